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
  if (m <= 48) {  // direct: cheaper than FFTs for short filters
    const std::vector<double>& a = x.size() >= h.size() ? x : h;
    const std::vector<double>& b = x.size() >= h.size() ? h : x;
    for (size_t k = 0; k < b.size(); ++k) {
      const double bk = b[k];
      double* yk = y.data() + k;
      for (size_t i = 0; i < a.size(); ++i) yk[i] += bk * a[i];
    }
    return y;
  }
  // Overlap-add with blocks of N = power of two >= 8 M (cache-resident FFTs, plans made once).
  const std::vector<double>& a = x.size() >= h.size() ? x : h;
  const std::vector<double>& b = x.size() >= h.size() ? h : x;
  const size_t M = b.size();
  size_t N = 1024;
  while (N < 8 * M) N *= 2;
  if (N >= 2 * n) N = NiceFftSize(n);  // short record: one transform
  const size_t chunk = N - M + 1;
  const size_t nb = N / 2 + 1;
  double* buf = fftw_alloc_real(N);
  fftw_complex* spec = fftw_alloc_complex(nb);
  fftw_complex* H = fftw_alloc_complex(nb);
  fftw_plan fwd, inv;
  {
    std::lock_guard<std::mutex> lock(PlanMutex());
    fwd = fftw_plan_dft_r2c_1d(static_cast<int>(N), buf, spec, FFTW_ESTIMATE);
    inv = fftw_plan_dft_c2r_1d(static_cast<int>(N), spec, buf, FFTW_ESTIMATE);
  }
  std::fill_n(buf, N, 0.0);
  std::copy(b.begin(), b.end(), buf);
  fftw_execute(fwd);
  std::copy_n(&spec[0][0], 2 * nb, &H[0][0]);
  const double scale = 1.0 / static_cast<double>(N);
  for (size_t s = 0; s < a.size(); s += chunk) {
    const size_t len = std::min(chunk, a.size() - s);
    std::fill_n(buf, N, 0.0);
    std::copy_n(a.begin() + s, len, buf);
    fftw_execute(fwd);
    for (size_t k = 0; k < nb; ++k) {
      const double re = spec[k][0] * H[k][0] - spec[k][1] * H[k][1];
      const double im = spec[k][0] * H[k][1] + spec[k][1] * H[k][0];
      spec[k][0] = re * scale;
      spec[k][1] = im * scale;
    }
    fftw_execute(inv);
    const size_t out = std::min(N, n - s);
    double* ys = y.data() + s;
    for (size_t i = 0; i < out; ++i) ys[i] += buf[i];
  }
  {
    std::lock_guard<std::mutex> lock(PlanMutex());
    fftw_destroy_plan(fwd);
    fftw_destroy_plan(inv);
  }
  fftw_free(buf);
  fftw_free(spec);
  fftw_free(H);
  return y;
}

}  // namespace dgpos::signal
