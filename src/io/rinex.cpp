// RINEX 2.10/2.11 and 3.02-3.05 observation and navigation readers, RINEX 3.04 observation
// writer (docs/formats.md "RINEX", docs/gnss.md §1). Errors name file, line and field.
#include "dgpos/io/rinex.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdarg>
#include <cstring>
#include <limits>
#include <map>

#include "dgpos/io/atomic_file.hpp"
#include "dgpos/io/text.hpp"

namespace dgpos::io {
namespace {

using gnss::ObsData;
using gnss::ObsEpoch;
using gnss::ObsValue;
using gnss::SatId;
using gnss::SatObservation;
using gnss::System;

std::string_view Col(std::string_view line, size_t start, size_t len) {
  if (start >= line.size()) return {};
  return line.substr(start, std::min(len, line.size() - start));
}

std::string_view Label(std::string_view line) { return line.size() > 60 ? Trim(line.substr(60)) : std::string_view{}; }

class Parser {
 public:
  Parser(std::string_view text, const std::string& name) : cur_(text), name_(name) {}
  bool Next(std::string_view* line) { return cur_.Next(line); }
  int line() const { return cur_.line_number(); }
  bool unterminated() const { return cur_.last_unterminated(); }
  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw DataError(name_, cur_.line_number(), field, what);
  }
  // Next line or a "truncated" error naming what was expected.
  std::string_view Require(const char* what) {
    std::string_view l;
    if (!cur_.Next(&l)) Fail(what, "file ends early (truncated file?)");
    return l;
  }
  double Double(std::string_view s, const char* field, bool blank_ok = false) const {
    const std::string_view t = Trim(s);
    if (t.empty()) {
      if (blank_ok) return 0.0;
      Fail(field, "missing value");
    }
    double v = 0;
    if (!ParseDouble(t, &v)) Fail(field, "not a number: '" + std::string(t) + "'");
    return v;
  }
  long long Int(std::string_view s, const char* field, bool blank_ok = false) const {
    const std::string_view t = Trim(s);
    if (t.empty()) {
      if (blank_ok) return 0;
      Fail(field, "missing value");
    }
    long long v = 0;
    if (!ParseInt(t, &v)) Fail(field, "not an integer: '" + std::string(t) + "'");
    return v;
  }
  SatId Sat(std::string_view s, char default_sys) const {
    if (s.size() < 2) Fail("satellite", "missing satellite number");
    char c = s[0];
    std::string_view num = s.substr(1);
    if (c == ' ') c = default_sys == 'M' ? 'G' : default_sys;
    if (c >= '0' && c <= '9') {
      c = default_sys == 'M' ? 'G' : default_sys;
      num = s;
    }
    if (!gnss::IsSystemLetter(c)) Fail("satellite", std::string("unknown system letter '") + c + "'");
    const long long prn = Int(num, "satellite");
    if (prn < 1 || prn > 99) Fail("satellite", "PRN out of range");
    return SatId{static_cast<System>(c), static_cast<int>(prn)};
  }
  GpsTime Epoch(long long y, long long mo, long long d, long long h, long long mi, double s, const char* field) const {
    if (y >= 0 && y < 100) y += y < 80 ? 2000 : 1900;
    if (y < 1980 || y > 2200) Fail(field, "year out of range 1980..2200");
    if (mo < 1 || mo > 12 || d < 1 || d > 31 || h < 0 || h > 23 || mi < 0 || mi > 59 || s < 0 || s >= 61)
      Fail(field, "invalid date/time");
    CalendarTime c;
    c.year = static_cast<int>(y);
    c.month = static_cast<int>(mo);
    c.day = static_cast<int>(d);
    c.hour = static_cast<int>(h);
    c.minute = static_cast<int>(mi);
    c.second = s;
    return FromGpsCalendar(c);
  }

