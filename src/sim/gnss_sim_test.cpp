// Simulator -> RTK closure on a short baseline with a synthetic Keplerian constellation
// (no files needed), plus properties of the simulated observables.
#include "dgpos/sim/gnss_sim.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>

#include "dgpos/core/units.hpp"
#include "dgpos/gnss/rtk.hpp"
#include "synthetic_constellation_test_util.hpp"

namespace dgpos::sim {
namespace {

constexpr double kLat0 = 51.08 * kDeg, kLon0 = -114.13 * kDeg, kH0 = 1100.0;

// Circle of radius 600 m at 30 m/s, centre 1 km east of the base, 300 m above it; 10 Hz.
Trajectory Circle(GpsTime t0, double seconds) {
  return testing::CircleFlight(t0, seconds, {kLat0, kLon0, kH0}, Eigen::Vector3d(1000.0, 0.0, 300.0), 600.0, 30.0);
}

TEST(GnssSim, ObservablesMatchGeometryAndNoise) {
  const GpsTime t0 = GpsTime::FromWeekSow(1590, 345600.0 + 3600.0);
  const auto nav = testing::SyntheticConstellation(t0);
  GnssSimOptions o;
  o.multipath_code_m = 0.0;
  o.multipath_phase_m = 0.0;
  o.iono_ppm = 0.0;
  o.tropo_ppm = 0.0;
  auto out = SimulateGnssObservations(Circle(t0, 60.0), nav, {kLat0, kLon0, kH0}, o, 42);
  ASSERT_TRUE(out.ok()) << out.error().what;
  const auto& b = out.value().base;
  ASSERT_GE(b.epochs.size(), 59u);
  ASSERT_GE(b.epochs[0].sats.size(), 5u);
  // Code minus phase (in metres) = 2 I + λN + noise; its epoch-to-epoch change has the code
  // noise only (no iono change over 1 s at the base, Klobuchar absent): σ ≈ 0.6·ef·√2.
  double s2 = 0;
  int n = 0;
  for (size_t k = 1; k < b.epochs.size(); ++k)
    for (const auto& so : b.epochs[k].sats)
      for (const auto& sp : b.epochs[k - 1].sats)
        if (sp.sat == so.sat) {
          const double cmc = so.code_m[0] - gnss::kLambdaL1 * so.phase_cyc[0];
          const double cmp = sp.code_m[0] - gnss::kLambdaL1 * sp.phase_cyc[0];
          s2 += (cmc - cmp) * (cmc - cmp);
          ++n;
        }
  const double sd = std::sqrt(s2 / n);
  // Elevation factor sqrt((1 + 1/sin²)/2) lies in [1, 4] above 10 deg.
  EXPECT_GT(sd, 0.6 * std::sqrt(2.0) * 0.9);
  EXPECT_LT(sd, 0.6 * std::sqrt(2.0) * 4.0);
  // Determinism by seed.
  auto again = SimulateGnssObservations(Circle(t0, 60.0), nav, {kLat0, kLon0, kH0}, o, 42);
  EXPECT_EQ(again.value().rover.epochs[10].sats[2].code_m[0], out.value().rover.epochs[10].sats[2].code_m[0]);
  // Satellite exclusion and cap.
  o.max_sats = 4;
  auto weak = SimulateGnssObservations(Circle(t0, 10.0), nav, {kLat0, kLon0, kH0}, o, 1);
  for (const auto& e : weak.value().rover.epochs) EXPECT_LE(e.sats.size(), 4u);
  GnssSimOptions bad;
  bad.interval_s = 0.0;
  EXPECT_FALSE(SimulateGnssObservations(Circle(t0, 10.0), nav, {kLat0, kLon0, kH0}, bad, 1).ok());
}

TEST(GnssSim, RtkClosesOnShortBaseline) {
  const GpsTime t0 = GpsTime::FromWeekSow(1590, 345600.0 + 3600.0);
  const auto nav = testing::SyntheticConstellation(t0);
  GnssSimOptions o;
  o.l_ba_b_frd = Eigen::Vector3d(0.0, 0.0, -1.5);  // antenna 1.5 m above the IMU (C_l_b = I)
  o.slip_rate_per_hour = 2.0;
  const Trajectory tr = Circle(t0, 600.0);
  auto out = SimulateGnssObservations(tr, nav, {kLat0, kLon0, kH0}, o, 7);
  ASSERT_TRUE(out.ok());
  gnss::RtkOptions ro;
  ro.dd.code_sigma_m = 0.6;
  ro.direction = gnss::RtkDirection::kForward;
  ro.accel_psd = 10.0;
  const auto res = gnss::ProcessRtk(out.value().rover, out.value().base, nav, out.value().r_base_e, ro);
  ASSERT_GE(res.size(), 590u);
  int nfix = 0;
  double nees = 0.0, s2 = 0.0;
  for (const auto& r : res) {
    if (r.quality != 1) continue;
    ++nfix;
    auto rec = InterpolateTrajectory(tr, r.t).value();
    const Eigen::Matrix3d C = geodesy::C_e_l(rec.lat_rad, rec.lon_rad);
    const Eigen::Vector3d truth = geodesy::EcefFromGeodetic({rec.lat_rad, rec.lon_rad, rec.h_m}) + C * Eigen::Vector3d(0, 0, 1.5);
    const Eigen::Vector3d e = r.r_e - truth;
    nees += e.dot(r.cov_r_e.inverse() * e);
    s2 += e.squaredNorm();
  }
  EXPECT_GE(nfix, static_cast<int>(0.99 * res.size()));
  const double rms3d = std::sqrt(s2 / nfix);
  // Phase 3 mm zenith, multipath 2 mm, 2 km baseline: a few mm to 2 cm in 3-D.
  EXPECT_LT(rms3d, 0.02);
  // Consistency: average NEES of 3 would be ideal; multipath is not in the filter's model,
  // so allow up to 3x.
  EXPECT_LT(nees / nfix, 9.0);
  EXPECT_GT(nees / nfix, 0.3);
  RecordProperty("rms3d_mm", static_cast<int>(rms3d * 1000));
}

}  // namespace
}  // namespace dgpos::sim
