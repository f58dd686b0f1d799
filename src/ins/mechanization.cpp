// Strapdown mechanization in l = ENU (thesis eq. 2.4). Derivation: docs/ins.md.
#include "dgpos/ins/mechanization.hpp"

#include <cmath>

#include "dgpos/core/error.hpp"
#include "dgpos/core/rotation.hpp"
#include "dgpos/geodesy/wgs84.hpp"

namespace dgpos::ins {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using geodesy::kA;
using geodesy::kE2;
using geodesy::kOmegaIe;

/// Earth-model quantities at one point (docs/ins.md eq. (2)-(4)).
struct EarthAt {
  double M, N, coslat, tanlat;
  Vector3d omega_ie_l, omega_el_l;
};

EarthAt Earth(double lat, double h, const Vector3d& v_eb_l) {
  const double s = std::sin(lat), c = std::cos(lat);
  const double w2 = 1.0 - kE2 * s * s;
  const double w = std::sqrt(w2);
  EarthAt e;
  e.N = kA / w;
  e.M = kA * (1.0 - kE2) / (w2 * w);
  e.coslat = c;
  e.tanlat = s / c;
  e.omega_ie_l = Vector3d(0.0, kOmegaIe * c, kOmegaIe * s);
  const double Nh = e.N + h;
  e.omega_el_l = Vector3d(-v_eb_l.y() / (e.M + h), v_eb_l.x() / Nh, v_eb_l.x() * s / (c * Nh));
  return e;
}

}  // namespace

Eigen::Vector3d Mechanizer::Gravity(double lat, double h) {
  // Normal gravity (geodesy::NormalGravity_l, exact) linearised about the last evaluation
  // point and re-evaluated beyond 5 m in height or 2e-5 rad (130 m) in latitude: the
  // neglected second-order terms are below 1e-10 m/s^2 (docs/ins.md eq. (6)).
  if (!have_gravity_ || std::abs(h - g_h0_) > 5.0 || std::abs(lat - g_lat0_) > 2e-5) {
    g_lat0_ = lat;
    g_h0_ = h;
    g0_ = geodesy::NormalGravity_l(lat, h);
    dg_dh_ = (geodesy::NormalGravity_l(lat, h + 1.0) - geodesy::NormalGravity_l(lat, h - 1.0)) * 0.5;
    dg_dlat_ = (geodesy::NormalGravity_l(lat + 1e-5, h) - geodesy::NormalGravity_l(lat - 1e-5, h)) * (0.5 / 1e-5);
    have_gravity_ = true;
  }
  return g0_ + dg_dh_ * (h - g_h0_) + dg_dlat_ * (lat - g_lat0_);
}

bool MechanizerOptions::Validate(std::string* why) const {
  auto fail = [&](const char* w) {
    if (why) *why = w;
    return false;
  };
  if (!(max_dt_s > 0.0)) return fail("max_dt_s must be > 0");
  if (aiding_height_m && !std::isfinite(*aiding_height_m)) return fail("aiding_height_m must be finite");
  if (aiding_height_m && !(aiding_period_s > 0.0)) return fail("aiding_period_s must be > 0");
  return true;
}

Mechanizer::Mechanizer(const NavState& initial, const MechanizerOptions& options)
    : state_(initial), options_(options) {
  std::string why;
  DGPOS_CHECK(options_.Validate(&why));  // programmer error: validate user options before
}

