// Filtering, spectra, dither removal and the Kasdin generator: scipy golden data
// (data/golden/signal/filtering.txt) and closed forms.
#include "dgpos/signal/filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dgpos/signal/dither.hpp"
#include "dgpos/signal/fft.hpp"
#include "dgpos/signal/kasdin.hpp"
#include "dgpos/signal/spectrum.hpp"
#include "golden_reader.hpp"

namespace dgpos::signal {
namespace {

using testing::GoldenPath;
using testing::MaxAbsDiff;
using testing::ReadGolden;

// Least-squares slope of log PSD against log frequency over [f_lo, f_hi] [Hz] (the base of
// the logarithm cancels): -gamma for 1/f^gamma noise.
double LogLogSlope(const Spectrum& s, double f_lo, double f_hi) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (size_t k = 0; k < s.f_hz.size(); ++k) {
    if (s.f_hz[k] < f_lo || s.f_hz[k] > f_hi) continue;
    const double a = std::log(s.f_hz[k]), b = std::log(s.value[k]);
    sx += a, sy += b, sxx += a * a, sxy += a * b, ++n;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

class Filtering : public ::testing::Test {
 protected:
  void SetUp() override {
    g_ = ReadGolden(GoldenPath("signal/filtering.txt"));
    ASSERT_FALSE(g_.empty());
  }
  std::map<std::string, std::vector<double>> g_;
};

TEST_F(Filtering, FirLfilterAndFiltfiltEqualScipy) {
  const auto& x = g_.at("x");
  const auto& h = g_.at("h_hamming121");
  EXPECT_LT(MaxAbsDiff(FirWin(121, 8.0, 64.0, Window::kHamming), h), 1e-15);
  // Signal amplitude ~2: 1e-13 absolute is ~100 ulp of the FFT convolution.
  EXPECT_LT(MaxAbsDiff(FirCausal(h, x), g_.at("lfilter_fir")), 1e-13);
  EXPECT_LT(MaxAbsDiff(FiltFilt(Iir{h, {1.0}}, x), g_.at("filtfilt_fir")), 1e-13);
}

TEST_F(Filtering, IirLfilterZiAndFiltfiltEqualScipy) {
  const auto& x = g_.at("x");
  const Iir f{g_.at("butter_b"), g_.at("butter_a")};
  EXPECT_LT(MaxAbsDiff(LFilterZi(f), g_.at("lfilter_zi_iir")), 1e-13);
  EXPECT_LT(MaxAbsDiff(LFilter(f, x), g_.at("lfilter_iir")), 1e-12);
  EXPECT_LT(MaxAbsDiff(FiltFilt(f, x), g_.at("filtfilt_iir")), 1e-12);
}

TEST_F(Filtering, WelchEqualsScipy) {
  const auto& x = g_.at("x");
  const Spectrum a = WelchPsd(x, 64.0, 256);
  EXPECT_LT(MaxAbsDiff(a.f_hz, g_.at("welch256_f")), 1e-13);
  const auto& pa = g_.at("welch256_p");
  ASSERT_EQ(a.value.size(), pa.size());
  for (size_t k = 0; k < pa.size(); ++k) EXPECT_NEAR(a.value[k], pa[k], 1e-11 * pa[k] + 1e-300) << k;
  const Spectrum b = WelchPsd(x, 64.0, 500, 100);
  const auto& pb = g_.at("welch500_p");
  ASSERT_EQ(b.value.size(), pb.size());
  for (size_t k = 0; k < pb.size(); ++k) EXPECT_NEAR(b.value[k], pb[k], 1e-11 * pb[k] + 1e-300) << k;
}

TEST(Filter, LinearPhaseRemovesTheDelayExactly) {
  // A sinusoid in the pass band comes out with its phase (|H| ~ 1 within the ripple),
  // a straight line passes unchanged, also at the record ends (odd reflection).
  const auto h = FirWin(121, 8.0, 64.0, Window::kBlackman);
  std::vector<double> x(2000), line(2000);
  for (size_t i = 0; i < x.size(); ++i) {
    x[i] = std::sin(2 * M_PI * 1.0 * i / 64.0);
    line[i] = 3.0 + 0.01 * i;
  }
  const auto y = FirLinearPhase(h, x);
  for (size_t i = 200; i < 1800; ++i) EXPECT_NEAR(y[i], x[i], 2e-4) << i;  // Blackman ripple ~2e-4
  const auto yl = FirLinearPhase(h, line);
  for (size_t i = 0; i < yl.size(); ++i) EXPECT_NEAR(yl[i], line[i], 1e-11) << i;
  // Away from the ends it equals the causal output advanced by L/2 samples.
  const auto yc = FirCausal(h, x);
  for (size_t i = 100; i < 1800; ++i) EXPECT_NEAR(y[i], yc[i + 60], 1e-13);
}

TEST(Filter, ConvolveDirectEqualsFft) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> nd;
  std::vector<double> x(5000), h(200), hs(20);
  for (double& v : x) v = nd(rng);
  for (double& v : h) v = nd(rng);
  for (double& v : hs) v = nd(rng);
  auto direct = [](const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> y(a.size() + b.size() - 1, 0.0);
    for (size_t i = 0; i < a.size(); ++i)
      for (size_t j = 0; j < b.size(); ++j) y[i + j] += a[i] * b[j];
    return y;
  };
  EXPECT_LT(MaxAbsDiff(Convolve(x, h), direct(x, h)), 1e-11);
  EXPECT_LT(MaxAbsDiff(Convolve(x, hs), direct(x, hs)), 1e-12);
  EXPECT_EQ(NiceFftSize(1031), 1080u);
}

TEST(Filter, SegmentsSplitAtGaps) {
  std::vector<int64_t> t{0, 10, 20, 30, 60, 70, 80, 200};
  const auto s = SegmentsBetweenGaps(t, 10);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0], (std::pair<size_t, size_t>(0u, 4u)));
  EXPECT_EQ(s[1], (std::pair<size_t, size_t>(4u, 7u)));
  EXPECT_EQ(s[2], (std::pair<size_t, size_t>(7u, 8u)));
}

