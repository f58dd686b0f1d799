#include "dgpos/signal/filter.hpp"

#include <algorithm>
#include <stdexcept>

#include "dgpos/signal/fft.hpp"

namespace dgpos::signal {
namespace {
bool IsFir(const Iir& f) { return f.a.size() == 1 && f.a[0] == 1.0; }

// Causal FIR whose past input is held at x[0] (the FIR case of lfilter with zi * x[0]).
std::vector<double> FirSteadyStart(const std::vector<double>& h, const std::vector<double>& x) {
  const size_t L = h.size() - 1;
  std::vector<double> xp(L + x.size());
  std::fill_n(xp.begin(), L, x.front());
  std::copy(x.begin(), x.end(), xp.begin() + L);
  const std::vector<double> full = Convolve(xp, h);
  return std::vector<double>(full.begin() + L, full.begin() + L + x.size());
}

std::vector<double> OddExtend(const std::vector<double>& x, size_t edge) {
  const size_t n = x.size();
  std::vector<double> e(n + 2 * edge);
  for (size_t i = 0; i < edge; ++i) e[i] = 2.0 * x[0] - x[edge - i];
  std::copy(x.begin(), x.end(), e.begin() + edge);
  for (size_t i = 0; i < edge; ++i) e[edge + n + i] = 2.0 * x[n - 1] - x[n - 2 - i];
  return e;
}
}  // namespace

std::vector<double> FirCausal(const std::vector<double>& h, const std::vector<double>& x) {
  if (x.empty()) return {};
  std::vector<double> full = Convolve(x, h);
  full.resize(x.size());
  return full;
}

std::vector<double> LFilter(const Iir& f, const std::vector<double>& x, const std::vector<double>& zi) {
  const size_t n = std::max(f.a.size(), f.b.size());
  std::vector<double> b(n, 0.0), a(n, 0.0);
  for (size_t i = 0; i < f.b.size(); ++i) b[i] = f.b[i] / f.a[0];
  for (size_t i = 0; i < f.a.size(); ++i) a[i] = f.a[i] / f.a[0];
  std::vector<double> z(n > 1 ? n - 1 : 0, 0.0);
  if (!zi.empty()) {
    if (zi.size() != z.size()) throw std::invalid_argument("lfilter: zi has the wrong size");
    z = zi;
  }
  std::vector<double> y(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const double yi = b[0] * x[i] + (z.empty() ? 0.0 : z[0]);
    for (size_t k = 0; k + 1 < z.size(); ++k) z[k] = b[k + 1] * x[i] - a[k + 1] * yi + z[k + 1];
    if (!z.empty()) z.back() = b[n - 1] * x[i] - a[n - 1] * yi;
    y[i] = yi;
  }
  return y;
}

std::vector<double> LFilterZi(const Iir& f) {
  const size_t n = std::max(f.a.size(), f.b.size());
  std::vector<double> b(n, 0.0), a(n, 0.0);
  for (size_t i = 0; i < f.b.size(); ++i) b[i] = f.b[i] / f.a[0];
  for (size_t i = 0; i < f.a.size(); ++i) a[i] = f.a[i] / f.a[0];
  double sb = 0, sa = 0;
  for (size_t i = 0; i < n; ++i) {
    sb += b[i];
    sa += a[i];
  }
  const double yss = sb / sa;  // steady output for a unit step
  std::vector<double> zi(n - 1, 0.0);
  double acc = 0;
  for (size_t k = n - 1; k >= 1; --k) {
    acc += b[k] - a[k] * yss;
    zi[k - 1] = acc;
  }
  return zi;
}

std::vector<double> FiltFilt(const Iir& f, const std::vector<double>& x, int padlen) {
  const size_t edge = padlen >= 0 ? static_cast<size_t>(padlen) : 3 * std::max(f.a.size(), f.b.size());
  if (x.size() <= edge) throw std::invalid_argument("filtfilt: the record must be longer than padlen");
  if (edge > 0 && x.size() < 2) throw std::invalid_argument("filtfilt: record too short");
  const std::vector<double> ext = edge > 0 ? OddExtend(x, edge) : x;
  std::vector<double> y;
  if (IsFir(f)) {
    y = FirSteadyStart(f.b, ext);
    std::reverse(y.begin(), y.end());
    y = FirSteadyStart(f.b, y);
  } else {
    const std::vector<double> zi = LFilterZi(f);
    std::vector<double> z0(zi);
    for (double& v : z0) v *= ext.front();
    y = LFilter(f, ext, z0);
    std::reverse(y.begin(), y.end());
    z0 = zi;
    for (double& v : z0) v *= y.front();
    y = LFilter(f, y, z0);
  }
  std::reverse(y.begin(), y.end());
  return std::vector<double>(y.begin() + edge, y.begin() + edge + x.size());
}

std::vector<double> FirLinearPhase(const std::vector<double>& h, const std::vector<double>& x) {
  if (h.size() % 2 != 1) throw std::invalid_argument("linear-phase filtering needs an odd number of taps");
  const size_t half = (h.size() - 1) / 2;
  if (x.size() <= half) throw std::invalid_argument("linear-phase filtering: record shorter than L/2");
  const std::vector<double> ext = OddExtend(x, half);
  const std::vector<double> full = Convolve(ext, h);
  // full[j] = sum_k h[k] ext[j-k]; output n uses j = n + 2 half (ext offset half + delay half).
  return std::vector<double>(full.begin() + 2 * half, full.begin() + 2 * half + x.size());
}

std::vector<std::pair<size_t, size_t>> SegmentsBetweenGaps(const std::vector<int64_t>& t_ns, int64_t nominal_ns,
                                                           double factor) {
  std::vector<std::pair<size_t, size_t>> seg;
  if (t_ns.empty()) return seg;
  size_t b = 0;
  const double lim = factor * static_cast<double>(nominal_ns);
  for (size_t i = 1; i < t_ns.size(); ++i) {
    if (static_cast<double>(t_ns[i] - t_ns[i - 1]) > lim) {
      seg.emplace_back(b, i);
      b = i;
    }
  }
  seg.emplace_back(b, t_ns.size());
  return seg;
}

}  // namespace dgpos::signal
