#include "dgpos/wavelet/dwt.hpp"

#include <cmath>
#include <stdexcept>

namespace dgpos::wavelet {
namespace {

// Index into a symmetric (half-sample) extension of a length-n signal.
inline size_t SymIndex(long long i, long long n) {
  const long long p = 2 * n;
  long long k = i % p;
  if (k < 0) k += p;
  return static_cast<size_t>(k < n ? k : p - 1 - k);
}

inline size_t PerIndex(long long i, long long n) {
  long long k = i % n;
  if (k < 0) k += n;
  return static_cast<size_t>(k);
}

}  // namespace

bool ParseBoundary(const std::string& s, Boundary* b) {
  if (s == "periodization" || s == "per") *b = Boundary::kPeriodization;
  else if (s == "symmetric" || s == "sym") *b = Boundary::kSymmetric;
  else return false;
  return true;
}

void Dwt(const std::vector<double>& x_in, const FilterBank& w, Boundary mode, std::vector<double>* a,
         std::vector<double>* d) {
  if (x_in.empty()) throw std::invalid_argument("dwt: empty signal");
  const long long F = w.taps();
  const double* lo = w.dec_lo.data();
  const double* hi = w.dec_hi.data();
  if (mode == Boundary::kPeriodization) {
    std::vector<double> x(x_in);
    if (x.size() % 2) x.push_back(x.back());
    const long long n = static_cast<long long>(x.size());
    const size_t K = x.size() / 2;
    a->assign(K, 0.0);
    d->assign(K, 0.0);
    const long long off = F / 2;
    for (size_t k = 0; k < K; ++k) {
      double sa = 0, sd = 0;
      const long long base = 2 * static_cast<long long>(k) + off;
      if (base - (F - 1) >= 0 && base < n) {  // interior: no wrap
        const double* xp = x.data() + base;
        for (long long j = 0; j < F; ++j) {
          sa += lo[j] * xp[-j];
          sd += hi[j] * xp[-j];
        }
      } else {
        for (long long j = 0; j < F; ++j) {
          const double v = x[PerIndex(base - j, n)];
          sa += lo[j] * v;
          sd += hi[j] * v;
        }
      }
      (*a)[k] = sa;
      (*d)[k] = sd;
    }
    return;
  }
  const long long n = static_cast<long long>(x_in.size());
  const size_t K = static_cast<size_t>((n + F - 1) / 2);
  a->assign(K, 0.0);
  d->assign(K, 0.0);
  for (size_t k = 0; k < K; ++k) {
    double sa = 0, sd = 0;
    const long long base = 2 * static_cast<long long>(k) + 1;
    if (base - (F - 1) >= 0 && base < n) {
      const double* xp = x_in.data() + base;
      for (long long j = 0; j < F; ++j) {
        sa += lo[j] * xp[-j];
        sd += hi[j] * xp[-j];
      }
    } else {
      for (long long j = 0; j < F; ++j) {
        const double v = x_in[SymIndex(base - j, n)];
        sa += lo[j] * v;
        sd += hi[j] * v;
      }
    }
    (*a)[k] = sa;
    (*d)[k] = sd;
  }
}

std::vector<double> Idwt(const std::vector<double>& a, const std::vector<double>& d, const FilterBank& w,
                         Boundary mode) {
  if (a.size() != d.size()) throw std::invalid_argument("idwt: approximation and detail lengths differ");
  const long long F = w.taps();
  const long long K = static_cast<long long>(a.size());
  if (mode == Boundary::kPeriodization) {
    // Transpose of the orthonormal periodic analysis: x[2k + F/2 - j] += lo[j] a[k] + hi[j] d[k].
    const long long n = 2 * K;
    std::vector<double> x(static_cast<size_t>(n), 0.0);
    const long long off = F / 2;
    for (long long k = 0; k < K; ++k) {
      const long long base = 2 * k + off;
      for (long long j = 0; j < F; ++j) x[PerIndex(base - j, n)] += w.dec_lo[j] * a[k] + w.dec_hi[j] * d[k];
    }
    return x;
  }
  // Symmetric: x[m] = sum_k a[k] rec_lo[m + F - 2 - 2k] + d[k] rec_hi[m + F - 2 - 2k].
  const long long n = 2 * K - F + 2;
  if (n <= 0) throw std::invalid_argument("idwt: too few coefficients for this wavelet");
  std::vector<double> x(static_cast<size_t>(n), 0.0);
  for (long long m = 0; m < n; ++m) {
    double s = 0;
    // indices i = m + F - 2 - 2k in [0, F)  =>  k in [(m - 1)/2, (m + F - 2)/2]
    const long long kmin = (m - 1 + 1) / 2 > 0 ? (m) / 2 : 0;
    for (long long k = kmin; k < K; ++k) {
      const long long i = m + F - 2 - 2 * k;
      if (i < 0) break;
      if (i >= F) continue;
      s += a[k] * w.rec_lo[i] + d[k] * w.rec_hi[i];
    }
    x[m] = s;
  }
  return x;
}

int MaxLevel(size_t n, int taps) {
  if (taps < 2 || n < static_cast<size_t>(taps - 1)) return 0;
  return static_cast<int>(std::floor(std::log2(static_cast<double>(n) / (taps - 1))));
}

Decomposition Wavedec(const std::vector<double>& x, const FilterBank& w, Boundary mode, int levels) {
  if (levels < 1) throw std::invalid_argument("wavedec: levels must be >= 1");
  Decomposition c;
  c.mode = mode;
  std::vector<double> a = x, na, nd;
  std::vector<std::vector<double>> fine_first;
  for (int l = 0; l < levels; ++l) {
    if (a.empty()) throw std::invalid_argument("wavedec: too many levels for this length");
    c.lengths.push_back(a.size());
    Dwt(a, w, mode, &na, &nd);
    fine_first.push_back(nd);
    a.swap(na);
  }
  c.approx = a;
  c.detail.assign(fine_first.rbegin(), fine_first.rend());
  return c;
}

std::vector<double> Waverec(const Decomposition& c, const FilterBank& w) {
  std::vector<double> a = c.approx;
  const int L = c.levels();
  for (int m = 1; m <= L; ++m) {
    const std::vector<double>& d = c.detail[m - 1];
    if (a.size() == d.size() + 1) a.pop_back();
    a = Idwt(a, d, w, c.mode);
    const size_t want = c.lengths[L - m];
    if (a.size() > want) a.resize(want);
  }
  return a;
}

}  // namespace dgpos::wavelet