StepStatus Mechanizer::Step(const ImuSample& s) {
  const int64_t dt_ns = s.t - state_.t;
  if (dt_ns <= 0) return StepStatus::kNonPositiveDt;
  const double dt = static_cast<double>(dt_ns) * 1e-9;
  if (dt > options_.max_dt_s) return StepStatus::kGap;

  const Vector3d& dtheta = s.dtheta_b;
  const Vector3d& dv = s.dv_b;
  Vector3d dtheta_p = Vector3d::Zero(), dv_p = Vector3d::Zero();
  if (have_prev_) {
    const double r = dt / prev_dt_;
    dtheta_p = prev_dtheta_b_ * r;
    dv_p = prev_dv_b_ * r;
  }

  const NavState old = state_;

  // --- Velocity (docs/ins.md eq. (5)-(7)): Earth terms at the extrapolated mid-point.
  Vector3d v_mid = old.v_eb_l;
  double lat_mid = old.lat, h_mid = old.h;
  if (have_prev_state_) {
    const double r = 0.5 * dt / prev_dt_;
    v_mid += r * (old.v_eb_l - prev_v_eb_l_);
    lat_mid += r * (old.lat - prev_lat_);
    h_mid += r * (old.h - prev_h_);
  }
  const EarthAt e1 = Earth(lat_mid, h_mid, v_mid);
  const Vector3d g_l = Gravity(lat_mid, h_mid);
  const Vector3d zeta1 = (e1.omega_ie_l + e1.omega_el_l) * dt;

  Vector3d dv_fb_b = dv;
  if (options_.sculling) {
    const Vector3d rot = dtheta.cross(dv);
    dv_fb_b += 0.5 * rot + dtheta.cross(rot) / 6.0 + (dtheta_p.cross(dv) + dv_p.cross(dtheta)) / 12.0;
  }
  const Vector3d C_dv = old.C_l_b * dv_fb_b;
  const Vector3d dv_f_l = C_dv - 0.5 * zeta1.cross(C_dv);
  const Vector3d dv_cor_l = (g_l - (2.0 * e1.omega_ie_l + e1.omega_el_l).cross(v_mid)) * dt;
  Vector3d v_new = old.v_eb_l + dv_f_l + dv_cor_l;

  // Optional height aiding (docs/ins.md "Vertical channel"): critically damped 2nd-order loop.
  double aid_dh = 0.0;
  if (options_.aiding_height_m) {
    const double wn = 2.0 * 3.14159265358979323846 / options_.aiding_period_s;
    const double err = old.h - *options_.aiding_height_m;
    v_new.z() -= wn * wn * err * dt;
    aid_dh = -2.0 * wn * err * dt;
  }

  // --- Position (docs/ins.md eq. (9)): trapezoid in velocity, radii at the mid-point.
  const double h_new = old.h + 0.5 * (old.v_eb_l.z() + v_new.z()) * dt + aid_dh;
  const double h_m = 0.5 * (old.h + h_new);
  const double lat_new = old.lat + 0.5 * (old.v_eb_l.y() + v_new.y()) / (e1.M + h_m) * dt;
  const double lat_m = 0.5 * (old.lat + lat_new);
  const Vector3d v_m = 0.5 * (old.v_eb_l + v_new);
  // The true mid-point differs from the extrapolated one by O(dt^2): the radii and Earth rate
  // of e1 serve (relative error < 1e-12); the transport rate takes the new mid velocity.
  const double lon_new = old.lon + v_m.x() / ((e1.N + h_m) * std::cos(lat_m)) * dt;
  const Vector3d omega_el_m(-v_m.y() / (e1.M + h_m), v_m.x() / (e1.N + h_m), v_m.x() * e1.tanlat / (e1.N + h_m));

  // --- Attitude (docs/ins.md eq. (8), (10)): two-sample coning, l rotation at the mid-point.
  Vector3d phi = dtheta;
  if (options_.coning) phi += dtheta_p.cross(dtheta) / 12.0;
  const Vector3d zeta2 = (e1.omega_ie_l + omega_el_m) * dt;
  const Matrix3d C_new = ExpSO3(-zeta2) * old.C_l_b * ExpSO3(phi);

  // Step record for the filter.
  last_.dt = dt;
  last_.omega_ib_b = dtheta / dt;
  last_.f_ib_b = dv / dt;
  last_.C_l_b = old.C_l_b + 0.5 * old.C_l_b * Skew(phi);  // first order: for F matrices only
  last_.f_ib_l = last_.C_l_b * last_.f_ib_b;
  last_.omega_ie_l = e1.omega_ie_l;
  last_.omega_el_l = omega_el_m;
  last_.g_l = g_l;

  prev_v_eb_l_ = old.v_eb_l;
  prev_lat_ = old.lat;
  prev_h_ = old.h;
  have_prev_state_ = true;
  prev_dtheta_b_ = dtheta;
  prev_dv_b_ = dv;
  prev_dt_ = dt;
  have_prev_ = true;

  state_.t = s.t;
  state_.lat = lat_new;
  state_.lon = lon_new;
  state_.h = h_new;
  state_.v_eb_l = v_new;
  state_.C_l_b = C_new;
  return StepStatus::kOk;
}

void Mechanizer::CorrectPosition(const Eigen::Vector3d& d_enu_m) {
  const geodesy::Radii r = geodesy::RadiiOfCurvature(state_.lat);
  const double dlat = d_enu_m.y() / (r.M + state_.h);
  state_.lon += d_enu_m.x() / ((r.N + state_.h) * std::cos(state_.lat));
  state_.lat += dlat;
  state_.h += d_enu_m.z();
  prev_lat_ += dlat;
  prev_h_ += d_enu_m.z();
}

void Mechanizer::CorrectAttitude(const Eigen::Vector3d& rot_l) { state_.C_l_b = ExpSO3(rot_l) * state_.C_l_b; }

NavState NavStateFromRecord(const TrajectoryRecord& r) {
  NavState s;
  s.t = r.t;
  s.lat = r.lat_rad;
  s.lon = r.lon_rad;
  s.h = r.h_m;
  s.v_eb_l = r.v_eb_l;
  s.C_l_b = r.C_l_b;
  return s;
}

TrajectoryRecord RecordFromNavState(const NavState& s) {
  TrajectoryRecord r;
  r.t = s.t;
  r.lat_rad = s.lat;
  r.lon_rad = s.lon;
  r.h_m = s.h;
  r.v_eb_l = s.v_eb_l;
  r.C_l_b = s.C_l_b;
  return r;
}

std::vector<NavState> MechanizeSeries(const NavState& initial, const ImuSeries& imu, const MechanizerOptions& options,
                                      long* failed_index) {
  if (failed_index) *failed_index = -1;
  std::vector<NavState> out;
  out.reserve(imu.size());
  Mechanizer m(initial, options);
  for (size_t i = 0; i < imu.samples.size(); ++i) {
    const ImuSample& s = imu.samples[i];
    if (i == 0 && s.t == initial.t) continue;  // the first sample only fixes the epoch
    if (m.Step(s) != StepStatus::kOk) {
      if (failed_index) *failed_index = static_cast<long>(i);
      break;
    }
    out.push_back(m.state());
  }
  return out;
}

}  // namespace dgpos::ins
