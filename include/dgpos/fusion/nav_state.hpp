#pragma once
/// @file
/// The filter's nominal state: navigation (position, velocity, attitude of the IMU centre)
/// plus the current estimates of the sensor errors, and the strapdown step that propagates it.
///
/// The strapdown step is a compact local-level (ENU) mechanization (thesis eq. 2.4; two-sample
/// coning and sculling, rotation compensation, Earth and transport rate, normal gravity with
/// height), derived in docs/fusion.md sec. 1. It is the fusion module's own so the filter
/// works before the ins module's Mechanizer (issue 3) is merged; see docs/fusion.md
/// "Relation to the ins module".
#include <Eigen/Core>

#include "dgpos/core/imu.hpp"
#include "dgpos/core/time.hpp"

namespace dgpos::fusion {

struct NavState {
  GpsTime t;
  double lat = 0.0, lon = 0.0, h = 0.0;                 ///< WGS-84 [rad, rad, m]
  Eigen::Vector3d v_eb_l = Eigen::Vector3d::Zero();     ///< [m/s], l = ENU
  Eigen::Matrix3d C_l_b = Eigen::Matrix3d::Identity();  ///< b = RFU
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();        ///< gyro bias [rad/s]
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();        ///< accelerometer bias [m/s^2]
  Eigen::Vector3d s_g = Eigen::Vector3d::Zero();        ///< gyro scale factor [-]
  Eigen::Vector3d s_a = Eigen::Vector3d::Zero();        ///< accelerometer scale factor [-]
  Eigen::Vector3d l_ba_b = Eigen::Vector3d::Zero();     ///< IMU->antenna lever arm [m], b
  double time_offset_s = 0.0;                           ///< GNSS tag = IMU time + offset
};

/// Sensor model: measured = (1 + s) * true + b (+ noise), per axis. Returns the corrected
/// increments (true estimate) for an interval dt [s].
void CorrectIncrements(const NavState& x, const ImuSample& raw, double dt, Eigen::Vector3d* dtheta_b,
                       Eigen::Vector3d* dv_b);

/// Strapdown integration over one IMU interval. Keeps the previous increments for the
/// two-sample coning/sculling terms. Accuracy: with exact increments of a smooth motion the
/// per-step error is O(dt^3); stationary 1 h at 100 Hz drifts < 1 mm (tested).
class Strapdown {
 public:
  /// Advance `x` from x->t to `t` with corrected increments over dt = t - x->t.
  void Step(GpsTime t, const Eigen::Vector3d& dtheta_b, const Eigen::Vector3d& dv_b, NavState* x);
  /// Forget the previous increments (after a gap or a reset).
  void Reset() { have_prev_ = false; }

 private:
  Eigen::Vector3d prev_dtheta_ = Eigen::Vector3d::Zero(), prev_dv_ = Eigen::Vector3d::Zero();
  bool have_prev_ = false;
  int steps_ = 0;
};

}  // namespace dgpos::fusion
