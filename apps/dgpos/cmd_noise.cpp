// dgpos noise: moving-window EM estimate of the 1/f^gamma + white noise model (thesis 4.4,
// Figs 4.9/4.10; docs/wavelet.md section 4).
#include <spdlog/spdlog.h>

#include <cmath>
#include <stdexcept>

#include "command.hpp"
#include "dgpos/io/series_io.hpp"
#include "dgpos/signal/filter.hpp"
#include "dgpos/wavelet/noise_model.hpp"

namespace {
struct Opts {
  std::string in, out, wavelet = "db6";
  double rate = 0, highpass_hz = 0;
  int window = 4096, step = 1024, levels = 0, hp_taps = 121;
  bool all_bands = false;
};
}  // namespace

DGPOS_COMMAND("noise", "Estimate (gamma, sigma2, sigma_w2) per moving window by the wavelet EM (Wornell & Oppenheim)",
              [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("--in", o->in, "Series file, one value per line")->required();
  sub.add_option("--rate", o->rate, "Sampling rate FS [Hz]")->required();
  sub.add_option("--window", o->window, "Window length [samples] (default 4096)");
  sub.add_option("--step", o->step, "Window step [samples] (default 1024)");
  sub.add_option("--wavelet", o->wavelet, "Daubechies wavelet dbN or orderT (default db6)");
  sub.add_option("--levels", o->levels, "DWT levels (default log2(window) - 4); m = 1 coarsest .. levels finest");
  sub.add_option("--highpass-hz", o->highpass_hz,
                 "High-pass the series first (Hamming FIR, zero phase) and use only bands above F [Hz]");
  sub.add_option("--highpass-taps", o->hp_taps, "Taps of that high-pass (odd, default 121)");
  sub.add_flag("--all-bands", o->all_bands, "Also use the finest octave [fs/4, fs/2] (biased for sampled 1/f noise)");
  sub.add_option("--out", o->out, "Output PARAMS.csv: t_s (window centre, s from the first value),gamma,sigma2,sigma_w2")
      ->required();
  return dgpos::cli::Runner([o]() {
    using namespace dgpos;
    if (!(o->rate > 0)) return cli::UsageError("noise", "--rate must be > 0");
    const int N = wavelet::ParseDaubechies(o->wavelet);
    if (N == 0) return cli::UsageError("noise", "--wavelet must be db1..db20 or order2..order40");
    wavelet::MovingOptions mo;
    mo.window = o->window;
    mo.step = o->step;
    mo.levels = o->levels;
    mo.min_band_hz = o->highpass_hz;
    mo.skip_finest = !o->all_bands;
    std::string why;
    if (!mo.Validate(&why)) return cli::UsageError("noise", why);
    if (o->highpass_hz > 0 && (o->hp_taps < 3 || o->hp_taps % 2 == 0 || !(o->highpass_hz < o->rate / 2)))
      return cli::UsageError("noise", "--highpass-taps must be odd >= 3 and --highpass-hz below rate/2");
    auto x = io::ReadSeries(o->in);
    if (!x) throw DataError(x.error());
    std::vector<double> v = x.value();
    if (v.size() < static_cast<size_t>(o->window))
      throw DataError(o->in, 0, "value",
                      "series has " + std::to_string(v.size()) + " values, fewer than --window " + std::to_string(o->window));
    if (o->highpass_hz > 0) {
      const auto h = signal::FirWin(o->hp_taps, o->highpass_hz, o->rate, signal::Window::kHamming, 0.0, true);
      if (v.size() <= 3 * h.size()) throw DataError(o->in, 0, "value", "series too short for the high-pass");
      v = signal::FiltFilt(signal::Iir{h, {1.0}}, v);
    }
    std::vector<io::NoiseParamRow> rows;
    try {
      for (const auto& e : wavelet::EstimateNoiseMoving(v, wavelet::Daubechies(N), o->rate, mo))
        rows.push_back({(e.start + 0.5 * o->window) / o->rate, e.model.gamma, e.model.sigma2, e.model.sigma_w2});
    } catch (const std::invalid_argument& e) {
      return cli::UsageError("noise", e.what());
    }
    auto r = io::WriteNoiseParamsCsv(o->out, rows);
    if (!r) throw DataError(r.error());
    spdlog::info("{} windows", rows.size());
    return 0;
  });
});
