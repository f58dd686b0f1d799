// Closed-form tests of the strapdown mechanization (docs/ins.md section "Tests").
#include "dgpos/ins/mechanization.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"

namespace dgpos::ins {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kLat = 50.9 * kDeg, kLon = 6.46 * kDeg, kH = 100.0;

NavState StaticState(const Matrix3d& C_l_b) {
  NavState s;
  s.t = GpsTime::FromWeekSow(1590, 300000.0);
  s.lat = kLat;
  s.lon = kLon;
  s.h = kH;
  s.C_l_b = C_l_b;
  return s;
}

/// Exact increments of a sensor at rest on the Earth (docs/ins.md eq. (12)): the body turns
/// with the Earth, the accelerometers measure minus normal gravity.
ImuSample StaticSample(GpsTime t, double dt, const Matrix3d& C_l_b, const Vector3d& gyro_bias_b = Vector3d::Zero(),
                       const Vector3d& acc_bias_b = Vector3d::Zero()) {
  ImuSample s;
  s.t = t;
  s.dtheta_b = (C_l_b.transpose() * geodesy::omega_ie_l(kLat) + gyro_bias_b) * dt;
  s.dv_b = (-C_l_b.transpose() * geodesy::NormalGravity_l(kLat, kH) + acc_bias_b) * dt;
  return s;
}

/// Run a static mechanization for `seconds` at `rate_hz`, calling `probe(t_s, state)` each step.
template <class Probe>
void RunStatic(const Matrix3d& C_l_b, double seconds, double rate_hz, const Vector3d& gyro_bias_b,
               const Vector3d& acc_bias_b, const MechanizerOptions& opt, Probe probe) {
  NavState s0 = StaticState(C_l_b);
  Mechanizer m(s0, opt);
  const int64_t step_ns = static_cast<int64_t>(std::llround(1e9 / rate_hz));
  const double dt = step_ns * 1e-9;
  const long n = std::lround(seconds * rate_hz);
  for (long k = 1; k <= n; ++k) {
    ASSERT_EQ(m.Step(StaticSample(s0.t + k * step_ns, dt, C_l_b, gyro_bias_b, acc_bias_b)), StepStatus::kOk);
    probe(k * dt, m.state());
  }
}

Vector3d EnuError(const NavState& s) {
  return geodesy::EnuOffset({kLat, kLon, kH}, {s.lat, s.lon, s.h});
}

TEST(Mechanizer, StationaryLevelOneHourStaysPut) {
  const Matrix3d C = C_l_b_FromRollPitchHeading({0.0, 0.0, 30.0 * kDeg});
  double max_horiz = 0.0, max_att = 0.0;
  RunStatic(C, 3600.0, 100.0, Vector3d::Zero(), Vector3d::Zero(), {}, [&](double, const NavState& s) {
    const Vector3d d = EnuError(s);
    max_horiz = std::max(max_horiz, std::hypot(d.x(), d.y()));
    max_att = std::max(max_att, LogSO3(s.C_l_b * C.transpose()).norm());
  });
  EXPECT_LT(max_horiz, 0.01);            // issue 3: < 1 cm
  EXPECT_LT(max_att, 0.01 * kArcsec);    // issue 3: < 0.01"
}

TEST(Mechanizer, RefusesNonPositiveAndGapSteps) {
  NavState s0 = StaticState(Matrix3d::Identity());
  Mechanizer m(s0);
  ImuSample s;
  s.t = s0.t;
  EXPECT_EQ(m.Step(s), StepStatus::kNonPositiveDt);
  s.t = s0.t - 10;
  EXPECT_EQ(m.Step(s), StepStatus::kNonPositiveDt);
  s.t = s0.t + 2 * kNsPerSec;
  EXPECT_EQ(m.Step(s), StepStatus::kGap);
  EXPECT_EQ(m.state().t, s0.t);
  MechanizerOptions bad;
  bad.max_dt_s = 0.0;
  std::string why;
  EXPECT_FALSE(bad.Validate(&why));
  EXPECT_NE(why.find("max_dt_s"), std::string::npos);
}

TEST(Mechanizer, CorrectionsAddInTheirFrames) {
  const Matrix3d C = C_l_b_FromRollPitchHeading({0.1, -0.2, 1.0});
  Mechanizer m(StaticState(C));
  m.CorrectPosition(Vector3d(1.0, 2.0, 3.0));
  EXPECT_LT((EnuError(m.state()) - Vector3d(1.0, 2.0, 3.0)).norm(), 1e-5);  // curvilinear: first order in d/R
  m.CorrectVelocity(Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(m.state().v_eb_l, Vector3d(0.1, 0.2, 0.3));
  const Vector3d rot(1e-4, -2e-4, 3e-4);
  m.CorrectAttitude(rot);
  EXPECT_LT((LogSO3(m.state().C_l_b * C.transpose()) - rot).norm(), 1e-15);
}

// Accelerometer bias b on the east axis: Schuler oscillation x(t) = b/ω_s² (1 - cos ω_s t),
// so the error at half the Schuler period (84.4 min) is 2 b / ω_s² (Britting 1971, ch. 9;
// Titterton & Weston 2004 eq. 12.13). Foucault rotation at 50.9° N shrinks it by 0.3 %.
TEST(Mechanizer, SchulerOscillationFromAccelerometerBias) {
  const double b = 100.0 * kMicroG;
  const geodesy::Radii r = geodesy::RadiiOfCurvature(kLat);
  const double g = geodesy::NormalGravity_l(kLat, kH).norm();
  const double ws2 = g / (r.N + kH);
  const double half_period = kPi / std::sqrt(ws2);
  EXPECT_NEAR(2.0 * half_period / 60.0, 84.4, 0.3);
  double err_half = 0.0, max_err = 0.0;
  MechanizerOptions opt;
  opt.aiding_height_m = kH;  // vertical channel held; the horizontal Schuler loop is what is tested
  RunStatic(Matrix3d::Identity(), half_period + 1.0, 50.0, Vector3d::Zero(), Vector3d(b, 0, 0), opt,
            [&](double t, const NavState& s) {
              const Vector3d d = EnuError(s);
              max_err = std::max(max_err, std::hypot(d.x(), d.y()));
              if (std::abs(t - half_period) < 0.011) err_half = std::hypot(d.x(), d.y());
            });
  const double expected = 2.0 * b / ws2;
  EXPECT_NEAR(err_half, expected, 0.02 * expected);
  EXPECT_NEAR(max_err, expected, 0.02 * expected);
}

// Vertical gyro drift ε: heading error grows as ε t (Britting 1971: the azimuth error is
// the integral of the vertical drift, the gyrocompass coupling is second order over 10 min).
TEST(Mechanizer, HeadingGrowthFromVerticalGyroDrift) {
  const double eps = 0.1 * kDegPerHour;
  double dpsi = 0.0;
  MechanizerOptions opt;
  opt.aiding_height_m = kH;
  RunStatic(Matrix3d::Identity(), 600.0, 50.0, Vector3d(0, 0, eps), Vector3d::Zero(), opt,
            [&](double, const NavState& s) { dpsi = LogSO3(s.C_l_b).z(); });
  EXPECT_NEAR(dpsi, eps * 600.0, 0.01 * eps * 600.0);
}

// East gyro drift ε_E tilts the platform; the Schuler loop turns it into a north position
// error δN(t) = R ε_E (t - sin(ω_s t)/ω_s) (Britting 1971; Titterton & Weston eq. 12.17),
// the Earth-rate couplings being second order over 20 min.
TEST(Mechanizer, PositionGrowthFromLevelGyroDrift) {
  const double eps = 0.01 * kDegPerHour;
  const geodesy::Radii r = geodesy::RadiiOfCurvature(kLat);
  const double g = geodesy::NormalGravity_l(kLat, kH).norm();
  const double R = r.M + kH, ws = std::sqrt(g / R);
  const double T = 1200.0;
  double dn = 0.0;
  MechanizerOptions opt;
  opt.aiding_height_m = kH;
  RunStatic(Matrix3d::Identity(), T, 50.0, Vector3d(eps, 0, 0), Vector3d::Zero(), opt,
            [&](double, const NavState& s) { dn = EnuError(s).y(); });
  const double expected = R * eps * (T - std::sin(ws * T) / ws);
  EXPECT_NEAR(std::abs(dn), expected, 0.03 * expected);
}

}  // namespace
}  // namespace dgpos::ins
