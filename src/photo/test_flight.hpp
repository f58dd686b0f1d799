#pragma once
// Test helper (not installed): an analytic straight flight with attitude oscillations.
#include <cmath>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/trajectory.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"

namespace dgpos::photo::testing {

struct FlightSpec {
  double lat0 = 50.9 * kDeg, lon0 = 6.46 * kDeg, h0 = 1000.0;
  double heading = 0.0;      ///< course, clockwise from north [rad]
  double speed = 70.0;       ///< [m/s]
  double yaw_rate = 0.0;     ///< constant heading rate [rad/s] (attitude only)
  double osc_amp = 1.5 * kDeg;  ///< roll/pitch/yaw oscillation amplitude [rad]
  double duration_s = 120.0;
  double rate_hz = 100.0;
  int64_t t0_ns = int64_t{1800} * 604800 * kNsPerSec + int64_t{300000} * kNsPerSec;
  double east_offset_m = 0.0, north_offset_m = 0.0;
};

inline RollPitchHeading AttitudeAt(const FlightSpec& f, double t) {
  const double a = f.osc_amp;
  RollPitchHeading r;
  r.roll = a * std::sin(2 * kPi * 0.31 * t) + 0.4 * a * std::sin(2 * kPi * 0.83 * t + 1.0);
  r.pitch = 0.5 * a * std::sin(2 * kPi * 0.23 * t + 0.5) + 0.2 * a * std::sin(2 * kPi * 0.61 * t);
  r.heading = Wrap2Pi(f.heading + f.yaw_rate * t + 0.4 * a * std::sin(2 * kPi * 0.17 * t + 2.0));
  return r;
}

inline Trajectory MakeFlight(const FlightSpec& f) {
  Trajectory tr;
  const geodesy::Geodetic o{f.lat0, f.lon0, f.h0};
  const Eigen::Matrix3d C_e_l0 = geodesy::C_e_l(f.lat0, f.lon0);
  const Eigen::Vector3d dir(std::sin(f.heading), std::cos(f.heading), 0.0);
  const int n = static_cast<int>(f.duration_s * f.rate_hz) + 1;
  for (int k = 0; k < n; ++k) {
    const double t = k / f.rate_hz;
    TrajectoryRecord r;
    r.t = GpsTime{f.t0_ns + static_cast<int64_t>(std::llround(t * 1e9))};
    const Eigen::Vector3d p =
        Eigen::Vector3d(f.east_offset_m, f.north_offset_m, 0.0) + f.speed * (t - 0.5 * f.duration_s) * dir;
    const geodesy::Geodetic g = geodesy::FromEnuOffset(o, p);
    r.lat_rad = g.lat, r.lon_rad = g.lon, r.h_m = g.h;
    r.v_eb_l = geodesy::C_e_l(g.lat, g.lon).transpose() * C_e_l0 * (f.speed * dir);
    r.C_l_b = C_l_b_FromRollPitchHeading(AttitudeAt(f, t));
    tr.records.push_back(r);
  }
  return tr;
}

}  // namespace dgpos::photo::testing
