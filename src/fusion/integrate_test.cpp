#include "dgpos/fusion/integrate.hpp"

#include <cmath>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"
#include "dgpos/io/config.hpp"
#include "dgpos/io/fusion_io.hpp"
#include "dgpos/io/gnss_solution_io.hpp"
#include "dgpos/io/imu_io.hpp"

namespace dgpos::fusion {
namespace {

using Eigen::Vector3d;

// ---------------------------------------------------------------------------------------------
// Monte Carlo consistency on simulated data: a stationary navigation-grade IMU (biases drawn
// per seed from the filter's own prior, white noise at the specified ARW/VRW), GNSS positions
// with 2 cm noise, 120 s static: coarse levelling + gyrocompassing, then fine alignment by
// the GNSS position updates. For a consistent filter e^2/sd^2 of each component averaged over N seeds is
// chi2(N)/N: 99 % bounds for N = 30 are [0.535, 1.671] (scipy.stats.chi2.ppf(0.005/0.995, 30)/30).
struct McResult {
  double nees[9] = {0};  // E N U, vE vN vU, roll pitch heading
};

McResult StaticMonteCarlo(int seeds) {
  Options o;
  o.imu.gyro_arw = 0.002 * kDegPerSqrtHour;
  o.imu.accel_vrw = 0.0005 * kMpsPerSqrtHour * 60.0;  // 0.03 m/s/sqrt(h)
  o.imu.gyro_bias_sd = 0.005 * kDegPerHour;
  o.imu.gyro_bias_tau_s = 1e6;
  o.imu.accel_bias_sd = 25 * kMicroG;
  o.imu.accel_bias_tau_s = 1e6;
  o.initial.heading_rad = 1.0 * kDeg;
  o.initial.roll_pitch_rad = 0.1 * kDeg;
  o.initial.position_m = 0.05;
  o.gnss_sd_floor_m = 0.0;
  // No ZUPT: with an exactly static truth the pseudo-measurement has no actual noise, which
  // would make any assumed R look pessimistic; GNSS positions alone are a fair test.
  o.zupt = false;
  o.smooth = false;
  const double lat = 50.9 * kDeg, lon = 6.46 * kDeg, h = 100.0;
  const Eigen::Matrix3d C_l_b = C_l_b_FromRollPitchHeading({0.01, -0.02, 1.0});
  const Vector3d g_l = geodesy::NormalGravity_l(lat, h);
  const Vector3d w_b = C_l_b.transpose() * geodesy::omega_ie_l(lat);
  const Vector3d f_b = -(C_l_b.transpose() * g_l);
  const double rate = 64.0, T = 120.0;
  const GpsTime t0 = GpsTime::FromWeekSow(1000, 1000.0);
  McResult r;
  for (int seed = 1; seed <= seeds; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    auto rv = [&] { return Vector3d(n01(rng), n01(rng), n01(rng)); };
    const Vector3d bg = rv() * o.imu.gyro_bias_sd, ba = rv() * o.imu.accel_bias_sd;
    ImuSeries imu;
    const int64_t dt_ns = static_cast<int64_t>(1e9 / rate);
    const double dt = dt_ns * 1e-9;
    for (int k = 0; k <= static_cast<int>(T * rate); ++k) {
      ImuSample s;
      s.t = t0 + k * dt_ns;
      s.dtheta_b = (w_b + bg) * dt + rv() * (o.imu.gyro_arw * std::sqrt(dt));
      s.dv_b = (f_b + ba) * dt + rv() * (o.imu.accel_vrw * std::sqrt(dt));
      imu.samples.push_back(s);
    }
    imu.nominal_rate_hz = rate;
    GnssSolution gnss;
    for (int k = 0; k <= static_cast<int>(T); ++k) {
      GnssFix f;
      f.t = t0 + k * kNsPerSec;
      const Vector3d e = rv() * 0.02;
      const geodesy::Geodetic p = geodesy::FromEnuOffset({lat, lon, h}, e);
      f.lat_rad = p.lat;
      f.lon_rad = p.lon;
      f.h_m = p.h;
      f.sd_enu_m = Vector3d::Constant(0.02);
      gnss.fixes.push_back(f);
    }
    auto res = IntegrateLooselyCoupled(imu, gnss, o);
    EXPECT_TRUE(res.ok()) << (res.ok() ? "" : res.error().Message());
    if (!res.ok()) return r;
    EXPECT_EQ(res.value().alignment.method, "static levelling + gyrocompassing");
    const TrajectoryRecord& x = res.value().forward.records.back();
    const Vector3d dp = geodesy::EnuOffset({lat, lon, h}, {x.lat_rad, x.lon_rad, x.h_m});
    const RollPitchHeading a = RollPitchHeadingFromC_l_b(x.C_l_b), at = RollPitchHeadingFromC_l_b(C_l_b);
    const double e[9] = {dp.x(), dp.y(), dp.z(), x.v_eb_l.x(), x.v_eb_l.y(), x.v_eb_l.z(),
                         WrapPi(a.roll - at.roll), WrapPi(a.pitch - at.pitch), WrapPi(a.heading - at.heading)};
    for (int k = 0; k < 9; ++k) r.nees[k] += e[k] * e[k] / ((*x.sd)(k) * (*x.sd)(k)) / seeds;
  }
  return r;
}

TEST(IntegrateLc, StaticNavGradeMonteCarloIsConsistent) {
  const McResult r = StaticMonteCarlo(30);
  const char* names[9] = {"E", "N", "U", "vE", "vN", "vU", "roll", "pitch", "heading"};
  for (int k = 0; k < 9; ++k) {
    RecordProperty(std::string("nees_") + names[k], std::to_string(r.nees[k]));
    EXPECT_GT(r.nees[k], 0.535) << names[k];
    EXPECT_LT(r.nees[k], 1.671) << names[k];
  }
}

// ---------------------------------------------------------------------------------------------
// Real data: ../shared/data/drive-0708 with configs/drive-0708.yaml.
struct DriveData {
  ImuSeries imu;
  GnssSolution gnss;
  io::IntegrateConfig cfg;
};

bool LoadDrive(DriveData* d) {
  const std::string cfg = std::string(DGPOS_SOURCE_DIR) + "/configs/drive-0708.yaml";
  if (!std::filesystem::exists(std::string(DGPOS_SHARED_DIR) + "/data/drive-0708/converted/gnss_rtk.txt")) return false;
  auto c = io::Config::Load(cfg);
  if (!c) return false;
  d->cfg = io::ReadIntegrateConfig(c.value());
  io::ImuReadOptions ro;
  ro.gps_week = d->cfg.gps_week;
  auto imu = io::ReadImu(d->cfg.imu_file, d->cfg.imu_format, ro);
  auto gnss = io::ReadGnssSolution(d->cfg.gnss_file, d->cfg.gnss_format, d->cfg.gps_week);
  if (!imu || !gnss) return false;
  d->imu = imu.value();
  d->gnss = gnss.value();
  return true;
}

/// Horizontal RMS [m] of (trajectory antenna - fix) over `fixes`.
double HorizontalRms(const Trajectory& tr, const std::vector<GnssFix>& fixes, const Vector3d& l_ba_b) {
  double s = 0.0;
  size_t n = 0;
  for (const GnssFix& f : fixes) {
    auto r = InterpolateTrajectory(tr, f.t);
    if (!r) continue;
    const geodesy::Geodetic ant =
        geodesy::FromEnuOffset({r.value().lat_rad, r.value().lon_rad, r.value().h_m}, r.value().C_l_b * l_ba_b);
    s += geodesy::EnuOffset({f.lat_rad, f.lon_rad, f.h_m}, ant).head<2>().squaredNorm();
    ++n;
  }
  return n ? std::sqrt(s / n) : 1e9;
}

TEST(IntegrateLcDrive0708, FullGnssSmoothedAgreesWithRtkAtCmLevel) {
  DriveData d;
  if (!LoadDrive(&d)) GTEST_SKIP() << "../shared/data/drive-0708 not available";
  auto r = IntegrateLooselyCoupled(d.imu, d.gnss, d.cfg.options);
  ASSERT_TRUE(r.ok()) << r.error().Message();
  const double rms = HorizontalRms(r.value().smoothed, d.gnss.fixes, d.cfg.options.l_ba_b);
  RecordProperty("smoothed_h_rms_m", std::to_string(rms));
  EXPECT_LT(rms, 0.03);  // measured 0.013 m (docs/evidence-drive-0708.md)
  EXPECT_LT(r.value().gnss_rejected, 50u);
}

TEST(IntegrateLcDrive0708, FifteenSecondOutagesEverySixtySeconds) {
  DriveData d;
  if (!LoadDrive(&d)) GTEST_SKIP() << "../shared/data/drive-0708 not available";
  // Same cut as scripts/evidence/make_outages.py: outages [243326 + 60 k, +15) s of week.
  GnssSolution cut;
  std::vector<GnssFix> inside;
  for (const GnssFix& f : d.gnss.fixes) {
    const double s = f.t.Sow();
    const double into = std::fmod(s - 243326.0, 60.0);
    (s >= 243326.0 && into < 15.0 ? inside : cut.fixes).push_back(f);
  }
  ASSERT_GT(inside.size(), 400u);
  auto r = IntegrateLooselyCoupled(d.imu, cut, d.cfg.options);
  ASSERT_TRUE(r.ok()) << r.error().Message();
  const double fwd = HorizontalRms(r.value().forward, inside, d.cfg.options.l_ba_b);
  const double smo = HorizontalRms(r.value().smoothed, inside, d.cfg.options.l_ba_b);
  RecordProperty("forward_h_rms_m", std::to_string(fwd));
  RecordProperty("smoothed_h_rms_m", std::to_string(smo));
  // KF-GINS (forward, 21 states) shows 5.5 m here; measured 1.39 m forward, 0.16 m smoothed.
  EXPECT_LT(fwd, 2.0);
  EXPECT_LT(smo, 0.3);
}

}  // namespace
}  // namespace dgpos::fusion
