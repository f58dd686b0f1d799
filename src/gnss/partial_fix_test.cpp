// Bootstrapped success rate and partial ambiguity resolution (docs/gnss.md §10).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "dgpos/gnss/lambda.hpp"
#include "dgpos/gnss/rtk.hpp"

namespace dgpos::gnss {
namespace {

// Closed form for independent ambiguities: P = Π (2Φ(1/(2σ_i)) − 1), Φ by std::erfc.
TEST(BootstrapSuccessRate, DiagonalClosedForm) {
  const Eigen::Vector3d sig(0.05, 0.2, 0.4);
  const Eigen::MatrixXd Q = sig.cwiseAbs2().asDiagonal();
  double expect = 1.0;
  for (int i = 0; i < 3; ++i) expect *= 2.0 * (0.5 * std::erfc(-(1.0 / (2.0 * sig(i))) / std::sqrt(2.0))) - 1.0;
  EXPECT_NEAR(BootstrapSuccessRate(Q), expect, 1e-12);
  EXPECT_GT(BootstrapSuccessRate(Eigen::MatrixXd::Identity(2, 2) * 1e-4), 1.0 - 1e-12);
  EXPECT_LT(BootstrapSuccessRate(Eigen::MatrixXd::Identity(2, 2) * 4.0), 0.05);
  EXPECT_EQ(BootstrapSuccessRate(-Eigen::MatrixXd::Identity(2, 2)), 0.0);  // not positive definite
}

// Teunissen (1999): the bootstrapped success rate of the decorrelated problem is a lower bound
// of the integer least-squares success rate. Monte Carlo of LAMBDA on correlated problems
// (the empirical ILS rate must not fall below the bound by more than 4 binomial sigmas).
TEST(BootstrapSuccessRate, LowerBoundOfLambdaSuccessMonteCarlo) {
  std::mt19937_64 rng(31);
  std::normal_distribution<double> g;
  for (int prob = 0; prob < 4; ++prob) {
    const int n = 4;
    Eigen::MatrixXd A(n, n);
    for (int i = 0; i < n * n; ++i) A(i) = g(rng);
    Eigen::MatrixXd Q = (A * A.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n)) * (0.004 * (prob + 1));
    const auto lr0 = Lambda(Eigen::VectorXd::Zero(n), Q, 1);
    ASSERT_TRUE(lr0.ok());
    const Eigen::MatrixXd Z = lr0.value().Z;
    const double pb = BootstrapSuccessRate(Z.transpose() * Q * Z);
    const Eigen::MatrixXd Lc = Q.llt().matrixL();
    const int trials = 2000;
    int ok = 0;
    for (int t = 0; t < trials; ++t) {
      Eigen::VectorXd w(n);
      for (int i = 0; i < n; ++i) w(i) = g(rng);
      const Eigen::VectorXd a = Lc * w;  // true integers 0
      const auto lr = Lambda(a, Q, 1);
      ASSERT_TRUE(lr.ok());
      ok += lr.value().candidates[0].cwiseAbs().maxCoeff() < 0.5;
    }
    const double ps = static_cast<double>(ok) / trials;
    EXPECT_GE(ps, pb - 4.0 * std::sqrt(pb * (1.0 - pb) / trials) - 1e-3) << "problem " << prob << " bound " << pb;
    // ... and the bound is not vacuous for these problems.
    EXPECT_GT(pb, 0.2) << "problem " << prob;
  }
}

// Five DD ambiguities on a 7-state vector: four well determined (σ 0.03 cycles), one with
// σ 3 cycles on the lowest-priority row. The full set fails the success-rate bound; the
// partial fix drops exactly that row and fixes the others to the true integers, and the
// conditioned state moves the correlated position states.
TEST(FixPartialAmbiguities, DropsTheUnresolvableRow) {
  const int n = 7;
  Eigen::VectorXd truth(n);
  truth << 0.0, 0.0, 3.0, -2.0, 7.0, 11.0, -5.0;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  P(0, 0) = P(1, 1) = 0.04;
  for (int i = 2; i < 6; ++i) P(i, i) = 0.03 * 0.03;
  P(6, 6) = 9.0;
  P(0, 2) = P(2, 0) = 0.5 * 0.2 * 0.03;  // position correlated with an ambiguity
  Eigen::VectorXd x = truth;
  x(2) += 0.04;
  x(3) -= 0.03;
  x(4) += 0.02;
  x(5) += 0.01;
  x(6) += 1.4;
  x(0) += 0.1;
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(5, n);
  for (int k = 0; k < 5; ++k) T(k, 2 + k) = 1.0;
  const std::vector<double> prio = {0.9, 0.8, 0.7, 0.6, 0.1};
  PartialFixOptions o;
  o.min_rows = 3;
  const AmbiguityFix f = FixPartialAmbiguities(x, P, T, prio, o);
  ASSERT_TRUE(f.fixed);
  ASSERT_EQ(f.rows.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(f.rows[k], k);
    EXPECT_EQ(f.z(k), truth(2 + k));
    EXPECT_NEAR(f.x_fixed(2 + k), truth(2 + k), 1e-9);
  }
  EXPECT_GE(f.success_rate, o.min_success_rate);
  EXPECT_GE(f.ratio, o.ratio_threshold);
  // Conditioning: x0 moves by the regression P02 / P22 × (a2 − z2).
  EXPECT_NEAR(f.x_fixed(0), x(0) - P(0, 2) / P(2, 2) * 0.04, 1e-9);
  EXPECT_NEAR(f.x_fixed(6), x(6), 1e-9);  // uncorrelated, unfixed
  // The full set fails: the same problem without the drop (min_rows = 5) is not fixed.
  o.min_rows = 5;
  EXPECT_FALSE(FixPartialAmbiguities(x, P, T, prio, o).fixed);
}

// Nothing validates: all rows poorly determined -> not fixed, down to min_rows.
TEST(FixPartialAmbiguities, RefusesWhenNoSubsetValidates) {
  const int n = 5;
  Eigen::VectorXd x(n);
  x << 0.3, 1.5, -2.4, 0.45, 3.6;
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n) * 0.25;
  const Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n, n);
  PartialFixOptions o;
  o.min_rows = 1;
  const AmbiguityFix f = FixPartialAmbiguities(x, P, T, {1, 2, 3, 4, 5}, o);
  EXPECT_FALSE(f.fixed);
  EXPECT_LT(f.success_rate, o.min_success_rate);
}

