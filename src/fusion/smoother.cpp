// RTS smoother for feedback-corrected nominals: docs/fusion.md sec. 7.
#include "dgpos/fusion/smoother.hpp"

#include <Eigen/Cholesky>

namespace dgpos::fusion {

SmoothedNodes RtsSmooth(const std::vector<SmootherNode>& nodes) {
  SmoothedNodes s;
  const size_t J = nodes.size();
  s.dx_after.resize(J);
  s.dx_before.resize(J);
  s.P.resize(J);
  if (J == 0) return s;
  const int n = static_cast<int>(nodes.back().P_plus.rows());
  s.dx_after[J - 1] = Eigen::VectorXd::Zero(n);
  s.dx_before[J - 1] = nodes[J - 1].dx;
  s.P[J - 1] = nodes[J - 1].P_plus;
  for (size_t j = J - 1; j-- > 0;) {
    const SmootherNode& a = nodes[j];
    const SmootherNode& b = nodes[j + 1];
    // A = P+_j Phi^T (P-_{j+1})^-1  <=>  A^T = (P-_{j+1})^-1 Phi P+_j   (eq. 7.1)
    Eigen::LDLT<Eigen::MatrixXd> ldlt(b.P_minus);
    const Eigen::MatrixXd At = ldlt.solve(b.Phi * a.P_plus);
    s.dx_after[j] = At.transpose() * s.dx_before[j + 1];                              // eq. 7.2
    s.dx_before[j] = s.dx_after[j] + a.dx;
    s.P[j] = a.P_plus + At.transpose() * (s.P[j + 1] - b.P_minus) * At;              // eq. 7.3
    s.P[j] = 0.5 * (s.P[j] + s.P[j].transpose());
  }
  return s;
}

}  // namespace dgpos::fusion
