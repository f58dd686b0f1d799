// Simulated IMU noise against its specification (docs/simulator.md "Tests").
#include "dgpos/sim/imu_errors.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dgpos/core/units.hpp"

namespace dgpos::sim {
namespace {

ImuSeries Zeros(double rate_hz, double seconds) {
  ImuSeries s;
  s.nominal_rate_hz = rate_hz;
  const int64_t step = static_cast<int64_t>(std::llround(1e9 / rate_hz));
  const GpsTime t0 = GpsTime::FromWeekSow(1590, 381600.0);
  for (long k = 1; k <= std::lround(seconds * rate_hz); ++k) {
    ImuSample x;
    x.t = t0 + k * step;
    s.samples.push_back(x);
  }
  return s;
}

/// Overlapping Allan deviation of the rate whose increments are x (interval dt) at τ = m dt
/// (IEEE Std 952-1997, eq. C.21): σ²(τ) = <(Θ_{k+2m} - 2Θ_{k+m} + Θ_k)²> / (2 τ²), Θ = Σ x.
double AllanDev(const std::vector<double>& x, double dt, size_t m) {
  std::vector<double> th(x.size() + 1, 0.0);
  for (size_t i = 0; i < x.size(); ++i) th[i + 1] = th[i] + x[i];
  double s = 0.0;
  size_t n = 0;
  for (size_t k = 0; k + 2 * m < th.size(); ++k, ++n) {
    const double d = th[k + 2 * m] - 2.0 * th[k + m] + th[k];
    s += d * d;
  }
  const double tau = m * dt;
  return std::sqrt(s / n / (2.0 * tau * tau));
}

TEST(ImuErrors, WhiteNoiseAllanDeviationIsArwOverSqrtTau) {
  ImuErrorModel m;
  m.gyro.white = 0.1 * kDegPerSqrtHour;
  m.accel.white = 50.0 * kMicroGPerSqrtHz;
  const ImuSeries out = ApplyImuErrors(Zeros(100.0, 3600.0), m, 7);
  std::vector<double> gx, az;
  for (const auto& s : out.samples) {
    gx.push_back(s.dtheta_b.x());
    az.push_back(s.dv_b.z());
  }
  for (size_t mm : {100u, 1000u}) {  // τ = 1 s, 10 s
    const double tau = mm * 0.01;
    EXPECT_NEAR(AllanDev(gx, 0.01, mm), m.gyro.white / std::sqrt(tau), 0.05 * m.gyro.white / std::sqrt(tau));
    EXPECT_NEAR(AllanDev(az, 0.01, mm), m.accel.white / std::sqrt(tau), 0.05 * m.accel.white / std::sqrt(tau));
  }
}

TEST(ImuErrors, ConstantBiasAndScaleAreExact) {
  ImuErrorModel m;
  m.gyro.bias = Eigen::Vector3d(1, 2, 3) * kDegPerHour;
  m.accel.scale = Eigen::Vector3d(100, 0, 0) * kPpm;
  ImuSeries in = Zeros(100.0, 10.0);
  for (auto& s : in.samples) s.dv_b = Eigen::Vector3d(0.1, 0, 0);
  const ImuSeries out = ApplyImuErrors(in, m, 1);
  EXPECT_NEAR(out.samples[5].dtheta_b.z(), 3 * kDegPerHour * 0.01, 1e-12 * 3 * kDegPerHour * 0.01);
  EXPECT_NEAR(out.samples[5].dv_b.x(), 0.1 * (1 + 100e-6), 1e-15);
}

TEST(ImuErrors, QuantizationCarriesTheResidual) {
  ImuErrorModel m;
  m.gyro.quantum = 1.0 * kArcsec;
  ImuSeries in = Zeros(100.0, 100.0);
  for (auto& s : in.samples) s.dtheta_b = Eigen::Vector3d(0.37, -0.81, 2.2) * kArcsec;
  const ImuSeries out = ApplyImuErrors(in, m, 1);
  Eigen::Vector3d sum_in = Eigen::Vector3d::Zero(), sum_out = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < in.size(); ++i) {
    sum_in += in.samples[i].dtheta_b;
    sum_out += out.samples[i].dtheta_b;
    const Eigen::Vector3d q = out.samples[i].dtheta_b / m.gyro.quantum;
    EXPECT_LT((q - q.array().round().matrix()).norm(), 1e-9);
    EXPECT_LE((sum_out - sum_in).cwiseAbs().maxCoeff(), 0.5 * m.gyro.quantum + 1e-12);
  }
}

TEST(ImuErrors, SameSeedSameBitsOtherSeedOtherBits) {
  ImuErrorModel m = *GradeModel("navigation");
  const ImuSeries in = Zeros(64.0, 120.0);
  const std::vector<VibrationWindow> vib{{in.samples[0].t, in.samples.back().t + 1, 1.0}};
  const ImuSeries a = ApplyImuErrors(in, m, 5, vib), b = ApplyImuErrors(in, m, 5, vib), c = ApplyImuErrors(in, m, 6, vib);
  bool differs = false;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.samples[i].dtheta_b, b.samples[i].dtheta_b);
    ASSERT_EQ(a.samples[i].dv_b, b.samples[i].dv_b);
    differs |= a.samples[i].dtheta_b != c.samples[i].dtheta_b;
  }
  EXPECT_TRUE(differs);
}

