#include "dgpos/wavelet/daubechies.hpp"

#include <cmath>
#include <complex>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace dgpos::wavelet {
namespace {
using LC = std::complex<long double>;

// P(y) and P'(y) by Horner (coefficients c[0..n-1], ascending powers).
void EvalP(const std::vector<long double>& c, LC y, LC* p, LC* dp) {
  LC v(0, 0), dv(0, 0);
  for (size_t i = c.size(); i-- > 0;) {
    dv = dv * y + v;
    v = v * y + c[i];
  }
  *p = v;
  *dp = dv;
}
}  // namespace

FilterBank Daubechies(int N) {
  if (N < 1 || N > 20) throw std::invalid_argument("Daubechies: N must lie in 1..20");
  FilterBank fb;
  fb.name = "db" + std::to_string(N);
  // P(y) coefficients: binomial(N-1+k, k), exact in long double.
  std::vector<long double> c(N);
  for (int k = 0; k < N; ++k) {
    long double b = 1;
    for (int i = 1; i <= k; ++i) b = b * (N - 1 + i) / i;
    c[k] = std::round(b);
  }
  std::vector<LC> zr;  // zeros of Q(z^-1) inside the unit circle
  if (N > 1) {
    const int d = N - 1;
    Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(d, d);
    for (int i = 0; i < d; ++i) comp(0, i) = -static_cast<double>(c[d - 1 - i] / c[d]);
    for (int i = 1; i < d; ++i) comp(i, i - 1) = 1.0;
    Eigen::EigenSolver<Eigen::MatrixXd> es(comp, false);
    for (int i = 0; i < d; ++i) {
      LC y(es.eigenvalues()(i).real(), es.eigenvalues()(i).imag());
      for (int it = 0; it < 60; ++it) {  // Newton polish in long double
        LC p, dp;
        EvalP(c, y, &p, &dp);
        const LC step = p / dp;
        y -= step;
        if (std::abs(step) <= 1e-19L * std::abs(y)) break;
      }
      // z + 1/z = 2 - 4y: keep the root inside the unit circle.
      const LC s = 2.0L - 4.0L * y;
      const LC disc = std::sqrt(s * s - 4.0L);
      LC z1 = (s + disc) / 2.0L, z2 = (s - disc) / 2.0L;
      zr.push_back(std::abs(z1) < std::abs(z2) ? z1 : z2);
    }
  }
  // h(z^-1) = (1 + z^-1)^N prod (1 - z_j z^-1), coefficients of ascending powers of z^-1.
  std::vector<LC> h{LC(1, 0)};
  auto mul = [&h](LC root) {  // times (1 - root z^-1)
    std::vector<LC> n(h.size() + 1, LC(0, 0));
    for (size_t i = 0; i < h.size(); ++i) {
      n[i] += h[i];
      n[i + 1] -= root * h[i];
    }
    h = n;
  };
  for (int i = 0; i < N; ++i) mul(LC(-1, 0));
  for (const LC& z : zr) mul(z);
  long double sum = 0;
  for (const LC& v : h) sum += v.real();
  const long double scale = std::sqrt(2.0L) / sum;
  const size_t F = h.size();
  fb.rec_lo.resize(F);
  for (size_t i = 0; i < F; ++i) fb.rec_lo[i] = static_cast<double>(h[i].real() * scale);
  fb.dec_lo.assign(fb.rec_lo.rbegin(), fb.rec_lo.rend());
  fb.rec_hi.resize(F);
  for (size_t k = 0; k < F; ++k) fb.rec_hi[k] = (k % 2 ? -1.0 : 1.0) * fb.dec_lo[k];
  fb.dec_hi.assign(fb.rec_hi.rbegin(), fb.rec_hi.rend());
  return fb;
}

int ParseDaubechies(const std::string& name) {
  auto to_int = [](const std::string& s) -> int {
    if (s.empty() || s.size() > 3) return 0;
    for (char ch : s)
      if (ch < '0' || ch > '9') return 0;
    return std::stoi(s);
  };
  if (name == "haar") return 1;
  if (name.rfind("db", 0) == 0) {
    const int n = to_int(name.substr(2));
    return (n >= 1 && n <= 20) ? n : 0;
  }
  if (name.rfind("order", 0) == 0) {
    const int t = to_int(name.substr(5));
    return (t >= 2 && t <= 40 && t % 2 == 0) ? t / 2 : 0;
  }
  return 0;
}

}  // namespace dgpos::wavelet
