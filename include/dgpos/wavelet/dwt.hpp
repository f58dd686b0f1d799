#pragma once
/// @file
/// Orthonormal discrete wavelet transform, multi-level (docs/wavelet.md section 2), with
/// PyWavelets' 'periodization' and 'symmetric' boundary modes and any signal length.
/// Scales are numbered as in the thesis: m = 1 the coarsest detail band decomposed ... L the
/// finest (octave [fs/4, fs/2]); `detail[m - 1]` holds band m.
#include <string>
#include <vector>

#include "dgpos/wavelet/daubechies.hpp"

namespace dgpos::wavelet {

enum class Boundary { kPeriodization, kSymmetric };
/// "periodization" | "symmetric"; false when unknown.
bool ParseBoundary(const std::string& s, Boundary* b);

/// One analysis step (pywt.dwt): approximation and detail coefficients.
/// Periodization: ceil(n/2) each (odd n: last sample repeated); symmetric: floor((n+F-1)/2).
void Dwt(const std::vector<double>& x, const FilterBank& w, Boundary mode, std::vector<double>* a,
         std::vector<double>* d);
/// One synthesis step (pywt.idwt); output length 2 len(a) (periodization) or
/// 2 len(a) - F + 2 (symmetric).
std::vector<double> Idwt(const std::vector<double>& a, const std::vector<double>& d, const FilterBank& w,
                         Boundary mode);

/// A multi-level decomposition.
struct Decomposition {
  std::vector<double> approx;               ///< coarsest approximation
  std::vector<std::vector<double>> detail;  ///< detail[m-1], m = 1 coarsest .. L finest
  std::vector<size_t> lengths;              ///< signal length entering each level, finest first
  Boundary mode = Boundary::kPeriodization;
  int levels() const { return static_cast<int>(detail.size()); }
};

/// pywt.wavedec(x, w, mode, level=levels); levels >= 1 and each level's input >= 1 sample.
Decomposition Wavedec(const std::vector<double>& x, const FilterBank& w, Boundary mode, int levels);
/// Inverse (pywt.waverec), trimmed to the original length (pywt returns one extra sample
/// for odd lengths). Perfect reconstruction to ~1e-13 relative for untouched coefficients.
std::vector<double> Waverec(const Decomposition& c, const FilterBank& w);

/// Largest useful level (pywt.dwt_max_level): floor(log2(n / (F - 1))), 0 if n < F - 1.
int MaxLevel(size_t n, int taps);

}  // namespace dgpos::wavelet
