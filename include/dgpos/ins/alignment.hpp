#pragma once
/// @file
/// Static alignment (thesis 6.4): coarse levelling + gyrocompassing from averaged static
/// data, then fine alignment by a Kalman filter with misalignment states and zero-velocity
/// updates. Derivations and error formulas: docs/ins.md "Alignment". Frames l = ENU, b = RFU.
#include <string>

#include <Eigen/Core>

#include "dgpos/core/error.hpp"
#include "dgpos/core/imu.hpp"
#include "dgpos/core/rotation.hpp"
#include "dgpos/core/time.hpp"

namespace dgpos::ins {

struct AlignmentOptions {
  double lat = 0.0, lon = 0.0, h = 0.0;  ///< known position of the static site [rad, rad, m]
  /// Gyrocompassing is refused when the predicted azimuth 1-sigma exceeds this [rad].
  double max_heading_sd = 1.0 * 3.14159265358979323846 / 180.0;
  /// Prior 1-sigma of the sensor biases (from the sensor's specification) [rad/s], [m/s^2].
  /// They bound what static data can tell (the east gyro bias and horizontal accelerometer
  /// biases are not separable from azimuth and tilt, thesis 6.4 eq. 6.2).
  double gyro_bias_sd = 0.01 * 3.14159265358979323846 / 180.0 / 3600.0;
  double accel_bias_sd = 50e-6 * 9.80665;
  bool fine = true;              ///< run the fine (Kalman / ZUPT) alignment after the coarse one
  double zupt_interval_s = 1.0;  ///< time between zero-velocity updates
  double zupt_sd_mps = 0.002;    ///< 1-sigma of a zero-velocity measurement (vibration, sway)
  /// White-noise densities for the filter; 0 = estimated from the static data.
  double arw = 0.0;  ///< [rad/sqrt(s)]
  double vrw = 0.0;  ///< [(m/s)/sqrt(s)]

  bool Validate(std::string* why) const;
};

/// Attitude with 1-sigma [rad].
struct AttitudeEstimate {
  RollPitchHeading rph;
  Eigen::Vector3d sd = Eigen::Vector3d::Zero();  ///< roll, pitch, heading 1-sigma [rad]
  Eigen::Matrix3d C_l_b = Eigen::Matrix3d::Identity();
};

struct AlignmentReport {
  GpsTime t0, t1;
  size_t samples = 0;
  Eigen::Vector3d omega_ib_b = Eigen::Vector3d::Zero();  ///< mean angular rate [rad/s] (Hann-weighted)
  Eigen::Vector3d f_ib_b = Eigen::Vector3d::Zero();      ///< mean specific force [m/s^2]
  Eigen::Vector3d sd_omega_mean = Eigen::Vector3d::Zero();  ///< 1-sigma of those means, from the data
  Eigen::Vector3d sd_f_mean = Eigen::Vector3d::Zero();
  double arw = 0.0, vrw = 0.0;  ///< white-noise densities estimated from the data
  /// Earth rate the horizontal gyros should see, Ω cos φ [rad/s], and what they saw.
  double expected_horizontal_rate = 0.0, measured_horizontal_rate = 0.0;
  bool heading_valid = false;  ///< false: gyros too noisy (or biased) for gyrocompassing
  std::string message;         ///< human-readable verdict
  AttitudeEstimate coarse;
  bool fine_done = false;
  AttitudeEstimate fine;
  Eigen::Vector3d gyro_bias_b = Eigen::Vector3d::Zero();   ///< estimated by the fine filter [rad/s]
  Eigen::Vector3d accel_bias_b = Eigen::Vector3d::Zero();  ///< [m/s^2]
  /// The result to start navigation from: fine if done, else coarse.
  const AttitudeEstimate& best() const { return fine_done ? fine : coarse; }
};

/// Coarse alignment from mean rate [rad/s] and specific force [m/s^2] in b at latitude lat
/// [rad], height h [m] (docs/ins.md eq. (20)): TRIAD on (f, ω) against (-γ_l, ω_ie_l): the up
/// axis from f, east from ω × f. Exact for error-free means. Errors: tilt ≈ accelerometer
/// bias / g, azimuth ≈ east gyro drift / (Ω cos φ) (eq. (21)).
Eigen::Matrix3d CoarseAlignment(const Eigen::Vector3d& omega_ib_b, const Eigen::Vector3d& f_ib_b, double lat, double h);

/// Latitude [rad] from static mean rate and specific force in b (docs/ins.md eq. (28)): the
/// Earth rate makes the angle 90° - φ with the up direction, φ = atan2(ω·u, |ω - (ω·u) u|),
/// u = f/|f|. 1-sigma ≈ σ_ω / Ω (≈ 0.02° for navigation-grade gyros over 20 min).
double LatitudeFromStatic(const Eigen::Vector3d& omega_ib_b, const Eigen::Vector3d& f_ib_b);

/// Align on the static samples with t in (t0, t1]. Errors: too few samples (< 10 s), motion
/// detected (|f| not within 2 % + 3 accel_bias_sd of g, or 10-s block means of f differing by
/// more than 0.05 m/s^2), non-finite data.
Result<AlignmentReport> Align(const ImuSeries& imu, GpsTime t0, GpsTime t1, const AlignmentOptions& opt);

}  // namespace dgpos::ins
