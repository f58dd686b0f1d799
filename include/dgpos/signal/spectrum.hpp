#pragma once
/// @file
/// Spectra of sampled series (docs/signal.md section 6).
#include <vector>

namespace dgpos::signal {

/// A one-sided spectrum: frequencies [Hz] and values (unit per estimator).
struct Spectrum {
  std::vector<double> f_hz, value;
};

/// One-sided amplitude spectrum of the whole record, mean removed: |X_k| * 2 / n (DC and
/// Nyquist * 1 / n), so a sinusoid of amplitude A on a bin shows A. Unit: that of x.
Spectrum AmplitudeSpectrum(const std::vector<double>& x, double fs_hz);

/// Welch PSD as scipy.signal.welch(x, fs, window='hann', nperseg, noverlap, detrend='constant',
/// scaling='density'): periodic Hann, segments of `nperseg` (shortened to the record when
/// longer), `noverlap` < 0 means nperseg / 2, mean of the segment periodograms.
/// Unit: x^2 / Hz. Agrees with scipy to 1e-12 relative.
Spectrum WelchPsd(const std::vector<double>& x, double fs_hz, int nperseg = 256, int noverlap = -1);

}  // namespace dgpos::signal