TEST(ImuErrors, NoVibrationOutsideTheWindows) {
  ImuErrorModel m;
  m.gyro.vibration = Eigen::Vector3d(0, 0.1, 0) * kDegPerSec;
  const ImuSeries in = Zeros(64.0, 10.0);
  const std::vector<VibrationWindow> vib{{in.samples[320].t, in.samples.back().t + 1, 1.0}};
  const ImuSeries out = ApplyImuErrors(in, m, 3, vib);
  EXPECT_EQ(out.samples[100].dtheta_b.y(), 0.0);
  // The sample tagged at the window's start measures the interval before it: no vibration.
  EXPECT_EQ(out.samples[320].dtheta_b.y(), 0.0);
  EXPECT_NE(out.samples[321].dtheta_b.y(), 0.0);
  double mx = 0.0;
  for (size_t i = 320; i < out.size(); ++i) mx = std::max(mx, std::abs(out.samples[i].dtheta_b.y()));
  // 16 Hz sinusoid of 0.1 deg/s sampled at 64 Hz: increments 2 A/ω sin(ω dt/2) sin(phase_k)
  // with 4 phases 90° apart, so the largest is between cos 45° and 1 times the peak.
  const double w = kTwoPi * 16.0, dt = 1.0 / 64.0, A = 0.1 * kDegPerSec;
  const double peak = 2.0 * A / w * std::sin(w * dt / 2.0);
  EXPECT_LE(mx, peak * (1 + 1e-12));
  EXPECT_GE(mx, peak * std::sqrt(0.5) * (1 - 1e-12));
}

TEST(ImuErrors, PowerLawTermIsDifferencedWhiteNoiseForGammaMinusTwo) {
  // γ = -2 (the thesis' gyro value) makes the Kasdin filter the first difference, so each
  // increment is σ (w_n - w_{n-1}) with w unit white noise: variance 2σ², lag-1 autocorrelation
  // -1/2, lag 2 zero. Standard errors for n = 38 400 samples: variance ratio ±0.8 %, correlations
  // ±0.005; the bounds are 5 of those.
  ImuErrorModel m;
  m.gyro.powerlaw_sigma = Eigen::Vector3d(0, 2.0, 0) * kArcsec;
  const ImuSeries out = ApplyImuErrors(Zeros(64.0, 600.0), m, 5);
  std::vector<double> y;
  for (const auto& s : out.samples) {
    EXPECT_EQ(s.dtheta_b.x(), 0.0);
    y.push_back(s.dtheta_b.y());
  }
  const double sigma = 2.0 * kArcsec;
  const auto lag = [&](size_t k) {
    double s = 0.0;
    for (size_t i = k + 1; i < y.size(); ++i) s += y[i] * y[i - k];  // skip sample 0 (w_{-1} = 0)
    return s / static_cast<double>(y.size() - k - 1);
  };
  const double v = lag(0);
  EXPECT_NEAR(v / (2.0 * sigma * sigma), 1.0, 0.04);
  EXPECT_NEAR(lag(1) / v, -0.5, 0.025);
  EXPECT_NEAR(lag(2) / v, 0.0, 0.025);
}

}  // namespace
}  // namespace dgpos::sim
