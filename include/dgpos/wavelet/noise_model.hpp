#pragma once
/// @file
/// The wavelet-domain 1/f^gamma + white noise model (thesis 4.3–4.4, eq. 4.10) and its
/// maximum-likelihood EM estimator (Wornell & Oppenheim 1992; thesis Appendix A;
/// docs/wavelet.md section 4).
#include <string>
#include <vector>

#include "dgpos/wavelet/dwt.hpp"

namespace dgpos::wavelet {

/// var(r_n^m) = sigma2 * 2^(-gamma m) + sigma_w2 (eq. 4.10), m numbered 1 (coarsest) ..
/// `levels` (finest, octave [fs/4, fs/2]) of a `levels`-level decomposition. Units: those of
/// the series squared.
struct NoiseModel {
  double gamma = 0.0;
  double sigma2 = 0.0;
  double sigma_w2 = 0.0;
  int levels = 0;          ///< L of the decomposition the scale numbers m refer to
  int iterations = 0;      ///< EM iterations used
  bool converged = false;  ///< |delta gamma| < tol reached
  bool white_fitted = false;  ///< false: the pure 1/f^gamma model (sigma_w2 = 0) was chosen
  /// sigma_m^2 for the band `octave` (1 = finest, covering fs/4..fs/2): m = levels + 1 - octave.
  double VarianceAtOctave(int octave) const;
};

struct EmOptions {
  int max_iter = 500;  // accelerated EM cycles (3 EM steps each)
  double tol = 1e-7;      ///< on gamma between iterations
  /// false: sigma_w2 fixed at 0 (pure 1/f^gamma, Wornell & Oppenheim's noise-free case,
  /// solved exactly by one M step). The white floor makes gamma unidentifiable when the
  /// process itself is white (gamma ~ 0); see docs/noise-monte-carlo.md.
  bool fit_white = true;
  /// Log-likelihood gain (eq. 4.13) the white floor must bring to be kept, else the pure
  /// 1/f^gamma fit is returned (likelihood-ratio test; 1.92 = chi2_1(0.95) / 2; 0 = always).
  double white_lrt = 1.92;
  bool Validate(std::string* why) const;
};

/// EM estimate from per-band sample variances: `var[m-1]` = sigma_hat_m^2 (eq. 4.14) and
/// `count[m-1]` = N(m), for bands m = first_m .. first_m + var.size() - 1 of an
/// `levels`-level decomposition. Needs >= 3 bands with positive variance.
NoiseModel EstimateNoiseEm(const std::vector<double>& var, const std::vector<double>& count, int first_m, int levels,
                           const EmOptions& opt = {});

/// EM from a series: periodized DWT with `levels` levels; the bands [fs/2^(j+1), fs/2^j]
/// (octave j) with lower edge >= min_band_hz and upper edge <= max_band_hz (0 = fs/2) enter
/// the estimate.
NoiseModel EstimateNoise(const std::vector<double>& x, const FilterBank& w, int levels, double fs_hz,
                         double min_band_hz = 0.0, const EmOptions& opt = {}, double max_band_hz = 0.0);

/// Moving-window estimates (thesis Figs 4.9/4.10): windows of `window` samples every `step`.
struct WindowEstimate {
  size_t start = 0;  ///< first sample of the window
  NoiseModel model;
};
struct MovingOptions {
  int window = 4096;
  int step = 1024;
  int levels = 0;            ///< 0: log2(window) - 3 (coarsest band 8 coefficients)
  double min_band_hz = 0.0;  ///< bands used start at this frequency (after a high-pass)
  /// Leave out the finest octave [fs/4, fs/2], where a sampled 1/f^gamma spectrum
  /// (|2 sin(pi f T)|^-gamma) departs from the power law and biases gamma towards 0
  /// (docs/noise-monte-carlo.md: RMS 0.13 -> 0.05 at gamma = -1).
  bool skip_finest = true;
  EmOptions em;
  bool Validate(std::string* why) const;
};
std::vector<WindowEstimate> EstimateNoiseMoving(const std::vector<double>& x, const FilterBank& w, double fs_hz,
                                                const MovingOptions& opt);

}  // namespace dgpos::wavelet
