#include "dgpos/signal/spectrum.hpp"

#include <cmath>
#include <stdexcept>

#include "dgpos/signal/fft.hpp"

namespace dgpos::signal {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

Spectrum AmplitudeSpectrum(const std::vector<double>& x_in, double fs_hz) {
  Spectrum s;
  const size_t n = x_in.size();
  if (n < 2) return s;
  double mean = 0;
  for (double v : x_in) mean += v;
  mean /= static_cast<double>(n);
  std::vector<double> x(n);
  for (size_t i = 0; i < n; ++i) x[i] = x_in[i] - mean;
  const auto X = Rfft(x);
  s.f_hz.resize(X.size());
  s.value.resize(X.size());
  for (size_t k = 0; k < X.size(); ++k) {
    s.f_hz[k] = fs_hz * static_cast<double>(k) / static_cast<double>(n);
    const bool edge = k == 0 || (n % 2 == 0 && k == n / 2);
    s.value[k] = std::abs(X[k]) * (edge ? 1.0 : 2.0) / static_cast<double>(n);
  }
  return s;
}

Spectrum WelchPsd(const std::vector<double>& x, double fs_hz, int nperseg, int noverlap) {
  if (x.empty()) throw std::invalid_argument("welch: empty record");
  if (nperseg < 2) throw std::invalid_argument("welch: nperseg must be >= 2");
  size_t L = std::min(static_cast<size_t>(nperseg), x.size());
  const size_t ov = noverlap < 0 ? L / 2 : static_cast<size_t>(noverlap);
  if (ov >= L) throw std::invalid_argument("welch: noverlap must be < nperseg");
  std::vector<double> w(L);
  double s2 = 0;
  for (size_t i = 0; i < L; ++i) {
    w[i] = 0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(L));  // periodic Hann
    s2 += w[i] * w[i];
  }
  const double scale = 1.0 / (fs_hz * s2);
  const size_t step = L - ov;
  const size_t nseg = (x.size() - ov) / step;
  Spectrum s;
  const size_t nb = L / 2 + 1;
  s.f_hz.resize(nb);
  s.value.assign(nb, 0.0);
  for (size_t k = 0; k < nb; ++k) s.f_hz[k] = fs_hz * static_cast<double>(k) / static_cast<double>(L);
  std::vector<double> seg(L);
  for (size_t j = 0; j < nseg; ++j) {
    double mean = 0;
    for (size_t i = 0; i < L; ++i) mean += x[j * step + i];
    mean /= static_cast<double>(L);
    for (size_t i = 0; i < L; ++i) seg[i] = (x[j * step + i] - mean) * w[i];
    const auto X = Rfft(seg);
    for (size_t k = 0; k < nb; ++k) {
      const bool edge = k == 0 || (L % 2 == 0 && k == L / 2);
      s.value[k] += std::norm(X[k]) * scale * (edge ? 1.0 : 2.0);
    }
  }
  for (double& v : s.value) v /= static_cast<double>(nseg);
  return s;
}

}  // namespace dgpos::signal
