#pragma once
/// @file
/// The filter's nominal state: the navigation state of the ins module's Mechanizer (position,
/// velocity, attitude of the IMU centre; issue 3, docs/ins.md) plus the current estimates of
/// the sensor errors the filter carries (docs/fusion.md sec. 1).
#include <Eigen/Core>

#include "dgpos/core/imu.hpp"
#include "dgpos/ins/mechanization.hpp"

namespace dgpos::fusion {

/// ins::NavState (t, lat, lon, h, v_eb_l, C_l_b) + sensor-error estimates. Slicing to the
/// base class gives what ins::Mechanizer propagates.
struct FilterState : ins::NavState {
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();     ///< gyro bias [rad/s]
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();     ///< accelerometer bias [m/s^2]
  Eigen::Vector3d s_g = Eigen::Vector3d::Zero();     ///< gyro scale factor [-]
  Eigen::Vector3d s_a = Eigen::Vector3d::Zero();     ///< accelerometer scale factor [-]
  Eigen::Vector3d l_ba_b = Eigen::Vector3d::Zero();  ///< IMU->antenna lever arm [m], b = RFU
  double time_offset_s = 0.0;                        ///< GNSS tag = IMU time + offset [s]
};

/// Sensor model: measured = (1 + s) * true + b (+ noise), per axis, s and b constant over the
/// interval. Returns the sample with the corrected increments (true estimate) over dt [s].
ImuSample CorrectIncrements(const FilterState& x, const ImuSample& raw, double dt);

}  // namespace dgpos::fusion
