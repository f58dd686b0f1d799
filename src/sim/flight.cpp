// Flight planning and exact IMU generation. docs/simulator.md.
#include "dgpos/sim/flight.hpp"

#include <algorithm>
#include <cmath>

#include "dgpos/core/error.hpp"
#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"

namespace dgpos::sim {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// C3 smooth step on [0, 1] (docs/simulator.md eq. (1)): S(0)=0, S(1)=1, S', S'', S''' zero at both ends.
inline double S(double u) { return u * u * u * u * (35.0 + u * (-84.0 + u * (70.0 - 20.0 * u))); }
inline double dS(double u) { return u * u * u * (140.0 + u * (-420.0 + u * (420.0 - 140.0 * u))); }
// Integral of S from 0 to u; S1(1) = 1/2.
inline double S1(double u) { return u * u * u * u * u * (7.0 + u * (-14.0 + u * (10.0 - 2.5 * u))); }

void StepValue(const FlightControls::Step& s, double t, double* v, double* dv) {
  const double u = (t - s.t0) / s.T;
  if (u <= 0.0) return;
  if (u >= 1.0) {
    *v += s.delta;
    return;
  }
  *v += s.delta * S(u);
  *dv += s.delta / s.T * dS(u);
}

/// Integral of a unit rate ramp starting at t0 over Tr (value at t), with its rate and rate derivative.
void RampIntegral(double t0, double Tr, double t, double* psi, double* dpsi, double* ddpsi, double sign) {
  const double u = (t - t0) / Tr;
  if (u <= 0.0) return;
  if (u >= 1.0) {
    *psi += sign * (Tr * 0.5 + (t - t0 - Tr));
    *dpsi += sign;
    return;
  }
  *psi += sign * Tr * S1(u);
  *dpsi += sign * S(u);
  *ddpsi += sign * dS(u) / Tr;
}

constexpr double kPlanDt = 0.05;  // planar planning integration step [s]

}  // namespace

FlightControls::Values FlightControls::At(double t) const {
  Values r{0, 0, 0, 0, 0, 0, psi0, 0, 0};
  for (const auto& s : V) StepValue(s, t, &r.V, &r.dV);
  for (const auto& s : gamma) StepValue(s, t, &r.gamma, &r.dgamma);
  for (const auto& s : alpha) StepValue(s, t, &r.alpha, &r.dalpha);
  for (const auto& q : turns) {
    if (t <= q.t0) continue;
    double psi = 0.0, dpsi = 0.0, ddpsi = 0.0;
    RampIntegral(q.t0, q.Tr, t, &psi, &dpsi, &ddpsi, 1.0);
    RampIntegral(q.t0 + q.Tr + q.Th, q.Tr, t, &psi, &dpsi, &ddpsi, -1.0);
    r.psi += q.rate * psi;
    r.dpsi += q.rate * dpsi;
    r.ddpsi += q.rate * ddpsi;
  }
  return r;
}

Kinematics KinematicsAt(const FlightControls& c, double t) {
  const FlightControls::Values x = c.At(t);
  const double sg = std::sin(x.gamma), cg = std::cos(x.gamma), sp = std::sin(x.psi), cp = std::cos(x.psi);
  Kinematics k;
  // docs/simulator.md eq. (3): velocity along the flight path.
  k.v_eb_l = x.V * Vector3d(cg * sp, cg * cp, sg);
  k.a_l = x.dV * Vector3d(cg * sp, cg * cp, sg) +
          x.V * Vector3d(-sg * x.dgamma * sp + cg * cp * x.dpsi, -sg * x.dgamma * cp - cg * sp * x.dpsi, cg * x.dgamma);
  // eq. (4): coordinated turn, pitch = γ + α.
  const double q = x.V * cg * x.dpsi / kG0;
  const double dq = (x.dV * cg * x.dpsi - x.V * sg * x.dgamma * x.dpsi + x.V * cg * x.ddpsi) / kG0;
  const double roll = std::atan(q), droll = dq / (1.0 + q * q);
  const double pitch = x.gamma + x.alpha, dpitch = x.dgamma + x.dalpha;
  const double yaw = -x.psi, dyaw = -x.dpsi;
  const Matrix3d R2t = R2(roll).transpose(), R1t = R1(pitch).transpose();
  k.C_l_b = R3(yaw) * R1(pitch) * R2(roll);
  // eq. (5): body rate of the thesis Euler sequence.
  k.omega_lb_b = R2t * R1t * Vector3d(0, 0, dyaw) + R2t * Vector3d(dpitch, 0, 0) + Vector3d(0, droll, 0);
  return k;
}

