// RTS smoother of feedback-corrected nominals against the batch least-squares solution
// (the smoother is the MAP estimate of all states given all data, so the two must agree to
// rounding for a linear-Gaussian model; covariance = inverse of the batch information matrix).
#include "dgpos/fusion/smoother.hpp"

#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "dgpos/fusion/kalman.hpp"

namespace dgpos::fusion {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

TEST(Rts, MatchesBatchLeastSquares) {
  const int N = 40, n = 2;
  const double dt = 0.5, q = 0.2, r = 0.3 * 0.3, p0 = 4.0;
  MatrixXd Phi(2, 2);
  Phi << 1, dt, 0, 1;
  MatrixXd Qd(2, 2);
  Qd << q * dt * dt * dt / 3, q * dt * dt / 2, q * dt * dt / 2, q * dt;
  MatrixXd H(1, 2);
  H << 1, 0;
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  VectorXd xt(2);
  xt << 1.0, -0.5;
  std::vector<double> z(N);
  Eigen::LLT<MatrixXd> Lq(Qd);
  for (int k = 0; k < N; ++k) {
    if (k > 0) xt = Phi * xt + Lq.matrixL() * VectorXd::NullaryExpr(2, [&](Eigen::Index) { return g(rng); });
    z[k] = xt(0) + std::sqrt(r) * g(rng);
  }
  // closed-loop forward filter with the nominal (prior mean 0) corrected at each node
  ErrorStateKf kf(n);
  kf.P() = MatrixXd::Identity(2, 2) * p0;
  VectorXd nom = VectorXd::Zero(2);
  std::vector<SmootherNode> nodes;
  std::vector<VectorXd> nominal_after;
  for (int k = 0; k < N; ++k) {
    MatrixXd Pm = kf.P();
    MatrixXd PhiK = MatrixXd::Identity(2, 2);
    if (k > 0) {
      nom = Phi * nom;
      kf.Predict(Phi, Qd);
      Pm = kf.P();
      PhiK = Phi;
    }
    VectorXd res(1);
    res << (H * nom)(0) - z[k];
    const UpdateResult u = kf.Update(res, H, MatrixXd::Identity(1, 1) * r, 1e9);
    nom -= u.dx;
    nodes.push_back({GpsTime{k}, static_cast<size_t>(k), PhiK, Pm, kf.P(), u.dx});
    nominal_after.push_back(nom);
  }
  const SmoothedNodes s = RtsSmooth(nodes);

  // batch: information matrix of all 2N states
  MatrixXd A = MatrixXd::Zero(2 * N, 2 * N);
  VectorXd b = VectorXd::Zero(2 * N);
  A.block(0, 0, 2, 2) += MatrixXd::Identity(2, 2) / p0;
  const MatrixXd Qi = Qd.inverse();
  for (int k = 0; k < N; ++k) {
    A.block(2 * k, 2 * k, 2, 2) += H.transpose() * H / r;
    b.segment(2 * k, 2) += H.transpose() * z[k] / r;
    if (k + 1 < N) {
      // ||x_{k+1} - Phi x_k||^2_{Q^-1}
      A.block(2 * k, 2 * k, 2, 2) += Phi.transpose() * Qi * Phi;
      A.block(2 * k + 2, 2 * k + 2, 2, 2) += Qi;
      A.block(2 * k, 2 * k + 2, 2, 2) -= Phi.transpose() * Qi;
      A.block(2 * k + 2, 2 * k, 2, 2) -= Qi * Phi;
    }
  }
  const VectorXd xb = A.ldlt().solve(b);
  const MatrixXd Cb = A.inverse();
  for (int k = 0; k < N; ++k) {
    const VectorXd xs = nominal_after[k] - s.dx_after[k];
    EXPECT_NEAR(xs(0), xb(2 * k), 1e-9) << k;
    EXPECT_NEAR(xs(1), xb(2 * k + 1), 1e-9) << k;
    EXPECT_NEAR(s.P[k](0, 0), Cb(2 * k, 2 * k), 1e-9) << k;
    EXPECT_NEAR(s.P[k](1, 1), Cb(2 * k + 1, 2 * k + 1), 1e-9) << k;
  }
  // smoothing helps: the middle variance is below the filtered one
  EXPECT_LT(s.P[N / 2](1, 1), 0.8 * nodes[N / 2].P_plus(1, 1));
}

}  // namespace
}  // namespace dgpos::fusion
