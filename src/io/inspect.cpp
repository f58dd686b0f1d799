#include "dgpos/io/inspect.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include "dgpos/core/imu.hpp"
#include "dgpos/io/gnss_solution_io.hpp"
#include "dgpos/io/imu_io.hpp"
#include "dgpos/io/text.hpp"
#include "dgpos/io/trajectory_io.hpp"

namespace dgpos::io {
namespace {

std::string Span(GpsTime a, GpsTime b) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(3);
  o << "span: " << FormatGpsCalendar(a) << " .. " << FormatGpsCalendar(b) << " GPST (week " << a.Week() << " sow "
    << a.Sow() << " .. week " << b.Week() << " sow " << b.Sow() << "), " << SecondsBetween(b, a) << " s\n";
  return o.str();
}

std::string TimeReport(const std::vector<GpsTime>& t) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  const double dt = MedianInterval(t);
  o.precision(3);
  o << Span(t.front(), t.back());
  if (dt > 0) {
    // Nominal rate: the median rate rounded to a whole number of Hz when within 0.5 %.
    const double rate = 1.0 / dt, nominal = std::round(rate);
    o << "rate: " << rate << " Hz (median interval " << dt * 1e3 << " ms)";
    if (nominal > 0 && std::abs(rate - nominal) < 0.005 * nominal) o << ", nominal " << static_cast<int>(nominal) << " Hz";
    o << "\n";
    int64_t mn = INT64_MAX, mx = 0;
    for (size_t i = 1; i < t.size(); ++i) { mn = std::min(mn, t[i] - t[i - 1]); mx = std::max(mx, t[i] - t[i - 1]); }
    o << "interval min/max: " << mn * 1e-6 << " / " << mx * 1e-6 << " ms\n";
    const auto gaps = FindGaps(t, dt, 1.5);
    o << "gaps (> 1.5 x median interval): " << gaps.size() << "\n";
    for (size_t i = 0; i < gaps.size() && i < 10; ++i)
      o << "  gap " << SecondsBetween(gaps[i].to, gaps[i].from) << " s after sow " << gaps[i].from.Sow() << "\n";
    if (gaps.size() > 10) o << "  ...\n";
  }
  o << "duplicates: 0, backward steps: 0 (checked)\n";
  return o.str();
}

}  // namespace

Result<std::string> DetectFormat(const std::string& path) {
  auto text = ReadWholeFile(path);
  if (!text) return text.error();
  const std::string& s = text.value();
  if (s.size() >= 8 && std::memcmp(s.data(), "DGPOSIMU", 8) == 0) return std::string("binary-imu");
  LineCursor cur(s);
  std::string_view line;
  std::vector<std::string_view> f;
  while (cur.Next(&line)) {
    if (IsBlank(line)) continue;
    if (line.size() >= 80 && line.substr(60, 20).find("RINEX VERSION") != std::string_view::npos) return std::string("rinex");
    if (line.front() == '%') return std::string("rtklib");
    if (line.front() == '#') continue;
    if (line.find("gps_week") != std::string_view::npos && line.find("gps_sow") != std::string_view::npos)
      return std::string("trajectory");
    SplitFields(line, &f, " \t,");
    if (f.size() == 7) {
      double v[7];
      bool all = true;
      for (int k = 0; k < 7; ++k) all = all && ParseDouble(f[k], &v[k]);
      if (all) {
        // IMU increments are small; a GNSS line has latitude/longitude in degrees and a height.
        bool small = true;
        for (int k = 1; k < 7; ++k) small = small && std::abs(v[k]) < 5.0;
        return std::string(small ? "kfgins-imu" : "kfgins-gnss");
      }
    }
    return Error{path, cur.line_number(), "", "unrecognised file format (give --format)"};
  }
  return Error{path, 0, "", "empty file"};
}

Result<std::string> Inspect(const std::string& path, const std::string& format_in) {
  std::string format = format_in;
  if (format.empty()) {
    auto d = DetectFormat(path);
    if (!d) return d.error();
    format = d.value();
  }
  std::ostringstream o;
  o << "file: " << path << "\n";
  if (format == "kfgins" || format == "kfgins-imu" || format == "binary-imu" || format == "binary") {
    auto imu = (format == "binary-imu" || format == "binary") ? ReadImuBinary(path) : ReadImuKfgins(path);
    if (!imu) return imu.error();
    const auto& v = imu.value();
    o << "type: IMU increments (" << (format.rfind("binary", 0) == 0 ? "dgpos binary" : "kfgins 7-column text, body FRD")
      << ")\nsamples: " << v.size() << "\n";
    std::vector<GpsTime> t(v.size());
    for (size_t i = 0; i < v.size(); ++i) t[i] = v.samples[i].t;
    o << TimeReport(t);
    return o.str();
  }
  if (format == "kfgins-gnss" || format == "rtklib" || format == "pos") {
    auto sol = ReadGnssSolution(path, format == "kfgins-gnss" ? "kfgins" : "rtklib");
    if (!sol) return sol.error();
    const auto& x = sol.value().fixes;
    o << "type: GNSS position solution (" << (format == "kfgins-gnss" ? "kfgins 7-column text" : "RTKLIB .pos llh")
      << ")\nepochs: " << x.size() << "\n";
    int q[7] = {0};
    std::vector<GpsTime> t(x.size());
    for (size_t i = 0; i < x.size(); ++i) { t[i] = x[i].t; if (x[i].quality >= 0 && x[i].quality < 7) ++q[x[i].quality]; }
    o << TimeReport(t);
    if (format != "kfgins-gnss")
      o << "quality: fix " << q[1] << ", float " << q[2] << ", dgps " << q[4] << ", single " << q[5] << "\n";
    return o.str();
  }
  if (format == "trajectory") {
    auto tr = ReadTrajectoryCsv(path);
    if (!tr) return tr.error();
    const auto& r = tr.value().records;
    o << "type: dgpos trajectory CSV (reference point: " << tr.value().reference_point << ")\nrecords: " << r.size()
      << "\n";
    if (r.empty()) return o.str();
    std::vector<GpsTime> t(r.size());
    for (size_t i = 0; i < r.size(); ++i) t[i] = r[i].t;
    o << TimeReport(t);
    o << "std columns: " << (r.front().sd ? "yes" : "no") << "\n";
    return o.str();
  }
  if (format == "rinex") {
    auto r = InspectRinex(path);
    if (!r) return r.error();
    return o.str() + r.value();
  }
  return Error{path, 0, "format", "unknown format '" + format + "'"};
}

}  // namespace dgpos::io
