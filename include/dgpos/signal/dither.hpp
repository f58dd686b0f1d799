#pragma once
/// @file
/// Removal of ring-laser-gyro dither spikes (thesis 3.1, docs/signal.md section 7):
/// frequency-domain spike clipping on slices, and the adaptive notch the thesis recommends.
#include <string>
#include <vector>

namespace dgpos::signal {

struct DitherOptions {
  int slice = 8192;           ///< FFT slice length [samples] (thesis: 8192)
  double k_sigma = 3.0;       ///< spike threshold m + k_sigma * sigma
  double exclude_top = 0.10;  ///< fraction of largest amplitudes left out of m and sigma
  double min_hz = 0.0;        ///< bins below this frequency are never touched [Hz]
  int dilate_bins = 2;        ///< spike windows widened by this many bins on each side
  bool Validate(std::string* why) const;
};

/// Spike windows from static data: the bins (of a slice of opt.slice samples, or of the
/// record when shorter) whose slice-averaged amplitude exceeds m + k sigma. Returns one flag
/// per rfft bin (slice / 2 + 1).
std::vector<char> FindSpikeBins(const std::vector<double>& static_x, double fs_hz, const DitherOptions& opt);

/// Clip the spikes: each slice is transformed, the amplitudes inside the spike windows that
/// exceed m + k sigma (m, sigma of the slice's amplitudes without the top 10 %) are set to m
/// with the phase kept, and transformed back. The last, partial slice reuses the final
/// `slice` samples (only the uncovered part is written). `mask` from FindSpikeBins (empty:
/// every bin above min_hz may be clipped).
std::vector<double> RemoveDitherSpikes(const std::vector<double>& x, double fs_hz, const std::vector<char>& mask,
                                       const DitherOptions& opt);

/// Adaptive second-order notch (zeros on the unit circle, Nehorai 1985), normalised to unit
/// gain at DC and Nyquist: H(z) = g (1 + a z^-1 + z^-2) / (1 + g a z^-1 + rho^2 z^-2),
/// g = (1 + rho^2) / 2, a = -2 cos(2 pi f0 / fs); f0 tracked by a normalised gradient step on
/// the output power.
struct NotchOptions {
  double f0_hz = 0.0;   ///< initial notch frequency [Hz] (e.g. the strongest spike bin)
  double rho = 0.98;    ///< pole radius (notch bandwidth ~ (1 - rho) fs / pi)
  double mu = 0.002;    ///< adaptation gain (0 = fixed notch)
  bool Validate(std::string* why, double fs_hz) const;
};
struct NotchResult {
  std::vector<double> y;        ///< filtered series (causal)
  std::vector<double> f0_hz;    ///< notch frequency after each sample [Hz]
};
NotchResult AdaptiveNotch(const std::vector<double>& x, double fs_hz, const NotchOptions& opt);

}  // namespace dgpos::signal
