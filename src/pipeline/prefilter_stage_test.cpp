// The IMU prefilter stage on a synthetic 64 Hz navigation-grade record with known motion,
// noise and spikes: stop band removed, pass band untouched, tags consistent, gaps respected.
#include "dgpos/pipeline/prefilter_stage.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dgpos::pipeline {
namespace {

constexpr double kFs = 64.0;
constexpr int64_t kDtNs = 15'625'000;  // 1/64 s

// Gyro x: 0.01 rad/s motion at 0.3 Hz + a 20 Hz vibration line; accel: 0.5 Hz; white noise.
ImuSeries Synthetic(size_t n, size_t gap_at = 0, int64_t gap_ns = 0, uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd;
  ImuSeries s;
  s.nominal_rate_hz = kFs;
  int64_t t = GpsTime::FromWeekSow(2000, 100000.0).ns;
  for (size_t i = 0; i < n; ++i) {
    t += kDtNs + (gap_at && i == gap_at ? gap_ns : 0);
    const double ts = static_cast<double>(i) / kFs, dt = 1.0 / kFs;
    ImuSample m;
    m.t = GpsTime::FromNs(t);
    m.dtheta_b = Eigen::Vector3d(0.01 * std::sin(2 * M_PI * 0.3 * ts) + 2e-3 * std::sin(2 * M_PI * 20.0 * ts),
                                 5e-3 * std::cos(2 * M_PI * 0.7 * ts), 1e-4) * dt +
                 Eigen::Vector3d(nd(rng), nd(rng), nd(rng)) * 1e-6;
    m.dv_b = Eigen::Vector3d(0.2 * std::sin(2 * M_PI * 0.5 * ts), 0.1, 9.81 + 0.3 * std::sin(2 * M_PI * 15.0 * ts)) * dt +
             Eigen::Vector3d(nd(rng), nd(rng), nd(rng)) * 1e-5;
    s.samples.push_back(m);
  }
  return s;
}

double BandRatio(const ChannelReport& c, double f0, double f1) {
  double a = 0, b = 0;
  for (size_t k = 0; k < c.psd_before.f_hz.size(); ++k) {
    if (c.psd_before.f_hz[k] < f0 || c.psd_before.f_hz[k] > f1) continue;
    a += c.psd_after.value[k];
    b += c.psd_before.value[k];
  }
  return a / b;
}

TEST(Prefilter, EveryMethodNameIsAccepted) {
  for (const std::string& m : PrefilterMethods()) {
    PrefilterOptions o;
    o.method = m;
    std::string why;
    EXPECT_TRUE(o.Validate(&why)) << m << ": " << why;
  }
  PrefilterOptions o;
  o.method = "median";
  std::string why;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_NE(why.find("median"), std::string::npos);
  EXPECT_EQ(PrefilterMethods().size(), 11u);
}

TEST(Prefilter, ConfigReadsKeysAndRefusesUnknownOnes) {
  auto c = io::Config::FromString("prefilter:\n  method: remez\n  order: 60\n  weights: [1, 20]\n"
                                  "  denoise:\n    levels: 4\n    threshold: hybrid\n",
                                  "test.yaml");
  ASSERT_TRUE(c.ok());
  const PrefilterOptions o = PrefilterOptions::FromConfig(c.value());
  EXPECT_EQ(o.method, "remez");
  EXPECT_EQ(o.order, 60);
  EXPECT_EQ(o.stop_weight, 20.0);
  EXPECT_EQ(o.levels, 4);
  EXPECT_EQ(o.threshold, wavelet::ThresholdRule::kHybrid);
  auto bad = io::Config::FromString("prefilter:\n  cutof_hz: 8\n", "bad.yaml");
  ASSERT_TRUE(bad.ok());
  try {
    PrefilterOptions::FromConfig(bad.value());
    ADD_FAILURE() << "unknown key accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("prefilter.cutof_hz"), std::string::npos) << e.what();
  }
  auto odd = io::Config::FromString("prefilter:\n  order: 121\n", "odd.yaml");
  EXPECT_THROW(PrefilterOptions::FromConfig(odd.value()), DataError);
}

TEST(Prefilter, LowPassMethodsRemoveTheStopBandAndKeepThePassBand) {
  const ImuSeries in = Synthetic(64 * 300);
  for (const std::string m : {"bartlett", "hann", "hamming", "blackman", "kaiser", "remez", "ls", "butterworth"}) {
    PrefilterOptions o;
    o.method = m;
    if (m == "remez") o.pass_weight = 100;  // the shipped configs/prefilter.yaml weights
    if (m == "ls") o.pass_weight = 100;
    const PrefilterResult r = RunPrefilter(in, o);
    ASSERT_EQ(r.imu.size(), in.size()) << m;
    EXPECT_EQ(r.imu.tag_shift_ns, 0) << m;
    for (size_t i = 0; i < in.size(); i += 997) EXPECT_EQ(r.imu.samples[i].t, in.samples[i].t);
    for (const ChannelReport& c : r.report.channels) {
      // Pass band [0, 4] Hz within 1 % in power; the 15 / 20 Hz lines and the noise above
      // 10 Hz down by > 30 dB (Butterworth order 4, zero phase: 8th-order roll-off).
      EXPECT_NEAR(BandRatio(c, 0.0, 4.0), 1.0, 0.01) << m << " " << c.name;
      EXPECT_LT(BandRatio(c, 12.0, 32.0), 1e-3) << m << " " << c.name;
    }
  }
}

TEST(Prefilter, LinearPhaseShiftsTagsByHalfTheOrder) {
  const ImuSeries in = Synthetic(64 * 120);
  PrefilterOptions o;
  o.method = "hamming";
  o.phase = "linear";
  const PrefilterResult r = RunPrefilter(in, o);
  EXPECT_EQ(r.report.tag_shift_ns, -60 * kDtNs);
  EXPECT_EQ(r.imu.tag_shift_ns, -60 * kDtNs);
  ASSERT_EQ(r.imu.size(), in.size() - 60);
  // Output k carries tag t_k and, in the pass band, the input value at t_k.
  o.phase = "zero";
  const PrefilterResult z = RunPrefilter(in, o);
  for (size_t k = 200; k + 200 < r.imu.size(); k += 13) {
    EXPECT_EQ(r.imu.samples[k].t, in.samples[k].t);
    // Single pass |H| vs forward-backward |H|^2 differ only by the noise in the transition
    // band (~1e-7); a one-sample tag error would differ by 2 pi 0.7 / 64 * 7.8e-5 = 5.4e-6.
    EXPECT_NEAR(r.imu.samples[k].dtheta_b.y(), z.imu.samples[k].dtheta_b.y(), 5e-7);
  }
}

TEST(Prefilter, NeverFiltersAcrossAGap) {
  ImuSeries in = Synthetic(64 * 100, 64 * 50, 2'000'000'000);  // 2 s gap in the middle
  for (size_t i = 64 * 50; i < in.size(); ++i) in.samples[i].dv_b.z() += 1.0;  // step across the gap
  PrefilterOptions o;
  o.method = "blackman";
  const PrefilterResult r = RunPrefilter(in, o);
  EXPECT_EQ(r.report.segments, 2u);
  ASSERT_EQ(r.report.gaps.size(), 1u);
  // The first segment alone gives the same output: nothing leaked from the far side.
  ImuSeries first;
  first.samples.assign(in.samples.begin(), in.samples.begin() + 64 * 50);
  first.nominal_rate_hz = kFs;
  const PrefilterResult f = RunPrefilter(first, o);
  for (size_t i = 0; i < first.size(); ++i)
    EXPECT_NEAR(r.imu.samples[i].dv_b.z(), f.imu.samples[i].dv_b.z(), 1e-15) << i;
}

TEST(Prefilter, RatesEqualIncrementsOnUniformSampling) {
  const ImuSeries in = Synthetic(64 * 60);
  PrefilterOptions o;
  o.method = "remez";
  const PrefilterResult a = RunPrefilter(in, o);
  o.quantity = "rates";
  const PrefilterResult b = RunPrefilter(in, o);
  for (size_t i = 0; i < in.size(); i += 7) {
    EXPECT_NEAR(a.imu.samples[i].dtheta_b.x(), b.imu.samples[i].dtheta_b.x(), 1e-15);
    EXPECT_NEAR(a.imu.samples[i].dv_b.z(), b.imu.samples[i].dv_b.z(), 1e-13);
  }
}

TEST(Prefilter, DenoiseEstimatesTheNoiseAndLowersIt) {
  // Motion below 1 Hz + white noise only: de-noising after the low-pass lowers the residual
  // with respect to the noise-free motion, and the EM finds a white (gamma ~ 0 or sigma_w
  // dominant) model on the gyro y channel.
  const size_t n = 64 * 400;
  ImuSeries in = Synthetic(n, 0, 0, 3), clean = Synthetic(n, 0, 0, 3);
  std::mt19937_64 rng(99);
  std::normal_distribution<double> nd;
  for (size_t i = 0; i < n; ++i) {
    clean.samples[i].dtheta_b.y() = 5e-3 * std::cos(2 * M_PI * 0.7 * i / kFs) / kFs;
    in.samples[i].dtheta_b.y() = clean.samples[i].dtheta_b.y() + 2e-5 * nd(rng);
  }
  PrefilterOptions o;
  o.method = "ls";
  o.pass_weight = 100;
  const PrefilterResult lp = RunPrefilter(in, o);
  o.method = "ls+denoise";
  const PrefilterResult dn = RunPrefilter(in, o);
  double e_lp = 0, e_dn = 0;
  for (size_t i = 500; i + 500 < n; ++i) {
    e_lp += std::pow(lp.imu.samples[i].dtheta_b.y() - clean.samples[i].dtheta_b.y(), 2);
    e_dn += std::pow(dn.imu.samples[i].dtheta_b.y() - clean.samples[i].dtheta_b.y(), 2);
  }
  EXPECT_LT(e_dn, 0.5 * e_lp);  // white noise in 0..8 Hz largely removed
  const ChannelReport& gy = dn.report.channels[1];
  EXPECT_GT(gy.model.levels, 0);
  const double var_white = 4e-10;  // (2e-5)^2 per sample
  EXPECT_NEAR(gy.model.VarianceAtOctave(1), var_white, 0.1 * var_white);
  EXPECT_FALSE(gy.window_models.empty());
  EXPECT_EQ(gy.bands.size(), 5u);
}

TEST(Prefilter, DitherSpikesRemoved) {
  ImuSeries in = Synthetic(64 * 400);
  PrefilterOptions o;
  o.method = "dither";
  o.dither_opt.min_hz = 10.0;
  const PrefilterResult r = RunPrefilter(in, o);
  const ChannelReport& gx = r.report.channels[0];
  EXPECT_LT(BandRatio(gx, 19.5, 20.5), 0.05);  // the 20 Hz line
  EXPECT_NEAR(BandRatio(gx, 0.0, 4.0), 1.0, 1e-3);
}

TEST(Prefilter, AdaptiveNotchRemovesTheDitherLine) {
  ImuSeries in = Synthetic(64 * 400);
  PrefilterOptions o;
  o.method = "dither";
  o.dither_mode = "notch";
  o.dither_opt.min_hz = 10.0;
  const PrefilterResult r = RunPrefilter(in, o);
  const ChannelReport& gx = r.report.channels[0];
  EXPECT_LT(BandRatio(gx, 19.5, 20.5), 0.05);
  EXPECT_NEAR(BandRatio(gx, 0.0, 4.0), 1.0, 1e-3);
  EXPECT_FALSE(r.report.notes.empty());
}

}  // namespace
}  // namespace dgpos::pipeline