namespace {

/// Position rates (lat', lon', h') for velocity v at (lat, h).
Vector3d PosRate(double lat, double h, const Vector3d& v) {
  const geodesy::Radii r = geodesy::RadiiOfCurvature(lat);
  return {v.y() / (r.M + h), v.x() / ((r.N + h) * std::cos(lat)), v.z()};
}

/// Sensor outputs at an instant (docs/simulator.md eq. (6)).
void Sensors(const Kinematics& k, double lat, double h, Vector3d* omega_ib_b, Vector3d* f_ib_b) {
  const Vector3d w_ie = geodesy::omega_ie_l(lat);
  const Vector3d w_el = geodesy::omega_el_l(lat, h, k.v_eb_l);
  const Matrix3d C_b_l = k.C_l_b.transpose();
  *omega_ib_b = k.omega_lb_b + C_b_l * (w_ie + w_el);
  *f_ib_b = C_b_l * (k.a_l + (2.0 * w_ie + w_el).cross(k.v_eb_l) - geodesy::NormalGravity_l(lat, h));
}

}  // namespace

void GenerateImu(const FlightControls& c, const Scenario& s, double t0_s, int64_t step_ns, size_t n, Trajectory* truth,
                 ImuSeries* imu, const ProgressFn& progress) {
  const double dt = static_cast<double>(step_ns) * 1e-9;
  const int64_t t0_ns = static_cast<int64_t>(std::llround(t0_s * 1e9));
  // Position at t0: integrate from the start of the static (the aircraft is at rest before it).
  const double lat0 = s.plan.site_lat, lon0 = s.plan.site_lon;
  geodesy::Geodetic start_pos = geodesy::FromEnuOffset({lat0, lon0, s.plan.ground_h_m},
                                                        {s.plan.airport_east_m, s.plan.airport_north_m, 0.0});
  start_pos.h = s.plan.ground_h_m;
  Vector3d p(start_pos.lat, start_pos.lon, start_pos.h);
  if (t0_ns > 0) {
    // Bring the position to t0 (RK4 at the same step).
    double t = 0.0;
    const double tend = t0_ns * 1e-9;
    while (t < tend - 1e-12) {
      const double h = std::min(dt, tend - t);
      auto f = [&](double tt, const Vector3d& y) { return PosRate(y.x(), y.z(), KinematicsAt(c, tt).v_eb_l); };
      const Vector3d k1 = f(t, p), k2 = f(t + h / 2, p + h / 2 * k1), k3 = f(t + h / 2, p + h / 2 * k2),
                     k4 = f(t + h, p + h * k3);
      p += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      t += h;
    }
  }
  truth->records.clear();
  truth->records.reserve(n + 1);
  imu->samples.clear();
  imu->samples.reserve(n);
  imu->nominal_rate_hz = 1.0 / dt;
  auto record = [&](int64_t t_ns, const Kinematics& k, const Vector3d& pos) {
    TrajectoryRecord r;
    r.t = s.start + t_ns;
    r.lat_rad = pos.x();
    r.lon_rad = pos.y();
    r.h_m = pos.z();
    r.v_eb_l = k.v_eb_l;
    r.C_l_b = k.C_l_b;
    truth->records.push_back(r);
  };
  double t = t0_ns * 1e-9;
  Kinematics k0 = KinematicsAt(c, t);
  Vector3d w0, f0;
  Sensors(k0, p.x(), p.z(), &w0, &f0);
  record(t0_ns, k0, p);
  Vector3d rate0 = PosRate(p.x(), p.z(), k0.v_eb_l);
  const size_t report_every = std::max<size_t>(1, n / 200);
  for (size_t i = 1; i <= n; ++i) {
    const int64_t t1_ns = t0_ns + static_cast<int64_t>(i) * step_ns;
    const double t1 = t1_ns * 1e-9;
    const double tm = t + 0.5 * dt;
    const Kinematics km = KinematicsAt(c, tm), k1 = KinematicsAt(c, t1);
    // RK4 of the curvilinear position (velocity analytic, docs/simulator.md eq. (2)).
    const Vector3d r2 = PosRate(p.x() + 0.5 * dt * rate0.x(), p.z() + 0.5 * dt * rate0.z(), km.v_eb_l);
    const Vector3d r3 = PosRate(p.x() + 0.5 * dt * r2.x(), p.z() + 0.5 * dt * r2.z(), km.v_eb_l);
    const Vector3d r4 = PosRate(p.x() + dt * r3.x(), p.z() + dt * r3.z(), k1.v_eb_l);
    const Vector3d p1 = p + dt / 6.0 * (rate0 + 2.0 * r2 + 2.0 * r3 + r4);
    const Vector3d rate1 = PosRate(p1.x(), p1.z(), k1.v_eb_l);
    // Cubic Hermite mid-point position for the Earth terms of the mid node.
    const Vector3d pm = 0.5 * (p + p1) + dt / 8.0 * (rate0 - rate1);
    Vector3d wm, fm, w1, f1;
    Sensors(km, pm.x(), pm.z(), &wm, &fm);
    Sensors(k1, p1.x(), p1.z(), &w1, &f1);
    // Simpson's rule for the increments (eq. (7)).
    ImuSample smp;
    smp.t = s.start + t1_ns;
    smp.dtheta_b = dt / 6.0 * (w0 + 4.0 * wm + w1);
    smp.dv_b = dt / 6.0 * (f0 + 4.0 * fm + f1);
    imu->samples.push_back(smp);
    record(t1_ns, k1, p1);
    p = p1;
    rate0 = rate1;
    w0 = w1;
    f0 = f1;
    t = t1;
    if (progress && i % report_every == 0) progress(static_cast<double>(i) / static_cast<double>(n));
  }
}

