// Benchmarks of the signal / wavelet modules (timing never gates CI), and the Monte Carlo study
// of the noise-parameter estimator (docs/noise-monte-carlo.md):
//   build/bench/dgpos_signal_bench                      # Google Benchmark
//   build/bench/dgpos_signal_bench --montecarlo > mc.md  # the study (about a minute)
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "dgpos/signal/fft.hpp"
#include "dgpos/signal/filter.hpp"
#include "dgpos/signal/fir_design.hpp"
#include "dgpos/signal/kasdin.hpp"
#include "dgpos/wavelet/denoise.hpp"
#include "dgpos/wavelet/noise_model.hpp"

namespace {
using namespace dgpos;

std::vector<double> Noise(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd;
  std::vector<double> x(n);
  for (double& v : x) v = nd(rng);
  return x;
}

constexpr size_t k50Min64Hz = 50 * 60 * 64;  // 192000 samples

// Issue 5 target: zero-phase order-120 FIR over 6 channels of a 50-min 64 Hz record <= 50 ms.
void BM_ZeroPhaseFir120_6ch_50min(benchmark::State& st) {
  const auto h = signal::FirWin(121, 8.0, 64.0, signal::Window::kHamming);
  std::vector<std::vector<double>> ch;
  for (int c = 0; c < 6; ++c) ch.push_back(Noise(k50Min64Hz, c));
  for (auto _ : st)
    for (const auto& x : ch) benchmark::DoNotOptimize(signal::FiltFilt(signal::Iir{h, {1.0}}, x));
}
BENCHMARK(BM_ZeroPhaseFir120_6ch_50min)->Unit(benchmark::kMillisecond);

// Baseline: the same forward-backward filtering by direct time-domain convolution (lfilter).
void BM_Baseline_ZeroPhaseFir120_6ch_50min_Direct(benchmark::State& st) {
  const auto h = signal::FirWin(121, 8.0, 64.0, signal::Window::kHamming);
  std::vector<std::vector<double>> ch;
  for (int c = 0; c < 6; ++c) ch.push_back(Noise(k50Min64Hz, c));
  const signal::Iir f{h, {1.0}};
  for (auto _ : st) {
    for (const auto& x : ch) {
      auto y = signal::LFilter(f, x);
      std::reverse(y.begin(), y.end());
      y = signal::LFilter(f, y);
      benchmark::DoNotOptimize(y);
    }
  }
}
BENCHMARK(BM_Baseline_ZeroPhaseFir120_6ch_50min_Direct)->Unit(benchmark::kMillisecond);

// Issue 5 target: DWT + de-noise of 2^20 samples <= 100 ms (db10, 5 levels, SURE, symmetric).
void BM_DwtDenoise_2e20(benchmark::State& st) {
  const auto x = Noise(1 << 20, 7);
  const auto w = wavelet::Daubechies(10);
  wavelet::NoiseModel m;
  m.levels = 5;
  m.sigma_w2 = 1.0;
  wavelet::DenoiseOptions o;
  o.levels = 5;
  o.mode = wavelet::Boundary::kSymmetric;
  for (auto _ : st) benchmark::DoNotOptimize(wavelet::Denoise(x, w, m, o));
}
BENCHMARK(BM_DwtDenoise_2e20)->Unit(benchmark::kMillisecond);

// Baseline: one forward + inverse real FFT of the same 2^20 samples.
void BM_Baseline_FftRoundTrip_2e20(benchmark::State& st) {
  const auto x = Noise(1 << 20, 7);
  for (auto _ : st) benchmark::DoNotOptimize(signal::Irfft(signal::Rfft(x), x.size()));
}
BENCHMARK(BM_Baseline_FftRoundTrip_2e20)->Unit(benchmark::kMillisecond);

// Issue 5 target: EM per 4096-sample window <= 1 ms (DWT db6, 8 levels, EM, white floor).
void BM_EmWindow4096(benchmark::State& st) {
  const auto x = signal::KasdinNoise(4096, -1.0, 1.0, 3);
  auto xw = x;
  const auto wn = Noise(4096, 4);
  for (size_t i = 0; i < xw.size(); ++i) xw[i] += 0.5 * wn[i];
  const auto w = wavelet::Daubechies(6);
  for (auto _ : st) benchmark::DoNotOptimize(wavelet::EstimateNoise(xw, w, 8, 64.0));
}
BENCHMARK(BM_EmWindow4096)->Unit(benchmark::kMicrosecond);

// Baseline: the DWT alone of the same window.
void BM_Baseline_Dwt4096(benchmark::State& st) {
  const auto x = Noise(4096, 3);
  const auto w = wavelet::Daubechies(6);
  for (auto _ : st) benchmark::DoNotOptimize(wavelet::Wavedec(x, w, wavelet::Boundary::kPeriodization, 8));
}
BENCHMARK(BM_Baseline_Dwt4096)->Unit(benchmark::kMicrosecond);

// ---- Monte Carlo (thesis 4.4.2, Figs 4.6-4.8) ------------------------------------------
struct McStat {
  double mean = 0, rms = 0;
  int n = 0;
};

McStat RunMc(double gamma, int window, int db, bool skip_finest, int runs = 20, size_t len = 1 << 15) {
  const auto w = wavelet::Daubechies(db);
  McStat s;
  double sum = 0, se = 0;
  for (int run = 0; run < runs; ++run) {
    const auto x = signal::KasdinNoise(len, gamma, 1.0, 1000003ull * run + static_cast<uint64_t>((gamma + 3) * 1000));
    const int levels = static_cast<int>(std::log2(window)) - 4;
    for (size_t b = 0; b + window <= len; b += window) {
      std::vector<double> seg(x.begin() + b, x.begin() + b + window);
      const auto m = wavelet::EstimateNoise(seg, w, levels, 1.0, 0.0, {}, skip_finest ? 0.25 : 0.0);
      sum += m.gamma;
      se += (m.gamma - gamma) * (m.gamma - gamma);
      ++s.n;
    }
  }
  s.mean = sum / s.n;
  s.rms = std::sqrt(se / s.n);
  return s;
}

int MonteCarlo() {
  const std::vector<double> gammas{-2, -1.5, -1, -0.5, 0, 0.5, 1, 1.5, 2};
  const std::vector<int> windows{512, 1024, 2048, 4096, 8192, 16384, 32768};
  std::printf("<!-- generated by build/bench/dgpos_signal_bench --montecarlo -->\n");
  for (int pass = 0; pass < 2; ++pass) {
    const bool skip = pass == 0;
    std::printf("\n### db6, %s: RMS of (gamma_hat - gamma) [mean gamma_hat in brackets]\n\n",
                skip ? "finest octave left out (dgpos default)" : "all bands (as the thesis)");
    std::printf("| gamma |");
    for (int w : windows) std::printf(" %d |", w);
    std::printf("\n|---|");
    for (size_t i = 0; i < windows.size(); ++i) std::printf("---|");
    std::printf("\n");
    for (double g : gammas) {
      std::printf("| %+.1f |", g);
      for (int w : windows) {
        const McStat s = RunMc(g, w, 6, skip);
        std::printf(" %.3f [%+.2f] |", s.rms, s.mean);
      }
      std::printf("\n");
      std::fflush(stdout);
    }
  }
  std::printf("\n### Window 4096: RMS of (gamma_hat - gamma) by wavelet\n\n");
  std::printf("| gamma | db2 | db6 | db10 | db2 all bands | db6 all bands | db10 all bands |\n|---|---|---|---|---|---|---|\n");
  for (double g : gammas) {
    std::printf("| %+.1f |", g);
    for (bool skip : {true, false})
      for (int db : {2, 6, 10}) std::printf(" %.3f |", RunMc(g, 4096, db, skip).rms);
    std::printf("\n");
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--montecarlo") == 0) return MonteCarlo();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
