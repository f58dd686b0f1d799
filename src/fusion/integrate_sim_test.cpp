// Loosely coupled filter on the simulated thesis flight (sim module, issue 3), shortened to a
// 5-min static alignment, the figure-eight and two strips: errors against the simulator's
// truth must be consistent with the filter's sd over a Monte Carlo of seeds, and an
// in-flight alignment (no static data) must converge.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/fusion/integrate.hpp"
#include "dgpos/geodesy/wgs84.hpp"
#include "dgpos/sim/flight.hpp"
#include "dgpos/sim/scenario.hpp"

namespace dgpos::fusion {
namespace {

using Eigen::Vector3d;

struct SimFlight {
  sim::FlightSimulation f;
  Vector3d l_ba_b{0.2, 1.0, 1.5};
};

const SimFlight& Flight() {
  static SimFlight s = [] {
    SimFlight x;
    sim::Scenario sc = sim::DefaultScenario();
    sc.plan.static_s = 300.0;
    if (sc.plan.strip_order.size() > 2) sc.plan.strip_order.resize(2);
    sc.imu = *sim::GradeModel("ideal");
    x.f = sim::SimulateFlight(sc);
    return x;
  }();
  return s;
}

// Navigation-grade errors the filter models exactly: constant biases drawn from its prior,
// white noise at its ARW / VRW.
Options NavOptions() {
  Options o;
  o.imu.gyro_arw = 0.002 * kDegPerSqrtHour;
  o.imu.accel_vrw = 0.03 * kMpsPerSqrtHour;
  o.imu.gyro_bias_sd = 0.005 * kDegPerHour;
  o.imu.gyro_bias_tau_s = 0.0;
  o.imu.accel_bias_sd = 25 * kMicroG;
  o.imu.accel_bias_tau_s = 0.0;
  o.initial.heading_rad = 1.0 * kDeg;
  o.initial.roll_pitch_rad = 0.1 * kDeg;
  o.gnss_sd_floor_m = 0.0;
  o.l_ba_b = Flight().l_ba_b;
  return o;
}

struct SimRun {
  ImuSeries imu;
  GnssSolution gnss;
};

SimRun MakeRun(const Options& o, uint64_t seed, GpsTime from) {
  const sim::FlightSimulation& f = Flight().f;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto rv = [&] { return Vector3d(n01(rng), n01(rng), n01(rng)); };
  const Vector3d bg = rv() * o.imu.gyro_bias_sd, ba = rv() * o.imu.accel_bias_sd;
  SimRun r;
  r.imu.nominal_rate_hz = f.imu_ideal.nominal_rate_hz;
  for (size_t k = 1; k < f.imu_ideal.samples.size(); ++k) {
    ImuSample s = f.imu_ideal.samples[k];
    if (s.t < from) continue;
    const double dt = SecondsBetween(s.t, f.imu_ideal.samples[k - 1].t);
    s.dtheta_b += bg * dt + rv() * (o.imu.gyro_arw * std::sqrt(dt));
    s.dv_b += ba * dt + rv() * (o.imu.accel_vrw * std::sqrt(dt));
    r.imu.samples.push_back(s);
  }
  for (size_t k = 0; k < f.truth.records.size(); k += 64) {  // 1 Hz at 64 Hz
    const TrajectoryRecord& t = f.truth.records[k];
    if (t.t < from) continue;
    GnssFix g{};
    g.t = t.t;
    const geodesy::Geodetic a =
        geodesy::FromEnuOffset({t.lat_rad, t.lon_rad, t.h_m}, t.C_l_b * Flight().l_ba_b + rv() * 0.02);
    g.lat_rad = a.lat;
    g.lon_rad = a.lon;
    g.h_m = a.h;
    g.sd_enu_m = Vector3d::Constant(0.02);
    r.gnss.fixes.push_back(g);
  }
  return r;
}

/// Errors (E N U, vE vN vU, roll pitch heading) of `rec` against the truth at its tag.
Eigen::Matrix<double, 9, 1> Errors(const TrajectoryRecord& rec) {
  const TrajectoryRecord t = InterpolateTrajectory(Flight().f.truth, rec.t).value();
  Eigen::Matrix<double, 9, 1> e;
  e.head<3>() = geodesy::EnuOffset({t.lat_rad, t.lon_rad, t.h_m}, {rec.lat_rad, rec.lon_rad, rec.h_m});
  e.segment<3>(3) = rec.v_eb_l - t.v_eb_l;
  const RollPitchHeading a = RollPitchHeadingFromC_l_b(rec.C_l_b), b = RollPitchHeadingFromC_l_b(t.C_l_b);
  e(6) = WrapPi(a.roll - b.roll);
  e(7) = WrapPi(a.pitch - b.pitch);
  e(8) = WrapPi(a.heading - b.heading);
  return e;
}

// NEES per component, averaged over seeds at 4 epochs in flight (after take-off, on the
// strips): for N = 8 seeds x 4 epochs treated as 32 draws, 99 % bounds of chi2(32)/32 are
// [0.55, 1.63]; the epochs are 200 s apart (weakly correlated), so the bounds are widened to
// [0.4, 2.0].
TEST(IntegrateLcSimFlight, ForwardAndSmoothedConsistentWithTruth) {
  const Options o = NavOptions();
  const sim::FlightSimulation& f = Flight().f;
  const int seeds = 8;
  double nees_f[9] = {0}, nees_s[9] = {0};
  double h_rms_f = 0.0, hd_rms_s = 0.0;
  int count = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const SimRun run = MakeRun(o, seed, f.truth.records.front().t);
    auto res = IntegrateLooselyCoupled(run.imu, run.gnss, o);
    ASSERT_TRUE(res.ok()) << res.error().Message();
    EXPECT_EQ(res.value().alignment.method, "static levelling + gyrocompassing");
    const auto& fw = res.value().forward.records;
    const auto& sm = res.value().smoothed.records;
    for (int j = 0; j < 4; ++j) {
      const GpsTime t = f.takeoff + SecondsToNs(300.0 + 200.0 * j);
      size_t i = 0;
      while (i + 1 < fw.size() && fw[i].t < t) ++i;
      const auto ef = Errors(fw[i]), es = Errors(sm[i]);
      for (int k = 0; k < 9; ++k) {
        nees_f[k] += ef(k) * ef(k) / ((*fw[i].sd)(k) * (*fw[i].sd)(k));
        nees_s[k] += es(k) * es(k) / ((*sm[i].sd)(k) * (*sm[i].sd)(k));
      }
      h_rms_f += ef.head<2>().squaredNorm();
      hd_rms_s += es(8) * es(8);
      ++count;
    }
  }
  const char* names[9] = {"E", "N", "U", "vE", "vN", "vU", "roll", "pitch", "heading"};
  for (int k = 0; k < 9; ++k) {
    nees_f[k] /= count;
    nees_s[k] /= count;
    RecordProperty(std::string("nees_forward_") + names[k], std::to_string(nees_f[k]));
    RecordProperty(std::string("nees_smoothed_") + names[k], std::to_string(nees_s[k]));
    EXPECT_GT(nees_f[k], 0.4) << "forward " << names[k];
    EXPECT_LT(nees_f[k], 2.0) << "forward " << names[k];
    EXPECT_GT(nees_s[k], 0.4) << "smoothed " << names[k];
    EXPECT_LT(nees_s[k], 2.0) << "smoothed " << names[k];
  }
  RecordProperty("forward_h_rms_m", std::to_string(std::sqrt(h_rms_f / count)));
  RecordProperty("smoothed_heading_rms_arcsec", std::to_string(std::sqrt(hd_rms_s / count) / kArcsec));
}

// In-flight alignment (thesis 6.4): start 60 s after take-off with no static data: heading
// from the GNSS track, roll 0 (wrong in turns), pitch from the climb; the figure-eight makes
// the azimuth observable (eq. 6.2). At the start of the first strip the forward heading error
// is below 3' and its sd has shrunk below 1/10 of the initial one.
TEST(IntegrateLcSimFlight, InFlightAlignmentConverges) {
  Options o = NavOptions();
  o.initial.heading_rad = 3.0 * kDeg;
  o.initial.roll_pitch_rad = 3.0 * kDeg;
  o.initial.velocity_mps = 0.5;
  o.alignment.auto_static = false;
  const sim::FlightSimulation& f = Flight().f;
  const SimRun run = MakeRun(o, 99, f.takeoff + SecondsToNs(60.0));
  auto res = IntegrateLooselyCoupled(run.imu, run.gnss, o);
  ASSERT_TRUE(res.ok()) << res.error().Message();
  EXPECT_NE(res.value().alignment.method.find("in motion"), std::string::npos);
  ASSERT_FALSE(f.strips.empty());
  const auto& fw = res.value().forward.records;
  size_t i = 0;
  while (i + 1 < fw.size() && fw[i].t < f.strips.front().start) ++i;
  const auto e = Errors(fw[i]);
  RecordProperty("heading_error_arcmin", std::to_string(e(8) / kArcmin));
  RecordProperty("heading_sd_arcmin", std::to_string((*fw[i].sd)(8) / kArcmin));
  EXPECT_LT(std::abs(e(8)), 3.0 * kArcmin);
  EXPECT_LT((*fw[i].sd)(8), 0.1 * o.initial.heading_rad);
  EXPECT_LT(e.head<2>().norm(), 0.1);
}

// The simulator's full navigation-grade model (LTN-90-100-like: biases, Gauss–Markov, scale,
// non-orthogonality, 1/f^2 noise, quantization, aliased dither, vibration, 55 ms output delay)
// through a 15-state + time-offset filter whose noise is inflated to cover the unmodelled
// terms. The offset state must find the sensor delay (GNSS tag = IMU tag - 0.055 s), and the
// attitude on the strips must reach the thesis' navigation-grade level (1'–3' azimuth,
// 30"–60" roll/pitch, thesis 6.4) or better.
TEST(IntegrateLcSimFlight, FullNavigationGradeModelWithSensorDelay) {
  static const sim::FlightSimulation f = [] {
    sim::Scenario sc = sim::DefaultScenario();
    sc.plan.static_s = 300.0;
    if (sc.plan.strip_order.size() > 2) sc.plan.strip_order.resize(2);
    sc.imu = *sim::GradeModel("navigation");
    return sim::SimulateFlight(sc);
  }();
  Options o = NavOptions();
  o.imu.gyro_arw = 0.01 * kDegPerSqrtHour;
  o.imu.accel_vrw = 0.05 * kMpsPerSqrtHour;
  o.imu.gyro_bias_sd = 0.01 * kDegPerHour;
  o.imu.accel_bias_sd = 50 * kMicroG;
  o.states.time_offset = true;
  o.initial.time_offset_s = 0.1;
  SimRun run;
  run.imu = f.imu;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (size_t k = 0; k < f.truth.records.size(); k += 64) {
    const TrajectoryRecord& t = f.truth.records[k];
    GnssFix g{};
    g.t = t.t;
    const Vector3d e(n01(rng), n01(rng), n01(rng));
    const geodesy::Geodetic a =
        geodesy::FromEnuOffset({t.lat_rad, t.lon_rad, t.h_m}, t.C_l_b * Flight().l_ba_b + e * 0.02);
    g.lat_rad = a.lat;
    g.lon_rad = a.lon;
    g.h_m = a.h;
    g.sd_enu_m = Vector3d::Constant(0.02);
    run.gnss.fixes.push_back(g);
  }
  auto res = IntegrateLooselyCoupled(run.imu, run.gnss, o);
  ASSERT_TRUE(res.ok()) << res.error().Message();
  const double tau = res.value().final_state.time_offset_s;
  RecordProperty("time_offset_s", std::to_string(tau));
  EXPECT_NEAR(tau, -0.055, 0.002);
  // The attitude is judged on 1-s means (64 records): the simulated flight vibration, a 16 Hz
  // line of 3.6' in roll and 20" in pitch/azimuth (thesis Fig. 4.10), passes unfiltered into
  // the attitude and averages out exactly over 16 periods; what remains is the filter's error.
  double s_h = 0, s_rp = 0, s_hd = 0;
  int n = 0, nb = 0;
  for (const sim::StripWindow& w : f.strips) {
    Eigen::Vector3d block = Eigen::Vector3d::Zero();
    int nblock = 0;
    for (const TrajectoryRecord& r : res.value().smoothed.records) {
      if (r.t < w.start || r.t > w.end) continue;
      const auto e = Errors(r);
      s_h += e.head<2>().squaredNorm();
      ++n;
      block += e.tail<3>();
      if (++nblock == 64) {
        block /= 64.0;
        s_rp += 0.5 * (block(0) * block(0) + block(1) * block(1));
        s_hd += block(2) * block(2);
        ++nb;
        block.setZero();
        nblock = 0;
      }
    }
  }
  ASSERT_GT(n, 1000);
  ASSERT_GT(nb, 20);
  const double h = std::sqrt(s_h / n), rp = std::sqrt(s_rp / nb), hd = std::sqrt(s_hd / nb);
  RecordProperty("strips_smoothed_h_rms_m", std::to_string(h));
  RecordProperty("strips_smoothed_roll_pitch_rms_arcsec", std::to_string(rp / kArcsec));
  RecordProperty("strips_smoothed_heading_rms_arcmin", std::to_string(hd / kArcmin));
  EXPECT_LT(h, 0.05);
  EXPECT_LT(rp, 30.0 * kArcsec);
  EXPECT_LT(hd, 1.0 * kArcmin);
}

}  // namespace
}  // namespace dgpos::fusion
