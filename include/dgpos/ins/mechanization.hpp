#pragma once
/// @file
/// Strapdown INS mechanization in the local-level frame l = ENU on the WGS-84 ellipsoid
/// (thesis eq. 2.4), body b = RFU. Derivation, error budget and the sign conventions of the
/// corrections: docs/ins.md. This header is a stable API (the closed-loop filter in fusion
/// builds on it): extend, do not rename.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dgpos/core/imu.hpp"
#include "dgpos/core/time.hpp"
#include "dgpos/core/trajectory.hpp"

namespace dgpos::ins {

/// Navigation state of the IMU centre at epoch t.
struct NavState {
  GpsTime t;
  double lat = 0.0, lon = 0.0, h = 0.0;                 ///< WGS-84 geodetic [rad, rad, m]
  Eigen::Vector3d v_eb_l = Eigen::Vector3d::Zero();     ///< velocity w.r.t. Earth [m/s], l = ENU
  Eigen::Matrix3d C_l_b = Eigen::Matrix3d::Identity();  ///< attitude, b = RFU, l = ENU
};

/// Options of the mechanization. Defaults: free-inertial, two-sample coning and sculling.
struct MechanizerOptions {
  /// Two-sample coning correction of the attitude increment (docs/ins.md eq. (8)).
  bool coning = true;
  /// Rotation (0.5 dθ×dv) and two-sample sculling correction of dv (docs/ins.md eq. (5)).
  bool sculling = true;
  /// Largest accepted step [s]; a longer one is a data gap and Step() refuses it.
  double max_dt_s = 1.0;
  /// Optional height aiding (docs/ins.md section "Vertical channel"): a second-order loop
  /// pulling h towards `aiding_height_m` with natural period `aiding_period_s` (critically
  /// damped). Unset (default) = pure free-inertial, whose vertical channel diverges with
  /// time constant sqrt(R/2g) ≈ 9.5 min.
  std::optional<double> aiding_height_m;
  double aiding_period_s = 100.0;

  /// True when the options are consistent; otherwise false and `why` names the constraint.
  bool Validate(std::string* why) const;
};

/// What the last Step() used, as a filter's F and G matrices need it (all at the middle of
/// the step, the point the discrete propagation is accurate to second order about).
struct StepInfo {
  double dt = 0.0;                                       ///< step [s]
  Eigen::Vector3d omega_ib_b = Eigen::Vector3d::Zero();  ///< mean angular rate dθ/dt [rad/s], b
  Eigen::Vector3d f_ib_b = Eigen::Vector3d::Zero();      ///< mean specific force dv/dt [m/s^2], b
  Eigen::Vector3d f_ib_l = Eigen::Vector3d::Zero();      ///< the same resolved in l (mid-step attitude) [m/s^2]
  Eigen::Vector3d omega_ie_l = Eigen::Vector3d::Zero();  ///< Earth rate [rad/s], l
  Eigen::Vector3d omega_el_l = Eigen::Vector3d::Zero();  ///< transport rate [rad/s], l
  Eigen::Vector3d g_l = Eigen::Vector3d::Zero();         ///< normal gravity [m/s^2], l
  Eigen::Matrix3d C_l_b = Eigen::Matrix3d::Identity();   ///< mid-step attitude
};

/// Why a step was refused.
enum class StepStatus {
  kOk,
  kNonPositiveDt,  ///< sample tag <= state epoch (duplicate or backwards time)
  kGap,            ///< dt > max_dt_s
};

/// Strapdown mechanization: advances a NavState by one IMU increment sample.
///
/// Algorithm (docs/ins.md): velocity first with the previous attitude (rotation + two-sample
/// sculling, l-frame rotation over the step, Coriolis and gravity at the extrapolated
/// mid-point), then curvilinear position (trapezoid in velocity, radii at the mid latitude),
/// then attitude (two-sample coning in b, Earth + transport rotation of l at the mid-point).
/// Accuracy: mechanizing exact increments of the simulated 57-min default flight at 64 Hz
/// closes to 6.8 mm horizontally, 2 mm vertically, 0.0005" (src/sim/flight_test.cpp); 1 h
/// static: 0 drift (src/ins/mechanization_test.cpp). Cost: 0.33 µs per step
/// (bench/ins_bench.cpp).
class Mechanizer {
 public:
  explicit Mechanizer(const NavState& initial, const MechanizerOptions& options = {});

