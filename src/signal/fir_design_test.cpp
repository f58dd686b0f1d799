// FIR / IIR design against scipy golden data (data/golden/signal, scripts/oracles/signal_scipy.py)
// and against closed-form specs (linear phase, ripple, attenuation).
#include "dgpos/signal/fir_design.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "golden_reader.hpp"

namespace dgpos::signal {
namespace {

using testing::GoldenPath;
using testing::MaxAbsDiff;
using testing::ReadGolden;

const char* kWindows[] = {"rectangular", "bartlett", "hann", "hamming", "blackman", "kaiser"};

TEST(FirDesign, WindowsEqualScipyGetWindow) {
  auto g = ReadGolden(GoldenPath("signal/firwin.txt"));
  ASSERT_FALSE(g.empty());
  for (const char* name : kWindows) {
    Window w;
    ASSERT_TRUE(ParseWindow(name, &w));
    for (int M : {1, 2, 7, 8, 121}) {
      const auto& ref = g.at(std::string("window_") + name + "_" + std::to_string(M));
      EXPECT_LT(MaxAbsDiff(MakeWindow(w, M, 5.0), ref), 1e-15) << name << " " << M;
    }
  }
}

TEST(FirDesign, FirwinEqualsScipy) {
  auto g = ReadGolden(GoldenPath("signal/firwin.txt"));
  for (const char* name : kWindows) {
    Window w;
    ASSERT_TRUE(ParseWindow(name, &w));
    EXPECT_LT(MaxAbsDiff(FirWin(121, 8.0, 64.0, w, 5.0), g.at(std::string("firwin_") + name + "_121_low")), 1e-15)
        << name;
    EXPECT_LT(MaxAbsDiff(FirWin(121, 2.0, 64.0, w, 5.0, true), g.at(std::string("firwin_") + name + "_121_high")),
              1e-15)
        << name;
    EXPECT_LT(MaxAbsDiff(FirWin(30, 10.0, 100.0, w, 5.0), g.at(std::string("firwin_") + name + "_30_low")), 1e-15)
        << name;
  }
}

TEST(FirDesign, KaiserOrdEqualsScipy) {
  auto g = ReadGolden(GoldenPath("signal/kaiserord.txt"));
  for (int i = 0; i < 5; ++i) {
    const auto& r = g.at("kaiserord_" + std::to_string(i));
    const KaiserSpec k = KaiserOrd(r[0], r[1], r[2]);
    EXPECT_EQ(k.numtaps, static_cast<int>(r[3])) << i;
    EXPECT_NEAR(k.beta, r[4], 1e-14) << i;
  }
}

TEST(FirDesign, KaiserDesignMeetsItsSpec) {
  // 60 dB, 2 Hz transition around 8 Hz at 64 Hz: pass deviation and stop gain <= 1e-3 (+ margin).
  const KaiserSpec k = KaiserOrd(60.0, 2.0, 64.0);
  const auto h = FirWin(k.numtaps | 1, 8.0, 64.0, Window::kKaiser, k.beta);
  for (double f = 0; f <= 7.0; f += 0.05) EXPECT_NEAR(FirGain(h, f, 64.0), 1.0, 1.2e-3) << f;
  for (double f = 9.0; f <= 32.0; f += 0.05) EXPECT_LT(FirGain(h, f, 64.0), 1.2e-3) << f;
}

TEST(FirDesign, RemezEqualsScipy) {
  auto g = ReadGolden(GoldenPath("signal/remez.txt"));
  for (const char* name : {"low121", "low121w", "low31", "low61", "band45", "low32"}) {
    const auto& s = g.at(std::string("remez_") + name + "_spec");
    const int n = static_cast<int>(s[0]);
    const double fs = s[1];
    const size_t nb = (s.size() - 2) / 4;
    std::vector<double> bands(s.begin() + 2, s.begin() + 2 + 2 * nb);
    std::vector<double> des(s.begin() + 2 + 2 * nb, s.begin() + 2 + 3 * nb);
    std::vector<double> w(s.begin() + 2 + 3 * nb, s.end());
    const auto h = Remez(n, bands, des, w, fs);
    EXPECT_LT(MaxAbsDiff(h, g.at(std::string("remez_") + name)), 1e-12) << name;  // measured <= 2.2e-14
  }
}

TEST(FirDesign, RemezIsEquiripple) {
  // Minimax property: weighted error peaks equal in both bands (weights 1 / 10).
  const auto h = Remez(121, {0, 8, 10, 32}, {1, 0}, {1, 10}, 64.0);
  double ep = 0, es = 0;
  for (double f = 0; f <= 8.0; f += 0.005) ep = std::max(ep, std::abs(FirGain(h, f, 64.0) - 1.0));
  for (double f = 10.0; f <= 32.0; f += 0.005) es = std::max(es, 10.0 * FirGain(h, f, 64.0));
  EXPECT_NEAR(ep / es, 1.0, 0.02);
  EXPECT_LT(es / 10.0, 1e-3);  // better than 60 dB stop band
}

TEST(FirDesign, FirlsEqualsScipy) {
  auto g = ReadGolden(GoldenPath("signal/firls.txt"));
  for (const char* name : {"low121", "low121w", "low31", "slope41"}) {
    const auto& s = g.at(std::string("firls_") + name + "_spec");
    const int n = static_cast<int>(s[0]);
    const double fs = s[1];
    const size_t nb = (s.size() - 2) / 5;
    std::vector<double> bands(s.begin() + 2, s.begin() + 2 + 2 * nb);
    std::vector<double> des(s.begin() + 2 + 2 * nb, s.begin() + 2 + 4 * nb);
    std::vector<double> w(s.begin() + 2 + 4 * nb, s.end());
    EXPECT_LT(MaxAbsDiff(Firls(n, bands, des, w, fs), g.at(std::string("firls_") + name)), 1e-12) << name;
  }
}

TEST(FirDesign, LsThesisIsLinearPhaseFlatAndAttenuating) {
  const auto h = LsThesis(121, 8.0, 10.0, 64.0, 100.0, 1.0);
  for (size_t i = 0; i < h.size(); ++i) EXPECT_NEAR(h[i], h[h.size() - 1 - i], 1e-12);
  for (double f = 0; f <= 8.0; f += 0.05) EXPECT_NEAR(FirGain(h, f, 64.0), 1.0, 2e-3) << f;
  for (double f = 10.5; f <= 32.0; f += 0.05) EXPECT_LT(FirGain(h, f, 64.0), 0.02) << f;
  // The same integral criterion as firls (grid -> integral): the two designs nearly agree.
  const auto hl = Firls(121, {0, 8, 10, 32}, {1, 1, 0, 0}, {100, 1}, 64.0);
  for (double f = 0; f <= 32.0; f += 0.25) EXPECT_NEAR(FirGain(h, f, 64.0), FirGain(hl, f, 64.0), 5e-3) << f;
}

TEST(FirDesign, HighPassByBandInterchange) {
  const auto lp = FirWin(121, 2.0, 64.0, Window::kHamming);
  const auto hp = SpectralInvert(lp);
  // Hamming: ripple ~ 2e-3 (-53 dB) outside the 1.7 Hz transition band around 2 Hz.
  for (double f : {0.0, 0.5, 1.0}) EXPECT_LT(FirGain(hp, f, 64.0), 5e-3) << f;
  for (double f : {3.0, 10.0, 20.0, 32.0}) EXPECT_NEAR(FirGain(hp, f, 64.0), 1.0, 5e-3) << f;
  // Zero-phase amplitudes add up to one exactly: A_hp(f) = 1 - A_lp(f).
  auto amplitude = [](const std::vector<double>& h, double f) {
    double a = 0;
    for (size_t n = 0; n < h.size(); ++n) a += h[n] * std::cos(2.0 * M_PI * f / 64.0 * (n - 60.0));
    return a;
  };
  for (double f = 0; f <= 32; f += 0.5) EXPECT_NEAR(amplitude(hp, f), 1.0 - amplitude(lp, f), 1e-14);
}

TEST(FirDesign, LinearPhaseSymmetry) {
  for (const char* name : kWindows) {
    Window w;
    ParseWindow(name, &w);
    const auto h = FirWin(121, 8.0, 64.0, w, 5.0);
    for (size_t i = 0; i < h.size(); ++i) EXPECT_EQ(h[i], h[120 - i]) << name;
  }
  const auto r = Remez(121, {0, 8, 10, 32}, {1, 0}, {1, 10}, 64.0);
  for (size_t i = 0; i < r.size(); ++i) EXPECT_EQ(r[i], r[120 - i]);
}

TEST(FirDesign, ButterworthEqualsScipy) {
  auto g = ReadGolden(GoldenPath("signal/butter.txt"));
  struct S {
    int order;
    double fc, fs;
    bool hp;
    const char* tag;
  };
  for (const S& s : {S{2, 8, 64, false, "butter_2_8_64_low"}, S{4, 8, 64, false, "butter_4_8_64_low"},
                     S{6, 5, 100, false, "butter_6_5_100_low"}, S{8, 10, 64, false, "butter_8_10_64_low"},
                     S{4, 2, 64, true, "butter_4_2_64_high"}, S{5, 12, 100, true, "butter_5_12_100_high"}}) {
    const Iir f = Butterworth(s.order, s.fc, s.fs, s.hp);
    const auto& b = g.at(std::string(s.tag) + "_b");
    const auto& a = g.at(std::string(s.tag) + "_a");
    ASSERT_EQ(f.b.size(), b.size());
    for (size_t i = 0; i < b.size(); ++i) EXPECT_NEAR(f.b[i], b[i], 1e-12 * (1 + std::abs(b[i]))) << s.tag;
    for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(f.a[i], a[i], 1e-12 * (1 + std::abs(a[i]))) << s.tag;
    EXPECT_NEAR(IirGain(f, s.fc, s.fs), std::sqrt(0.5), 1e-12) << s.tag;  // -3 dB at the cut-off
  }
}

TEST(FirDesign, BadSpecsThrow) {
  EXPECT_THROW(FirWin(120, 2.0, 64.0, Window::kHann, 0, true), std::invalid_argument);
  EXPECT_THROW(FirWin(121, 40.0, 64.0, Window::kHann), std::invalid_argument);
  EXPECT_THROW(Remez(121, {0, 8, 7, 32}, {1, 0}, {1, 1}, 64.0), std::invalid_argument);
  EXPECT_THROW(Firls(120, {0, 8, 10, 32}, {1, 1, 0, 0}, {1, 1}, 64.0), std::invalid_argument);
  Window w;
  EXPECT_FALSE(ParseWindow("triangle", &w));
}

}  // namespace
}  // namespace dgpos::signal
