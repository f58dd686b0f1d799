#pragma once
/// @file
/// Test helpers (not installed) so simulator tests need no files: a 24-satellite GPS
/// constellation, 6 planes at 55°, circular orbits and perfect clocks (IS-GPS-200 ephemeris
/// fields), and a level circular flight around a point given in the base's ENU frame.
#include <cmath>

#include <Eigen/Core>

#include "dgpos/core/trajectory.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"
#include "dgpos/gnss/ephemeris.hpp"

namespace dgpos::sim::testing {

inline gnss::NavData SyntheticConstellation(GpsTime toe) {
  gnss::NavData nav;
  int prn = 1;
  for (int p = 0; p < 6; ++p)
    for (int k = 0; k < 4; ++k) {
      gnss::Ephemeris e;
      e.sat = gnss::SatId{gnss::System::kGps, prn++};
      e.toe = e.toc = toe;
      e.sqrt_a = 5153.7;
      e.i0 = 55.0 * kDeg;
      e.omega0 = p * 60.0 * kDeg;
      e.m0 = (k * 90.0 + p * 15.0) * kDeg;
      e.fit_interval_h = 4.0;
      e.sv_accuracy_m = 2.0;
      nav.eph.push_back(e);
    }
  return nav;
}

/// Level circle of radius `radius_m` [m] flown at `speed_mps` [m/s] counter-clockwise around
/// `centre_enu_m` (ENU offset from `base` [m], its up component is the flight height above the
/// base), sampled at 10 Hz for `seconds` from `t0`.
inline Trajectory CircleFlight(GpsTime t0, double seconds, const geodesy::Geodetic& base,
                               const Eigen::Vector3d& centre_enu_m, double radius_m, double speed_mps) {
  Trajectory tr;
  const double R = radius_m, w = speed_mps / radius_m;
  for (int i = 0; i <= static_cast<int>(seconds * 10); ++i) {
    const double t = 0.1 * i;
    const Eigen::Vector3d d = centre_enu_m + Eigen::Vector3d(R * std::cos(w * t), R * std::sin(w * t), 0.0);
    const geodesy::Geodetic g = geodesy::FromEnuOffset(base, d);
    TrajectoryRecord r;
    r.t = t0 + SecondsToNs(t);
    r.lat_rad = g.lat;
    r.lon_rad = g.lon;
    r.h_m = g.h;
    r.v_eb_l = Eigen::Vector3d(-R * w * std::sin(w * t), R * w * std::cos(w * t), 0.0);
    tr.records.push_back(r);
  }
  return tr;
}

}  // namespace dgpos::sim::testing
