#pragma once
/// @file
/// Unit constants. Inside dgpos everything is SI and radians; these constants convert once,
/// at I/O. Multiply a value in the named unit by the constant to get SI:
///   `double drift_rad_s = cfg_drift_deg_h * kDegPerHour;`
/// and divide to go back. Each constant's name says the unit it converts from.
#include <cmath>

namespace dgpos {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;
/// deg -> rad.
inline constexpr double kDeg = kPi / 180.0;
/// arc-minute -> rad.
inline constexpr double kArcmin = kDeg / 60.0;
/// arc-second -> rad.
inline constexpr double kArcsec = kDeg / 3600.0;
/// Standard gravity g0 [m/s^2] (CGPM 1901), used for "g" units in IMU files.
inline constexpr double kG0 = 9.80665;
/// µg -> m/s^2.
inline constexpr double kMicroG = 1e-6 * kG0;
/// mg -> m/s^2.
inline constexpr double kMilliG = 1e-3 * kG0;
/// mGal -> m/s^2.
inline constexpr double kMilliGal = 1e-5;
/// ppm -> dimensionless.
inline constexpr double kPpm = 1e-6;
/// hour -> s.
inline constexpr double kHour = 3600.0;
/// deg/h -> rad/s (gyro drift).
inline constexpr double kDegPerHour = kDeg / kHour;
/// deg/s -> rad/s.
inline constexpr double kDegPerSec = kDeg;
/// deg/sqrt(h) -> rad/sqrt(s) (angle random walk).
inline constexpr double kDegPerSqrtHour = kDeg / 60.0;  // sqrt(3600 s) = 60
/// (m/s)/sqrt(h) -> (m/s)/sqrt(s) (velocity random walk).
inline constexpr double kMpsPerSqrtHour = 1.0 / 60.0;
/// µg/sqrt(Hz) -> (m/s^2)/sqrt(Hz) (accelerometer noise density).
inline constexpr double kMicroGPerSqrtHz = kMicroG;
/// (deg/s)/sqrt(Hz) -> (rad/s)/sqrt(Hz) (gyro noise density).
inline constexpr double kDegPerSecPerSqrtHz = kDeg;
/// (deg/h)/sqrt(Hz) -> (rad/s)/sqrt(Hz).
inline constexpr double kDegPerHourPerSqrtHz = kDegPerHour;

/// Speed of light in vacuum [m/s] (IS-GPS-200).
inline constexpr double kSpeedOfLight = 299792458.0;

}  // namespace dgpos