namespace {

/// Planner: builds the controls forward in time, tracking an approximate position in the
/// site's local plane (x east, y north [m]) and the height.
class Planner {
 public:
  explicit Planner(const FlightPlan& p) : plan_(p) {}
  FlightControls c;
  double t = 0.0;            // planning cursor [s]
  double x = 0.0, y = 0.0;   // plane position [m]
  double h = 0.0;            // ellipsoidal height [m]

  /// Integrate the plane state from the cursor to t_new with the current controls.
  void AdvanceTo(double t_new) {
    while (t < t_new - 1e-9) {
      const double dt = std::min(kPlanDt, t_new - t);
      const auto a = c.At(t), b = c.At(t + dt), m = c.At(t + 0.5 * dt);
      auto vel = [](const FlightControls::Values& v) {
        return Vector3d(v.V * std::cos(v.gamma) * std::sin(v.psi), v.V * std::cos(v.gamma) * std::cos(v.psi),
                        v.V * std::sin(v.gamma));
      };
      const Vector3d d = dt / 6.0 * (vel(a) + 4.0 * vel(m) + vel(b));
      x += d.x();
      y += d.y();
      h += d.z();
      t += dt;
    }
  }
  double Speed() const { return c.At(t).V; }
  double Heading() const { return c.At(t).psi; }

