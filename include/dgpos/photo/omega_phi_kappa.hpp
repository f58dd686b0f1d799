#pragma once
/// @file
/// Photogrammetric ω-φ-κ angles, the one place dgpos uses them (docs/photo.md §2).
/// Rotation of the camera frame c to an object frame o (the mapping frame m or the local
/// level l): C_o_c = R1(ω) R2(φ) R3(κ) (sequence ω-φ-κ, rotations on the moved axes, active
/// R1..R3 of core/rotation.hpp, angles counter-clockwise positive). This is the convention of
/// Pix4D ("cam-to-world Rx(ω) Ry(φ) Rz(κ)") and of the classical bundle adjustment. The
/// reversed sequence κ-φ-ω, C_o_c = R3(κ) R2(φ) R1(ω), is the one of thesis 6.3 under which
/// the meridian convergence is simply subtracted from κ.
#include <Eigen/Core>

namespace dgpos::photo {

enum class OpkOrder {
  kOmegaPhiKappa,  ///< C = R1(ω) R2(φ) R3(κ)
  kKappaPhiOmega,  ///< C = R3(κ) R2(φ) R1(ω)
};

struct OmegaPhiKappa {
  double omega = 0.0;  ///< [rad]
  double phi = 0.0;    ///< [rad], in [-pi/2, pi/2] when extracted
  double kappa = 0.0;  ///< [rad]
};

/// Rotation matrix of ω-φ-κ in the given order. Exact.
Eigen::Matrix3d RotationFromOpk(const OmegaPhiKappa& a, OpkOrder order = OpkOrder::kOmegaPhiKappa);
/// ω-φ-κ of a rotation (φ in [-pi/2, pi/2], ω and κ in (-pi, pi]). Exact to a few ulp away
/// from the gimbal lock |φ| = pi/2 (there κ is set to 0).
OmegaPhiKappa OpkFromRotation(const Eigen::Matrix3d& C, OpkOrder order = OpkOrder::kOmegaPhiKappa);

}  // namespace dgpos::photo
