#include "dgpos/io/gnss_solution_io.hpp"

#include <cmath>
#include <cstdio>

#include "dgpos/core/units.hpp"
#include "dgpos/io/atomic_file.hpp"
#include "dgpos/io/text.hpp"

namespace dgpos::io {
namespace {

bool ParseDateTime(std::string_view d, std::string_view t, GpsTime* out) {
  // "YYYY/MM/DD" "hh:mm:ss.sss"
  long long y, mo, da, hh, mi;
  double ss;
  if (d.size() != 10 || d[4] != '/' || d[7] != '/') return false;
  if (!ParseInt(d.substr(0, 4), &y) || !ParseInt(d.substr(5, 2), &mo) || !ParseInt(d.substr(8, 2), &da)) return false;
  if (t.size() < 8 || t[2] != ':' || t[5] != ':') return false;
  if (!ParseInt(t.substr(0, 2), &hh) || !ParseInt(t.substr(3, 2), &mi) || !ParseDouble(t.substr(6), &ss)) return false;
  if (mo < 1 || mo > 12 || da < 1 || da > 31 || hh > 23 || mi > 59 || ss < 0 || ss >= 61) return false;
  CalendarTime c{static_cast<int>(y), static_cast<int>(mo), static_cast<int>(da), static_cast<int>(hh),
                 static_cast<int>(mi), ss};
  *out = FromGpsCalendar(c);
  return true;
}

Result<bool> CheckIncreasing(const std::string& path, int line, const GnssSolution& s, GpsTime t) {
  if (!s.fixes.empty() && t <= s.fixes.back().t)
    return Error{path, line, "time", t == s.fixes.back().t ? "duplicate time tag" : "time goes backwards"};
  return true;
}

}  // namespace

Result<GnssSolution> ReadRtklibPos(const std::string& path) {
  auto text = ReadWholeFile(path);
  if (!text) return text.error();
  LineCursor cur(text.value());
  std::string_view line;
  std::vector<std::string_view> f;
  GnssSolution sol;
  bool header_seen = false;
  static const char* kNames[] = {"date", "time", "latitude", "longitude", "height", "Q", "ns",
                                 "sdn", "sde", "sdu", "sdne", "sdeu", "sdun", "age", "ratio",
                                 "vn", "ve", "vu", "sdvn", "sdve", "sdvu"};
  while (cur.Next(&line)) {
    if (IsBlank(line)) continue;
    if (line.front() == '%') {
      if (line.find("GPST") != std::string_view::npos && line.find("latitude(deg)") != std::string_view::npos)
        header_seen = true;
      else if (line.find("UTC") != std::string_view::npos || line.find("x-ecef") != std::string_view::npos ||
               line.find("e-baseline") != std::string_view::npos || line.find("latitude(d'\")") != std::string_view::npos)
        return Error{path, cur.line_number(), "header",
                     "only the llh (decimal degrees) GPST layout is read; set RTKLIB out-solformat=llh, out-timesys=gpst"};
      continue;
    }
    SplitFields(line, &f, " \t");
    if (f.size() < 15)
      return Error{path, cur.line_number(), f.size() < 15 ? kNames[f.size()] : "",
                   "expected at least 15 columns, found " + std::to_string(f.size())};
    GnssFix x;
    if (!ParseDateTime(f[0], f[1], &x.t))
      return Error{path, cur.line_number(), "time", "not a 'YYYY/MM/DD hh:mm:ss.sss' GPST epoch"};
    double v[21];
    const size_t n = std::min<size_t>(f.size(), 21);
    for (size_t k = 2; k < n; ++k)
      if (!ParseDouble(f[k], &v[k]))
        return Error{path, cur.line_number(), kNames[k], "not a finite number: '" + std::string(f[k]) + "'"};
    x.lat_rad = v[2] * kDeg;
    x.lon_rad = v[3] * kDeg;
    x.h_m = v[4];
    x.quality = static_cast<int>(v[5]);
    x.num_sats = static_cast<int>(v[6]);
    x.sd_enu_m = Eigen::Vector3d(v[8], v[7], v[9]);
    x.ratio = v[14];
    if (n >= 18) x.v_enu_mps = Eigen::Vector3d(v[16], v[15], v[17]);
    if (n >= 21) x.sd_v_enu_mps = Eigen::Vector3d(v[19], v[18], v[20]);
    auto ok = CheckIncreasing(path, cur.line_number(), sol, x.t);
    if (!ok) return ok.error();
    sol.fixes.push_back(x);
  }
  if (!header_seen && sol.fixes.empty()) return Error{path, 0, "", "no RTKLIB solution records"};
  if (sol.fixes.empty()) return Error{path, 0, "", "no solution epochs"};
  return sol;
}

Result<bool> WriteRtklibPos(const std::string& path, const GnssSolution& sol, const std::string& program) {
  AtomicFile out(path);
  if (!out.ok()) return out.error();
  std::string s = "% program   : " + program + "\n";
  s += "% (lat/lon/height=WGS84/ellipsoidal,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp,ns=# of satellites)\n";
  s += "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio\n";
  char buf[320];
  for (const GnssFix& x : sol.fixes) {
    std::snprintf(buf, sizeof buf, "%s %14.9f %14.9f %10.4f %3d %3d %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f %6.2f %6.1f\n",
                  FormatGpsCalendar(x.t, 3).c_str(), x.lat_rad / kDeg, x.lon_rad / kDeg, x.h_m, x.quality, x.num_sats,
                  x.sd_enu_m.y(), x.sd_enu_m.x(), x.sd_enu_m.z(), 0.0, 0.0, 0.0, 0.0, x.ratio);
    s += buf;
  }
  out.Write(s);
  return out.Commit();
}

Result<GnssSolution> ReadGnssKfgins(const std::string& path, int gps_week) {
  auto text = ReadWholeFile(path);
  if (!text) return text.error();
  LineCursor cur(text.value());
  std::string_view line;
  std::vector<std::string_view> f;
  GnssSolution sol;
  static const char* kNames[] = {"sow", "lat_deg", "lon_deg", "h_m", "sd_n_m", "sd_e_m", "sd_u_m"};
  int week = gps_week;
  double last_sow = -1;
  while (cur.Next(&line)) {
    if (IsBlank(line) || Trim(line).front() == '#') continue;
    SplitFields(line, &f, " \t,");
    if (f.size() < 7)
      return Error{path, cur.line_number(), kNames[f.size()],
                   "expected 7 columns (sow, lat, lon, h, sd N E U), found " + std::to_string(f.size())};
    double v[7];
    for (int k = 0; k < 7; ++k)
      if (!ParseDouble(f[k], &v[k]))
        return Error{path, cur.line_number(), kNames[k], "not a finite number: '" + std::string(f[k]) + "'"};
    if (last_sow >= 0 && v[0] < last_sow - 302400.0) ++week;
    last_sow = v[0];
    GnssFix x;
    x.t = GpsTime::FromWeekSow(week, v[0]);
    if (std::abs(v[1]) > 90) return Error{path, cur.line_number(), "lat_deg", "latitude outside [-90, 90]"};
    x.lat_rad = v[1] * kDeg;
    x.lon_rad = v[2] * kDeg;
    x.h_m = v[3];
    x.sd_enu_m = Eigen::Vector3d(v[5], v[4], v[6]);
    if (!(x.sd_enu_m.minCoeff() > 0)) return Error{path, cur.line_number(), "sd", "standard deviations must be > 0"};
    auto ok = CheckIncreasing(path, cur.line_number(), sol, x.t);
    if (!ok) return ok.error();
    sol.fixes.push_back(x);
  }
  if (sol.fixes.empty()) return Error{path, 0, "", "no GNSS epochs"};
  return sol;
}

Result<GnssSolution> ReadGnssSolution(const std::string& path, const std::string& format, int gps_week) {
  if (format == "kfgins") return ReadGnssKfgins(path, gps_week);
  if (format == "rtklib" || format == "pos") return ReadRtklibPos(path);
  return Error{path, 0, "gnss-format", "unknown GNSS solution format '" + format + "' (rtklib, kfgins)"};
}

}  // namespace dgpos::io