  void ChangeSpeed(double v_new, double T) {
    c.V.push_back({t, T, v_new - Speed()});
  }
  /// Turn by `angle` [rad] (positive right) at the bank limit; returns its duration.
  double TurnDuration(double angle) const {
    const double r = kG0 * std::tan(plan_.max_bank) / std::max(Speed(), 1.0);
    // Short turns keep the roll-in time and lower the rate (AddTurn).
    const double Tr = plan_.roll_in_s, Th = std::max(0.0, std::abs(angle) / r - Tr);
    return 2.0 * Tr + Th;
  }
  void AddTurn(double t0, double angle) {
    if (std::abs(angle) < 1e-12) return;
    const double r = kG0 * std::tan(plan_.max_bank) / std::max(Speed(), 1.0);
    double Tr = plan_.roll_in_s, Th = std::abs(angle) / r - Tr, rate = r;
    if (Th < 0.0) {
      Th = 0.0;
      rate = std::abs(angle) / Tr;
    }
    c.turns.push_back({t0, Tr, Th, angle > 0 ? rate : -rate});
  }
  /// Turn and advance the cursor to its end.
  void Turn(double angle) {
    AddTurn(t, angle);
    AdvanceTo(t + TurnDuration(angle));
  }
  void Straight(double dist) { AdvanceTo(t + std::max(0.0, dist) / std::max(Speed(), 1.0)); }

  /// End point of a trial maneuver (turn a1, straight L, turn a2) in the frame of the current
  /// heading: along, lateral (right positive). No side effect.
  Eigen::Vector2d Trial(double a1, double L, double a2) const {
    Planner p = *this;
    p.Turn(a1);
    p.Straight(L);
    p.Turn(a2);
    const double dx = p.x - x, dy = p.y - y, psi = Heading();
    return {dx * std::sin(psi) + dy * std::cos(psi), dx * std::cos(psi) - dy * std::sin(psi)};
  }

  /// Reverse direction and arrive on the line through (sx, sy) (heading = current + pi)
  /// with at least `run_in` metres of straight flight before reaching it (docs/simulator.md
  /// "Strip transitions"). Returns when the aircraft is at the line start.
  void UTurnTo(double sx, double sy, double run_in) {
    const double psi = Heading();
    const double dxs = sx - x, dys = sy - y;
    const double uS = dxs * std::sin(psi) + dys * std::cos(psi);
    const double d = dxs * std::cos(psi) - dys * std::sin(psi);
    const double sg = d >= 0.0 ? 1.0 : -1.0, ad = std::abs(d);
    double a1 = 0.0, L = 0.0, a2 = kPi;
    const double W1 = std::abs(Trial(0.0, 0.0, sg * kPi).y());
    const double W2 = std::abs(Trial(sg * kPi / 2, 0.0, sg * kPi / 2).y());
    auto width = [&](double b1, double b2) { return sg * Trial(b1, 0.0, b2).y(); };
    if (ad >= W2) {
      a1 = kPi / 2;
      a2 = kPi / 2;
      L = ad - W2;
    } else if (ad >= W1) {
      double lo = 0.0, hi = kPi / 2;
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        (width(sg * mid, sg * (kPi - mid)) < ad ? lo : hi) = mid;
      }
      a1 = 0.5 * (lo + hi);
      a2 = kPi - a1;
    } else {
      double lo = 0.0, hi = 0.75 * kPi;
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        (width(-sg * mid, sg * (kPi + mid)) > ad ? lo : hi) = mid;
      }
      a1 = -0.5 * (lo + hi);
      a2 = kPi + 0.5 * (lo + hi);
    }
    const Eigen::Vector2d end = Trial(sg * a1, L, sg * a2);
    const double run_out = std::max(0.0, uS + run_in - end.x());
    Straight(run_out);
    Turn(sg * a1);
    Straight(L);
    Turn(sg * a2);
    // Now heading psi + pi; fly the run-in to the line start.
    const double psi2 = Heading();
    const double along = (sx - x) * std::sin(psi2) + (sy - y) * std::cos(psi2);
    Straight(along);
  }

 private:
  FlightPlan plan_;
};

}  // namespace

