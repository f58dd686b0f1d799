// Kalman filter core and the chi-square gate: docs/fusion.md sec. 5.
#include "dgpos/fusion/kalman.hpp"

#include <cmath>

#include <Eigen/Cholesky>

#include "dgpos/core/error.hpp"

namespace dgpos::fusion {

double RegularizedGammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double lg = std::lgamma(a);
  if (x < a + 1.0) {  // series: P = e^-x x^a / Gamma(a+1) * sum x^k / ((a+1)...(a+k))
    double term = 1.0 / a, sum = term;
    for (int k = 1; k < 1000; ++k) {
      term *= x / (a + k);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-16) break;
    }
    return sum * std::exp(-x + a * std::log(x) - lg);
  }
  // continued fraction for Q = 1 - P (modified Lentz)
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(-x + a * std::log(x) - lg) * h;
}

double ChiSquareQuantile(double p, int dof) {
  DGPOS_CHECK(dof >= 1 && dof <= 100 && p > 0.0 && p < 1.0);
  const double a = 0.5 * dof;
  double lo = 0.0, hi = dof + 10.0;
  while (RegularizedGammaP(a, 0.5 * hi) < p) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (RegularizedGammaP(a, 0.5 * mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void ErrorStateKf::Predict(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& Qd) {
  const int m = static_cast<int>(Phi.rows());
  if (m == n()) {
    // Coefficient-based products: faster than blocked GEMM at these sizes (n <= 25).
    const Eigen::MatrixXd PhiP = Phi.lazyProduct(P_);
    P_ = PhiP.lazyProduct(Phi.transpose()) + Qd;
    P_ = 0.5 * (P_ + P_.transpose());
    return;
  }
  // Augmented states beyond the first m are random constants (transition I): only the
  // leading block and the cross terms change, P_ii = Phi P_ii Phi^T + Qd, P_ia = Phi P_ia.
  const int a = n() - m;
  const Eigen::MatrixXd Pii = Phi.lazyProduct(P_.topLeftCorner(m, m)).lazyProduct(Phi.transpose()) + Qd;
  P_.topLeftCorner(m, m) = 0.5 * (Pii + Pii.transpose());
  const Eigen::MatrixXd Pia = Phi * P_.topRightCorner(m, a);
  P_.topRightCorner(m, a) = Pia;
  P_.bottomLeftCorner(a, m) = Pia.transpose();
}

UpdateResult ErrorStateKf::Update(const Eigen::VectorXd& z, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R,
                                  double threshold, bool force) {
  UpdateResult r;
  r.innovation = z;
  const Eigen::MatrixXd PHt = P_ * H.transpose();
  r.S = H * PHt + R;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(r.S);
  r.nis = z.dot(ldlt.solve(z));
  r.threshold = threshold;
  r.accepted = r.nis <= threshold || force;
  r.forced = r.accepted && r.nis > threshold;
  if (!r.accepted) {
    r.dx = Eigen::VectorXd::Zero(n());
    return r;
  }
  const Eigen::MatrixXd K = ldlt.solve(PHt.transpose()).transpose();
  r.dx = K * z;
  // P+ = P - K S K^T = P - K (P H^T)^T: equal to the Joseph form for the optimal gain and a
  // rank-m update instead of two n x n products; symmetrised.
  P_.noalias() -= K * PHt.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  return r;
}

}  // namespace dgpos::fusion
