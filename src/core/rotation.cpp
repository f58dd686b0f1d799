#include "dgpos/core/rotation.hpp"

#include <Eigen/SVD>
#include <cmath>

#include "dgpos/core/units.hpp"

namespace dgpos {

Matrix3d Skew(const Vector3d& a) {
  Matrix3d S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

Matrix3d ExpSO3(const Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const double t = std::sqrt(t2);
  double a, b;  // sin(t)/t, (1-cos t)/t^2
  if (t < 1e-4) {
    a = 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
    b = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
  } else {
    a = std::sin(t) / t;
    b = (1.0 - std::cos(t)) / t2;
  }
  const Matrix3d S = Skew(phi);
  return Matrix3d::Identity() + a * S + b * S * S;
}

Quaterniond QuatFromRotVec(const Vector3d& phi) {
  const double t = phi.norm();
  const double h = 0.5 * t;
  const double s = t < 1e-4 ? 0.5 - t * t / 48.0 : std::sin(h) / t;  // sin(t/2)/t
  return Quaterniond(std::cos(h), s * phi.x(), s * phi.y(), s * phi.z());
}

Vector3d RotVecFromQuat(const Quaterniond& q_in) {
  Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // shortest rotation, angle in [0, pi]
  const Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;  // first order, exact to O(t^3)
  const double t = 2.0 * std::atan2(s, q.w());
  return (t / s) * v;
}

Vector3d LogSO3(const Matrix3d& C) {
  // Through the quaternion: Eigen's matrix->quaternion conversion is stable near pi too.
  return RotVecFromQuat(Quaterniond(C));
}

Matrix3d Orthonormalize(const Matrix3d& C) {
  Eigen::JacobiSVD<Matrix3d> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

Matrix3d R1(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3d R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}
Matrix3d R2(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3d R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}
Matrix3d R3(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

Matrix3d C_l_b_FromThesisEuler(const ThesisEuler& e) { return R3(e.yaw) * R1(e.pitch) * R2(e.roll); }

ThesisEuler ThesisEulerFromC_l_b(const Matrix3d& C) {
  // From the thesis matrix: C(2,1) = sin(theta), C(2,0) = -cos(theta) sin(phi),
  // C(2,2) = cos(theta) cos(phi), C(0,1) = -cos(theta) sin(psi), C(1,1) = cos(theta) cos(psi).
  ThesisEuler e;
  e.pitch = std::asin(std::max(-1.0, std::min(1.0, C(2, 1))));
  e.roll = std::atan2(-C(2, 0), C(2, 2));
  e.yaw = std::atan2(-C(0, 1), C(1, 1));
  return e;
}

const Matrix3d& C_enu_ned() {
  static const Matrix3d M = (Matrix3d() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished();
  return M;
}

Matrix3d C_l_b_FromRollPitchHeading(const RollPitchHeading& a) {
  const Matrix3d C_n_f = R3(a.heading) * R2(a.pitch) * R1(a.roll);
  return C_enu_ned() * C_n_f * C_rfu_frd().transpose();
}

RollPitchHeading RollPitchHeadingFromC_l_b(const Matrix3d& C_l_b) {
  const Matrix3d C_n_f = C_enu_ned().transpose() * C_l_b * C_rfu_frd();
  RollPitchHeading a;
  a.pitch = std::asin(std::max(-1.0, std::min(1.0, -C_n_f(2, 0))));
  a.roll = std::atan2(C_n_f(2, 1), C_n_f(2, 2));
  a.heading = Wrap2Pi(std::atan2(C_n_f(1, 0), C_n_f(0, 0)));
  return a;
}

double WrapPi(double a) {
  a = std::fmod(a + kPi, kTwoPi);
  if (a <= 0) a += kTwoPi;
  return a - kPi;
}
double Wrap2Pi(double a) {
  a = std::fmod(a, kTwoPi);
  if (a < 0) a += kTwoPi;
  if (a >= kTwoPi) a -= kTwoPi;
  return a;
}

}  // namespace dgpos