TEST(Spectrum, AmplitudeOfABinCentredSinusoid) {
  const int n = 1024;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = 5.0 + 0.7 * std::cos(2 * M_PI * 100.0 * i / n + 0.3);
  const Spectrum s = AmplitudeSpectrum(x, 64.0);
  EXPECT_NEAR(s.value[100], 0.7, 1e-12);
  EXPECT_NEAR(s.f_hz[100], 6.25, 1e-12);
  EXPECT_NEAR(s.value[0], 0.0, 1e-12);  // mean removed
  EXPECT_NEAR(s.value[99], 0.0, 1e-12);
}

TEST(Spectrum, WelchOfWhiteNoiseIsFlatAtTwiceVarianceOverFs) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> nd(0.0, 0.5);
  std::vector<double> x(1 << 16);
  for (double& v : x) v = nd(rng);
  const Spectrum s = WelchPsd(x, 100.0, 512);
  double mean = 0;
  for (size_t k = 5; k + 5 < s.value.size(); ++k) mean += s.value[k];
  mean /= (s.value.size() - 10);
  EXPECT_NEAR(mean, 2.0 * 0.25 / 100.0, 0.02 * 0.005);  // one-sided density 2 sigma^2 / fs, 2 %
}

TEST(Dither, RemovesKnownSpikesKeepsTheRest) {
  // Synthetic RLG-like record: motion at 0.5 Hz, white noise, dither lines at 23.7 and 41.3 Hz
  // (100 Hz). Static part for the spike windows, then the "flight".
  const double fs = 100.0;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> nd(0.0, 0.01);
  auto make = [&](size_t n, bool motion, std::vector<double>* clean) {
    std::vector<double> x(n);
    clean->resize(n);
    for (size_t i = 0; i < n; ++i) {
      const double t = i / fs;
      (*clean)[i] = (motion ? 0.3 * std::sin(2 * M_PI * 0.5 * t) : 0.0) + nd(rng);
      x[i] = (*clean)[i] + 0.2 * std::sin(2 * M_PI * 23.7 * t) + 0.15 * std::sin(2 * M_PI * 41.3 * t + 1.0);
    }
    return x;
  };
  std::vector<double> c_static, c_flight;
  const auto x_static = make(8192 * 2, false, &c_static);
  const auto x_flight = make(8192 * 3 + 1000, true, &c_flight);
  DitherOptions opt;
  std::string why;
  ASSERT_TRUE(opt.Validate(&why)) << why;
  const auto mask = FindSpikeBins(x_static, fs, opt);
  // Spike windows: around the two lines (their unwindowed leakage stays above m + 3 sigma
  // several Hz away at this SNR), never in the motion band below 10 Hz.
  int flagged = 0;
  for (size_t k = 0; k < mask.size(); ++k) {
    if (!mask[k]) continue;
    ++flagged;
    EXPECT_GT(k * fs / 8192, 10.0);
  }
  EXPECT_LT(flagged, static_cast<int>(mask.size()) / 4);
  EXPECT_GT(flagged, 2);
  EXPECT_FALSE(mask[static_cast<size_t>(0.5 * 8192 / fs)]);  // motion band untouched
  const auto y = RemoveDitherSpikes(x_flight, fs, mask, opt);
  // Residual vs the spike-free record: the lines (amplitude 0.2 and 0.15) are gone down to
  // the noise level, the motion survives.
  const Spectrum s_in = AmplitudeSpectrum(x_flight, fs), s_out = AmplitudeSpectrum(y, fs);
  auto peak_near = [](const Spectrum& s, double f0) {
    double p = 0;
    for (size_t k = 0; k < s.f_hz.size(); ++k)
      if (std::abs(s.f_hz[k] - f0) < 0.05) p = std::max(p, s.value[k]);
    return p;
  };
  EXPECT_GT(peak_near(s_in, 23.7), 0.1);
  EXPECT_LT(peak_near(s_out, 23.7), 0.01);
  EXPECT_LT(peak_near(s_out, 41.3), 0.01);
  EXPECT_NEAR(peak_near(s_out, 0.5), peak_near(s_in, 0.5), 1e-3);
  double rms = 0;
  for (size_t i = 0; i < y.size(); ++i) rms += (y[i] - c_flight[i]) * (y[i] - c_flight[i]);
  EXPECT_LT(std::sqrt(rms / y.size()), 0.01);  // below the white-noise sigma
}

