// `dgpos inspect` for RINEX observation and navigation files: epochs, interval, satellites,
// signals (observation); ephemerides per system (navigation). Errors carry FILE:LINE.
#include <algorithm>
#include <map>
#include <set>
#include <limits>
#include <sstream>

#include "dgpos/io/inspect.hpp"
#include "dgpos/io/rinex.hpp"
#include "dgpos/io/text.hpp"

namespace dgpos::io {
namespace {

char RinexFileType(std::string_view text) {
  LineCursor cur(text);
  std::string_view line;
  if (!cur.Next(&line) || line.size() < 21) return 0;
  return line[20];
}

std::string InspectObs(const gnss::ObsData& d) {
  std::ostringstream o;
  const auto& h = d.header;
  o << "type: RINEX " << h.version << " observation (" << h.file_system << ")\n";
  if (!h.marker_name.empty()) o << "marker: " << h.marker_name << "\n";
  if (!h.receiver_type.empty()) o << "receiver: " << h.receiver_type << ", antenna: " << h.antenna_type << "\n";
  o << "epochs: " << d.epochs.size() << "\n";
  if (d.epochs.empty()) return o.str();
  o << "first: " << FormatGpsCalendar(d.epochs.front().t) << " GPST\n";
  o << "last:  " << FormatGpsCalendar(d.epochs.back().t) << " GPST\n";
  std::vector<int64_t> dts;
  for (size_t i = 1; i < d.epochs.size(); ++i) dts.push_back(d.epochs[i].t - d.epochs[i - 1].t);
  double interval = h.interval_s;
  if (!dts.empty()) {
    std::vector<int64_t> s = dts;
    std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
    interval = static_cast<double>(s[s.size() / 2]) * 1e-9;
  }
  o << "interval: " << interval << " s (header: " << h.interval_s << " s)\n";
  int gaps = 0;
  for (int64_t dt : dts)
    if (static_cast<double>(dt) * 1e-9 > 1.5 * interval) ++gaps;
  o << "gaps: " << gaps << "\n";
  std::map<char, std::set<int>> sats;
  std::map<char, std::map<std::string, int>> signal_count;
  size_t nobs = 0, lli = 0;
  for (const auto& ep : d.epochs)
    for (const auto& so : ep.sats) {
      const char s = static_cast<char>(so.sat.sys);
      sats[s].insert(so.sat.prn);
      const auto& codes = h.codes.at(s);
      for (size_t k = 0; k < so.values.size(); ++k)
        if (so.values[k].present) {
          ++signal_count[s][codes[k]];
          ++nobs;
          if (so.values[k].lli & 1) ++lli;
        }
    }
  size_t nsat = 0;
  for (const auto& [s, p] : sats) nsat += p.size();
  o << "satellites: " << nsat << "\n";
  for (const auto& [s, p] : sats) {
    o << "  " << s << ":";
    for (int prn : p) o << " " << gnss::SatId{static_cast<gnss::System>(s), prn}.ToString();
    o << "\n";
  }
  o << "signals:\n";
  for (const auto& [s, m] : signal_count) {
    o << "  " << s << ":";
    for (const auto& [c, n] : m) o << " " << c << "(" << n << ")";
    o << "\n";
  }
  o << "observations: " << nobs << ", with loss-of-lock flag: " << lli << "\n";
  return o.str();
}

std::string InspectNav(const gnss::NavData& n) {
  std::ostringstream o;
  o << "type: RINEX navigation\n";
  std::map<char, std::set<int>> sats;
  GpsTime t0{std::numeric_limits<int64_t>::max()}, t1{std::numeric_limits<int64_t>::min()};
  for (const auto& e : n.eph) {
    sats[static_cast<char>(e.sat.sys)].insert(e.sat.prn);
    t0 = std::min(t0, e.toc);
    t1 = std::max(t1, e.toc);
  }
  for (const auto& g : n.glo) sats['R'].insert(g.sat.prn);
  o << "ephemerides: " << n.eph.size() << " Keplerian, " << n.glo.size() << " GLONASS\n";
  if (!n.eph.empty()) o << "toc span: " << FormatGpsCalendar(t0, 0) << " .. " << FormatGpsCalendar(t1, 0) << " GPST\n";
  for (const auto& [s, p] : sats) o << "  " << s << ": " << p.size() << " satellites\n";
  o << "klobuchar: " << (n.klobuchar.valid ? "yes" : "no") << ", leap seconds: " << n.leap_seconds << "\n";
  return o.str();
}

}  // namespace

Result<std::string> InspectRinex(const std::string& path) {
  auto text = ReadWholeFile(path);
  if (!text) return text.error();
  const char type = RinexFileType(text.value());
  if (type == 'O') {
    auto d = ParseRinexObs(text.value(), path);
    if (!d) return d.error();
    return InspectObs(d.value());
  }
  auto n = ParseRinexNav(text.value(), path);
  if (!n) return n.error();
  return InspectNav(n.value());
}

}  // namespace dgpos::io
