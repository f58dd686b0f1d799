#pragma once
/// @file
/// Rotations: direction cosine matrices (DCM), unit quaternions, rotation vectors and the two
/// Euler conventions dgpos meets. Names carry frames, target first: `v_l = C_l_b * v_b`.
///
/// Frames (see docs/frames.md): l = local level ENU (thesis), b = body RFU (thesis: x right,
/// y forward, z up), n = NED and f = FRD appear only at the edges (files in NED/FRD).
/// All angles in radians. Accuracy: every function is exact to a few ulp except where noted.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dgpos {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

/// Skew-symmetric (cross-product) matrix: Skew(a) * b == a.cross(b). Thesis Notation 1.5.
Matrix3d Skew(const Vector3d& a);

/// DCM of the rotation vector phi [rad] (Rodrigues; series below |phi| = 1e-4 for full
/// precision at tiny angles). Exp(phi) * v rotates v by |phi| about phi/|phi|.
Matrix3d ExpSO3(const Vector3d& phi);
/// Rotation vector of a DCM, |phi| in [0, pi]. Accurate near 0 and near pi.
Vector3d LogSO3(const Matrix3d& C);
/// Quaternion of the rotation vector phi [rad].
Quaterniond QuatFromRotVec(const Vector3d& phi);
/// Rotation vector of a unit quaternion, |phi| in [0, pi].
Vector3d RotVecFromQuat(const Quaterniond& q);
/// Nearest orthonormal matrix (SVD), for re-orthonormalising after long integration.
Matrix3d Orthonormalize(const Matrix3d& C);
/// Elementary rotation matrices as used in the thesis, R1(a) about x, R2 about y, R3 about z:
/// active rotations, e.g. R3(a) * e_x = (cos a, sin a, 0).
Matrix3d R1(double a);
Matrix3d R2(double a);
Matrix3d R3(double a);

/// Thesis Euler angles (Notation, "Body frame"): R_b^l = R3(yaw) * R1(pitch) * R2(roll) with
/// l = ENU and b = RFU; pitch about x (right), roll about y (forward), yaw about z (up), each
/// positive counter-clockwise seen from the positive end of its axis.
struct ThesisEuler {
  double pitch = 0.0;  ///< theta [rad], nose up positive
  double roll = 0.0;   ///< phi [rad], right wing down positive
  double yaw = 0.0;    ///< psi [rad], counter-clockwise from north (= -heading)
};
/// C_l_b (thesis R_b^l) from thesis Euler angles.
Matrix3d C_l_b_FromThesisEuler(const ThesisEuler& e);
/// Thesis Euler angles from C_l_b; pitch in [-pi/2, pi/2], roll and yaw in (-pi, pi].
ThesisEuler ThesisEulerFromC_l_b(const Matrix3d& C_l_b);

/// Aerospace attitude as written in dgpos trajectory files: the 3-2-1 (Z-Y-X) sequence of the
/// FRD body w.r.t. NED: C_n_f = R3(heading) * R2(pitch) * R1(roll).
struct RollPitchHeading {
  double roll = 0.0;     ///< [rad], right wing down positive
  double pitch = 0.0;    ///< [rad], nose up positive
  double heading = 0.0;  ///< [rad], clockwise from north
};
/// C_l_b (l = ENU, b = RFU) from roll/pitch/heading. Equal to the thesis matrix with
/// yaw = -heading (tested).
Matrix3d C_l_b_FromRollPitchHeading(const RollPitchHeading& a);
/// Roll/pitch/heading from C_l_b; heading in [0, 2 pi), roll in (-pi, pi], pitch in [-pi/2, pi/2].
RollPitchHeading RollPitchHeadingFromC_l_b(const Matrix3d& C_l_b);

/// The fixed axis swap between ENU and NED; also between RFU and FRD (the same matrix:
/// swap x and y, negate z). Symmetric and its own inverse: C_enu_ned == C_ned_enu.
const Matrix3d& C_enu_ned();
/// v_rfu = C_rfu_frd() * v_frd. Same matrix as C_enu_ned().
inline const Matrix3d& C_rfu_frd() { return C_enu_ned(); }

/// Wrap an angle to (-pi, pi].
double WrapPi(double a);
/// Wrap an angle to [0, 2 pi).
double Wrap2Pi(double a);

}  // namespace dgpos
