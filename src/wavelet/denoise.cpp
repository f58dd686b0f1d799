#include "dgpos/wavelet/denoise.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace dgpos::wavelet {

bool ParseThresholdRule(const std::string& s, ThresholdRule* r) {
  if (s == "sure") *r = ThresholdRule::kSure;
  else if (s == "hybrid") *r = ThresholdRule::kHybrid;
  else if (s == "universal") *r = ThresholdRule::kUniversal;
  else return false;
  return true;
}

double Sure(const std::vector<double>& x, double t) {
  double s = static_cast<double>(x.size());
  for (double v : x) {
    const double a = std::abs(v);
    if (a <= t) s -= 2.0;
    const double mn = std::min(a, t);
    s += mn * mn;
  }
  return s;
}

namespace {
// Exact ascending sort of non-negative doubles: LSD radix sort on the IEEE bit patterns
// (monotone for x >= 0), 11-bit digits (cache-resident counts); faster than std::sort for
// the 2^19-long bands.
void SortNonNegative(std::vector<double>* v) {
  const size_t n = v->size();
  if (n < 4096) {
    std::sort(v->begin(), v->end());
    return;
  }
  std::vector<uint64_t> a(n), b(n);
  std::memcpy(a.data(), v->data(), n * sizeof(double));
  std::vector<size_t> count(1 << 11);
  for (int pass = 0; pass < 6; ++pass) {
    const int shift = 11 * pass;
    std::fill(count.begin(), count.end(), 0);
    for (uint64_t k : a) ++count[(k >> shift) & 0x7FF];
    if (count[(a[0] >> shift) & 0x7FF] == n) continue;  // digit constant: nothing to do
    size_t sum = 0;
    for (size_t& c : count) {
      const size_t t = c;
      c = sum;
      sum += t;
    }
    for (uint64_t k : a) b[count[(k >> shift) & 0x7FF]++] = k;
    a.swap(b);
  }
  std::memcpy(v->data(), a.data(), n * sizeof(double));
}
}  // namespace

double UniversalThreshold(size_t n) { return n > 1 ? std::sqrt(2.0 * std::log(static_cast<double>(n))) : 0.0; }

namespace {
// Reference algorithm: sort |x|, scan the candidates in ascending order.
double SureThresholdSorted(const std::vector<double>& x) {
  const size_t n = x.size();
  const double lam = UniversalThreshold(n);
  std::vector<double> a(n);
  for (size_t i = 0; i < n; ++i) a[i] = std::abs(x[i]);
  SortNonNegative(&a);
  // SURE(t) = n - 2 c(t) + S(c) + (n - c) t^2 with c = #{a <= t}, S(c) = sum of the c smallest a^2.
  size_t c = 0;
  double S = 0;
  while (c < n && a[c] <= 0.0) ++c;  // exact zeros
  double best_t = 0.0, best = static_cast<double>(n) - 2.0 * c;
  size_t i = c;
  while (i < n && a[i] <= lam) {
    const double t = a[i];
    while (i < n && a[i] == t) {
      S += t * t;
      ++i;
    }
    const double v = static_cast<double>(n) - 2.0 * i + S + (n - i) * t * t;
    if (v < best) {
      best = v;
      best_t = t;
    }
  }
  const double v = static_cast<double>(n) - 2.0 * i + S + (n - i) * lam * lam;
  if (v < best) best_t = lam;
  return best_t;
}
}  // namespace

