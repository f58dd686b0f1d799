#include "dgpos/signal/dither.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "dgpos/signal/fft.hpp"

namespace dgpos::signal {
namespace {
constexpr double kPi = 3.14159265358979323846;

// Mean and standard deviation of the amplitudes (bins >= 1) without the top `top` fraction.
void TrimmedStats(const std::vector<double>& amp, double top, double* m, double* s) {
  std::vector<double> a(amp.begin() + 1, amp.end());
  std::sort(a.begin(), a.end());
  const size_t keep = std::max<size_t>(1, static_cast<size_t>(std::floor(a.size() * (1.0 - top))));
  double sum = 0, sum2 = 0;
  for (size_t i = 0; i < keep; ++i) sum += a[i];
  *m = sum / keep;
  for (size_t i = 0; i < keep; ++i) sum2 += (a[i] - *m) * (a[i] - *m);
  *s = keep > 1 ? std::sqrt(sum2 / (keep - 1)) : 0.0;
}
}  // namespace

bool DitherOptions::Validate(std::string* why) const {
  if (slice < 16) return *why = "dither.slice must be >= 16", false;
  if (!(k_sigma > 0)) return *why = "dither.k_sigma must be > 0", false;
  if (!(exclude_top >= 0 && exclude_top < 1)) return *why = "dither.exclude_top must lie in [0, 1)", false;
  if (!(min_hz >= 0)) return *why = "dither.min_hz must be >= 0", false;
  if (dilate_bins < 0) return *why = "dither.dilate_bins must be >= 0", false;
  return true;
}

std::vector<char> FindSpikeBins(const std::vector<double>& x, double fs_hz, const DitherOptions& opt) {
  const size_t L = std::min(static_cast<size_t>(opt.slice), x.size());
  const size_t nb = L / 2 + 1;
  std::vector<double> avg(nb, 0.0);
  const size_t nslices = std::max<size_t>(1, x.size() / L);
  for (size_t s = 0; s < nslices; ++s) {
    std::vector<double> seg(x.begin() + s * L, x.begin() + (s + 1) * L);
    const auto X = Rfft(seg);
    for (size_t k = 0; k < nb; ++k) avg[k] += std::abs(X[k]) / nslices;
  }
  double m, sd;
  TrimmedStats(avg, opt.exclude_top, &m, &sd);
  std::vector<char> mask(nb, 0);
  for (size_t k = 1; k < nb; ++k) {
    if (fs_hz * k / L < opt.min_hz || avg[k] <= m + opt.k_sigma * sd) continue;
    const size_t lo = k >= static_cast<size_t>(opt.dilate_bins) ? k - opt.dilate_bins : 0;
    for (size_t j = std::max<size_t>(lo, 1); j <= std::min(nb - 1, k + opt.dilate_bins); ++j)
      if (fs_hz * j / L >= opt.min_hz) mask[j] = 1;
  }
  return mask;
}

std::vector<double> RemoveDitherSpikes(const std::vector<double>& x, double fs_hz, const std::vector<char>& mask_in,
                                       const DitherOptions& opt) {
  std::vector<double> y(x);
  if (x.size() < 16) return y;
  const size_t L = std::min(static_cast<size_t>(opt.slice), x.size());
  const size_t nb = L / 2 + 1;
  std::vector<char> mask = mask_in;
  if (mask.size() != nb) {  // no (or differently sized) static mask: every bin above min_hz
    mask.assign(nb, 0);
    for (size_t k = 1; k < nb; ++k) mask[k] = fs_hz * k / L >= opt.min_hz;
  }
  size_t done = 0;
  while (done < x.size()) {
    const size_t start = std::min(done, x.size() - L);
    std::vector<double> seg(x.begin() + start, x.begin() + start + L);
    auto X = Rfft(seg);
    std::vector<double> amp(nb);
    for (size_t k = 0; k < nb; ++k) amp[k] = std::abs(X[k]);
    double m, sd;
    TrimmedStats(amp, opt.exclude_top, &m, &sd);
    const double lim = m + opt.k_sigma * sd;
    for (size_t k = 1; k < nb; ++k)
      if (mask[k] && amp[k] > lim) X[k] *= m / amp[k];  // amplitude -> m, phase kept
    const std::vector<double> back = Irfft(X, L);
    for (size_t i = done; i < start + L; ++i) y[i] = back[i - start];
    done = start + L;
  }
  return y;
}

bool NotchOptions::Validate(std::string* why, double fs_hz) const {
  if (!(f0_hz > 0 && f0_hz < fs_hz / 2)) return *why = "notch.f0_hz must lie in (0, fs/2)", false;
  if (!(rho > 0 && rho < 1)) return *why = "notch.rho must lie in (0, 1)", false;
  if (!(mu >= 0 && mu < 1)) return *why = "notch.mu must lie in [0, 1)", false;
  return true;
}

NotchResult AdaptiveNotch(const std::vector<double>& x, double fs_hz, const NotchOptions& opt) {
  NotchResult r;
  r.y.resize(x.size());
  r.f0_hz.resize(x.size());
  double a = -2.0 * std::cos(2.0 * kPi * opt.f0_hz / fs_hz);
  const double rho2 = opt.rho * opt.rho, g = 0.5 * (1.0 + rho2);
  double x1 = 0, x2 = 0, e1 = 0, e2 = 0, s1 = 0, s2 = 0, power = 1e-30;
  for (size_t n = 0; n < x.size(); ++n) {
    const double e = g * (x[n] + a * x1 + x2) - g * a * e1 - rho2 * e2;
    // de/da, neglecting the dependence of past a (recursive-prediction-error form).
    const double s = g * x1 - g * e1 - g * a * s1 - rho2 * s2;
    power = 0.99 * power + 0.01 * s * s;
    a -= opt.mu * e * s / (power + 1e-300);
    a = std::clamp(a, -1.999999, 1.999999);
    x2 = x1;
    x1 = x[n];
    e2 = e1;
    e1 = e;
    s2 = s1;
    s1 = s;
    r.y[n] = e;
    r.f0_hz[n] = std::acos(-a / 2.0) * fs_hz / (2.0 * kPi);
  }
  return r;
}

}  // namespace dgpos::signal
