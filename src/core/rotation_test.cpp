#include "dgpos/core/rotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dgpos/core/units.hpp"

namespace dgpos {
namespace {

// The thesis' R_b^l written out element by element (Notation, "Body frame"); an oracle
// independent of the R3*R1*R2 product used by the code.
Matrix3d ThesisMatrix(double th, double ph, double ps) {
  using std::cos;
  using std::sin;
  Matrix3d R;
  R << cos(ph) * cos(ps) - sin(th) * sin(ph) * sin(ps), -cos(th) * sin(ps),
      sin(ph) * cos(ps) + sin(th) * cos(ph) * sin(ps),  //
      cos(ph) * sin(ps) + sin(th) * sin(ph) * cos(ps), cos(th) * cos(ps),
      sin(ph) * sin(ps) - sin(th) * cos(ph) * cos(ps),  //
      -cos(th) * sin(ph), sin(th), cos(th) * cos(ph);
  return R;
}

TEST(Rotation, ReproducesThesisRbl) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-kPi, kPi), p(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    ThesisEuler e{p(rng), u(rng), u(rng)};
    const Matrix3d C = C_l_b_FromThesisEuler(e);
    EXPECT_LT((C - ThesisMatrix(e.pitch, e.roll, e.yaw)).cwiseAbs().maxCoeff(), 1e-15);
    const ThesisEuler b = ThesisEulerFromC_l_b(C);
    EXPECT_NEAR(b.pitch, e.pitch, 1e-12);
    EXPECT_NEAR(WrapPi(b.roll - e.roll), 0.0, 1e-12);
    EXPECT_NEAR(WrapPi(b.yaw - e.yaw), 0.0, 1e-12);
  }
}

TEST(Rotation, ThesisAnglesAreAerospaceWithYawMinusHeading) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0), p(-1.4, 1.4);
  for (int i = 0; i < 200; ++i) {
    const RollPitchHeading a{u(rng), p(rng), Wrap2Pi(u(rng))};
    const Matrix3d C = C_l_b_FromRollPitchHeading(a);
    const Matrix3d T = C_l_b_FromThesisEuler({a.pitch, a.roll, -a.heading});
    EXPECT_LT((C - T).cwiseAbs().maxCoeff(), 1e-14);
    const RollPitchHeading b = RollPitchHeadingFromC_l_b(C);
    EXPECT_NEAR(b.roll, a.roll, 1e-12);
    EXPECT_NEAR(b.pitch, a.pitch, 1e-12);
    EXPECT_NEAR(WrapPi(b.heading - a.heading), 0.0, 1e-12);
    EXPECT_GE(b.heading, 0.0);
    EXPECT_LT(b.heading, kTwoPi);
  }
}

TEST(Rotation, PhysicalMeaningOfAngles) {
  // Heading 90 deg: the forward axis (b = RFU y) points east.
  Matrix3d C = C_l_b_FromRollPitchHeading({0, 0, 90 * kDeg});
  EXPECT_LT((C * Vector3d(0, 1, 0) - Vector3d(1, 0, 0)).norm(), 1e-15);
  // Pitch +10 deg: the nose rises.
  C = C_l_b_FromRollPitchHeading({0, 10 * kDeg, 0});
  EXPECT_NEAR((C * Vector3d(0, 1, 0)).z(), std::sin(10 * kDeg), 1e-15);
  // Roll +10 deg: right wing down.
  C = C_l_b_FromRollPitchHeading({10 * kDeg, 0, 0});
  EXPECT_NEAR((C * Vector3d(1, 0, 0)).z(), -std::sin(10 * kDeg), 1e-15);
}

TEST(Rotation, ExpLogRoundTripAtSpecialAngles) {
  const Vector3d axis = Vector3d(1, -2, 0.5).normalized();
  for (double th : {0.0, 1e-12, 1e-8, 1e-4, 0.3, 1.0, 3.0, kPi - 1e-7, kPi}) {
    const Vector3d phi = th * axis;
    const Matrix3d C = ExpSO3(phi);
    EXPECT_LT((C.transpose() * C - Matrix3d::Identity()).cwiseAbs().maxCoeff(), 2e-15) << th;
    EXPECT_NEAR(C.determinant(), 1.0, 2e-15);
    const Vector3d back = LogSO3(C);
    if (th < kPi - 1e-6) {
      EXPECT_LT((back - phi).norm(), 1e-14 + 1e-12 * th) << th;
    } else {  // at pi the sign of the axis is ambiguous
      EXPECT_NEAR(back.norm(), th, 1e-7);
      EXPECT_LT(std::min((back - phi).norm(), (back + phi).norm()), 1e-6);
    }
    // Quaternion path agrees with the matrix.
    const Quaterniond q = QuatFromRotVec(phi);
    EXPECT_LT((q.toRotationMatrix() - C).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(Rotation, ExpMatchesRodriguesClosedForm) {
  // Rotation by 90 deg about z maps x to y.
  EXPECT_LT((ExpSO3(Vector3d(0, 0, kPi / 2)) * Vector3d(1, 0, 0) - Vector3d(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((ExpSO3(Vector3d(0, 0, 0.3)) - R3(0.3)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((ExpSO3(Vector3d(0.3, 0, 0)) - R1(0.3)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((ExpSO3(Vector3d(0, 0.3, 0)) - R2(0.3)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Rotation, SkewIsCrossProduct) {
  const Vector3d a(1.5, -2, 3), b(0.1, 7, -4);
  EXPECT_LT((Skew(a) * b - a.cross(b)).norm(), 1e-14);
}

TEST(Rotation, OrthonormalizeRemovesPerturbation) {
  Matrix3d C = ExpSO3(Vector3d(0.2, 0.3, -0.1));
  Matrix3d P = C;
  P(0, 1) += 1e-6;
  const Matrix3d O = Orthonormalize(P);
  EXPECT_LT((O.transpose() * O - Matrix3d::Identity()).cwiseAbs().maxCoeff(), 4e-15);
  EXPECT_LT((O - C).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Rotation, FrameSwapsAreInvolutions) {
  EXPECT_LT((C_enu_ned() * C_enu_ned() - Matrix3d::Identity()).norm(), 1e-16);
  EXPECT_LT((C_enu_ned() * Vector3d(1, 2, 3) - Vector3d(2, 1, -3)).norm(), 1e-16);  // NED (n,e,d) -> ENU
}

TEST(Rotation, Wrap) {
  EXPECT_NEAR(WrapPi(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapPi(-kPi), kPi, 1e-12);
  EXPECT_NEAR(Wrap2Pi(-0.1), kTwoPi - 0.1, 1e-12);
  EXPECT_EQ(Wrap2Pi(0.0), 0.0);
}

}  // namespace
}  // namespace dgpos
