// dgpos align: static coarse + fine alignment with a report (docs/ins.md "Alignment").
#include <spdlog/spdlog.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "imu_options.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/io/atomic_file.hpp"
#include "dgpos/io/imu_io.hpp"
#include "dgpos/io/text.hpp"
#include "dgpos/ins/alignment.hpp"

namespace {
struct Opts {
  std::string imu, format = "kfgins", imu_csv, window, pos, out;
  int gps_week = 0;
  double gyro_bias_sd_deg_h = 0.01, accel_bias_sd_ug = 50.0, max_heading_sd_deg = 1.0;
  bool no_fine = false;
};

bool ParseList(const std::string& s, size_t n, std::vector<double>* v) {
  std::vector<std::string_view> f;
  dgpos::io::SplitFields(s, &f, ",");
  if (f.size() != n) return false;
  v->resize(n);
  for (size_t i = 0; i < n; ++i)
    if (!dgpos::io::ParseDouble(f[i], &(*v)[i])) return false;
  return true;
}

nlohmann::json AttJson(const dgpos::ins::AttitudeEstimate& a, bool heading) {
  using dgpos::kArcsec;
  using dgpos::kDeg;
  nlohmann::json j = {{"roll_deg", a.rph.roll / kDeg},
                      {"pitch_deg", a.rph.pitch / kDeg},
                      {"sd_roll_arcsec", a.sd.x() / kArcsec},
                      {"sd_pitch_arcsec", a.sd.y() / kArcsec}};
  if (heading) {
    j["heading_deg"] = a.rph.heading / kDeg;
    j["sd_heading_arcmin"] = a.sd.z() / dgpos::kArcmin;
  } else {
    j["heading_deg"] = nullptr;
    j["sd_heading_arcmin"] = nullptr;
  }
  return j;
}
}  // namespace

