#pragma once
/// @file
/// LAMBDA integer least squares (Teunissen 1995; search by Chang, Yang & Zhou 2005 "MLAMBDA"):
/// minimise (â − z)ᵀ Q⁻¹ (â − z) over integer vectors z, via Q = Lᵀ D L, integer
/// decorrelation (Z-transformation) and a depth-first search with shrinking ellipsoid.
/// docs/gnss.md §5. Thesis ch. 5.1 uses it for the search space/validation.
#include <string>
#include <vector>
#include <Eigen/Core>
#include "dgpos/core/error.hpp"

namespace dgpos::gnss {

/// The `m` best integer candidates, best first, with their squared norms
/// sqnorm[k] = (â − z_k)ᵀ Q⁻¹ (â − z_k) (non-decreasing).
struct LambdaResult {
  std::vector<Eigen::VectorXd> candidates;
  std::vector<double> sqnorm;
  Eigen::MatrixXd Z;   ///< the decorrelating unimodular transformation used (z = Zᵀ a)
};

/// Integer least squares of float ambiguities `a_float` [cycles] with covariance `Q_a`
/// [cycles²] (symmetric positive definite, n >= 1), returning `m` >= 1 candidates.
/// Exact (the search is exhaustive within the shrinking ellipsoid). Error (no throw) when Q
/// is not positive definite or sizes disagree; `what` says which.
Result<LambdaResult> Lambda(const Eigen::VectorXd& a_float, const Eigen::MatrixXd& Q_a, int m = 2);

/// Ratio test value sqnorm[1] / sqnorm[0] (Euler & Schaffrin; RTKLIB's "ratio"), 0 when
/// fewer than 2 candidates; capped at 999.9 like RTKLIB's output.
double RatioTestValue(const LambdaResult& r);

/// The LᵀDL factorisation used by Lambda: Q = Lᵀ diag(d) L with L unit lower triangular.
/// false when Q is not positive definite.
bool LtdlDecomposition(const Eigen::MatrixXd& Q, Eigen::MatrixXd* L, Eigen::VectorXd* d);

}  // namespace dgpos::gnss