FlightSimulation PlanFlight(const Scenario& s) {
  const FlightPlan& fp = s.plan;
  FlightSimulation out;
  Planner P(fp);
  P.c.psi0 = fp.runway_heading;
  P.x = fp.airport_east_m;
  P.y = fp.airport_north_m;
  P.h = fp.ground_h_m;
  auto at = [&](double ts) { return s.start + static_cast<int64_t>(std::llround(ts * 1e9)); };
  out.static_start = s.start;
  // 1. Static alignment.
  P.AdvanceTo(fp.static_s);
  out.static_end = at(fp.static_s);
  // 2. Taxi and take-off roll.
  P.ChangeSpeed(fp.taxi_speed_mps, 8.0);
  P.AdvanceTo(P.t + 8.0 + fp.taxi_s);
  const double roll_T = std::max(6.0, (fp.rotate_speed_mps - fp.taxi_speed_mps) / 2.0);
  P.ChangeSpeed(fp.rotate_speed_mps, roll_T);
  P.AdvanceTo(P.t + roll_T);
  out.takeoff = at(P.t);
  const double takeoff_t = P.t;
  // 3. Rotation and climb.
  const double gc = std::asin(fp.climb_rate_mps / fp.climb_speed_mps);
  P.c.alpha.push_back({P.t, 4.0, fp.angle_of_attack});
  P.c.gamma.push_back({P.t, 8.0, gc});
  P.ChangeSpeed(fp.climb_speed_mps, 10.0);
  // Height gain V sin(γc) (8 + hold) for symmetric 8-s ramps (plus the speed change, corrected
  // by integrating): solve the hold by two passes.
  const double target_h = fp.ground_h_m + fp.strip_height_agl_m;
  double hold = (target_h - P.h) / (fp.climb_speed_mps * std::sin(gc)) - 8.0;
  for (int pass = 0; pass < 3; ++pass) {
    Planner trial = P;
    trial.c.gamma.push_back({P.t + 8.0 + hold, 8.0, -gc});
    trial.AdvanceTo(P.t + 16.0 + hold);
    hold += (target_h - trial.h) / (fp.climb_speed_mps * std::sin(gc));
  }
  P.c.gamma.push_back({P.t + 8.0 + hold, 8.0, -gc});
  P.AdvanceTo(P.t + 16.0 + hold);
  P.ChangeSpeed(fp.strip_speed_mps, 15.0);
  P.AdvanceTo(P.t + 15.0);
  // 4. Figure-eights.
  for (int i = 0; i < fp.figure_eights; ++i) {
    P.Turn(kTwoPi);
    P.Turn(-kTwoPi);
  }
  // 5. Strips.
  const double H = fp.strip_heading;
  const Eigen::Vector2d u(std::sin(H), std::cos(H)), v(std::cos(H), -std::sin(H));
  const int nlines = static_cast<int>(fp.line_lengths_m.size());
  auto line_end = [&](int line, bool forward, bool start) {
    const double off = (line - 0.5 * (nlines - 1)) * fp.strip_spacing_m;
    const double half = 0.5 * fp.line_lengths_m[static_cast<size_t>(line)];
    const double sgn = (forward == start) ? -1.0 : 1.0;
    return Eigen::Vector2d(v * off + u * (sgn * half));
  };
  // Turn parallel to the first strip, opposite direction, then reverse onto it.
  {
    const double want = WrapPi(H + kPi - P.Heading());
    P.Turn(want);
  }
  for (size_t i = 0; i < fp.strip_order.size(); ++i) {
    const int line = fp.strip_order[i];
    const bool forward = (i % 2 == 0);
    const Eigen::Vector2d a = line_end(line, forward, true), b = line_end(line, forward, false);
    // The aircraft flies opposite to this strip's direction now (true by construction).
    P.UTurnTo(a.x(), a.y(), fp.run_in_m);
    StripWindow w;
    w.start = at(P.t);
    w.line = line;
    w.heading = Wrap2Pi(forward ? H : H + kPi);
    w.h_m = P.h;
    P.Straight((b - a).norm());
    w.end = at(P.t);
    out.strips.push_back(w);
  }
  // 6. Return and descent towards the airfield.
  P.Straight(fp.run_in_m);
  {
    const double bearing = std::atan2(fp.airport_east_m - P.x, fp.airport_north_m - P.y);
    P.Turn(WrapPi(bearing - P.Heading()));
  }
  P.ChangeSpeed(fp.approach_speed_mps, 15.0);
  P.AdvanceTo(P.t + 15.0);
  const double gd = std::asin(fp.descent_rate_mps / fp.approach_speed_mps);
  double dhold = (P.h - fp.ground_h_m) / (fp.approach_speed_mps * std::sin(gd)) - 8.0;
  for (int pass = 0; pass < 3; ++pass) {
    Planner trial = P;
    trial.c.gamma.push_back({P.t, 8.0, -gd});
    trial.c.gamma.push_back({P.t + 8.0 + dhold, 8.0, gd});
    trial.AdvanceTo(P.t + 16.0 + dhold);
    dhold += (trial.h - fp.ground_h_m) / (fp.approach_speed_mps * std::sin(gd));
  }
  P.c.gamma.push_back({P.t, 8.0, -gd});
  P.c.gamma.push_back({P.t + 8.0 + dhold, 8.0, gd});
  P.AdvanceTo(P.t + 16.0 + dhold);
  out.landing = at(P.t);
  P.c.alpha.push_back({P.t, 4.0, -fp.angle_of_attack});
  const double stop_T = std::max(8.0, fp.approach_speed_mps / 1.5);
  P.ChangeSpeed(0.0, stop_T);
  P.AdvanceTo(P.t + stop_T + fp.final_static_s);
  out.end = at(P.t);
  (void)takeoff_t;
  // Vibration: engines on from the end of the static (or the start) to the end.
  const GpsTime engines_on = fp.static_engines_on ? s.start : out.static_end;
  out.vibration.push_back({engines_on, out.takeoff, s.imu.vibration_ground_scale});
  out.vibration.push_back({out.takeoff, out.landing, 1.0});
  out.vibration.push_back({out.landing, out.end + 1, s.imu.vibration_ground_scale});
  out.controls = P.c;
  return out;
}

