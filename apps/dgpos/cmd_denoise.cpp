// dgpos denoise: wavelet thresholding with per-band noise normalisation (thesis 4.2-4.3;
// docs/wavelet.md section 3).
#include <spdlog/spdlog.h>

#include <cmath>
#include <stdexcept>

#include "command.hpp"
#include "dgpos/io/series_io.hpp"
#include "dgpos/wavelet/denoise.hpp"

namespace {
struct Opts {
  std::string in, out, wavelet = "db10", threshold = "sure", boundary = "symmetric";
  double rate = 0, min_band_hz = 0;
  int levels = 0;
  std::vector<double> noise;
  bool hard = false, all_bands = false;
};
}  // namespace

DGPOS_COMMAND("denoise", "Wavelet de-noising (SURE / hybrid / universal) with the 1/f^gamma + white noise model",
              [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("--in", o->in, "Series file, one value per line")->required();
  sub.add_option("--rate", o->rate, "Sampling rate FS [Hz]")->required();
  sub.add_option("--wavelet", o->wavelet, "dbN (PyWavelets naming) or orderT (T taps, thesis naming); default db10");
  sub.add_option("--levels", o->levels, "Decomposition levels L (m = 1 coarsest .. L finest)")->required();
  sub.add_option("--threshold", o->threshold, "sure|hybrid|universal (default sure)");
  sub.add_flag("--hard", o->hard, "Hard instead of soft thresholding");
  sub.add_option("--boundary", o->boundary, "symmetric|periodization (default symmetric)");
  sub.add_option("--noise", o->noise,
                 "GAMMA,SIGMA2,SIGMAW2 of eq. 4.10 with m numbered in this L-level decomposition "
                 "(default: estimated from the data by EM)")
      ->delimiter(',')
      ->expected(3);
  sub.add_option("--min-band-hz", o->min_band_hz, "Estimation only: use bands above this frequency [Hz]");
  sub.add_flag("--all-bands", o->all_bands, "Estimation only: include the finest octave");
  sub.add_option("--out", o->out, "Output series, one value per line")->required();
  return dgpos::cli::Runner([o]() {
    using namespace dgpos;
    if (!(o->rate > 0)) return cli::UsageError("denoise", "--rate must be > 0");
    const int N = wavelet::ParseDaubechies(o->wavelet);
    if (N == 0) return cli::UsageError("denoise", "--wavelet must be db1..db20 or order2..order40");
    wavelet::DenoiseOptions d;
    d.levels = o->levels;
    d.hard = o->hard;
    if (!wavelet::ParseThresholdRule(o->threshold, &d.rule))
      return cli::UsageError("denoise", "--threshold must be sure|hybrid|universal");
    if (!wavelet::ParseBoundary(o->boundary, &d.mode))
      return cli::UsageError("denoise", "--boundary must be symmetric|periodization");
    std::string why;
    if (!d.Validate(&why)) return cli::UsageError("denoise", why);
    auto x = io::ReadSeries(o->in);
    if (!x) throw DataError(x.error());
    const wavelet::FilterBank w = wavelet::Daubechies(N);
    if (wavelet::MaxLevel(x.value().size(), w.taps()) < 1 ||
        (x.value().size() >> o->levels) == 0)
      throw DataError(o->in, 0, "value", "series too short for " + std::to_string(o->levels) + " levels");
    wavelet::NoiseModel model;
    if (!o->noise.empty()) {
      if (o->noise.size() != 3 || !(o->noise[1] >= 0 && o->noise[2] >= 0))
        return cli::UsageError("denoise", "--noise needs GAMMA,SIGMA2,SIGMAW2 with non-negative variances");
      model.gamma = o->noise[0];
      model.sigma2 = o->noise[1];
      model.sigma_w2 = o->noise[2];
      model.levels = o->levels;
    } else {
      const size_t n = x.value().size();
      const int lev = std::max(3, std::min(wavelet::MaxLevel(n, w.taps()), static_cast<int>(std::log2(n)) - 4));
      try {
        model = wavelet::EstimateNoise(x.value(), w, lev, o->rate, o->min_band_hz, {}, o->all_bands ? 0.0 : o->rate / 4);
      } catch (const std::invalid_argument& e) {
        return cli::UsageError("denoise", std::string("noise model: ") + e.what());
      }
      spdlog::info("noise model (EM, {} levels): gamma {:.4f} sigma2 {:.6g} sigma_w2 {:.6g}{}", model.levels,
                   model.gamma, model.sigma2, model.sigma_w2, model.white_fitted ? "" : " (pure 1/f^gamma)");
    }
    wavelet::DenoiseResult r;
    try {
      r = wavelet::Denoise(x.value(), w, model, d);
    } catch (const std::invalid_argument& e) {
      return cli::UsageError("denoise", e.what());
    }
    for (const auto& b : r.bands)
      spdlog::debug("band m={} sigma_m={:.6g} threshold={:.4f} kept {}/{}", b.m, b.sigma_m, b.threshold, b.kept,
                    b.count);
    auto wr = io::WriteSeries(o->out, r.y);
    if (!wr) throw DataError(wr.error());
    return 0;
  });
});
