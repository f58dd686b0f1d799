#pragma once
/// @file
/// Wavelet de-noising by coefficient thresholding (thesis 4.2–4.3, Donoho & Johnstone 1994,
/// 1995; docs/wavelet.md section 3).
#include <string>
#include <vector>

#include "dgpos/wavelet/dwt.hpp"
#include "dgpos/wavelet/noise_model.hpp"

namespace dgpos::wavelet {

enum class ThresholdRule { kSure, kHybrid, kUniversal };
bool ParseThresholdRule(const std::string& s, ThresholdRule* r);

/// SURE(t; x) = n - 2 #{|x_i| <= t} + sum min(|x_i|, t)^2 (thesis eq. 4.5).
double Sure(const std::vector<double>& x, double t);
/// The smallest minimiser of SURE over t in {0} u {|x_i| <= sqrt(2 ln n)} u {sqrt(2 ln n)}
/// (x normalised to unit noise variance). O(n log n).
double SureThreshold(const std::vector<double>& x);
/// sqrt(2 ln n).
double UniversalThreshold(size_t n);
/// Hybrid SureShrink (Donoho & Johnstone 1995): universal when the band is sparse,
/// (sum x^2 - n) / n <= (log2 n)^(3/2) / sqrt(n), SURE otherwise.
double HybridThreshold(const std::vector<double>& x);
double Threshold(const std::vector<double>& x, ThresholdRule rule);

/// Soft sgn(y)(|y| - t)_+ (eq. 4.4) or hard y 1{|y| > t}, in place.
void SoftThreshold(std::vector<double>* y, double t);
void HardThreshold(std::vector<double>* y, double t);

struct DenoiseOptions {
  int levels = 5;
  Boundary mode = Boundary::kPeriodization;
  ThresholdRule rule = ThresholdRule::kSure;
  bool hard = false;
  bool Validate(std::string* why) const;
};

/// Per-band result: sigma_m used and the threshold (in units of sigma_m).
struct BandReport {
  int m = 0;
  double sigma_m = 0.0, threshold = 0.0;
  size_t kept = 0, count = 0;
};
struct DenoiseResult {
  std::vector<double> y;
  std::vector<BandReport> bands;  ///< m = 1 .. L
};

/// Decompose, divide band m by sigma_m = sqrt(sigma2 2^(-gamma m) + sigma_w2) of `model`
/// (mapped to this decomposition by octave), threshold, multiply back, leave the
/// approximation untouched, reconstruct. A band with sigma_m = 0 is left as it is.
DenoiseResult Denoise(const std::vector<double>& x, const FilterBank& w, const NoiseModel& model,
                      const DenoiseOptions& opt);

}  // namespace dgpos::wavelet
