// Every measurement Jacobian against central differences of the measurement function:
// column i of H ~ (h(Inject(x, +e_i eps)) - h(Inject(x, -e_i eps))) / (2 eps).
#include "dgpos/fusion/measurements.hpp"

#include <functional>

#include <gtest/gtest.h>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"

namespace dgpos::fusion {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

FilterState State() {
  FilterState x;
  x.lat = 40.1 * kDeg;
  x.lon = -105.1 * kDeg;
  x.h = 1600.0;
  x.v_eb_l = Vector3d(8.0, -12.0, 0.4);
  x.C_l_b = C_l_b_FromRollPitchHeading({0.05, -0.12, 2.3});
  x.b_g = Vector3d(1e-3, -2e-3, 5e-4);
  x.s_g = Vector3d(1e-3, -1e-3, 2e-3);
  x.l_ba_b = Vector3d(0.3, -1.2, 0.8);
  x.time_offset_s = 0.02;
  return x;
}

MatrixXd NumericJacobian(const StateLayout& L, const FilterState& x, const std::function<VectorXd(const FilterState&)>& h,
                         const VectorXd& steps) {
  const VectorXd h0 = h(x);
  MatrixXd J(h0.size(), L.n);
  for (int i = 0; i < L.n; ++i) {
    VectorXd d = VectorXd::Zero(L.n);
    d(i) = steps(i);
    J.col(i) = (h(InjectError(L, x, d)) - h(InjectError(L, x, -d))) / (2.0 * steps(i));
  }
  return J;
}

VectorXd Steps(const StateLayout& L) {
  VectorXd s = VectorXd::Constant(L.n, 1e-6);
  s.segment<3>(0).setConstant(1e-2);  // metres: the curvilinear mapping is nonlinear at 1e-9/m
  return s;
}

void ExpectJacobian(const MatrixXd& H, const MatrixXd& J, double tol) {
  ASSERT_EQ(H.rows(), J.rows());
  ASSERT_EQ(H.cols(), J.cols());
  for (int r = 0; r < H.rows(); ++r)
    for (int c = 0; c < H.cols(); ++c) EXPECT_NEAR(H(r, c), J(r, c), tol) << "row " << r << " col " << c;
}

const StateLayout kFull = StateLayout::From({true, true, true});

TEST(Jacobian, GnssPosition) {
  const FilterState x = State();
  const double lat = x.lat + 1e-6, lon = x.lon - 2e-6, h = x.h + 3.0, dtx = -0.004;
  auto f = [&](const FilterState& s) -> VectorXd { return PredictAntennaPositionEnu(s, lat, lon, h, dtx); };
  const Linearized m = GnssPosition(kFull, x, lat, lon, h, dtx);
  ExpectJacobian(m.H, NumericJacobian(kFull, x, f, Steps(kFull)), 2e-6);
  EXPECT_LT((m.residual - f(x)).norm(), 1e-12);
}

TEST(Jacobian, GnssVelocity) {
  const FilterState x = State();
  const Vector3d w(0.3, -0.2, 0.5), v_meas(8.1, -11.9, 0.3);
  auto f = [&](const FilterState& s) -> VectorXd { return PredictAntennaVelocity(s, w) - v_meas; };
  const Linearized m = GnssVelocity(kFull, x, w, v_meas);
  // first-order in the scale factor: d w / d s = -w/(1+s)^2 vs -w (relative 2e-3)
  ExpectJacobian(m.H, NumericJacobian(kFull, x, f, Steps(kFull)), 3e-3);
  EXPECT_LT((m.residual - f(x)).norm(), 1e-12);
}

TEST(Jacobian, Zupt) {
  const FilterState x = State();
  auto f = [&](const FilterState& s) -> VectorXd { return s.v_eb_l; };
  ExpectJacobian(Zupt(kFull, x).H, NumericJacobian(kFull, x, f, Steps(kFull)), 1e-8);
}

TEST(Jacobian, NonHolonomic) {
  const FilterState x = State();
  const Eigen::Matrix3d C_v_b = ExpSO3(Vector3d(0.01, -0.12, 0.09));
  auto f = [&](const FilterState& s) -> VectorXd { return PredictNhc(s, C_v_b); };
  const Linearized m = Nhc(kFull, x, C_v_b);
  ExpectJacobian(m.H, NumericJacobian(kFull, x, f, Steps(kFull)), 1e-6);
  EXPECT_GT(m.H.cwiseAbs().maxCoeff(), 1.0);  // non-trivial (attitude columns ~ |v|)
}

}  // namespace
}  // namespace dgpos::fusion