TEST(Dither, AdaptiveNotchTracksAndRemovesALine) {
  const double fs = 100.0;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> nd(0.0, 0.01);
  std::vector<double> x(40000);
  for (size_t i = 0; i < x.size(); ++i) x[i] = std::sin(2 * M_PI * 23.7 * i / fs) + nd(rng);
  std::vector<double> slow(x.size());  // a 0.5 Hz motion must pass with unit gain
  for (size_t i = 0; i < x.size(); ++i) slow[i] = x[i] + 0.3 * std::sin(2 * M_PI * 0.5 * i / fs);
  NotchOptions opt;
  opt.f0_hz = 22.0;  // start 1.7 Hz off
  std::string why;
  ASSERT_TRUE(opt.Validate(&why, fs)) << why;
  const NotchResult r = AdaptiveNotch(x, fs, opt);
  EXPECT_NEAR(r.f0_hz.back(), 23.7, 0.02);
  double p = 0;
  for (size_t i = 30000; i < x.size(); ++i) p += r.y[i] * r.y[i];
  EXPECT_LT(std::sqrt(p / 10000), 0.02);  // the unit line is gone (noise 0.01 remains)
  const NotchResult rs = AdaptiveNotch(slow, fs, opt);
  double e = 0;
  for (size_t i = 30000; i < x.size(); ++i) {
    const double motion = 0.3 * std::sin(2 * M_PI * 0.5 * i / fs);
    e += (rs.y[i] - motion) * (rs.y[i] - motion);
  }
  EXPECT_LT(std::sqrt(e / 10000), 0.02);  // motion through at unit gain, line removed
}