FlightSimulation SimulateFlight(const Scenario& s, const ProgressFn& progress) {
  std::string why;
  DGPOS_CHECK(s.Validate(&why));  // programmer error: io::ScenarioFromConfig validates user input
  FlightSimulation out = PlanFlight(s);
  const int64_t step_ns = static_cast<int64_t>(std::llround(1e9 / s.imu_rate_hz));
  const size_t n = static_cast<size_t>((out.end - s.start) / step_ns);
  const bool delayed = s.imu.delay_s != 0.0;
  auto part = [&](double a, double b) -> ProgressFn {
    if (!progress) return {};
    return [=](double f) { progress(a + (b - a) * f); };
  };
  GenerateImu(out.controls, s, 0.0, step_ns, n, &out.truth, &out.imu_ideal, part(0.0, delayed ? 0.45 : 0.9));
  out.truth.reference_point = "IMU centre";
  out.truth.comments.push_back("dgpos simulate: scenario " + s.name + ", seed " + std::to_string(s.seed));
  ImuSeries sensed = out.imu_ideal;
  if (delayed) {
    // The sensor output tagged t measures the motion over (t_prev - d, t - d] (docs/simulator.md "Delay").
    Trajectory unused;
    ImuSeries shifted;
    GenerateImu(out.controls, s, -s.imu.delay_s, step_ns, n, &unused, &shifted, part(0.45, 0.9));
    for (size_t i = 0; i < n; ++i) shifted.samples[i].t = out.imu_ideal.samples[i].t;
    sensed = shifted;
  }
  out.imu = ApplyImuErrors(sensed, s.imu, s.seed, out.vibration);
  if (progress) progress(1.0);
  return out;
}

}  // namespace dgpos::sim
