#pragma once
/// @file
/// Error-state Kalman filter core: covariance propagation and a gated measurement update that
/// reports its health (innovation, its covariance, NIS, accepted). docs/fusion.md sec. 5.
#include <Eigen/Core>

namespace dgpos::fusion {

/// Upper quantile of the chi-square distribution: x with P(X <= x) = p for `dof` degrees of
/// freedom (1..100), by bisection on the regularised lower incomplete gamma function
/// (series / continued fraction). Relative error < 1e-9.
double ChiSquareQuantile(double p, int dof);

/// Regularised lower incomplete gamma P(a, x) (the chi-square CDF is P(dof/2, x/2)).
double RegularizedGammaP(double a, double x);

/// Outcome of one measurement update.
struct UpdateResult {
  Eigen::VectorXd innovation;  ///< z - H dx^- (dx^- = 0 in closed loop) [measurement units]
  Eigen::MatrixXd S;           ///< innovation covariance H P H^T + R
  double nis = 0.0;            ///< innovation^T S^-1 innovation
  double threshold = 0.0;      ///< chi-square gate
  bool accepted = false;
  bool forced = false;         ///< accepted although above the gate (too many rejects in a row)
  Eigen::VectorXd dx;          ///< state correction (zero when rejected)
};

/// The error-state covariance of a closed-loop filter (the error estimate is zero between
/// updates because every correction is fed back at once).
class ErrorStateKf {
 public:
  explicit ErrorStateKf(int n = 15) : P_(Eigen::MatrixXd::Zero(n, n)) {}
  const Eigen::MatrixXd& P() const { return P_; }
  Eigen::MatrixXd& P() { return P_; }
  int n() const { return static_cast<int>(P_.rows()); }

  /// P = Phi P Phi^T + Qd. When P is larger than Phi the trailing states are random
  /// constants (identity transition, no noise): only the leading block and the cross terms change.
  void Predict(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& Qd);

  /// Update with innovation z (measured - predicted in the filter's sign convention, so that
  /// z = H dx + v), Jacobian H and noise R. Gate: accepted when NIS <= `threshold` or
  /// `force`. On acceptance P = P - K S K^T (symmetrised) and `dx` returned.
  UpdateResult Update(const Eigen::VectorXd& z, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R,
                      double threshold, bool force = false);

 private:
  Eigen::MatrixXd P_;
};

}  // namespace dgpos::fusion
