// Classic coning motion: the attitude drift of the coning algorithm against its closed form
// (docs/ins.md eq. (16)-(18)).
#include <gtest/gtest.h>

#include <cmath>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"
#include "dgpos/ins/mechanization.hpp"

namespace dgpos::ins {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kLat = 50.9 * kDeg, kH = 150.0;

// Coning of half-angle α at frequency Ω: q(t) = [cos α/2, 0, sin α/2 cos Ωt, sin α/2 sin Ωt],
// body rate ω_lb_b = Ω (-2 sin² α/2, -sin α sin Ωt, sin α cos Ωt) (Savage 1998, eq. 7.1.1-2).
struct Coning {
  double alpha, Omega;
  Matrix3d C0;
  Matrix3d Q(double t) const {
    return Quaterniond(std::cos(alpha / 2), 0.0, std::sin(alpha / 2) * std::cos(Omega * t),
                       std::sin(alpha / 2) * std::sin(Omega * t))
        .toRotationMatrix();
  }
  Matrix3d C_l_b(double t) const { return C0 * Q(t); }
  /// Exact gyro and accelerometer increments over (t0, t1]: the coning part analytically, the
  /// Earth-rate and gravity parts by Simpson's rule (error < 1e-18 rad per step here).
  ImuSample Increment(GpsTime tag, double t0, double t1) const {
    ImuSample s;
    s.t = tag;
    const double sa = std::sin(alpha);
    s.dtheta_b = Vector3d(-2.0 * std::pow(std::sin(alpha / 2), 2) * Omega * (t1 - t0),
                          sa * (std::cos(Omega * t1) - std::cos(Omega * t0)),
                          sa * (std::sin(Omega * t1) - std::sin(Omega * t0)));
    const Vector3d w_ie = geodesy::omega_ie_l(kLat), f_l = -geodesy::NormalGravity_l(kLat, kH);
    auto w = [&](double t) { return Vector3d(C_l_b(t).transpose() * w_ie); };
    auto f = [&](double t) { return Vector3d(C_l_b(t).transpose() * f_l); };
    const double tm = 0.5 * (t0 + t1), h = t1 - t0;
    s.dtheta_b += h / 6.0 * (w(t0) + 4.0 * w(tm) + w(t1));
    s.dv_b = h / 6.0 * (f(t0) + 4.0 * f(tm) + f(t1));
    return s;
  }
};

/// Attitude error rate about the cone axis [rad/s] after `seconds` of coning at `rate_hz`.
double MeasuredDriftRate(const Coning& c, double rate_hz, double seconds, bool coning) {
  NavState s0;
  s0.t = GpsTime::FromWeekSow(1590, 381600.0);
  s0.lat = kLat;
  s0.h = kH;
  s0.C_l_b = c.C_l_b(0.0);
  MechanizerOptions o;
  o.coning = coning;
  o.aiding_height_m = kH;
  Mechanizer m(s0, o);
  const int64_t step = static_cast<int64_t>(std::llround(1e9 / rate_hz));
  const long n = std::lround(seconds * rate_hz), n1 = n / 6;
  double e1 = 0.0;
  for (long k = 1; k <= n; ++k) {
    const double t0 = (k - 1) * step * 1e-9, t1 = k * step * 1e-9;
    EXPECT_EQ(m.Step(c.Increment(s0.t + k * step, t0, t1)), StepStatus::kOk);
    // Error as a body-frame rotation, C_computed = C_true Exp(e_b); the slope between two
    // whole cone periods excludes the first step (which has no previous increment).
    if (k == n1 || k == n) {
      const double e = LogSO3(c.C_l_b(t1).transpose() * m.state().C_l_b).x();
      if (k == n1) e1 = e;
      else return (e - e1) / ((n - n1) * step * 1e-9);
    }
  }
  return 0.0;
}

TEST(Coning, TwoSampleAlgorithmDriftMatchesClosedForm) {
  Coning c{1.0 * kDeg, kTwoPi * 2.0, C_l_b_FromRollPitchHeading({0.0, 0.0, 30.0 * kDeg})};
  const double rate = 100.0, h = 1.0 / rate, lam = c.Omega * h, s2 = std::pow(std::sin(c.alpha), 2);
  // Per step: algorithm x-increment minus the exact (Bortz) one, docs/ins.md eq. (17):
  // s² [ (1/3) sin²(λ/2) sin λ - (λ - sin λ)/2 ] ≈ -α² λ⁵ / 60 (Ignagni 1990: α²Ω(ΩT)⁴/960, T = 2h).
  const double predicted = s2 * (std::pow(std::sin(lam / 2), 2) * std::sin(lam) / 3.0 - (lam - std::sin(lam)) / 2.0) / h;
  const double measured = MeasuredDriftRate(c, rate, 60.0, true);
  EXPECT_NEAR(measured, predicted, 0.05 * std::abs(predicted)) << "predicted " << predicted;
  EXPECT_NEAR(predicted, -c.alpha * c.alpha * c.Omega * std::pow(lam, 4) / 60.0, 0.02 * std::abs(predicted));
}

TEST(Coning, WithoutCorrectionTheDriftIsTheUncompensatedConingTerm) {
  Coning c{1.0 * kDeg, kTwoPi * 2.0, Matrix3d::Identity()};
  const double rate = 100.0, h = 1.0 / rate, lam = c.Omega * h, s2 = std::pow(std::sin(c.alpha), 2);
  const double predicted = -s2 * (lam - std::sin(lam)) / (2.0 * h);  // ≈ -α² Ω λ² / 12
  const double measured = MeasuredDriftRate(c, rate, 20.0, false);
  EXPECT_NEAR(measured, predicted, 0.05 * std::abs(predicted));
  // The correction reduces the drift by orders of magnitude (λ²/5 here).
  EXPECT_LT(std::abs(MeasuredDriftRate(c, rate, 20.0, true)), 0.01 * std::abs(predicted));
}

}  // namespace
}  // namespace dgpos::ins
