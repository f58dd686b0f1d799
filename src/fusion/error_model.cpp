// phi-angle error model in l = ENU: docs/fusion.md sec. 2 (F, G) and sec. 4 (Phi, Qd).
#include "dgpos/fusion/error_model.hpp"

#include <cmath>

#include <unsupported/Eigen/MatrixFunctions>

#include "dgpos/core/rotation.hpp"
#include "dgpos/geodesy/wgs84.hpp"

namespace dgpos::fusion {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;

StateLayout StateLayout::From(const StateOptions& o) {
  StateLayout L;
  int n = 15;
  if (o.scale_factors) {
    L.sg = n;
    L.sa = n + 3;
    n += 6;
  }
  if (o.lever_arm) {
    L.lever = n;
    n += 3;
  }
  if (o.time_offset) L.toff = n++;
  L.n = n;
  return L;
}

namespace {
double GmPsd(double sd, double tau) { return tau > 0.0 ? 2.0 * sd * sd / tau : 0.0; }
}  // namespace

ContinuousModel BuildContinuousModel(const StateLayout& L, const FilterState& x, const MeanSensors& s,
                                     const ImuErrorSpec& spec) {
  const int n = L.n;
  const int p = L.sg >= 0 ? 18 : 12;
  ContinuousModel m;
  m.F = MatrixXd::Zero(n, n);
  m.G = MatrixXd::Zero(n, p);
  m.Q = MatrixXd::Zero(p, p);

  const geodesy::Radii R = geodesy::RadiiOfCurvature(x.lat);
  const double Mh = R.M + x.h, Nh = R.N + x.h;
  const Vector3d w_ie = geodesy::omega_ie_l(x.lat);
  const Vector3d w_el = geodesy::omega_el_l(x.lat, x.h, x.v_eb_l);
  const Vector3d f_l = x.C_l_b * s.f_ib_b;
  const double gamma = geodesy::NormalGravity_l(x.lat, x.h).norm();
  const double Rg = std::sqrt(R.M * R.N) + x.h;
  const Matrix3d& C = x.C_l_b;

  // d(omega_el)/d(dv) (eq. 2.3) and d(omega_ie)/d(dr) through dlat = dr_N / (M + h).
  Matrix3d Dv = Matrix3d::Zero();
  Dv(0, 1) = -1.0 / Mh;
  Dv(1, 0) = 1.0 / Nh;
  Dv(2, 0) = std::tan(x.lat) / Nh;
  Matrix3d Dr = Matrix3d::Zero();
  Dr(1, 1) = -geodesy::kOmegaIe * std::sin(x.lat) / Mh;
  Dr(2, 1) = geodesy::kOmegaIe * std::cos(x.lat) / Mh;

  const int P = StateLayout::kPos, V = StateLayout::kVel, A = StateLayout::kAtt, BG = StateLayout::kBg,
            BA = StateLayout::kBa;
  // position (eq. 2.1)
  m.F.block<3, 3>(P, V) = Matrix3d::Identity();
  // velocity (eq. 2.2)
  m.F.block<3, 3>(V, A) = Skew(f_l);
  m.F.block<3, 3>(V, V) = -Skew(2.0 * w_ie + w_el) + Skew(x.v_eb_l) * Dv;
  m.F.block<3, 3>(V, P) = Skew(x.v_eb_l) * (2.0 * Dr);
  m.F(V + 2, P + 2) += 2.0 * gamma / Rg;
  m.F.block<3, 3>(V, BA) = -C;
  // attitude (eq. 2.4)
  m.F.block<3, 3>(A, A) = -Skew(w_ie + w_el);
  m.F.block<3, 3>(A, V) = Dv;
  m.F.block<3, 3>(A, P) = Dr;
  m.F.block<3, 3>(A, BG) = C;
  // sensor errors: first-order Gauss–Markov (eq. 2.5)
  const double ig = spec.gyro_bias_tau_s > 0 ? 1.0 / spec.gyro_bias_tau_s : 0.0;
  const double ia = spec.accel_bias_tau_s > 0 ? 1.0 / spec.accel_bias_tau_s : 0.0;
  m.F.block<3, 3>(BG, BG) = -ig * Matrix3d::Identity();
  m.F.block<3, 3>(BA, BA) = -ia * Matrix3d::Identity();
  m.G.block<3, 3>(A, 0) = -C;
  m.G.block<3, 3>(V, 3) = C;
  m.G.block<3, 3>(BG, 6) = Matrix3d::Identity();
  m.G.block<3, 3>(BA, 9) = Matrix3d::Identity();
  const double q[4] = {spec.gyro_arw * spec.gyro_arw, spec.accel_vrw * spec.accel_vrw,
                       GmPsd(spec.gyro_bias_sd, spec.gyro_bias_tau_s),
                       GmPsd(spec.accel_bias_sd, spec.accel_bias_tau_s)};
  for (int k = 0; k < 12; ++k) m.Q(k, k) = q[k / 3];
  if (L.sg >= 0) {  // scale factors (eq. 2.6)
    m.F.block<3, 3>(A, L.sg) = C * s.omega_ib_b.asDiagonal();
    m.F.block<3, 3>(V, L.sa) = -C * s.f_ib_b.asDiagonal();
    const double is = spec.sf_tau_s > 0 ? 1.0 / spec.sf_tau_s : 0.0;
    m.F.block<3, 3>(L.sg, L.sg) = -is * Matrix3d::Identity();
    m.F.block<3, 3>(L.sa, L.sa) = -is * Matrix3d::Identity();
    m.G.block<3, 3>(L.sg, 12) = Matrix3d::Identity();
    m.G.block<3, 3>(L.sa, 15) = Matrix3d::Identity();
    for (int k = 0; k < 3; ++k) {
      m.Q(12 + k, 12 + k) = GmPsd(spec.gyro_sf_sd, spec.sf_tau_s);
      m.Q(15 + k, 15 + k) = GmPsd(spec.accel_sf_sd, spec.sf_tau_s);
    }
  }
  // W = G Q G^T from the blocks: C diag(q) C^T for attitude and velocity, diag for the rest.
  m.W = MatrixXd::Zero(n, n);
  m.W.block<3, 3>(A, A) = C * Vector3d::Constant(q[0]).asDiagonal() * C.transpose();
  m.W.block<3, 3>(V, V) = C * Vector3d::Constant(q[1]).asDiagonal() * C.transpose();
  for (int k = 0; k < 3; ++k) {
    m.W(BG + k, BG + k) = q[2];
    m.W(BA + k, BA + k) = q[3];
    if (L.sg >= 0) {
      m.W(L.sg + k, L.sg + k) = m.Q(12 + k, 12 + k);
      m.W(L.sa + k, L.sa + k) = m.Q(15 + k, 15 + k);
    }
  }
  return m;
}

void Discretize(const ContinuousModel& m, double dt, PhiMethod method, MatrixXd* Phi, MatrixXd* Qd) {
  const int n = static_cast<int>(m.F.rows());
  const MatrixXd GQGt = m.W.size() ? m.W : MatrixXd(m.G * m.Q.diagonal().asDiagonal() * m.G.transpose());
  if (method == PhiMethod::kVanLoan) {
    MatrixXd M = MatrixXd::Zero(2 * n, 2 * n);
    M.topLeftCorner(n, n) = -m.F * dt;
    M.topRightCorner(n, n) = GQGt * dt;
    M.bottomRightCorner(n, n) = m.F.transpose() * dt;
    const MatrixXd E = M.exp();
    *Phi = E.bottomRightCorner(n, n).transpose();
    *Qd = *Phi * E.topRightCorner(n, n);
    *Qd = 0.5 * (*Qd + Qd->transpose());
    return;
  }
  const MatrixXd Fdt = m.F * dt;
  *Phi = MatrixXd::Identity(n, n) + Fdt + 0.5 * Fdt * Fdt;
  // Taylor series of the Van Loan integral to dt^3 (docs/fusion.md eq. 4.3).
  const MatrixXd FW = m.F * GQGt;
  const MatrixXd F2W = m.F * FW;
  const MatrixXd FWFt = FW * m.F.transpose();
  *Qd = GQGt * dt + (FW + FW.transpose()) * (dt * dt / 2.0) + (F2W + 2.0 * FWFt + F2W.transpose()) * (dt * dt * dt / 6.0);
}

void ApplyCorrection(const StateLayout& L, const Eigen::VectorXd& dx, FilterState* x) {
  const geodesy::Radii R = geodesy::RadiiOfCurvature(x->lat);
  x->lat -= dx(StateLayout::kPos + 1) / (R.M + x->h);
  x->lon -= dx(StateLayout::kPos + 0) / ((R.N + x->h) * std::cos(x->lat));
  x->h -= dx(StateLayout::kPos + 2);
  x->v_eb_l -= dx.segment<3>(StateLayout::kVel);
  x->C_l_b = ExpSO3(dx.segment<3>(StateLayout::kAtt)) * x->C_l_b;
  x->b_g -= dx.segment<3>(StateLayout::kBg);
  x->b_a -= dx.segment<3>(StateLayout::kBa);
  if (L.sg >= 0) {
    x->s_g -= dx.segment<3>(L.sg);
    x->s_a -= dx.segment<3>(L.sa);
  }
  if (L.lever >= 0) x->l_ba_b -= dx.segment<3>(L.lever);
  if (L.toff >= 0) x->time_offset_s -= dx(L.toff);
}

FilterState InjectError(const StateLayout& L, const FilterState& truth, const Eigen::VectorXd& dx) {
  FilterState x = truth;
  const geodesy::Radii R = geodesy::RadiiOfCurvature(truth.lat);
  x.lat += dx(StateLayout::kPos + 1) / (R.M + truth.h);
  x.lon += dx(StateLayout::kPos + 0) / ((R.N + truth.h) * std::cos(truth.lat));
  x.h += dx(StateLayout::kPos + 2);
  x.v_eb_l += dx.segment<3>(StateLayout::kVel);
  x.C_l_b = ExpSO3(-dx.segment<3>(StateLayout::kAtt)) * truth.C_l_b;
  x.b_g += dx.segment<3>(StateLayout::kBg);
  x.b_a += dx.segment<3>(StateLayout::kBa);
  if (L.sg >= 0) {
    x.s_g += dx.segment<3>(L.sg);
    x.s_a += dx.segment<3>(L.sa);
  }
  if (L.lever >= 0) x.l_ba_b += dx.segment<3>(L.lever);
  if (L.toff >= 0) x.time_offset_s += dx(L.toff);
  return x;
}

}  // namespace dgpos::fusion
