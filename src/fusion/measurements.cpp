// Loosely coupled measurement models: docs/fusion.md sec. 5.
#include "dgpos/fusion/measurements.hpp"

#include <cmath>

#include "dgpos/core/rotation.hpp"
#include "dgpos/geodesy/wgs84.hpp"

namespace dgpos::fusion {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;

namespace {
constexpr int P = StateLayout::kPos, V = StateLayout::kVel, A = StateLayout::kAtt, BG = StateLayout::kBg;
}

Vector3d PredictAntennaPositionEnu(const FilterState& x, double ref_lat, double ref_lon, double ref_h,
                                   double dt_extrap_s) {
  const geodesy::Radii R = geodesy::RadiiOfCurvature(ref_lat);
  const Vector3d d_b((x.lon - ref_lon) * (R.N + ref_h) * std::cos(ref_lat), (x.lat - ref_lat) * (R.M + ref_h),
                     x.h - ref_h);
  return d_b + x.C_l_b * x.l_ba_b + x.v_eb_l * (dt_extrap_s - x.time_offset_s);
}

Linearized GnssPosition(const StateLayout& L, const FilterState& x, double lat, double lon, double h,
                        double dt_extrap_s) {
  Linearized m;
  m.residual = PredictAntennaPositionEnu(x, lat, lon, h, dt_extrap_s);
  m.H = MatrixXd::Zero(3, L.n);
  m.H.block<3, 3>(0, P) = Matrix3d::Identity();
  m.H.block<3, 3>(0, V) = (dt_extrap_s - x.time_offset_s) * Matrix3d::Identity();
  m.H.block<3, 3>(0, A) = Skew(x.C_l_b * x.l_ba_b);
  if (L.lever >= 0) m.H.block<3, 3>(0, L.lever) = x.C_l_b;
  if (L.toff >= 0) m.H.col(L.toff) = -x.v_eb_l;
  return m;
}

Vector3d PredictAntennaVelocity(const FilterState& x, const Vector3d& raw_omega_ib_b) {
  const Vector3d w = (raw_omega_ib_b - x.b_g).cwiseQuotient(Vector3d::Ones() + x.s_g);
  return x.v_eb_l + x.C_l_b * w.cross(x.l_ba_b);
}

Linearized GnssVelocity(const StateLayout& L, const FilterState& x, const Vector3d& raw_omega_ib_b,
                        const Vector3d& v_meas_l) {
  const Vector3d w = (raw_omega_ib_b - x.b_g).cwiseQuotient(Vector3d::Ones() + x.s_g);
  Linearized m;
  m.residual = x.v_eb_l + x.C_l_b * w.cross(x.l_ba_b) - v_meas_l;
  m.H = MatrixXd::Zero(3, L.n);
  m.H.block<3, 3>(0, V) = Matrix3d::Identity();
  m.H.block<3, 3>(0, A) = Skew(x.C_l_b * w.cross(x.l_ba_b));
  // d(w)/d(db_g) = -I / (1 + s) ~ -I:  C (-db x l) = C [l x] db
  m.H.block<3, 3>(0, BG) = x.C_l_b * Skew(x.l_ba_b);
  if (L.sg >= 0) m.H.block<3, 3>(0, L.sg) = x.C_l_b * Skew(x.l_ba_b) * w.asDiagonal();
  if (L.lever >= 0) m.H.block<3, 3>(0, L.lever) = x.C_l_b * Skew(w);
  return m;
}

Linearized Zupt(const StateLayout& L, const FilterState& x) {
  Linearized m;
  m.residual = x.v_eb_l;
  m.H = MatrixXd::Zero(3, L.n);
  m.H.block<3, 3>(0, V) = Matrix3d::Identity();
  return m;
}

Eigen::Vector2d PredictNhc(const FilterState& x, const Matrix3d& C_v_b) {
  const Vector3d v_v = C_v_b * x.C_l_b.transpose() * x.v_eb_l;
  return {v_v.x(), v_v.z()};
}

Linearized Nhc(const StateLayout& L, const FilterState& x, const Matrix3d& C_v_b) {
  Linearized m;
  m.residual = PredictNhc(x, C_v_b);
  const Matrix3d C_v_l = C_v_b * x.C_l_b.transpose();
  const Matrix3d Hv = C_v_l, Ha = -C_v_l * Skew(x.v_eb_l);
  m.H = MatrixXd::Zero(2, L.n);
  m.H.block<1, 3>(0, V) = Hv.row(0);
  m.H.block<1, 3>(1, V) = Hv.row(2);
  m.H.block<1, 3>(0, A) = Ha.row(0);
  m.H.block<1, 3>(1, A) = Ha.row(2);
  return m;
}

}  // namespace dgpos::fusion
