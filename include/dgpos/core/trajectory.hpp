#pragma once
/// @file
/// A navigation solution: position, velocity and attitude of a reference point (the IMU
/// centre unless a file says otherwise) at GPS epochs. This is what every dgpos trajectory
/// output holds (docs/formats.md "Trajectory CSV").
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dgpos/core/error.hpp"
#include "dgpos/core/time.hpp"

namespace dgpos {

struct TrajectoryRecord {
  GpsTime t;
  double lat_rad = 0.0, lon_rad = 0.0, h_m = 0.0;        ///< WGS-84 geodetic, ellipsoidal height
  Eigen::Vector3d v_eb_l = Eigen::Vector3d::Zero();      ///< velocity w.r.t. Earth [m/s], l = ENU
  Eigen::Matrix3d C_l_b = Eigen::Matrix3d::Identity();   ///< attitude, b = RFU, l = ENU
  /// Optional 1-sigma: position E, N, U [m]; velocity E, N, U [m/s]; roll, pitch, heading [rad].
  std::optional<Eigen::Matrix<double, 9, 1>> sd;
};

struct Trajectory {
  std::vector<TrajectoryRecord> records;
  /// Which point the positions refer to, written as a comment (e.g. "IMU centre").
  std::string reference_point = "IMU centre";
  /// Free comment lines carried through files (without the leading '#').
  std::vector<std::string> comments;
};

/// A GNSS position (and optionally velocity) solution epoch, for loose coupling.
struct GnssFix {
  GpsTime t;
  double lat_rad = 0.0, lon_rad = 0.0, h_m = 0.0;   ///< antenna phase centre, WGS-84
  Eigen::Vector3d sd_enu_m = Eigen::Vector3d::Constant(1.0);  ///< 1-sigma E, N, U [m]
  std::optional<Eigen::Vector3d> v_enu_mps;          ///< velocity E, N, U [m/s]
  std::optional<Eigen::Vector3d> sd_v_enu_mps;
  int quality = 0;     ///< RTKLIB Q: 1 fix, 2 float, 4 DGPS, 5 single; 0 unknown
  int num_sats = 0;
  double ratio = 0.0;  ///< ambiguity ratio test value (0 if unknown)
};

struct GnssSolution {
  std::vector<GnssFix> fixes;
};

/// Interpolate a trajectory at t: geodetic position and velocity linearly (exact for the
/// piecewise-linear motion between records; at 100 Hz the error of an aircraft's curved
/// path is < 1 mm), attitude on SO(3) along the geodesic between the neighbouring records,
/// sd linearly. Error when t is outside [first, last] (no extrapolation).
Result<TrajectoryRecord> InterpolateTrajectory(const Trajectory& traj, GpsTime t);

}  // namespace dgpos
