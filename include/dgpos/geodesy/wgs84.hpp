#pragma once
/// @file
/// WGS-84 ellipsoid geodesy: ECEF <-> geodetic, the local-level frame (thesis R_l^e), radii of
/// curvature, normal gravity with height, Earth and transport rates. Frames: e = ECEF,
/// l = local level ENU. Conversions go through GeographicLib (C. Karney), exact to ~1 nm.
#include <Eigen/Core>

namespace dgpos::geodesy {

/// WGS-84 defining constants (NIMA TR8350.2).
inline constexpr double kA = 6378137.0;                 ///< semi-major axis [m]
inline constexpr double kF = 1.0 / 298.257223563;       ///< flattening
inline constexpr double kE2 = kF * (2.0 - kF);          ///< first eccentricity squared
inline constexpr double kOmegaIe = 7.292115e-5;         ///< Earth rotation rate [rad/s]
inline constexpr double kGM = 3.986004418e14;           ///< gravitational constant [m^3/s^2]

/// Geodetic coordinates on WGS-84: latitude, longitude [rad], ellipsoidal height [m].
struct Geodetic {
  double lat = 0.0, lon = 0.0, h = 0.0;
};

/// r_e [m] of a geodetic point. Exact (closed form).
Eigen::Vector3d EcefFromGeodetic(const Geodetic& g);
/// Geodetic of r_e [m]. GeographicLib::Geocentric, error < 5 nm anywhere.
Geodetic GeodeticFromEcef(const Eigen::Vector3d& r_e);

/// C_e_l (thesis R_l^e, Notation): columns are the E, N, U unit vectors in ECEF.
Eigen::Matrix3d C_e_l(double lat, double lon);

/// Meridian radius M and prime-vertical radius N [m] at latitude `lat` [rad].
struct Radii {
  double M = 0.0, N = 0.0;
};
Radii RadiiOfCurvature(double lat);

/// Normal gravity (gravitation + centrifugal) of the WGS-84 level ellipsoid at `lat` [rad],
/// height `h` [m], as a vector in l = ENU [m/s^2] (the tiny northern component from the
/// plumb-line curvature above the ellipsoid included). GeographicLib::NormalGravity, exact.
Eigen::Vector3d NormalGravity_l(double lat, double h);
/// |gamma| [m/s^2] on the ellipsoid by Somigliana's closed formula (for tests and docs).
double SomiglianaGravity(double lat);

/// Earth rate in l: omega_ie_l = (0, w cos(lat), w sin(lat)) [rad/s].
Eigen::Vector3d omega_ie_l(double lat);
/// Transport rate omega_el_l [rad/s] for ground velocity v_eb_l (ENU) [m/s] at lat, h:
/// (-v_N/(M+h), v_E/(N+h), v_E tan(lat)/(N+h)).
Eigen::Vector3d omega_el_l(double lat, double h, const Eigen::Vector3d& v_eb_l);

/// ENU offset [m] of point `p` from point `origin` (rigorous: through ECEF, resolved in the
/// local level at origin).
Eigen::Vector3d EnuOffset(const Geodetic& origin, const Geodetic& p);
/// Inverse of EnuOffset.
Geodetic FromEnuOffset(const Geodetic& origin, const Eigen::Vector3d& d_enu);

}  // namespace dgpos::geodesy
