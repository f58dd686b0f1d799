#include "dgpos/signal/kasdin.hpp"

#include <cmath>
#include <random>

#include "dgpos/signal/fft.hpp"

namespace dgpos::signal {

std::vector<double> KasdinFilter(size_t n, double gamma) {
  std::vector<double> h(n);
  if (n == 0) return h;
  h[0] = 1.0;
  for (size_t k = 1; k < n; ++k) h[k] = h[k - 1] * (static_cast<double>(k) - 1.0 + gamma / 2.0) / static_cast<double>(k);
  return h;
}

std::vector<double> KasdinNoise(size_t n, double gamma, double q, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> nd(0.0, std::sqrt(q));
  std::vector<double> w(n);
  for (double& v : w) v = nd(rng);
  return KasdinNoise(w, gamma);
}

std::vector<double> KasdinNoise(const std::vector<double>& w, double gamma) {
  const size_t n = w.size();
  if (n == 0) return {};
  std::vector<double> h = KasdinFilter(n, gamma);
  // For integer gamma <= 0 the recursion reaches an exact zero and stays there: drop the tail.
  size_t taps = n;
  while (taps > 1 && h[taps - 1] == 0.0) --taps;
  h.resize(taps);
  std::vector<double> y = Convolve(w, h);
  y.resize(n);
  return y;
}

}  // namespace dgpos::signal