TEST(Kasdin, FilterRecursionAndSpectralSlope) {
  const auto h = KasdinFilter(4, 1.0);  // h_k = h_{k-1} (k - 1/2) / k
  EXPECT_DOUBLE_EQ(h[1], 0.5);
  EXPECT_DOUBLE_EQ(h[2], 0.375);
  EXPECT_DOUBLE_EQ(h[3], 0.3125);
  // gamma = 0: white; gamma = 2: random walk (all h = 1).
  for (double v : KasdinFilter(10, 2.0)) EXPECT_DOUBLE_EQ(v, 1.0);
  // PSD slope of gamma = 1 noise over two decades: log-log slope -1 within 0.1.
  const auto x = KasdinNoise(1 << 17, 1.0, 1.0, 42);
  EXPECT_NEAR(LogLogSlope(WelchPsd(x, 1.0, 4096), 0.002, 0.2), -1.0, 0.1);
}

TEST(Kasdin, FilterClosedFormsForIntegerGamma) {
  const auto diff = KasdinFilter(5, -2.0), white = KasdinFilter(5, 0.0);
  EXPECT_DOUBLE_EQ(diff[0], 1.0);  // gamma = -2: first difference
  EXPECT_DOUBLE_EQ(diff[1], -1.0);
  for (size_t k = 2; k < 5; ++k) EXPECT_EQ(diff[k], 0.0);
  EXPECT_DOUBLE_EQ(white[0], 1.0);  // gamma = 0: identity
  for (size_t k = 1; k < 5; ++k) EXPECT_EQ(white[k], 0.0);
}

TEST(Kasdin, ColouringGivenWhiteNoiseIsTheTruncatedConvolution) {
  // Brute-force oracle: x_n = sum_{k<=n} h_k w_{n-k} with h from the recursion, for a
  // non-integer gamma (FFT path, 300 taps) and gamma = -2 (exact first difference).
  std::mt19937_64 rng(7);
  std::normal_distribution<double> nd;
  std::vector<double> w(300);
  for (double& v : w) v = nd(rng);
  for (double gamma : {0.5, 1.5, -1.0}) {
    const auto h = KasdinFilter(w.size(), gamma);
    const auto x = KasdinNoise(w, gamma);
    ASSERT_EQ(x.size(), w.size());
    for (size_t i = 0; i < w.size(); ++i) {
      double s = 0.0, sa = 0.0;
      for (size_t k = 0; k <= i; ++k) s += h[k] * w[i - k], sa += std::abs(h[k] * w[i - k]);
      EXPECT_NEAR(x[i], s, 1e-13 * sa + 1e-300) << "gamma " << gamma << " i " << i;
    }
  }
  const auto d = KasdinNoise(w, -2.0);
  EXPECT_EQ(d[0], w[0]);
  for (size_t i = 1; i < w.size(); ++i) EXPECT_EQ(d[i], w[i] - w[i - 1]);
  EXPECT_EQ(KasdinNoise(w, 0.0), w);
  EXPECT_TRUE(KasdinNoise(std::vector<double>{}, 1.0).empty());
  // The seeded generator is this colouring of its own N(0, q) draws.
  std::mt19937_64 rng2(99);
  std::normal_distribution<double> nd2(0.0, std::sqrt(2.5));
  std::vector<double> w2(500);
  for (double& v : w2) v = nd2(rng2);
  EXPECT_EQ(KasdinNoise(500, 0.7, 2.5, 99), KasdinNoise(w2, 0.7));
}

TEST(Kasdin, SpectralSlopeForSeveralGammas) {
  // The exact PSD is Q |2 sin(pi f)|^{-gamma}; over f in [0.002, 0.05] its log-log slope is
  // -gamma to within 0.4 % (sin x ~ x); Welch scatter over 2^18 samples stays well inside 0.05.
  for (double gamma : {0.5, 1.5, -2.0}) {
    const auto x = KasdinNoise(1 << 18, gamma, 1.0, 11);
    EXPECT_NEAR(LogLogSlope(WelchPsd(x, 1.0, 4096), 0.002, 0.05), -gamma, 0.05) << "gamma " << gamma;
  }
}

}  // namespace
}  // namespace dgpos::signal
