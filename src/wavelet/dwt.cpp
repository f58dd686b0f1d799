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

// sum_j f[j] x[base - j] over the interior, as a forward dot product with the reversed filter
// (fr[i] = f[F-1-i]) over x[base-F+1 ..]; two filters at once, four partial sums each.
inline void Dot2(const double* xp, const double* lr, const double* hr, long long F, double* sa, double* sd) {
  double a0 = 0, a1 = 0, a2 = 0, a3 = 0, d0 = 0, d1 = 0, d2 = 0, d3 = 0;
  long long i = 0;
  for (; i + 4 <= F; i += 4) {
    a0 += lr[i] * xp[i];
    a1 += lr[i + 1] * xp[i + 1];
    a2 += lr[i + 2] * xp[i + 2];
    a3 += lr[i + 3] * xp[i + 3];
    d0 += hr[i] * xp[i];
    d1 += hr[i + 1] * xp[i + 1];
    d2 += hr[i + 2] * xp[i + 2];
    d3 += hr[i + 3] * xp[i + 3];
  }
  for (; i < F; ++i) {
    a0 += lr[i] * xp[i];
    d0 += hr[i] * xp[i];
  }
  *sa = (a0 + a1) + (a2 + a3);
  *sd = (d0 + d1) + (d2 + d3);
}

void Dwt(const std::vector<double>& x_in, const FilterBank& w, Boundary mode, std::vector<double>* a,
         std::vector<double>* d) {
  if (x_in.empty()) throw std::invalid_argument("dwt: empty signal");
  const long long F = w.taps();
  const double* lo = w.dec_lo.data();
  const double* hi = w.dec_hi.data();
  const std::vector<double> lr(w.dec_lo.rbegin(), w.dec_lo.rend()), hr(w.dec_hi.rbegin(), w.dec_hi.rend());
  const bool per = mode == Boundary::kPeriodization;
  std::vector<double> xe;
  if (per && x_in.size() % 2) {  // odd length: last sample repeated (pywt)
    xe = x_in;
    xe.push_back(x_in.back());
  }
  const std::vector<double>& x = xe.empty() ? x_in : xe;
  const long long n = static_cast<long long>(x.size());
  const size_t K = per ? x.size() / 2 : static_cast<size_t>((n + F - 1) / 2);
  const long long off = per ? F / 2 : 1;  // out[k] = sum_j f[j] x[2k + off - j]
  a->assign(K, 0.0);
  d->assign(K, 0.0);
  for (size_t k = 0; k < K; ++k) {
    double sa = 0, sd = 0;
    const long long base = 2 * static_cast<long long>(k) + off;
    if (base - (F - 1) >= 0 && base < n) {
      Dot2(x.data() + base - (F - 1), lr.data(), hr.data(), F, &sa, &sd);
    } else {
      for (long long j = 0; j < F; ++j) {
        const double v = x[per ? PerIndex(base - j, n) : SymIndex(base - j, n)];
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
  const long long Q = F / 2;  // taps per polyphase component
  if (mode == Boundary::kPeriodization) {
    // Transpose of the periodic analysis c[k] = sum_j f[j] x[(2k + F/2 - j) mod n]: output m
    // gathers the k with 2k = m - F/2 + j (mod n), i.e. the taps j of the right parity.
    const long long n = 2 * K;
    std::vector<double> x(static_cast<size_t>(n), 0.0);
    const long long off = F / 2;
    for (long long m = 0; m < n; ++m) {
      double s = 0;
      // j runs over the parity that makes m - off + j even.
      long long j0 = ((m - off) % 2 + 2) % 2;
      for (long long j = j0; j < F; j += 2) {
        long long k = (m - off + j) / 2;
        k %= K;
        if (k < 0) k += K;
        s += w.dec_lo[j] * a[k] + w.dec_hi[j] * d[k];
      }
      x[m] = s;
    }
    return x;
  }
  // Symmetric: the transpose of c[k] = sum_j f[j] x[2k + 1 - j] in polyphase form: output
  // m = 2p + r uses a[p + q], d[p + q] with rec[F - 2 + r - 2q], q = 0 .. F/2 - 1.
  const long long n = 2 * K - F + 2;
  if (n <= 0) throw std::invalid_argument("idwt: too few coefficients for this wavelet");
  std::vector<double> le(Q), he(Q), lo(Q), ho(Q);  // even / odd outputs
  for (long long q = 0; q < Q; ++q) {
    le[q] = w.rec_lo[F - 2 - 2 * q];
    he[q] = w.rec_hi[F - 2 - 2 * q];
    lo[q] = w.rec_lo[F - 1 - 2 * q];
    ho[q] = w.rec_hi[F - 1 - 2 * q];
  }
  std::vector<double> x(static_cast<size_t>(n), 0.0);
  for (long long m = 0; m < n; ++m) {
    const long long p = m / 2;
    const bool odd = m % 2;
    const double* fl = odd ? lo.data() : le.data();
    const double* fh = odd ? ho.data() : he.data();
    const long long qmax = std::min(Q, K - p);
    const double* ap = a.data() + p;
    const double* dp = d.data() + p;
    double s0 = 0, s1 = 0;
    long long q = 0;
    for (; q + 2 <= qmax; q += 2) {
      s0 += ap[q] * fl[q] + dp[q] * fh[q];
      s1 += ap[q + 1] * fl[q + 1] + dp[q + 1] * fh[q + 1];
    }
    for (; q < qmax; ++q) s0 += ap[q] * fl[q] + dp[q] * fh[q];
    x[m] = s0 + s1;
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
