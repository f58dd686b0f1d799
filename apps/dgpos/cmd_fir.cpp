// dgpos fir: design a low-/high-pass FIR (docs/signal.md sections 1-3).
#include <spdlog/spdlog.h>

#include <cmath>
#include <stdexcept>

#include "command.hpp"
#include "dgpos/io/series_io.hpp"
#include "dgpos/signal/fir_design.hpp"

namespace {
struct Opts {
  std::string method, out;
  int taps = 121;
  double rate = 0, cutoff = 0, transition = 2.0, beta = 5.0;
  std::vector<double> weights{1.0, 1.0};
  bool highpass = false;
};
}  // namespace

DGPOS_COMMAND("fir", "Design an FIR low-/high-pass (window, Kaiser, Remez, least squares); one tap per line",
              [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("--method", o->method,
                 "rectangular|bartlett|hann|hamming|blackman|kaiser|remez|ls (thesis eq. 3.8-3.9)|firls")
      ->required();
  sub.add_option("--taps", o->taps, "Number of coefficients L + 1 (odd for high-pass)")->required();
  sub.add_option("--rate", o->rate, "Sampling rate FS [Hz]")->required();
  sub.add_option("--cutoff", o->cutoff, "Cut-off / pass-band edge FC [Hz]")->required();
  sub.add_option("--transition", o->transition, "remez/ls/firls: stop band starts at FC + DF [Hz] (default 2)");
  sub.add_option("--beta", o->beta, "Kaiser shape beta (default 5)");
  sub.add_option("--weights", o->weights, "Pass- and stop-band weights WP,WS (remez/ls/firls; default 1,1)")
      ->delimiter(',')
      ->expected(2);
  sub.add_flag("--highpass", o->highpass, "High-pass by interchanging pass and stop bands");
  sub.add_option("--out", o->out, "Output TAPS.csv, one coefficient per line")->required();
  return dgpos::cli::Runner([o]() {
    using namespace dgpos::signal;
    const double fs = o->rate, fc = o->cutoff, df = o->transition;
    if (!(fs > 0)) return dgpos::cli::UsageError("fir", "--rate must be > 0");
    if (!(fc > 0 && fc < fs / 2)) return dgpos::cli::UsageError("fir", "--cutoff must lie in (0, rate/2)");
    if (o->taps < 3) return dgpos::cli::UsageError("fir", "--taps must be >= 3");
    if (o->highpass && o->taps % 2 == 0) return dgpos::cli::UsageError("fir", "--highpass needs an odd --taps");
    if (o->weights.size() != 2 || !(o->weights[0] > 0 && o->weights[1] > 0))
      return dgpos::cli::UsageError("fir", "--weights must be two positive numbers WP,WS");
    const bool banded = o->method == "remez" || o->method == "ls" || o->method == "firls";
    if (banded && !(df > 0 && fc + df < fs / 2))
      return dgpos::cli::UsageError("fir", "--transition must be > 0 with cutoff + transition < rate/2");
    std::vector<double> h;
    try {
      Window w;
      if (ParseWindow(o->method, &w)) {
        h = FirWin(o->taps, fc, fs, w, o->beta, o->highpass);
      } else if (o->method == "remez") {
        const double wp = o->weights[0], ws = o->weights[1];
        h = o->highpass ? Remez(o->taps, {0, fc, fc + df, fs / 2}, {0, 1}, {ws, wp}, fs)
                        : Remez(o->taps, {0, fc, fc + df, fs / 2}, {1, 0}, {wp, ws}, fs);
      } else if (o->method == "ls") {
        if (o->taps % 2 == 0) return dgpos::cli::UsageError("fir", "ls needs an odd --taps");
        h = LsThesis(o->taps, fc, fc + df, fs, o->weights[0], o->weights[1]);
        if (o->highpass) h = SpectralInvert(h);
      } else if (o->method == "firls") {
        if (o->taps % 2 == 0) return dgpos::cli::UsageError("fir", "firls needs an odd --taps");
        h = o->highpass ? Firls(o->taps, {0, fc, fc + df, fs / 2}, {0, 0, 1, 1}, {o->weights[1], o->weights[0]}, fs)
                        : Firls(o->taps, {0, fc, fc + df, fs / 2}, {1, 1, 0, 0}, {o->weights[0], o->weights[1]}, fs);
      } else {
        return dgpos::cli::UsageError("fir", "unknown --method '" + o->method + "'");
      }
    } catch (const std::invalid_argument& e) {
      return dgpos::cli::UsageError("fir", e.what());
    }
    auto r = dgpos::io::WriteSeries(o->out, h);
    if (!r) throw dgpos::DataError(r.error());
    spdlog::info("{} taps, gain {:.6f} at DC, {:.3e} at {} Hz", h.size(), FirGain(h, 0.0, fs), FirGain(h, fs / 2, fs),
                 fs / 2);
    return 0;
  });
});
