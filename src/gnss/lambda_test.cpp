// LAMBDA against brute-force enumeration and RTKLIB's published vectors.
#include "dgpos/gnss/lambda.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

namespace dgpos::gnss {
namespace {

double SqNorm(const Eigen::VectorXd& a, const Eigen::MatrixXd& Qi, const Eigen::VectorXd& z) {
  const Eigen::VectorXd e = a - z;
  return e.dot(Qi * e);
}

TEST(LtdlDecomposition, Reconstructs) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  Eigen::MatrixXd A(5, 5);
  for (int i = 0; i < 25; ++i) A(i) = g(rng);
  const Eigen::MatrixXd Q = A * A.transpose() + 0.1 * Eigen::MatrixXd::Identity(5, 5);
  Eigen::MatrixXd L;
  Eigen::VectorXd d;
  ASSERT_TRUE(LtdlDecomposition(Q, &L, &d));
  EXPECT_LT((L.transpose() * d.asDiagonal() * L - Q).cwiseAbs().maxCoeff(), 1e-12);
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(L(i, i), 1.0);
  EXPECT_FALSE(LtdlDecomposition(-Q, &L, &d));
}

// Exhaustive enumeration in the box that must contain the two best candidates: the box
// |z_i − a_i| <= sqrt(chi2 Q_ii) contains the ellipsoid sqnorm <= chi2, and chi2 is the
// second-smallest norm among the rounded vector and its 2n unit neighbours (an upper bound
// of the true second-best norm). Independent of LAMBDA's own decorrelation and search.
TEST(Lambda, MatchesBruteForceOnRandomProblems) {
  std::mt19937_64 rng(20261214);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  int checked = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const int n = 1 + trial % 6;
    Eigen::MatrixXd A(n, n);
    for (int i = 0; i < n * n; ++i) A(i) = g(rng);
    // Strongly correlated (like DD ambiguities) but small enough for enumeration.
    const double scale = 0.05 + 0.3 * (trial % 4);
    Eigen::MatrixXd Q = scale * (A * A.transpose()) + 0.02 * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd a(n);
    for (int i = 0; i < n; ++i) a(i) = u(rng);
    const Eigen::MatrixXd Qi = Q.inverse();
    std::vector<double> seeds;
    Eigen::VectorXd r0 = a.array().round().matrix();
    seeds.push_back(SqNorm(a, Qi, r0));
    for (int i = 0; i < n; ++i)
      for (int s : {-1, 1}) {
        Eigen::VectorXd r = r0;
        r(i) += s;
        seeds.push_back(SqNorm(a, Qi, r));
      }
    std::sort(seeds.begin(), seeds.end());
    const double chi2 = seeds[1] + 1e-9;
    std::vector<long> lo(n), hi(n);
    double boxes = 1.0;
    for (int i = 0; i < n; ++i) {
      const double w = std::sqrt(chi2 * Q(i, i));
      lo[i] = static_cast<long>(std::ceil(a(i) - w));
      hi[i] = static_cast<long>(std::floor(a(i) + w));
      boxes *= static_cast<double>(hi[i] - lo[i] + 1);
    }
    if (boxes > 3e6) continue;
    double best1 = 1e300, best2 = 1e300;
    Eigen::VectorXd z1(n);
    std::vector<long> z(lo);
    Eigen::VectorXd zv(n);
    while (true) {
      for (int i = 0; i < n; ++i) zv(i) = static_cast<double>(z[i]);
      const double s = SqNorm(a, Qi, zv);
      if (s < best1) {
        best2 = best1;
        best1 = s;
        z1 = zv;
      } else if (s < best2) {
        best2 = s;
      }
      int k = 0;
      while (k < n && ++z[k] > hi[k]) {
        z[k] = lo[k];
        ++k;
      }
      if (k == n) break;
    }
    auto r = Lambda(a, Q, 2);
    ASSERT_TRUE(r.ok()) << r.error().what;
    ASSERT_EQ(r.value().candidates.size(), 2u);
    EXPECT_EQ((r.value().candidates[0] - z1).cwiseAbs().maxCoeff(), 0.0) << "trial " << trial;
    EXPECT_NEAR(r.value().sqnorm[0], best1, 1e-7 * (1 + best1));
    EXPECT_NEAR(r.value().sqnorm[1], best2, 1e-7 * (1 + best2));
    // The returned norm is the norm of the returned vector.
    EXPECT_NEAR(SqNorm(a, Qi, r.value().candidates[1]), r.value().sqnorm[1], 1e-7 * (1 + best2));
    // Z is unimodular.
    EXPECT_NEAR(std::abs(r.value().Z.determinant()), 1.0, 1e-9);
    ++checked;
  }
  EXPECT_GE(checked, 80);
}

TEST(Lambda, RtklibPublishedVectors) {
  std::ifstream f(std::string(DGPOS_SOURCE_DIR) + "/data/golden/gnss/lambda_rtklib_vectors.json");
  ASSERT_TRUE(f.good());
  const auto j = nlohmann::json::parse(f);
  for (const auto& c : j["cases"]) {
    const int n = static_cast<int>(c["float"].size());
    Eigen::VectorXd a(n);
    Eigen::MatrixXd Q(n, n);
    for (int i = 0; i < n; ++i) {
      a(i) = c["float"][i];
      for (int k = 0; k < n; ++k) Q(i, k) = c["Q"][i][k];
    }
    auto r = Lambda(a, Q, 2);
    ASSERT_TRUE(r.ok());
    for (int m = 0; m < 2; ++m) {
      for (int i = 0; i < n; ++i) EXPECT_EQ(r.value().candidates[m](i), c["candidates"][m][i].get<double>()) << n;
      // Published norms have 6 decimals.
      EXPECT_NEAR(r.value().sqnorm[m], c["sqnorm"][m].get<double>(), 2e-6 * c["sqnorm"][m].get<double>());
    }
  }
}

TEST(Lambda, RejectsBadInput) {
  Eigen::VectorXd a(2);
  a << 0.3, 0.4;
  Eigen::MatrixXd Q(2, 2);
  Q << 1, 2, 2, 1;  // indefinite
  EXPECT_FALSE(Lambda(a, Q).ok());
  EXPECT_FALSE(Lambda(a, Eigen::MatrixXd::Identity(3, 3)).ok());
  EXPECT_TRUE(Lambda(a, Eigen::MatrixXd::Identity(2, 2), 1).ok());
}

TEST(Lambda, RatioTest) {
  Eigen::VectorXd a(1);
  a << 0.1;
  auto r = Lambda(a, Eigen::MatrixXd::Constant(1, 1, 0.01), 2);
  ASSERT_TRUE(r.ok());
  // Candidates 0 and 1: norms 0.01/0.01 = 1 and 0.81/0.01 = 81 -> ratio 81.
  EXPECT_NEAR(r.value().sqnorm[0], 1.0, 1e-12);
  EXPECT_NEAR(r.value().sqnorm[1], 81.0, 1e-12);
  EXPECT_NEAR(RatioTestValue(r.value()), 81.0, 1e-10);
}

}  // namespace
}  // namespace dgpos::gnss
