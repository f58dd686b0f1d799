// Coarse alignment against its closed-form error theory (docs/ins.md eq. (21)).
#include "dgpos/ins/alignment.hpp"

#include <gtest/gtest.h>

#include <random>

#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"

namespace dgpos::ins {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kLat = 50.9 * kDeg, kLon = 6.46 * kDeg, kH = 150.0;

/// 20 min at 100 Hz of a static IMU with constant biases and optional white noise.
ImuSeries StaticImu(const Matrix3d& C_l_b, const Vector3d& gyro_bias, const Vector3d& acc_bias, double arw = 0.0,
                    double vrw = 0.0, double seconds = 1200.0) {
  ImuSeries imu;
  imu.nominal_rate_hz = 100.0;
  const GpsTime t0 = GpsTime::FromWeekSow(1590, 381600.0);
  const double dt = 0.01;
  const Vector3d w = C_l_b.transpose() * geodesy::omega_ie_l(kLat) + gyro_bias;
  const Vector3d f = -C_l_b.transpose() * geodesy::NormalGravity_l(kLat, kH) + acc_bias;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> N(0.0, 1.0);
  for (long k = 0; k <= std::lround(seconds * 100); ++k) {
    ImuSample s;
    s.t = t0 + k * 10'000'000LL;
    s.dtheta_b = w * dt + arw * std::sqrt(dt) * Vector3d(N(rng), N(rng), N(rng));
    s.dv_b = f * dt + vrw * std::sqrt(dt) * Vector3d(N(rng), N(rng), N(rng));
    imu.samples.push_back(s);
  }
  return imu;
}

AlignmentOptions Opts() {
  AlignmentOptions o;
  o.lat = kLat;
  o.lon = kLon;
  o.h = kH;
  o.fine = false;
  return o;
}

Vector3d ErrorL(const Matrix3d& C_est, const Matrix3d& C_true) { return LogSO3(C_est * C_true.transpose()); }

TEST(CoarseAlignment, ExactForErrorFreeMeans) {
  const Matrix3d C = C_l_b_FromRollPitchHeading({2.0 * kDeg, -1.5 * kDeg, 237.0 * kDeg});
  const ImuSeries imu = StaticImu(C, Vector3d::Zero(), Vector3d::Zero());
  auto r = Align(imu, imu.samples.front().t, imu.samples.back().t, Opts());
  ASSERT_TRUE(r.ok()) << r.error().Message();
  EXPECT_LT(ErrorL(r.value().coarse.C_l_b, C).norm(), 1e-9);
  EXPECT_TRUE(r.value().heading_valid);
}

// Levelling error = accelerometer bias / g (Britting 1971; thesis 6.4).
TEST(CoarseAlignment, LevellingErrorIsAccelBiasOverG) {
  const Matrix3d C = Matrix3d::Identity();  // level, heading north: body x = east, y = north
  const double b = 100.0 * kMicroG;
  const ImuSeries imu = StaticImu(C, Vector3d::Zero(), Vector3d(0.0, b, 0.0));
  auto r = Align(imu, imu.samples.front().t, imu.samples.back().t, Opts());
  ASSERT_TRUE(r.ok());
  const Vector3d e = ErrorL(r.value().coarse.C_l_b, C);
  const double g = geodesy::NormalGravity_l(kLat, kH).norm();
  // A north accelerometer bias reads as a tilt about east of b/g.
  EXPECT_NEAR(std::abs(e.x()), b / g, 0.01 * b / g);
  EXPECT_LT(std::abs(e.y()), 1e-3 * b / g);
}

// Gyrocompassing error = east gyro drift / (Ω cos φ) (Britting 1971; thesis eq. 6.2).
TEST(CoarseAlignment, AzimuthErrorIsEastDriftOverEarthRate) {
  const Matrix3d C = Matrix3d::Identity();
  const double eps = 0.01 * kDegPerHour;
  const ImuSeries imu = StaticImu(C, Vector3d(eps, 0.0, 0.0), Vector3d::Zero());
  auto r = Align(imu, imu.samples.front().t, imu.samples.back().t, Opts());
  ASSERT_TRUE(r.ok());
  // The drift turns the computed east towards south: the computed frame is rotated clockwise
  // by ε/(Ω cos φ), so the body's heading reads that much less (docs/ins.md eq. (21)).
  const double expected = -eps / (geodesy::kOmegaIe * std::cos(kLat));  // -3.6 arcmin
  const double dheading = WrapPi(r.value().coarse.rph.heading - 0.0);
  EXPECT_NEAR(dheading, expected, 0.01 * std::abs(expected));
}

TEST(CoarseAlignment, TacticalGyroNoiseIsRefusedNotAligned) {
  const Matrix3d C = C_l_b_FromRollPitchHeading({0.0, 0.0, 45.0 * kDeg});
  // 0.3 deg/sqrt(h) white noise (quartz rate sensors): azimuth 1-sigma ~3 deg after 20 min.
  const ImuSeries imu = StaticImu(C, Vector3d::Zero(), Vector3d::Zero(), 0.3 * kDegPerSqrtHour, 1e-4);
  AlignmentOptions o = Opts();
  o.fine = true;
  auto r = Align(imu, imu.samples.front().t, imu.samples.back().t, o);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.value().heading_valid);
  EXPECT_FALSE(r.value().fine_done);
  EXPECT_NE(r.value().message.find("too noisy for gyrocompassing"), std::string::npos) << r.value().message;
  // The estimated white noise is the one simulated (within 10 %).
  EXPECT_NEAR(r.value().arw, 0.3 * kDegPerSqrtHour, 0.1 * 0.3 * kDegPerSqrtHour);
}

TEST(Alignment, RefusesMotionAndShortWindows) {
  ImuSeries imu = StaticImu(Matrix3d::Identity(), Vector3d::Zero(), Vector3d::Zero(), 0, 0, 60.0);
  auto shortw = Align(imu, imu.samples.front().t, imu.samples.front().t + 5 * kNsPerSec, Opts());
  EXPECT_FALSE(shortw.ok());
  for (size_t i = 3000; i < 3100; ++i) imu.samples[i].dv_b.x() += 0.02;  // 2 m/s^2 push for 1 s
  auto moved = Align(imu, imu.samples.front().t, imu.samples.back().t, Opts());
  ASSERT_FALSE(moved.ok());
  EXPECT_NE(moved.error().what.find("moved"), std::string::npos) << moved.error().what;
}

}  // namespace
}  // namespace dgpos::ins
