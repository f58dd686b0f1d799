#pragma once
/// @file
/// Rauch–Tung–Striebel smoother for the closed-loop error-state filter (docs/fusion.md sec. 7).
///
/// The forward filter stores one node per update epoch (and at least every
/// Options::smoother_node_interval_s): the transition matrix from the previous node, the
/// covariance before and after the node's updates, and the correction it fed back. Memory per
/// node: 3 n^2 + n doubles (n = 15: 5.5 kB), i.e. linear in mission length; the nominal
/// trajectory between nodes is kept by the caller at the IMU rate (~170 B per IMU epoch).
#include <vector>

#include <Eigen/Core>

#include "dgpos/core/time.hpp"

namespace dgpos::fusion {

struct SmootherNode {
  GpsTime t;
  size_t imu_index = 0;     ///< IMU epoch (nominal record) the node sits at
  Eigen::MatrixXd Phi;      ///< transition from the previous node to this one
  Eigen::MatrixXd P_minus;  ///< covariance before this node's updates
  Eigen::MatrixXd P_plus;   ///< covariance after them
  Eigen::VectorXd dx;       ///< total correction fed back at this node (zero when none)
};

/// Smoothed errors at each node, w.r.t. the forward nominal state after (`dx_after`) and
/// before (`dx_before` = dx_after + node.dx) the node's correction, and their covariance.
struct SmoothedNodes {
  std::vector<Eigen::VectorXd> dx_after, dx_before;
  std::vector<Eigen::MatrixXd> P;
};

/// RTS backward pass: A_k = P+_k Phi_{k+1}^T (P-_{k+1})^-1,
/// dx_k = A_k dx^-_{k+1},  P^s_k = P+_k + A_k (P^s_{k+1} - P-_{k+1}) A_k^T
/// (Rauch, Tung & Striebel 1965; Gelb 1974 table 5.2-2, written for feedback-corrected
/// nominals, docs/fusion.md eq. (7.1)–(7.3)). Exact for a linear model (tested against batch
/// least squares).
SmoothedNodes RtsSmooth(const std::vector<SmootherNode>& nodes);

}  // namespace dgpos::fusion
