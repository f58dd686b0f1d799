// Daubechies filters and the DWT against PyWavelets golden data (data/golden/wavelet,
// scripts/oracles/wavelet_pywt.py); SURE against brute force; EM on synthetic data.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "../signal/golden_reader.hpp"
#include "dgpos/signal/kasdin.hpp"
#include "dgpos/wavelet/daubechies.hpp"
#include "dgpos/wavelet/denoise.hpp"
#include "dgpos/wavelet/dwt.hpp"
#include "dgpos/wavelet/noise_model.hpp"

namespace dgpos::wavelet {
namespace {

using testing::GoldenPath;
using testing::MaxAbsDiff;
using testing::ReadGolden;

TEST(Daubechies, EqualsPywtForDb1ToDb20) {  // measured <= 2.8e-16 (db20)
  auto g = ReadGolden(GoldenPath("wavelet/daubechies.txt"));
  ASSERT_FALSE(g.empty());
  for (int N = 1; N <= 20; ++N) {
    const FilterBank w = Daubechies(N);
    const std::string p = "db" + std::to_string(N) + "_";
    EXPECT_EQ(w.taps(), 2 * N);
    EXPECT_LT(MaxAbsDiff(w.dec_lo, g.at(p + "dec_lo")), 1e-14) << N;
    EXPECT_LT(MaxAbsDiff(w.dec_hi, g.at(p + "dec_hi")), 1e-14) << N;
    EXPECT_LT(MaxAbsDiff(w.rec_lo, g.at(p + "rec_lo")), 1e-14) << N;
    EXPECT_LT(MaxAbsDiff(w.rec_hi, g.at(p + "rec_hi")), 1e-14) << N;
  }
}

TEST(Daubechies, OrthonormalityAndVanishingMoments) {
  for (int N : {1, 4, 10, 20}) {
    const FilterBank w = Daubechies(N);
    for (int s = 0; s < w.taps() / 2; ++s) {  // sum_k h_k h_{k+2s} = delta_s
      double v = 0;
      for (int k = 0; k + 2 * s < w.taps(); ++k) v += w.rec_lo[k] * w.rec_lo[k + 2 * s];
      EXPECT_NEAR(v, s == 0 ? 1.0 : 0.0, 1e-13) << N << " " << s;
    }
    for (int p = 0; p < N; ++p) {  // sum_k k^p g_k = 0, scaled by taps^p
      double v = 0;
      for (int k = 0; k < w.taps(); ++k) v += std::pow(static_cast<double>(k) / w.taps(), p) * w.rec_hi[k];
      EXPECT_NEAR(v, 0.0, 1e-11) << N << " " << p;
    }
  }
}

TEST(Daubechies, NamingPywtAndThesis) {
  EXPECT_EQ(ParseDaubechies("db10"), 10);
  EXPECT_EQ(ParseDaubechies("order20"), 10);  // thesis: "order 20" = 20 taps
  EXPECT_EQ(ParseDaubechies("order12"), 6);
  EXPECT_EQ(ParseDaubechies("haar"), 1);
  EXPECT_EQ(ParseDaubechies("db21"), 0);
  EXPECT_EQ(ParseDaubechies("order13"), 0);
  EXPECT_EQ(ParseDaubechies("sym4"), 0);
}

TEST(Dwt, WavedecAndWaverecEqualPywt) {
  auto g = ReadGolden(GoldenPath("wavelet/dwt.txt"));
  ASSERT_FALSE(g.empty());
  for (int n : {256, 301, 77, 13}) {
    const auto& x = g.at("x_" + std::to_string(n));
    for (int N : {1, 2, 6, 10}) {
      const FilterBank w = Daubechies(N);
      for (const char* mode : {"periodization", "symmetric"}) {
        Boundary b;
        ASSERT_TRUE(ParseBoundary(mode, &b));
        const std::string tag = "db" + std::to_string(N) + "_" + mode + "_" + std::to_string(n);
        const int lev = static_cast<int>(g.at("wavedec_" + tag + "_levels")[0]);
        Decomposition c = Wavedec(x, w, b, lev);
        ASSERT_EQ(c.levels(), lev);
        EXPECT_LT(MaxAbsDiff(c.approx, g.at("wavedec_" + tag + "_c0")), 1e-12) << tag;
        for (int m = 1; m <= lev; ++m)  // m = 1 coarsest = pywt's c[1]
          EXPECT_LT(MaxAbsDiff(c.detail[m - 1], g.at("wavedec_" + tag + "_c" + std::to_string(m))), 1e-12) << tag;
        // Perfect reconstruction.
        EXPECT_LT(MaxAbsDiff(Waverec(c, w), x), 1e-12) << tag;
        // Reconstruction of modified coefficients equals pywt (first n samples).
        for (int m = 1; m < lev; ++m)
          for (double& v : c.detail[m - 1]) v *= 0.5;
        for (double& v : c.detail[lev - 1]) v = 0.0;
        const auto y = Waverec(c, w);
        auto ref = g.at("waverec_" + tag);
        ASSERT_GE(ref.size(), y.size());
        ref.resize(y.size());
        EXPECT_LT(MaxAbsDiff(y, ref), 1e-12) << tag;
      }
    }
  }
}

TEST(Dwt, PeriodizationIsOrthonormal) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> nd;
  std::vector<double> x(1024);
  double e = 0;
  for (double& v : x) v = nd(rng), e += v * v;
  const Decomposition c = Wavedec(x, Daubechies(6), Boundary::kPeriodization, 6);
  double ec = 0;
  for (double v : c.approx) ec += v * v;
  for (const auto& d : c.detail)
    for (double v : d) ec += v * v;
  EXPECT_NEAR(ec, e, 1e-10 * e);  // Parseval
  EXPECT_EQ(MaxLevel(1024, 12), 6);
}

TEST(Sure, EqualsBruteForceMinimisation) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> nd;
  for (int trial = 0; trial < 20; ++trial) {
    const size_t n = 16 + 37 * trial;
    std::vector<double> x(n);
    for (size_t i = 0; i < n; ++i) x[i] = nd(rng) + (i % 7 == 0 ? 4.0 * trial / 20.0 : 0.0);
    const double t = SureThreshold(x);
    const double lam = UniversalThreshold(n);
    // Brute force over the candidate set of eq. (4.5) and a fine grid of [0, lambda]:
    // no t does better, and no smaller candidate is as good.
    double best = Sure(x, t);
    for (double s = 0; s <= lam; s += lam / 20000) EXPECT_GE(Sure(x, s), best - 1e-9) << trial << " " << s;
    EXPECT_GE(Sure(x, lam), best - 1e-12);
    for (double v : x) {
      const double a = std::abs(v);
      if (a <= lam && a < t) {
        EXPECT_GT(Sure(x, a), best) << trial;
      }
    }
    EXPECT_LE(t, lam);
  }
  // Pure small noise in a long band: SURE picks a large threshold, hybrid the universal one.
  std::vector<double> z(4096);
  for (double& v : z) v = nd(rng);
  EXPECT_DOUBLE_EQ(HybridThreshold(z), UniversalThreshold(4096));
}

