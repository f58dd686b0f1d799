#include "dgpos/photo/omega_phi_kappa.hpp"

#include <algorithm>
#include <cmath>

#include "dgpos/core/rotation.hpp"

namespace dgpos::photo {

Eigen::Matrix3d RotationFromOpk(const OmegaPhiKappa& a, OpkOrder order) {
  if (order == OpkOrder::kOmegaPhiKappa) return R1(a.omega) * R2(a.phi) * R3(a.kappa);
  return R3(a.kappa) * R2(a.phi) * R1(a.omega);
}

OmegaPhiKappa OpkFromRotation(const Eigen::Matrix3d& C, OpkOrder order) {
  OmegaPhiKappa a;
  if (order == OpkOrder::kOmegaPhiKappa) {
    // C = R1(w) R2(p) R3(k): C(0,2) = sin p, C(1,2) = -sin w cos p, C(2,2) = cos w cos p,
    // C(0,0) = cos p cos k, C(0,1) = -cos p sin k.
    a.phi = std::asin(std::clamp(C(0, 2), -1.0, 1.0));
    if (std::abs(C(0, 2)) < 1.0 - 1e-15) {
      a.omega = std::atan2(-C(1, 2), C(2, 2));
      a.kappa = std::atan2(-C(0, 1), C(0, 0));
    } else {
      a.kappa = 0.0;
      a.omega = std::atan2(C(2, 1), C(1, 1));
    }
  } else {
    // C = R3(k) R2(p) R1(w): C(2,0) = -sin p, C(2,1) = cos p sin w, C(2,2) = cos p cos w,
    // C(0,0) = cos k cos p, C(1,0) = sin k cos p.
    a.phi = std::asin(std::clamp(-C(2, 0), -1.0, 1.0));
    if (std::abs(C(2, 0)) < 1.0 - 1e-15) {
      a.omega = std::atan2(C(2, 1), C(2, 2));
      a.kappa = std::atan2(C(1, 0), C(0, 0));
    } else {
      a.kappa = 0.0;
      a.omega = std::atan2(-C(1, 2), C(1, 1));
    }
  }
  return a;
}

}  // namespace dgpos::photo
