// Strapdown step in the local-level frame: docs/fusion.md sec. 1 (thesis eq. 2.4).
#include "dgpos/fusion/nav_state.hpp"

#include <cmath>

#include "dgpos/core/rotation.hpp"
#include "dgpos/geodesy/wgs84.hpp"

namespace dgpos::fusion {

using Eigen::Matrix3d;
using Eigen::Vector3d;

void CorrectIncrements(const NavState& x, const ImuSample& raw, double dt, Vector3d* dtheta_b, Vector3d* dv_b) {
  // measured = (1 + s) true + b  ->  true = (measured - b dt) / (1 + s)
  *dtheta_b = (raw.dtheta_b - x.b_g * dt).cwiseQuotient(Vector3d::Ones() + x.s_g);
  *dv_b = (raw.dv_b - x.b_a * dt).cwiseQuotient(Vector3d::Ones() + x.s_a);
}

void Strapdown::Step(GpsTime t, const Vector3d& dth, const Vector3d& dv, NavState* x) {
  const double dt = SecondsBetween(t, x->t);
  const Vector3d pdth = have_prev_ ? prev_dtheta_ : Vector3d::Zero();
  const Vector3d pdv = have_prev_ ? prev_dv_ : Vector3d::Zero();

  // Rates at the start of the interval (docs/fusion.md eq. 1.2); the mid-point value is
  // extrapolated from them to first order in dt.
  const geodesy::Radii R0 = geodesy::RadiiOfCurvature(x->lat);
  const Vector3d w_ie = geodesy::omega_ie_l(x->lat);
  const Vector3d w_el = geodesy::omega_el_l(x->lat, x->h, x->v_eb_l);
  const Vector3d g_l = geodesy::NormalGravity_l(x->lat, x->h);

  // Velocity: rotation + sculling compensation (eq. 1.3), frame rotation over dt (eq. 1.4).
  const Vector3d dv_rot = 0.5 * dth.cross(dv);
  const Vector3d dv_scul = (pdth.cross(dv) + pdv.cross(dth)) / 12.0;
  const Vector3d zeta = (w_ie + w_el) * dt;
  const Vector3d dv_f_l = (Matrix3d::Identity() - 0.5 * Skew(zeta)) * x->C_l_b * (dv + dv_rot + dv_scul);
  const Vector3d dv_gc = (g_l - (2.0 * w_ie + w_el).cross(x->v_eb_l)) * dt;
  const Vector3d v_new = x->v_eb_l + dv_f_l + dv_gc;

  // Position: trapezoid in velocity, radii at the mid height/latitude (eq. 1.5).
  const Vector3d v_mid = 0.5 * (x->v_eb_l + v_new);
  const double h_new = x->h + v_mid.z() * dt;
  const double h_mid = 0.5 * (x->h + h_new);
  const double lat_new = x->lat + v_mid.y() / (R0.M + h_mid) * dt;
  const double lat_mid = 0.5 * (x->lat + lat_new);
  const geodesy::Radii Rm = geodesy::RadiiOfCurvature(lat_mid);
  const double lon_new = x->lon + v_mid.x() / ((Rm.N + h_mid) * std::cos(lat_mid)) * dt;

  // Attitude: coning-corrected body rotation vector (eq. 1.6), l-frame rotation at mid point.
  const Vector3d phi_b = dth + pdth.cross(dth) / 12.0;
  const Vector3d zeta_mid =
      (geodesy::omega_ie_l(lat_mid) + geodesy::omega_el_l(lat_mid, h_mid, v_mid)) * dt;
  x->C_l_b = ExpSO3(-zeta_mid) * x->C_l_b * ExpSO3(phi_b);
  if (++steps_ % 1000 == 0) x->C_l_b = Orthonormalize(x->C_l_b);

  x->v_eb_l = v_new;
  x->lat = lat_new;
  x->lon = lon_new;
  x->h = h_new;
  x->t = t;
  prev_dtheta_ = dth;
  prev_dv_ = dv;
  have_prev_ = true;
}

}  // namespace dgpos::fusion
