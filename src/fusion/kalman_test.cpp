#include "dgpos/fusion/kalman.hpp"

#include <gtest/gtest.h>

namespace dgpos::fusion {
namespace {

// Oracle: scipy.stats.chi2.ppf / scipy.special.gammainc (python3-scipy 1.x), values printed
// by scripts/oracles/fusion_chi2.py.
TEST(ChiSquare, QuantilesMatchScipy) {
  struct Case {
    double p;
    int dof;
    double x;
  } cases[] = {{0.99, 1, 6.6348966010212145},  {0.95, 2, 5.991464547107979},  {0.999, 3, 16.26623619623813},
               {0.9999, 3, 21.107513466160444}, {0.5, 10, 9.34181776559197}, {0.9999, 1, 15.136705226623606}};
  for (const Case& c : cases) EXPECT_NEAR(ChiSquareQuantile(c.p, c.dof), c.x, 1e-8 * c.x) << c.p << " " << c.dof;
}

TEST(ChiSquare, IncompleteGammaMatchesScipy) {
  EXPECT_NEAR(RegularizedGammaP(0.5, 0.1), 0.34527915398142317, 1e-13);
  EXPECT_NEAR(RegularizedGammaP(1.5, 3.0), 0.8883897749052874, 1e-13);
  EXPECT_NEAR(RegularizedGammaP(5.0, 2.0), 0.052653017343711125, 1e-13);
  EXPECT_NEAR(RegularizedGammaP(2.5, 20.0), 0.99999985066321, 1e-13);
}

TEST(ErrorStateKf, ScalarUpdateClosedForm) {
  // Scalar: P = 4, R = 1, z = 2  ->  K = 0.8, dx = 1.6, P+ = 0.8, S = 5, NIS = 0.8.
  ErrorStateKf kf(1);
  kf.P()(0, 0) = 4.0;
  Eigen::VectorXd z(1);
  z << 2.0;
  const UpdateResult u = kf.Update(z, Eigen::MatrixXd::Identity(1, 1), Eigen::MatrixXd::Identity(1, 1), 10.0);
  EXPECT_TRUE(u.accepted);
  EXPECT_NEAR(u.dx(0), 1.6, 1e-15);
  EXPECT_NEAR(kf.P()(0, 0), 0.8, 1e-15);
  EXPECT_NEAR(u.S(0, 0), 5.0, 1e-15);
  EXPECT_NEAR(u.nis, 0.8, 1e-15);
}

TEST(ErrorStateKf, GateRejectsAndLeavesPUnchanged) {
  ErrorStateKf kf(1);
  kf.P()(0, 0) = 1.0;
  Eigen::VectorXd z(1);
  z << 10.0;  // NIS = 100 / 2 = 50 > 6.63
  const UpdateResult u =
      kf.Update(z, Eigen::MatrixXd::Identity(1, 1), Eigen::MatrixXd::Identity(1, 1), ChiSquareQuantile(0.99, 1));
  EXPECT_FALSE(u.accepted);
  EXPECT_NEAR(u.nis, 50.0, 1e-12);
  EXPECT_EQ(kf.P()(0, 0), 1.0);
  EXPECT_EQ(u.dx(0), 0.0);
  const UpdateResult f = kf.Update(z, Eigen::MatrixXd::Identity(1, 1), Eigen::MatrixXd::Identity(1, 1), 6.63, true);
  EXPECT_TRUE(f.accepted);
  EXPECT_TRUE(f.forced);
}


// Augmented random-constant states (tight coupling's ambiguities): Predict with the leading
// m x m Phi equals the full product with blkdiag(Phi, I) and blkdiag(Qd, 0).
TEST(ErrorStateKf, AugmentedConstantStatesMatchFullTransition) {
  const int m = 4, a = 3;
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(m + a, m + a);
  ErrorStateKf kf(m + a);
  kf.P() = A * A.transpose() + Eigen::MatrixXd::Identity(m + a, m + a);
  const Eigen::MatrixXd P0 = kf.P();
  const Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(m, m) + 0.1 * Eigen::MatrixXd::Random(m, m);
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(m, m);
  const Eigen::MatrixXd Qd = 0.01 * B * B.transpose();
  kf.Predict(Phi, Qd);
  Eigen::MatrixXd F = Eigen::MatrixXd::Identity(m + a, m + a), Q = Eigen::MatrixXd::Zero(m + a, m + a);
  F.topLeftCorner(m, m) = Phi;
  Q.topLeftCorner(m, m) = Qd;
  const Eigen::MatrixXd expect = F * P0 * F.transpose() + Q;
  EXPECT_LT((kf.P() - expect).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace dgpos::fusion