// Priority decides which row goes first: with two equally poor rows and a success-rate bound
// that one poor row still passes, the lower-priority poor row is the one dropped.
TEST(FixPartialAmbiguities, DropsLowestPriorityFirst) {
  const int n = 4;
  Eigen::VectorXd x(n);
  x << 1.02, -3.01, 4.2, 8.1;
  Eigen::Vector4d sd(0.02, 0.02, 0.2, 0.2);
  const Eigen::MatrixXd P = sd.cwiseAbs2().asDiagonal();
  const Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n, n);
  PartialFixOptions o;
  o.min_rows = 2;
  o.ratio_threshold = 2.0;
  o.min_success_rate = 0.98;  // one row of σ 0.2 passes (0.9876), two do not (0.9753)
  const double two = BootstrapSuccessRate(sd.cwiseAbs2().asDiagonal());
  ASSERT_LT(two, o.min_success_rate);
  const AmbiguityFix a = FixPartialAmbiguities(x, P, T, {4, 3, 1, 2}, o);
  const AmbiguityFix b = FixPartialAmbiguities(x, P, T, {4, 3, 2, 1}, o);
  ASSERT_TRUE(a.fixed);
  ASSERT_TRUE(b.fixed);
  EXPECT_EQ(a.rows, (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(b.rows, (std::vector<int>{0, 1, 2}));
}

}  // namespace
}  // namespace dgpos::gnss
