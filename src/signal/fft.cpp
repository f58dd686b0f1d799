#include "dgpos/signal/fft.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cstring>
#include <mutex>

namespace dgpos::signal {
namespace {
std::mutex& PlanMutex() {
  static std::mutex m;
  return m;
}
}  // namespace

std::vector<std::complex<double>> Rfft(const std::vector<double>& x) {
  const size_t n = x.size();
  std::vector<std::complex<double>> X(n / 2 + 1);
  if (n == 0) return X;
  std::vector<double> in(x);
  fftw_plan p;
  {
    std::lock_guard<std::mutex> lock(PlanMutex());
    p = fftw_plan_dft_r2c_1d(static_cast<int>(n), in.data(), reinterpret_cast<fftw_complex*>(X.data()),
                             FFTW_ESTIMATE);
  }
  fftw_execute(p);
  {
    std::lock_guard<std::mutex> lock(PlanMutex());
    fftw_destroy_plan(p);
  }
  return X;
}

std::vector<double> Irfft(const std::vector<std::complex<double>>& X_in, size_t n) {
  std::vector<double> out(n);
  if (n == 0) return out;
  std::vector<std::complex<double>> X(n / 2 + 1);
  std::copy_n(X_in.begin(), std::min(X.size(), X_in.size()), X.begin());
  fftw_plan p;
  {
    std::lock_guard<std::mutex> lock(PlanMutex());
    p = fftw_plan_dft_c2r_1d(static_cast<int>(n), reinterpret_cast<fftw_complex*>(X.data()), out.data(),
                             FFTW_ESTIMATE);
  }
  fftw_execute(p);  // destroys X (a copy)
  {
    std::lock_guard<std::mutex> lock(PlanMutex());
    fftw_destroy_plan(p);
  }
  const double s = 1.0 / static_cast<double>(n);
  for (double& v : out) v *= s;
  return out;
}

size_t NiceFftSize(size_t n) {
  if (n <= 1) return 1;
  for (size_t m = n;; ++m) {
    size_t r = m;
    for (size_t f : {2u, 3u, 5u})
      while (r % f == 0) r /= f;
    if (r == 1) return m;
  }
}

std::vector<double> Convolve(const std::vector<double>& x, const std::vector<double>& h) {
  if (x.empty() || h.empty()) return {};
  const size_t n = x.size() + h.size() - 1;
  const size_t m = std::min(x.size(), h.size());
  std::vector<double> y(n, 0.0);
  if (m <= 48) {  // direct: cheaper than two FFTs of the whole record for short filters
    const std::vector<double>& a = x.size() >= h.size() ? x : h;
    const std::vector<double>& b = x.size() >= h.size() ? h : x;
    for (size_t k = 0; k < b.size(); ++k) {
      const double bk = b[k];
      double* yk = y.data() + k;
      for (size_t i = 0; i < a.size(); ++i) yk[i] += bk * a[i];
    }
    return y;
  }
  const size_t N = NiceFftSize(n);
  std::vector<double> xa(N, 0.0), ha(N, 0.0);
  std::copy(x.begin(), x.end(), xa.begin());
  std::copy(h.begin(), h.end(), ha.begin());
  std::vector<std::complex<double>> X = Rfft(xa);
  const std::vector<std::complex<double>> H = Rfft(ha);
  for (size_t k = 0; k < X.size(); ++k) X[k] *= H[k];
  std::vector<double> full = Irfft(X, N);
  std::copy_n(full.begin(), n, y.begin());
  return y;
}

}  // namespace dgpos::signal