DGPOS_COMMAND("align", "Static alignment (levelling, gyrocompassing, ZUPT Kalman) with a report (docs/ins.md)",
              [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("--imu", o->imu, "IMU file")->required();
  sub.add_option("--imu-format", o->format, std::string(dgpos::cli::kImuFormatHelp) + "; default kfgins");
  sub.add_option("--imu-csv", o->imu_csv, dgpos::cli::kImuCsvHelp);
  sub.add_option("--static", o->window, "Static window T0,T1 [GPS seconds of week]")->required();
  sub.add_option("--gps-week", o->gps_week, "GPS week of the IMU tags (kfgins files carry only sow)");
  sub.add_option("--pos", o->pos, "Site LAT,LON,H [deg, deg, m] (default: latitude estimated from the gyros)");
  sub.add_option("--gyro-bias-sd", o->gyro_bias_sd_deg_h, "Gyro bias 1-sigma of the sensor spec [deg/h] (0.01)");
  sub.add_option("--accel-bias-sd", o->accel_bias_sd_ug, "Accelerometer bias 1-sigma [ug] (50)");
  sub.add_option("--max-heading-sd", o->max_heading_sd_deg,
                 "Refuse gyrocompassing above this predicted azimuth 1-sigma [deg] (1)");
  sub.add_flag("--no-fine", o->no_fine, "Coarse alignment only");
  sub.add_option("--out", o->out, "Alignment report (JSON)")->required();
  return dgpos::cli::Runner([o]() {
    using namespace dgpos;
    std::vector<double> win, pos;
    if (!ParseList(o->window, 2, &win) || !(win[1] > win[0]))
      return cli::UsageError("align", "--static needs T0,T1 with T1 > T0 (GPS seconds of week)");
    if (!o->pos.empty() && !ParseList(o->pos, 3, &pos))
      return cli::UsageError("align", "--pos needs LAT,LON,H (deg, deg, m)");
    io::ImuReadOptions ro;
    if (auto why = cli::ApplyImuFormat(o->format, o->imu_csv, &ro); !why.empty()) return cli::UsageError("align", why);
    ro.gps_week = o->gps_week;
    auto imu_r = io::ReadImu(o->imu, o->format, ro);
    if (!imu_r) throw DataError(imu_r.error());
    const ImuSeries& imu = imu_r.value();
    if (imu.size() < 2) throw DataError(o->imu, 0, "", "fewer than 2 IMU samples");
    const int week = imu.samples.front().t.Week();
    const GpsTime t0 = GpsTime::FromWeekSow(week, win[0]), t1 = GpsTime::FromWeekSow(week, win[1]);
    if (t1 <= imu.samples.front().t || t0 >= imu.samples.back().t)
      return cli::UsageError("align", "--static window is not inside the IMU record (" +
                                          std::to_string(imu.samples.front().t.Sow()) + " .. " +
                                          std::to_string(imu.samples.back().t.Sow()) + ")");
    ins::AlignmentOptions ao;
    ao.gyro_bias_sd = o->gyro_bias_sd_deg_h * kDegPerHour;
    ao.accel_bias_sd = o->accel_bias_sd_ug * kMicroG;
    ao.max_heading_sd = o->max_heading_sd_deg * kDeg;
    ao.fine = !o->no_fine;
    bool lat_estimated = false;
    if (!pos.empty()) {
      ao.lat = pos[0] * kDeg;
      ao.lon = pos[1] * kDeg;
      ao.h = pos[2];
    } else {
      // First pass only for the means, then the latitude from the Earth rate (docs/ins.md eq. (28)).
      ins::AlignmentOptions first = ao;
      first.fine = false;
      first.max_heading_sd = 1e9;
      auto r0 = ins::Align(imu, t0, t1, first);
      if (!r0) throw DataError(Error{o->imu, 0, r0.error().field, r0.error().what});
      ao.lat = ins::LatitudeFromStatic(r0.value().omega_ib_b, r0.value().f_ib_b);
      lat_estimated = true;
    }
    std::string why;
    if (!ao.Validate(&why)) return cli::UsageError("align", why);
    auto r = ins::Align(imu, t0, t1, ao);
    if (!r) throw DataError(Error{o->imu, 0, r.error().field, r.error().what});
    const ins::AlignmentReport& rep = r.value();
    nlohmann::json j;
    j["imu"] = o->imu;
    j["static"] = {{"gps_week", week}, {"t0_sow", win[0]}, {"t1_sow", win[1]}, {"samples", rep.samples}};
    j["position"] = {{"lat_deg", ao.lat / kDeg}, {"lon_deg", ao.lon / kDeg}, {"h_m", ao.h},
                     {"latitude_estimated_from_gyros", lat_estimated}};
    j["heading_valid"] = rep.heading_valid;
    j["message"] = rep.message;
    j["coarse"] = AttJson(rep.coarse, rep.heading_valid);
    if (rep.fine_done) {
      j["fine"] = AttJson(rep.fine, true);
      j["gyro_bias_deg_h"] = {rep.gyro_bias_b.x() / kDegPerHour, rep.gyro_bias_b.y() / kDegPerHour,
                              rep.gyro_bias_b.z() / kDegPerHour};
      j["accel_bias_ug"] = {rep.accel_bias_b.x() / kMicroG, rep.accel_bias_b.y() / kMicroG,
                            rep.accel_bias_b.z() / kMicroG};
    }
    j["noise"] = {{"arw_deg_sqrt_h", rep.arw / kDegPerSqrtHour},
                  {"vrw_ug_sqrt_hz", rep.vrw / kMicroGPerSqrtHz},
                  {"earth_rate_horizontal_deg_h", rep.expected_horizontal_rate / kDegPerHour},
                  {"measured_horizontal_deg_h", rep.measured_horizontal_rate / kDegPerHour}};
    j["frames"] = "roll/pitch/heading of the FRD body w.r.t. NED (heading clockwise from north)";
    auto w = io::WriteFileAtomic(o->out, j.dump(2) + "\n");
    if (!w) throw DataError(w.error());
    if (!rep.heading_valid) {
      spdlog::warn("{}", rep.message);
      return 1;
    }
    spdlog::info("{}", rep.message);
    const auto& b = rep.best();
    spdlog::info("roll {:.4f} deg, pitch {:.4f} deg, heading {:.4f} deg", b.rph.roll / kDeg, b.rph.pitch / kDeg,
                 b.rph.heading / kDeg);
    return 0;
  });
});