TEST(Sure, LongBandsEqualTheFullSort) {
  // Bands >= 8192 use bucket pruning: the same minimiser as sorting everything.
  std::mt19937_64 rng(31);
  std::normal_distribution<double> nd;
  auto reference = [](const std::vector<double>& x) {
    std::vector<double> a;
    for (double v : x) a.push_back(std::abs(v));
    std::sort(a.begin(), a.end());
    const double n = static_cast<double>(a.size()), lam = UniversalThreshold(a.size());
    size_t i = 0;
    while (i < a.size() && a[i] == 0.0) ++i;
    double S = 0, best = n - 2.0 * i, bt = 0;
    while (i < a.size() && a[i] <= lam) {
      const double t = a[i];
      while (i < a.size() && a[i] == t) S += t * t, ++i;
      const double v = n - 2.0 * i + S + (n - i) * t * t;
      if (v < best) best = v, bt = t;
    }
    if (n - 2.0 * i + S + (n - i) * lam * lam < best) bt = lam;
    return bt;
  };
  for (int trial = 0; trial < 8; ++trial) {
    const size_t n = (8192u << (trial % 4)) + 17 * trial;
    std::vector<double> x(n);
    for (size_t i = 0; i < n; ++i) {
      x[i] = nd(rng);
      if (trial % 2) x[i] += (i % 11 == 0) ? 3.0 + trial : 0.0;  // sparse signal
      if (trial >= 6) x[i] = std::round(x[i] * 20) / 20;         // many ties and zeros
    }
    const double t = SureThreshold(x), r = reference(x);
    EXPECT_NEAR(Sure(x, t), Sure(x, r), 1e-8 * n) << trial;
    EXPECT_DOUBLE_EQ(t, r) << trial;
  }
}

TEST(Threshold, SoftAndHard) {
  std::vector<double> y{-3.0, -1.0, 0.5, 2.0};
  auto s = y, h = y;
  SoftThreshold(&s, 1.5);
  HardThreshold(&h, 1.5);
  EXPECT_EQ(s, (std::vector<double>{-1.5, 0.0, 0.0, 0.5}));
  EXPECT_EQ(h, (std::vector<double>{-3.0, 0.0, 0.0, 2.0}));
}

// Coefficients drawn exactly from model (4.10): EM recovers (gamma, sigma2, sigma_w2).
struct EmCase {
  double gamma, sigma2, sigma_w2;
  size_t n0;
};
class NoiseEmCases : public ::testing::TestWithParam<EmCase> {};