// Long bands: bucket |x| <= lambda into B equal bins (monotone, so bins are ordered and ties
// share a bin). SURE is evaluated exactly at each bin's largest value (counts and sums up to
// that bin are exact), and a lower bound per bin, n - 2 C_b + S_{b-1} + (n - C_b) min_b^2,
// prunes the bins that cannot hold a better candidate; only the remaining bins are sorted
// and scanned. Same minimiser as the full sort, O(n) plus a few small sorts.
double SureThreshold(const std::vector<double>& x) {
  const size_t n = x.size();
  if (n == 0) return 0.0;
  if (n < 8192) return SureThresholdSorted(x);
  const double lam = UniversalThreshold(n);
  const double nn = static_cast<double>(n);
  const size_t B = n / 32;
  std::vector<uint32_t> bin(n);
  std::vector<size_t> cnt(B, 0);
  std::vector<double> sq(B, 0.0), mn(B, lam), mx(B, 0.0);
  size_t zeros = 0;
  const uint32_t kOut = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    const double a = std::abs(x[i]);
    if (a == 0.0 || a > lam) {
      zeros += a == 0.0;
      bin[i] = kOut;
      continue;
    }
    const size_t b = std::min(B - 1, static_cast<size_t>(a / lam * static_cast<double>(B)));
    bin[i] = static_cast<uint32_t>(b);
    ++cnt[b];
    sq[b] += a * a;
    mn[b] = std::min(mn[b], a);
    mx[b] = std::max(mx[b], a);
  }
  std::vector<size_t> C(B);      // values <= the end of bin b (zeros included)
  std::vector<double> Sb(B);     // their sum of squares
  size_t c = zeros;
  double S = 0;
  double best = nn - 2.0 * zeros, best_t = 0.0;
  for (size_t b = 0; b < B; ++b) {
    c += cnt[b];
    S += sq[b];
    C[b] = c;
    Sb[b] = S;
    if (cnt[b] == 0) continue;
    const double v = nn - 2.0 * c + S + (nn - c) * mx[b] * mx[b];
    if (v < best || (v == best && mx[b] < best_t)) {
      best = v;
      best_t = mx[b];
    }
  }
  {
    const double v = nn - 2.0 * c + S + (nn - c) * lam * lam;
    if (v < best) {
      best = v;
      best_t = lam;
    }
  }
  const double margin = 1e-9 * nn;  // rounding of the cumulative sums
  std::vector<char> open(B, 0);
  std::vector<std::vector<double>> vals(B);
  for (size_t b = 0; b < B; ++b) {
    if (cnt[b] < 2) continue;  // a single value is its bin's maximum: already exact
    const double s_before = b ? Sb[b - 1] : 0.0;
    const double lb = nn - 2.0 * C[b] + s_before + (nn - C[b]) * mn[b] * mn[b];
    if (lb <= best + margin) open[b] = 1;
  }
  for (size_t i = 0; i < n; ++i)
    if (bin[i] != kOut && open[bin[i]]) vals[bin[i]].push_back(std::abs(x[i]));
  for (size_t b = 0; b < B; ++b) {
    if (!open[b]) continue;
    std::vector<double>& v = vals[b];
    std::sort(v.begin(), v.end());
    size_t cc = (b ? C[b - 1] : zeros);
    double ss = b ? Sb[b - 1] : 0.0;
    for (size_t i = 0; i < v.size();) {
      const double t = v[i];
      while (i < v.size() && v[i] == t) {
        ss += t * t;
        ++cc;
        ++i;
      }
      const double r = nn - 2.0 * cc + ss + (nn - cc) * t * t;
      if (r < best || (r == best && t < best_t)) {
        best = r;
        best_t = t;
      }
    }
  }
  return best_t;
}

double HybridThreshold(const std::vector<double>& x) {
  const size_t n = x.size();
  if (n < 2) return 0.0;
  double s = 0;
  for (double v : x) s += v * v;
  const double nn = static_cast<double>(n);
  const double s2 = (s - nn) / nn;
  const double eta = std::pow(std::log2(nn), 1.5) / std::sqrt(nn);
  return s2 <= eta ? UniversalThreshold(n) : SureThreshold(x);
}

double Threshold(const std::vector<double>& x, ThresholdRule rule) {
  switch (rule) {
    case ThresholdRule::kSure: return SureThreshold(x);
    case ThresholdRule::kHybrid: return HybridThreshold(x);
    case ThresholdRule::kUniversal: return UniversalThreshold(x.size());
  }
  return 0.0;
}

void SoftThreshold(std::vector<double>* y, double t) {
  for (double& v : *y) {
    const double a = std::abs(v) - t;
    v = a > 0 ? std::copysign(a, v) : 0.0;
  }
}

void HardThreshold(std::vector<double>* y, double t) {
  for (double& v : *y)
    if (std::abs(v) <= t) v = 0.0;
}

bool DenoiseOptions::Validate(std::string* why) const {
  if (levels < 1 || levels > 30) return *why = "levels must lie in 1..30", false;
  return true;
}

DenoiseResult Denoise(const std::vector<double>& x, const FilterBank& w, const NoiseModel& model,
                      const DenoiseOptions& opt) {
  std::string why;
  if (!opt.Validate(&why)) throw std::invalid_argument(why);
  Decomposition d = Wavedec(x, w, opt.mode, opt.levels);
  DenoiseResult r;
  const int L = d.levels();
  for (int m = 1; m <= L; ++m) {
    std::vector<double>& b = d.detail[m - 1];
    BandReport br;
    br.m = m;
    br.count = b.size();
    const double v = model.VarianceAtOctave(L + 1 - m);
    br.sigma_m = v > 0 ? std::sqrt(v) : 0.0;
    if (br.sigma_m > 0 && std::isfinite(br.sigma_m)) {
      for (double& c : b) c /= br.sigma_m;
      br.threshold = Threshold(b, opt.rule);
      if (opt.hard) HardThreshold(&b, br.threshold);
      else SoftThreshold(&b, br.threshold);
      for (double& c : b) c *= br.sigma_m;
    }
    for (double c : b) br.kept += c != 0.0;
    r.bands.push_back(br);
  }
  r.y = Waverec(d, w);
  return r;
}

}  // namespace dgpos::wavelet
