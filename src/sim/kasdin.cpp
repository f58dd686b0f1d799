// Kasdin (1995) power-law noise. docs/simulator.md "Kasdin generator".
#include "dgpos/sim/kasdin.hpp"

#include <fftw3.h>

#include <complex>

namespace dgpos::sim {

std::vector<double> KasdinFilter(double alpha, size_t n) {
  std::vector<double> h(n, 0.0);
  if (n == 0) return h;
  h[0] = 1.0;
  for (size_t k = 1; k < n; ++k) h[k] = h[k - 1] * (static_cast<double>(k) - 1.0 + 0.5 * alpha) / static_cast<double>(k);
  return h;
}

std::vector<double> KasdinNoise(double alpha, const std::vector<double>& w) {
  const size_t n = w.size();
  std::vector<double> x(n, 0.0);
  if (n == 0) return x;
  if (alpha == 0.0) return w;
  const std::vector<double> h = KasdinFilter(alpha, n);
  // Short filters (integer alpha <= 0 ends in zeros) are applied directly.
  size_t nz = n;
  while (nz > 1 && h[nz - 1] == 0.0) --nz;
  if (nz <= 64) {
    for (size_t i = 0; i < n; ++i) {
      double s = 0.0;
      for (size_t k = 0; k < nz && k <= i; ++k) s += h[k] * w[i - k];
      x[i] = s;
    }
    return x;
  }
  const size_t m = 2 * n;
  const size_t mc = m / 2 + 1;
  double* a = fftw_alloc_real(m);
  double* b = fftw_alloc_real(m);
  fftw_complex* A = fftw_alloc_complex(mc);
  fftw_complex* B = fftw_alloc_complex(mc);
  fftw_plan pa = fftw_plan_dft_r2c_1d(static_cast<int>(m), a, A, FFTW_ESTIMATE);
  fftw_plan pb = fftw_plan_dft_r2c_1d(static_cast<int>(m), b, B, FFTW_ESTIMATE);
  fftw_plan pi = fftw_plan_dft_c2r_1d(static_cast<int>(m), A, a, FFTW_ESTIMATE);
  for (size_t i = 0; i < m; ++i) {
    a[i] = i < n ? h[i] : 0.0;
    b[i] = i < n ? w[i] : 0.0;
  }
  fftw_execute(pa);
  fftw_execute(pb);
  for (size_t i = 0; i < mc; ++i) {
    const std::complex<double> p = std::complex<double>(A[i][0], A[i][1]) * std::complex<double>(B[i][0], B[i][1]);
    A[i][0] = p.real();
    A[i][1] = p.imag();
  }
  fftw_execute(pi);
  for (size_t i = 0; i < n; ++i) x[i] = a[i] / static_cast<double>(m);
  fftw_destroy_plan(pa);
  fftw_destroy_plan(pb);
  fftw_destroy_plan(pi);
  fftw_free(a);
  fftw_free(b);
  fftw_free(A);
  fftw_free(B);
  return x;
}

}  // namespace dgpos::sim