 private:
  LineCursor cur_;
  const std::string& name_;
};

// RINEX 2 observation type -> RINEX 3 code (docs/gnss.md "Signal choice").
std::string TranslateV2(std::string_view t) {
  if (t.size() != 2) return std::string(t);
  const char type = t[0] == 'P' ? 'C' : t[0];
  const char band = t[1];
  char attr = 'X';
  if (band == '1') attr = t[0] == 'P' ? 'W' : 'C';
  if (band == '2') attr = (t[0] == 'C') ? 'C' : 'W';
  return std::string{type, band, attr};
}

// Band digits (processing index 0, 1) per system.
std::pair<char, char> Bands(char sys) {
  switch (sys) {
    case 'E': return {'1', '5'};
    case 'C': return {'2', '7'};
    case 'S': return {'1', '5'};
    case 'I': return {'5', '9'};
    default: return {'1', '2'};
  }
}

int AttrRank(char sys, char band, char attr) {
  const char* order = "CWPXLSIQBYMDZNA";
  if (sys == 'G' && band == '2') order = "WPXLSCDYMN";
  if (sys == 'G' && band == '1') order = "CWPXLSYMN";
  const char* p = std::strchr(order, attr);
  return p ? static_cast<int>(p - order) : 100;
}

struct SystemIndex {
  // [type C,L,D,S][band] -> header indices in priority order
  std::vector<int> idx[4][2];
};

SystemIndex BuildIndex(char sys, const std::vector<std::string>& codes) {
  SystemIndex si;
  const auto bands = Bands(sys);
  const char types[4] = {'C', 'L', 'D', 'S'};
  for (int t = 0; t < 4; ++t)
    for (int b = 0; b < 2; ++b) {
      const char band = b == 0 ? bands.first : bands.second;
      std::vector<int>& v = si.idx[t][b];
      for (int i = 0; i < static_cast<int>(codes.size()); ++i)
        if (codes[i].size() == 3 && codes[i][0] == types[t] && codes[i][1] == band) v.push_back(i);
      std::stable_sort(v.begin(), v.end(), [&](int a, int c) {
        return AttrRank(sys, band, codes[a][2]) < AttrRank(sys, band, codes[c][2]);
      });
    }
  return si;
}

void FillView(const SystemIndex& si, SatObservation* so) {
  // First present value in priority order, or nullptr.
  auto first = [&](const std::vector<int>& idx) -> const ObsValue* {
    for (int i : idx)
      if (so->values[i].present) return &so->values[i];
    return nullptr;
  };
  for (int b = 0; b < 2; ++b) {
    if (const ObsValue* v = first(si.idx[0][b])) so->code_m[b] = v->value;
    if (const ObsValue* v = first(si.idx[1][b])) {
      so->phase_cyc[b] = v->value;
      so->lli[b] = v->lli;
    }
    if (const ObsValue* v = first(si.idx[2][b])) so->doppler_hz[b] = v->value;
    if (const ObsValue* v = first(si.idx[3][b])) so->snr_dbhz[b] = v->value;
  }
}

void ParseValue(const Parser& p, std::string_view f, ObsValue* v) {
  const std::string_view num = Trim(Col(f, 0, 14));
  if (num.empty()) return;
  double x = 0;
  if (!ParseDouble(num, &x)) p.Fail("observation", "not a number: '" + std::string(num) + "'");
  v->value = x;
  v->present = x != 0.0;
  if (f.size() > 14 && f[14] >= '0' && f[14] <= '9') v->lli = f[14] - '0';
  if (f.size() > 15 && f[15] >= '0' && f[15] <= '9') v->ssi = f[15] - '0';
}

ObsData ParseObs(std::string_view text, const std::string& name) {
  Parser p(text, name);
  ObsData d;
  auto& h = d.header;
  std::string_view line;
  bool have_version = false, end = false;
  std::vector<std::string> v2types;
  int v2_n = 0;
  char v3_sys = 0;
  int v3_n = 0;
  while (p.Next(&line)) {
    const std::string_view lab = Label(line);
    if (!have_version) {
      if (lab != "RINEX VERSION / TYPE") p.Fail("header", "first line is not 'RINEX VERSION / TYPE'");
      h.version = p.Double(Col(line, 0, 9), "RINEX VERSION");
      const char type = line.size() > 20 ? line[20] : ' ';
      if (type != 'O') p.Fail("RINEX VERSION / TYPE", "not an observation file (type '" + std::string(1, type) + "')");
      h.file_system = line.size() > 40 && line[40] != ' ' ? line[40] : 'G';
      if (h.version < 2.0 || h.version >= 4.0) p.Fail("RINEX VERSION", "unsupported version");
      have_version = true;
      continue;
    }
    if (lab == "END OF HEADER") {
      end = true;
      break;
    }
    if (lab == "MARKER NAME") h.marker_name = std::string(Trim(Col(line, 0, 60)));
    else if (lab == "REC # / TYPE / VERS") h.receiver_type = std::string(Trim(Col(line, 20, 20)));
    else if (lab == "ANT # / TYPE") h.antenna_type = std::string(Trim(Col(line, 20, 20)));
    else if (lab == "APPROX POSITION XYZ") {
      for (int i = 0; i < 3; ++i) h.approx_r_e(i) = p.Double(Col(line, 14 * i, 14), "APPROX POSITION XYZ", true);
    } else if (lab == "ANTENNA: DELTA H/E/N") {
      for (int i = 0; i < 3; ++i) h.antenna_delta_hen(i) = p.Double(Col(line, 14 * i, 14), "ANTENNA: DELTA H/E/N", true);
    } else if (lab == "INTERVAL") {
      h.interval_s = p.Double(Col(line, 0, 10), "INTERVAL", true);
    } else if (lab == "# / TYPES OF OBSERV" && h.version < 3.0) {
      if (!Trim(Col(line, 0, 6)).empty()) v2_n = static_cast<int>(p.Int(Col(line, 0, 6), "# / TYPES OF OBSERV"));
      for (int i = 0; i < 9 && static_cast<int>(v2types.size()) < v2_n; ++i) {
        const std::string_view t = Trim(Col(line, 10 + 6 * i, 2));
        if (t.empty()) p.Fail("# / TYPES OF OBSERV", "fewer types than announced");
        v2types.emplace_back(t);
      }
    } else if (lab == "SYS / # / OBS TYPES" && h.version >= 3.0) {
      if (line[0] != ' ') {
        v3_sys = line[0];
        if (!gnss::IsSystemLetter(v3_sys)) p.Fail("SYS / # / OBS TYPES", "unknown system letter");
        v3_n = static_cast<int>(p.Int(Col(line, 3, 3), "SYS / # / OBS TYPES"));
      } else if (v3_sys == 0) {
        p.Fail("SYS / # / OBS TYPES", "continuation line without a system");
      }
      auto& list = h.codes[v3_sys];
      for (int i = 0; i < 13 && static_cast<int>(list.size()) < v3_n; ++i) {
        const std::string_view t = Trim(Col(line, 7 + 4 * i, 3));
        if (t.size() != 3) p.Fail("SYS / # / OBS TYPES", "fewer codes than announced");
        list.emplace_back(t);
      }
    }
  }
  if (!have_version) p.Fail("header", "empty file");
  if (!end) p.Fail("header", "file ends before END OF HEADER (truncated RINEX?)");
  if (h.version < 3.0) {
    if (v2types.empty() || static_cast<int>(v2types.size()) != v2_n) p.Fail("# / TYPES OF OBSERV", "missing or incomplete");
    std::vector<std::string> codes;
    for (const auto& t : v2types) codes.push_back(TranslateV2(t));
    for (char s : {'G', 'R', 'E', 'S', 'J', 'C', 'I'}) h.codes[s] = codes;
  } else if (h.codes.empty()) {
    p.Fail("SYS / # / OBS TYPES", "missing");
  }
  std::map<char, SystemIndex> index;
  for (const auto& [s, c] : h.codes) index[s] = BuildIndex(s, c);

  const bool v3 = h.version >= 3.0;
  const int n2 = v3 ? 0 : static_cast<int>(v2types.size());
  GpsTime last{std::numeric_limits<int64_t>::min()};
  while (p.Next(&line)) {
    if (IsBlank(line)) continue;
    ObsEpoch ep;
    int nsat = 0;
    std::vector<SatId> v2sats;
    if (v3) {
      if (line[0] != '>') p.Fail("epoch", "expected an epoch line starting with '>'");
      ep.flag = static_cast<int>(p.Int(Col(line, 31, 1), "epoch flag"));
      nsat = static_cast<int>(p.Int(Col(line, 32, 3), "number of satellites"));
      if (ep.flag >= 2 && ep.flag <= 5) {
        for (int i = 0; i < nsat; ++i) p.Require("event record");
        continue;
      }
      ep.t = p.Epoch(p.Int(Col(line, 2, 4), "epoch year"), p.Int(Col(line, 7, 2), "epoch month"),
                     p.Int(Col(line, 10, 2), "epoch day"), p.Int(Col(line, 13, 2), "epoch hour"),
                     p.Int(Col(line, 16, 2), "epoch minute"), p.Double(Col(line, 18, 11), "epoch second"), "epoch");
      ep.rcv_clock_offset_s = p.Double(Col(line, 41, 15), "receiver clock offset", true);
    } else {
      ep.flag = static_cast<int>(p.Int(Col(line, 28, 1), "epoch flag"));
      nsat = static_cast<int>(p.Int(Col(line, 29, 3), "number of satellites"));
      if (ep.flag >= 2 && ep.flag <= 5) {
        for (int i = 0; i < nsat; ++i) p.Require("event record");
        continue;
      }
      std::vector<std::string_view> f;
      SplitFields(Col(line, 0, 26), &f, " ");
      if (f.size() != 6) p.Fail("epoch", "expected 'yy mm dd hh mm ss.sssssss'");
      ep.t = p.Epoch(p.Int(f[0], "epoch year"), p.Int(f[1], "epoch month"), p.Int(f[2], "epoch day"),
                     p.Int(f[3], "epoch hour"), p.Int(f[4], "epoch minute"), p.Double(f[5], "epoch second"), "epoch");
      ep.rcv_clock_offset_s = p.Double(Col(line, 68, 12), "receiver clock offset", true);
      std::string_view sl = line;
      for (int i = 0; i < nsat; ++i) {
        if (i > 0 && i % 12 == 0) sl = p.Require("satellite list continuation");
        v2sats.push_back(p.Sat(Col(sl, 32 + 3 * (i % 12), 3), h.file_system));
      }
    }
    if (nsat < 0 || nsat > 999) p.Fail("number of satellites", "out of range");
    const int epoch_line = p.line();
    for (int i = 0; i < nsat; ++i) {
      SatObservation so;
      if (v3) {
        const std::string_view l = p.Require("satellite observation record");
        so.sat = p.Sat(Col(l, 0, 3), 'G');
        const auto it = h.codes.find(static_cast<char>(so.sat.sys));
        if (it == h.codes.end()) p.Fail("satellite", "system has no SYS / # / OBS TYPES record");
        const int n = static_cast<int>(it->second.size());
        so.values.resize(n);
        for (int k = 0; k < n; ++k) ParseValue(p, Col(l, 3 + 16 * k, 16), &so.values[k]);
        if (p.unterminated()) p.Fail("observation", "last line not terminated (truncated file?)");
      } else {
        so.sat = v2sats[i];
        so.values.resize(n2);
        std::string_view l;
        for (int k = 0; k < n2; ++k) {
          if (k % 5 == 0) l = p.Require("observation record");
          ParseValue(p, Col(l, 16 * (k % 5), 16), &so.values[k]);
        }
        if (p.unterminated()) p.Fail("observation", "last line not terminated (truncated file?)");
      }
      FillView(index[static_cast<char>(so.sat.sys)], &so);
      ep.sats.push_back(std::move(so));
    }
    if (ep.flag == 6) continue;  // cycle-slip records: not observations
    if (ep.t <= last) {
      throw DataError(name, epoch_line, "epoch",
                      ep.t == last ? "duplicated epoch " + FormatGpsCalendar(ep.t)
                                   : "time goes backwards at " + FormatGpsCalendar(ep.t));
    }
    last = ep.t;
    d.epochs.push_back(std::move(ep));
  }
  return d;
}

gnss::NavData ParseNav(std::string_view text, const std::string& name) {
  Parser p(text, name);
  gnss::NavData nav;
  std::string_view line;
  double version = 0;
  char type = 0, sys = 'G';
  bool end = false;
  while (p.Next(&line)) {
    const std::string_view lab = Label(line);
    if (version == 0) {
      if (lab != "RINEX VERSION / TYPE") p.Fail("header", "first line is not 'RINEX VERSION / TYPE'");
      version = p.Double(Col(line, 0, 9), "RINEX VERSION");
      type = line.size() > 20 ? line[20] : ' ';
      if (version < 3.0) {
        if (type == 'N') sys = 'G';
        else if (type == 'G') sys = 'R';
        else if (type == 'H') sys = 'S';
        else if (type == 'E') sys = 'E';
        else p.Fail("RINEX VERSION / TYPE", "not a navigation file");
      } else {
        if (type != 'N') p.Fail("RINEX VERSION / TYPE", "not a navigation file");
        sys = line.size() > 40 && line[40] != ' ' ? line[40] : 'G';
      }
      if (version >= 4.0) p.Fail("RINEX VERSION", "RINEX 4 navigation is not supported");
      continue;
    }
    if (lab == "END OF HEADER") {
      end = true;
      break;
    }
    if (lab == "ION ALPHA" || lab == "ION BETA") {
      double* dst = lab == "ION ALPHA" ? nav.klobuchar.alpha : nav.klobuchar.beta;
      for (int i = 0; i < 4; ++i) dst[i] = p.Double(Col(line, 2 + 12 * i, 12), "ION ALPHA/BETA", true);
      if (lab == "ION BETA") nav.klobuchar.valid = true;
    } else if (lab == "IONOSPHERIC CORR") {
      const std::string_view k = Col(line, 0, 4);
      if (k == "GPSA" || k == "GPSB") {
        double* dst = k == "GPSA" ? nav.klobuchar.alpha : nav.klobuchar.beta;
        for (int i = 0; i < 4; ++i) dst[i] = p.Double(Col(line, 5 + 12 * i, 12), "IONOSPHERIC CORR", true);
        if (k == "GPSB") nav.klobuchar.valid = true;
      }
    } else if (lab == "LEAP SECONDS") {
      nav.leap_seconds = static_cast<int>(p.Int(Col(line, 0, 6), "LEAP SECONDS", true));
    }
  }
  if (version == 0) p.Fail("header", "empty file");
  if (!end) p.Fail("header", "file ends before END OF HEADER (truncated RINEX?)");
  const bool v3 = version >= 3.0;
  const size_t c0 = v3 ? 4 : 3;
  while (p.Next(&line)) {
    if (IsBlank(line)) continue;
    SatId sat;
    GpsTime toc;
    double clk[3];
    const int rec_line = p.line();
    char rsys = sys;
    if (v3) {
      sat = p.Sat(Col(line, 0, 3), 'G');
      rsys = static_cast<char>(sat.sys);
      toc = p.Epoch(p.Int(Col(line, 4, 4), "toc year"), p.Int(Col(line, 9, 2), "toc month"), p.Int(Col(line, 12, 2), "toc day"),
                    p.Int(Col(line, 15, 2), "toc hour"), p.Int(Col(line, 18, 2), "toc minute"),
                    p.Double(Col(line, 21, 2), "toc second"), "toc");
      for (int i = 0; i < 3; ++i) clk[i] = p.Double(Col(line, 23 + 19 * i, 19), "clock", true);
    } else {
      const long long prn = p.Int(Col(line, 0, 2), "PRN");
      if (prn < 1 || prn > 99) p.Fail("PRN", "out of range");
      sat = SatId{static_cast<System>(sys), static_cast<int>(prn)};
      std::vector<std::string_view> f;
      SplitFields(Col(line, 2, 20), &f, " ");
      if (f.size() != 6) p.Fail("toc", "expected 'yy mm dd hh mm ss.s'");
      toc = p.Epoch(p.Int(f[0], "toc year"), p.Int(f[1], "toc month"), p.Int(f[2], "toc day"), p.Int(f[3], "toc hour"),
                    p.Int(f[4], "toc minute"), p.Double(f[5], "toc second"), "toc");
      for (int i = 0; i < 3; ++i) clk[i] = p.Double(Col(line, 22 + 19 * i, 19), "clock", true);
    }
    const int norbit = (rsys == 'R' || rsys == 'S') ? 3 : 7;
    double o[7][4] = {};
    for (int k = 0; k < norbit; ++k) {
      const std::string_view l = p.Require("broadcast orbit line");
      for (int i = 0; i < 4; ++i) o[k][i] = p.Double(Col(l, c0 + 19 * i, 19), "broadcast orbit", true);
    }
    if (p.unterminated()) p.Fail("broadcast orbit", "last line not terminated (truncated file?)");
    if (rsys == 'R') {
      gnss::GlonassEphemeris g;
      g.sat = sat;
      // GLONASS toc is UTC.
      const CalendarTime c = ToGpsCalendar(toc);
      g.toc = FromUtc(c);
      g.tau_n = -clk[0];
      g.gamma_n = clk[1];
      for (int i = 0; i < 3; ++i) {
        g.r_e(i) = o[i][0] * 1e3;
        g.v_e(i) = o[i][1] * 1e3;
        g.a_e(i) = o[i][2] * 1e3;
      }
      if (std::abs(o[0][3]) > 1e6 || std::abs(o[1][3]) > 1e6)
        throw DataError(name, rec_line, "broadcast orbit", "implausible GLONASS health or frequency number");
      g.health = static_cast<int>(o[0][3]);
      g.freq_num = static_cast<int>(o[1][3]);
      nav.glo.push_back(g);
      continue;
    }
    if (rsys == 'S') continue;  // SBAS: parsed, not used
    gnss::Ephemeris e;
    e.sat = sat;
    e.af0 = clk[0];
    e.af1 = clk[1];
    e.af2 = clk[2];
    e.iode = o[0][0];
    e.crs = o[0][1];
    e.delta_n = o[0][2];
    e.m0 = o[0][3];
    e.cuc = o[1][0];
    e.e = o[1][1];
    e.cus = o[1][2];
    e.sqrt_a = o[1][3];
    const double toe_sow = o[2][0];
    e.cic = o[2][1];
    e.omega0 = o[2][2];
    e.cis = o[2][3];
    e.i0 = o[3][0];
    e.crc = o[3][1];
    e.omega = o[3][2];
    e.omega_dot = o[3][3];
    e.idot = o[4][0];
    double week = o[4][2];
    e.sv_accuracy_m = o[5][0];
    e.sv_health = o[5][1];
    e.tgd_s = o[5][2];
    e.iodc = o[5][3];
    e.fit_interval_h = (rsys == 'G' && o[6][1] > 0) ? o[6][1] : 4.0;
    if (e.sqrt_a < 1000.0 || toe_sow < 0 || toe_sow > 604800.0 || week < 0 || week > 9999)
      throw DataError(name, rec_line, "broadcast orbit", "implausible sqrt(A), toe or week");
    if (rsys == 'C') {  // BDT -> GPST
      week += 1356;
      toc = toc + 14 * kNsPerSec;
      e.toe = GpsTime::FromWeekSow(static_cast<int>(week), toe_sow) + 14 * kNsPerSec;
    } else {
      e.toe = GpsTime::FromWeekSow(static_cast<int>(week), toe_sow);
    }
    e.toc = toc;
    nav.eph.push_back(e);
  }
  return nav;
}

std::string Fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string Fmt(const char* f, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

std::string HeaderLine(const std::string& content, const char* label) {
  std::string s = content;
  s.resize(60, ' ');
  return s + label + "\n";
}

}  // namespace

// A parser that throws DataError, as a Result; and the same from a file.
template <class T, class F>
Result<T> Guarded(F parse, std::string_view text, const std::string& name) {
  try {
    return parse(text, name);
  } catch (const DataError& e) {
    return e.error();
  }
}
template <class T, class F>
Result<T> FromFile(F parse, const std::string& path) {
  auto t = ReadWholeFile(path);
  if (!t) return t.error();
  return Guarded<T>(parse, t.value(), path);
}

Result<gnss::ObsData> ParseRinexObs(std::string_view text, const std::string& name) {
  return Guarded<gnss::ObsData>(ParseObs, text, name);
}
Result<gnss::ObsData> ReadRinexObs(const std::string& path) { return FromFile<gnss::ObsData>(ParseObs, path); }
Result<gnss::NavData> ParseRinexNav(std::string_view text, const std::string& name) {
  return Guarded<gnss::NavData>(ParseNav, text, name);
}
Result<gnss::NavData> ReadRinexNav(const std::string& path) { return FromFile<gnss::NavData>(ParseNav, path); }

void MergeNav(const gnss::NavData& extra, gnss::NavData* into) {
  into->eph.insert(into->eph.end(), extra.eph.begin(), extra.eph.end());
  into->glo.insert(into->glo.end(), extra.glo.begin(), extra.glo.end());
  if (!into->klobuchar.valid) into->klobuchar = extra.klobuchar;
  if (into->leap_seconds == 0) into->leap_seconds = extra.leap_seconds;
}

std::string FormatRinex3Obs(const gnss::ObsData& data, const std::string& program) {
  const auto& h = data.header;
  std::string o;
  o.reserve(64 * 1024);
  bool mixed = h.codes.size() > 1;
  const char sys = mixed ? 'M' : (h.codes.empty() ? 'G' : h.codes.begin()->first);
  o += HeaderLine(Fmt("%9.2f%11s%-20s%c", 3.04, "", "OBSERVATION DATA", sys), "RINEX VERSION / TYPE");
  o += HeaderLine(Fmt("%-20s%-20s%-20s", program.c_str(), "dgpos", "20000101 000000 UTC"), "PGM / RUN BY / DATE");
  o += HeaderLine(h.marker_name.empty() ? "UNKNOWN" : h.marker_name, "MARKER NAME");
  o += HeaderLine("", "MARKER TYPE");
  o += HeaderLine(Fmt("%-20s%-40s", "dgpos", "dgpos"), "OBSERVER / AGENCY");
  o += HeaderLine(Fmt("%-20s%-20s%-20s", "0", h.receiver_type.empty() ? "SIMULATED" : h.receiver_type.c_str(), ""),
                  "REC # / TYPE / VERS");
  o += HeaderLine(Fmt("%-20s%-20s", "0", h.antenna_type.empty() ? "SIMULATED" : h.antenna_type.c_str()), "ANT # / TYPE");
  o += HeaderLine(Fmt("%14.4f%14.4f%14.4f", h.approx_r_e.x(), h.approx_r_e.y(), h.approx_r_e.z()), "APPROX POSITION XYZ");
  o += HeaderLine(Fmt("%14.4f%14.4f%14.4f", h.antenna_delta_hen.x(), h.antenna_delta_hen.y(), h.antenna_delta_hen.z()),
                  "ANTENNA: DELTA H/E/N");
  for (const auto& [s, codes] : h.codes) {
    for (size_t i = 0; i < codes.size() || i == 0; i += 13) {
      std::string l = i == 0 ? Fmt("%c  %3d", s, static_cast<int>(codes.size())) : std::string(6, ' ');
      for (size_t k = i; k < std::min(codes.size(), i + 13); ++k) l += " " + codes[k];
      o += HeaderLine(l, "SYS / # / OBS TYPES");
      if (codes.empty()) break;
    }
  }
  if (h.interval_s > 0) o += HeaderLine(Fmt("%10.3f", h.interval_s), "INTERVAL");
  if (!data.epochs.empty()) {
    const CalendarTime c = ToGpsCalendar(data.epochs.front().t);
    o += HeaderLine(Fmt("  %4d    %02d    %02d    %02d    %02d   %10.7f     GPS", c.year, c.month, c.day, c.hour, c.minute,
                        c.second),
                    "TIME OF FIRST OBS");
  }
  for (const auto& [s, codes] : h.codes) {
    (void)codes;
    o += HeaderLine(Fmt("%c", s), "SYS / PHASE SHIFT");
  }
  o += HeaderLine("", "END OF HEADER");
  for (const auto& ep : data.epochs) {
    const CalendarTime c = ToGpsCalendar(ep.t);
    o += Fmt("> %4d %02d %02d %02d %02d%11.7f  %d%3d      %15.12f\n", c.year, c.month, c.day, c.hour, c.minute,
             c.second, ep.flag, static_cast<int>(ep.sats.size()), ep.rcv_clock_offset_s);
    for (const auto& so : ep.sats) {
      o += so.sat.ToString();
      for (const auto& v : so.values) {
        if (!v.present) {
          o += "                ";
          continue;
        }
        o += Fmt("%14.3f", v.value);
        o += v.lli ? static_cast<char>('0' + v.lli) : ' ';
        o += v.ssi ? static_cast<char>('0' + v.ssi) : ' ';
      }
      while (!o.empty() && o.back() == ' ') o.pop_back();
      o += "\n";
    }
  }
  return o;
}

Result<bool> WriteRinex3Obs(const std::string& path, const gnss::ObsData& data, const std::string& program) {
  return WriteFileAtomic(path, FormatRinex3Obs(data, program));
}

}  // namespace dgpos::io