  /// Advance by one sample covering (state().t, s.t]; s.dtheta_b [rad] and s.dv_b [m/s] are
  /// in b = RFU. Refuses (state unchanged) when dt <= 0 or dt > max_dt_s. Steps of varying
  /// length are fine: the previous increments are rescaled to the current step for the
  /// two-sample terms.
  StepStatus Step(const ImuSample& s);

  const NavState& state() const { return state_; }
  const StepInfo& last_step() const { return last_; }
  const MechanizerOptions& options() const { return options_; }

  /// Replace the whole state (e.g. after a filter update). Keeps the increment history (the
  /// next step's coning/sculling terms use the previous sample); the next step's Earth terms
  /// are then taken at the start instead of the extrapolated mid-point.
  void SetState(const NavState& s) {
    state_ = s;
    have_prev_state_ = false;
  }
  /// Closed-loop corrections, each ADDED to the state (the filter chooses signs):
  /// position by an offset in the local ENU frame [m] (converted with M+h and (N+h) cos lat),
  void CorrectPosition(const Eigen::Vector3d& d_enu_m);
  /// velocity by dv_l [m/s] (v_eb_l += dv_l),
  /// (The corrections also shift the state one step back, so the mid-point extrapolation of
  /// the next step is not disturbed by the jump.)
  void CorrectVelocity(const Eigen::Vector3d& dv_l) {
    state_.v_eb_l += dv_l;
    prev_v_eb_l_ += dv_l;
  }
  /// attitude by a small rotation rot_l [rad] resolved in l: C_l_b <- Exp(rot_l) * C_l_b.
  /// (If the filter's misalignment psi is defined by C_l_b_computed = (I - [psi×]) C_l_b_true,
  /// the correction is rot_l = +psi.)
  void CorrectAttitude(const Eigen::Vector3d& rot_l);
  /// Forget the previous increments (after a gap or a reset): the next step has no two-sample
  /// terms.
  void ResetHistory() { have_prev_ = false; }
  /// Set the time tag without moving (e.g. to start at the first sample of a record).
  void SetTime(GpsTime t) { state_.t = t; }

 private:
  NavState state_;
  MechanizerOptions options_;
  StepInfo last_;
  bool have_prev_ = false;
  Eigen::Vector3d prev_dtheta_b_ = Eigen::Vector3d::Zero(), prev_dv_b_ = Eigen::Vector3d::Zero();
  double prev_dt_ = 0.0;
  Eigen::Vector3d prev_v_eb_l_ = Eigen::Vector3d::Zero();  ///< velocity one step back (extrapolation)
  double prev_lat_ = 0.0, prev_h_ = 0.0;
  bool have_prev_state_ = false;
  // Gravity linearisation (see Gravity()).
  Eigen::Vector3d Gravity(double lat, double h);
  bool have_gravity_ = false;
  double g_lat0_ = 0.0, g_h0_ = 0.0;
  Eigen::Vector3d g0_ = Eigen::Vector3d::Zero(), dg_dh_ = Eigen::Vector3d::Zero(), dg_dlat_ = Eigen::Vector3d::Zero();
};

/// NavState of a trajectory record (sd dropped) and back (no sd).
NavState NavStateFromRecord(const TrajectoryRecord& r);
TrajectoryRecord RecordFromNavState(const NavState& s);

/// Convenience: mechanize a whole series from `initial` (whose t must be before the first
/// sample, or equal to it, in which case the first sample only sets the time). Returns one
/// state per accepted sample; stops at the first refused sample and reports its index in
/// `failed_index` (or -1). Numeric: no printing.
std::vector<NavState> MechanizeSeries(const NavState& initial, const ImuSeries& imu,
                                      const MechanizerOptions& options, long* failed_index = nullptr);

}  // namespace dgpos::ins