TEST_P(NoiseEmCases, RecoversKnownParametersFromModelCoefficients) {
  const EmCase k = GetParam();
  std::mt19937_64 rng(17);
  std::normal_distribution<double> nd;
  const int L = 10;
  std::vector<double> var, cnt, ex;
  for (int m = 1; m <= L; ++m) {
    const size_t N = k.n0 << (m - 1);  // N(m) = N_o 2^(m-1)
    const double v = k.sigma2 * std::exp2(-k.gamma * m) + k.sigma_w2;
    double acc = 0;
    for (size_t i = 0; i < N; ++i) {
      const double c = std::sqrt(v) * nd(rng);
      acc += c * c;
    }
    var.push_back(acc / N);
    cnt.push_back(static_cast<double>(N));
    ex.push_back(v);
  }
  const NoiseModel r = EstimateNoiseEm(var, cnt, 1, L);
  EXPECT_TRUE(r.converged) << r.iterations;
  // Tolerance: 4 x the Cramer-Rao standard deviation of each parameter for these band
  // counts (Fisher information of eq. 4.13 in gamma, ln sigma2, ln sigma_w2).
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  for (int m = 1; m <= L; ++m) {
    const double sx = k.sigma2 * std::exp2(-k.gamma * m), v = sx + k.sigma_w2;
    const Eigen::Vector3d dv(-m * std::log(2.0) * sx, sx, k.sigma_w2);
    info += 0.5 * cnt[m - 1] / (v * v) * dv * dv.transpose();
  }
  const Eigen::Matrix3d crb = info.inverse();
  EXPECT_NEAR(r.gamma, k.gamma, 4 * std::sqrt(crb(0, 0)));
  EXPECT_NEAR(std::log(r.sigma2), std::log(k.sigma2), 4 * std::sqrt(crb(1, 1)));
  EXPECT_NEAR(std::log(r.sigma_w2), std::log(k.sigma_w2), 4 * std::sqrt(crb(2, 2)));
  EXPECT_LT(4 * std::sqrt(crb(0, 0)), 0.3);  // the test has teeth
  // Exact variances: EM converges to the true parameters.
  EmOptions tight;
  tight.tol = 1e-12;
  const NoiseModel e = EstimateNoiseEm(ex, cnt, 1, L, tight);
  EXPECT_NEAR(e.gamma, k.gamma, 1e-6);
  EXPECT_NEAR(e.sigma2, k.sigma2, 1e-5 * k.sigma2);
  EXPECT_NEAR(e.sigma_w2, k.sigma_w2, 1e-5 * k.sigma_w2);
}

INSTANTIATE_TEST_SUITE_P(Cases, NoiseEmCases,
                         ::testing::Values(EmCase{1.0, 50.0, 1.0, 64}, EmCase{-1.0, 0.01, 1.0, 64},
                                           EmCase{0.5, 4.0, 0.5, 64}, EmCase{-1.8, 1e-3, 2.0, 64}));

TEST(NoiseEm, KasdinNoiseGammaWithinThesisAccuracy) {
  // Kasdin's IIR model is independent of the wavelet synthesis (thesis 4.4.2). Windows of
  // 4096, db6, 9 levels, finest octave left out; full Monte Carlo: docs/noise-monte-carlo.md.
  const FilterBank w = Daubechies(6);
  for (bool fit_white : {false, true}) {
    for (double gamma : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
      double se = 0;
      EmOptions o;
      o.fit_white = fit_white;
      for (int run = 0; run < 5; ++run) {
        const auto x = signal::KasdinNoise(4096, gamma, 1.0, 1000 + run);
        const NoiseModel r = EstimateNoise(x, w, 9, 64.0, 0.0, o, 16.0);
        se += (r.gamma - gamma) * (r.gamma - gamma);
      }
      EXPECT_LT(std::sqrt(se / 5), 0.1) << gamma << " fit_white " << fit_white;
    }
  }
}

TEST(Denoise, ReducesWhiteNoiseOnASmoothSignal) {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> nd(0.0, 0.2);
  const size_t n = 4096;
  std::vector<double> s(n), x(n);
  for (size_t i = 0; i < n; ++i) {
    s[i] = std::sin(2 * M_PI * i / 512.0) + 0.5 * std::sin(2 * M_PI * i / 97.0);
    x[i] = s[i] + nd(rng);
  }
  NoiseModel white;
  white.levels = 6;
  white.sigma_w2 = 0.04;
  for (ThresholdRule rule : {ThresholdRule::kSure, ThresholdRule::kHybrid, ThresholdRule::kUniversal}) {
    DenoiseOptions o;
    o.levels = 6;
    o.rule = rule;
    o.mode = Boundary::kSymmetric;
    const DenoiseResult r = Denoise(x, Daubechies(10), white, o);
    ASSERT_EQ(r.y.size(), n);
    double e_in = 0, e_out = 0;
    for (size_t i = 0; i < n; ++i) {
      e_in += (x[i] - s[i]) * (x[i] - s[i]);
      e_out += (r.y[i] - s[i]) * (r.y[i] - s[i]);
    }
    EXPECT_LT(e_out, 0.35 * e_in) << static_cast<int>(rule);  // > 4.5 dB better
    ASSERT_EQ(r.bands.size(), 6u);
    EXPECT_NEAR(r.bands[5].sigma_m, 0.2, 1e-12);
  }
}

}  // namespace
}  // namespace dgpos::wavelet
