#include "dgpos/fusion/error_model.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"

namespace dgpos::fusion {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

// Closed form: white acceleration noise of PSD q driving (p, v):
// Phi = [1 dt; 0 1], Qd = q [dt^3/3 dt^2/2; dt^2/2 dt].
TEST(Discretize, VanLoanDoubleIntegratorClosedForm) {
  ContinuousModel m{MatrixXd::Zero(2, 2), MatrixXd::Zero(2, 1), MatrixXd::Identity(1, 1) * 0.3, MatrixXd()};
  m.F(0, 1) = 1.0;
  m.G(1, 0) = 1.0;
  const double dt = 0.7, q = 0.3;
  MatrixXd Phi, Qd;
  Discretize(m, dt, PhiMethod::kVanLoan, &Phi, &Qd);
  EXPECT_NEAR(Phi(0, 1), dt, 1e-14);
  EXPECT_NEAR(Qd(0, 0), q * dt * dt * dt / 3.0, 1e-14);
  EXPECT_NEAR(Qd(0, 1), q * dt * dt / 2.0, 1e-14);
  EXPECT_NEAR(Qd(1, 1), q * dt, 1e-14);
}

// Closed form: first-order Gauss–Markov of sigma s, tau T: Phi = e^{-dt/T},
// Qd = s^2 (1 - e^{-2 dt/T}).
TEST(Discretize, VanLoanGaussMarkovClosedForm) {
  const double s = 2.0, T = 5.0, dt = 1.3;
  ContinuousModel m{MatrixXd::Constant(1, 1, -1.0 / T), MatrixXd::Identity(1, 1),
                    MatrixXd::Constant(1, 1, 2.0 * s * s / T), MatrixXd()};
  MatrixXd Phi, Qd;
  Discretize(m, dt, PhiMethod::kVanLoan, &Phi, &Qd);
  EXPECT_NEAR(Phi(0, 0), std::exp(-dt / T), 1e-14);
  EXPECT_NEAR(Qd(0, 0), s * s * (1.0 - std::exp(-2.0 * dt / T)), 1e-13);
}

FilterState MovingState() {
  FilterState x;
  x.lat = 50.9 * kDeg;
  x.lon = 6.46 * kDeg;
  x.h = 900.0;
  x.v_eb_l = Vector3d(40.0, -25.0, 2.0);
  x.C_l_b = C_l_b_FromRollPitchHeading({0.1, -0.05, 2.0});
  return x;
}

ImuErrorSpec NavSpec() {
  ImuErrorSpec s;
  s.gyro_arw = 0.002 * kDegPerSqrtHour;
  s.accel_vrw = 0.01 * kMpsPerSqrtHour;
  s.gyro_bias_sd = 0.01 * kDegPerHour;
  s.gyro_bias_tau_s = 3600;
  s.accel_bias_sd = 50 * kMicroG;
  s.accel_bias_tau_s = 3600;
  s.gyro_sf_sd = 10 * kPpm;
  s.accel_sf_sd = 100 * kPpm;
  s.sf_tau_s = 7200;
  return s;
}

TEST(Discretize, Taylor2AgreesWithVanLoanAtFilterRates) {
  const StateLayout L = StateLayout::From({true, true, true});
  const MeanSensors s{Vector3d(0.1, -0.05, 0.2), Vector3d(0.5, 1.0, 9.8)};
  const ContinuousModel m = BuildContinuousModel(L, MovingState(), s, NavSpec());
  MatrixXd P1, Q1, P2, Q2;
  Discretize(m, 0.05, PhiMethod::kVanLoan, &P1, &Q1);
  Discretize(m, 0.05, PhiMethod::kTaylor2, &P2, &Q2);
  // Truncation bound of the 2nd-order series: |F dt|^3 / 6 * e^|F dt|.
  const double a = (m.F * 0.05).norm();
  EXPECT_LT((P1 - P2).norm(), a * a * a / 6.0 * std::exp(a));
  EXPECT_GT((P1 - P2).norm(), 1e-9);  // the test sees the difference at all
  EXPECT_LT((Q1 - Q2).norm(), 1e-3 * Q1.norm());
}

TEST(ContinuousModel, BlockWEqualsGQGt) {
  const StateLayout L = StateLayout::From({true, true, true});
  const ContinuousModel m =
      BuildContinuousModel(L, MovingState(), {Vector3d(0.1, 0, 0), Vector3d(0, 0, 9.8)}, NavSpec());
  const MatrixXd W = m.G * m.Q * m.G.transpose();
  EXPECT_LT((m.W - W).cwiseAbs().maxCoeff(), 1e-25 + 1e-12 * W.cwiseAbs().maxCoeff());
}

// F against the nonlinear mechanization: propagate a truth and an estimate carrying the
// error dx0 through the same raw increments for 1 s, and compare the actual error with
// prod(Phi) dx0. The residual is the second-order part (|phi|^2 |f| t etc.).
TEST(ErrorModel, PhiMatchesNonlinearMechanization) {
  const StateLayout L = StateLayout::From({true, false, false});
  const ImuErrorSpec spec = NavSpec();
  FilterState truth = MovingState();
  truth.b_g = Vector3d(1e-4, -2e-4, 5e-5);
  truth.b_a = Vector3d(0.01, -0.02, 0.03);
  truth.s_g = Vector3d(1e-4, 2e-4, -1e-4);
  truth.s_a = Vector3d(-3e-4, 1e-4, 2e-4);
  VectorXd dx0(L.n);
  dx0 << 1.0, -2.0, 0.5,  0.05, -0.03, 0.02,  2e-4, -1e-4, 3e-4,  2e-5, -1e-5, 3e-5,  1e-3, 2e-3, -1e-3,
      1e-4, -2e-4, 1e-4,  2e-4, 1e-4, -1e-4;
  FilterState est = InjectError(L, truth, dx0);

  const Vector3d w_true(0.1, -0.05, 0.2), f_true(0.5, 1.0, 9.8);
  const double dt = 0.01;
  ins::MechanizerOptions mo;
  ins::Mechanizer mt(truth, mo), me(est, mo);
  MatrixXd Phi_tot = MatrixXd::Identity(L.n, L.n), Phi, Qd;
  for (int k = 1; k <= 100; ++k) {
    ImuSample raw;
    raw.t = truth.t + SecondsToNs(dt);
    raw.dtheta_b = ((Vector3d::Ones() + truth.s_g).cwiseProduct(w_true) + truth.b_g) * dt;
    raw.dv_b = ((Vector3d::Ones() + truth.s_a).cwiseProduct(f_true) + truth.b_a) * dt;
    const ContinuousModel m = BuildContinuousModel(L, est, {w_true, f_true}, spec);
    Discretize(m, dt, PhiMethod::kTaylor2, &Phi, &Qd);
    Phi_tot = Phi * Phi_tot;
    ASSERT_EQ(mt.Step(CorrectIncrements(truth, raw, dt)), ins::StepStatus::kOk);
    ASSERT_EQ(me.Step(CorrectIncrements(est, raw, dt)), ins::StepStatus::kOk);
    static_cast<ins::NavState&>(truth) = mt.state();
    static_cast<ins::NavState&>(est) = me.state();
  }
  const geodesy::Radii R = geodesy::RadiiOfCurvature(truth.lat);
  VectorXd actual(L.n);
  actual.segment<3>(0) << (est.lon - truth.lon) * (R.N + truth.h) * std::cos(truth.lat),
      (est.lat - truth.lat) * (R.M + truth.h), est.h - truth.h;
  actual.segment<3>(3) = est.v_eb_l - truth.v_eb_l;
  actual.segment<3>(6) = LogSO3(truth.C_l_b * est.C_l_b.transpose());
  actual.segment<3>(9) = est.b_g - truth.b_g;
  actual.segment<3>(12) = est.b_a - truth.b_a;
  actual.segment<3>(15) = est.s_g - truth.s_g;
  actual.segment<3>(18) = est.s_a - truth.s_a;
  const VectorXd predicted = Phi_tot * dx0;
  // Position error grows to ~1 m + 0.05 m/s * 1 s + ...: agree to 5 mm; velocity to 0.5 mm/s;
  // attitude to 2e-6 rad (second-order terms of 1e-3-rad-level errors).
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(actual(k), predicted(k), 5e-3) << "pos " << k;
  for (int k = 3; k < 6; ++k) EXPECT_NEAR(actual(k), predicted(k), 5e-4) << "vel " << k;
  for (int k = 6; k < 9; ++k) EXPECT_NEAR(actual(k), predicted(k), 2e-6) << "att " << k;
  // and the error did change (the test can fail): velocity error moved by > 1 mm/s
  EXPECT_GT((actual.segment<3>(3) - dx0.segment<3>(3)).norm(), 1e-3);
}

TEST(ErrorModel, CorrectionUndoesInjection) {
  const StateLayout L = StateLayout::From({true, true, true});
  FilterState truth = MovingState();
  VectorXd dx = VectorXd::LinSpaced(L.n, -1.0, 1.0) * 1e-3;
  FilterState e = InjectError(L, truth, dx);
  ApplyCorrection(L, dx, &e);
  EXPECT_NEAR(e.lat, truth.lat, 1e-15);
  EXPECT_NEAR(e.lon, truth.lon, 1e-15);
  EXPECT_NEAR(e.h, truth.h, 1e-12);
  EXPECT_LT((e.C_l_b - truth.C_l_b).norm(), 1e-15);
  EXPECT_NEAR(e.time_offset_s, truth.time_offset_s, 1e-18);
}

}  // namespace
}  // namespace dgpos::fusion
