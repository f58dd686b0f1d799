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
  std::vector<double> y = Convolve(w, KasdinFilter(n, gamma));
  y.resize(n);
  return y;
}

}  // namespace dgpos::signal
