#pragma once
/// @file
/// The flight simulator: a C2-smooth (in fact C3 in the controls) trajectory on WGS-84 from a
/// flight plan, exact IMU increments for it, and the erroneous IMU output of a grade.
/// docs/simulator.md; the mechanization it is consistent with: docs/ins.md.
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "dgpos/core/imu.hpp"
#include "dgpos/core/time.hpp"
#include "dgpos/core/trajectory.hpp"
#include "dgpos/sim/imu_errors.hpp"
#include "dgpos/sim/scenario.hpp"

namespace dgpos {
/// Fraction done in [0, 1] (the same type as dgpos/io/progress.hpp's).
using ProgressFn = std::function<void(double fraction)>;
}  // namespace dgpos

namespace dgpos::sim {

/// One photogrammetric strip as flown.
struct StripWindow {
  GpsTime start, end;
  double heading = 0.0;  ///< [rad] clockwise from north
  double h_m = 0.0;      ///< ellipsoidal height [m]
  int line = 0;          ///< line number in FlightPlan::line_lengths_m
};

/// Piecewise-smooth controls of the aircraft (docs/simulator.md "Controls"): ground speed
/// V, flight-path angle γ, angle of attack α and heading ψ, each a sum of C3 smooth steps
/// (heading: of smooth turn-rate trapezoids). Roll follows from the coordinated-turn
/// condition tan φ = V cos γ ψ' / g0; pitch = γ + α.
class FlightControls {
 public:
  /// A smooth change of a channel by `delta` over [t0, t0 + T] (t in s from the start).
  struct Step {
    double t0, T, delta;
  };
  /// A turn: rate ramps 0 -> rate over Tr, holds Th, ramps back over Tr. Heading change
  /// rate * (Tr + Th).
  struct Turn {
    double t0, Tr, Th, rate;
  };
  double psi0 = 0.0;
  std::vector<Step> V, gamma, alpha;
  std::vector<Turn> turns;

  /// Channel values and derivatives at t [s].
  struct Values {
    double V, dV, gamma, dgamma, alpha, dalpha, psi, dpsi, ddpsi;
  };
  Values At(double t) const;
};

/// Kinematics of the IMU at one instant (docs/simulator.md eq. (3)-(6)).
struct Kinematics {
  Eigen::Vector3d v_eb_l, a_l;           ///< velocity and its time derivative in l [m/s, m/s^2]
  Eigen::Matrix3d C_l_b;                 ///< attitude
  Eigen::Vector3d omega_lb_b;            ///< body rate w.r.t. l [rad/s]
};
Kinematics KinematicsAt(const FlightControls& c, double t);

/// What SimulateFlight returns.
struct FlightSimulation {
  Trajectory truth;          ///< IMU-centre truth at every IMU tag (first record = start)
  ImuSeries imu_ideal;       ///< exact increments, tags = truth tags from the second on
  ImuSeries imu;             ///< with the scenario's errors (including the output delay)
  std::vector<StripWindow> strips;
  GpsTime static_start, static_end;   ///< the static alignment window
  GpsTime takeoff, landing, end;
  std::vector<VibrationWindow> vibration;
  FlightControls controls;   ///< for evaluating the motion at any instant (KinematicsAt)
};

/// Plan the controls for a flight plan (no trajectory yet). Also fills the strip windows,
/// static window, take-off and landing times. docs/simulator.md "Flight plan".
FlightSimulation PlanFlight(const Scenario& s);

/// Simulate the whole flight: plan, integrate the trajectory on WGS-84 (RK4 in the
/// curvilinear position, the velocity and attitude analytic), exact increments by Simpson's
/// rule over each IMU interval (docs/simulator.md eq. (7)), errors of the scenario's IMU.
/// Mechanizing imu_ideal (docs/ins.md) closes on truth to mm over the default flight.
/// Deterministic in scenario.seed.
FlightSimulation SimulateFlight(const Scenario& s, const ProgressFn& progress = {});

/// Exact increments and truth for `n` IMU intervals of `step_ns` after `t0` (t in s from the
/// scenario start, may be negative: the aircraft is at rest before the start). For tests and
/// for the delayed sensor.
void GenerateImu(const FlightControls& c, const Scenario& s, double t0_s, int64_t step_ns, size_t n,
                 Trajectory* truth, ImuSeries* imu, const ProgressFn& progress = {});

}  // namespace dgpos::sim
