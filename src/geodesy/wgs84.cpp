#include "dgpos/geodesy/wgs84.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/NormalGravity.hpp>
#include <cmath>

#include "dgpos/core/units.hpp"

namespace dgpos::geodesy {

Eigen::Vector3d EcefFromGeodetic(const Geodetic& g) {
  const double sl = std::sin(g.lat), cl = std::cos(g.lat);
  const double N = kA / std::sqrt(1.0 - kE2 * sl * sl);
  return {(N + g.h) * cl * std::cos(g.lon), (N + g.h) * cl * std::sin(g.lon), (N * (1.0 - kE2) + g.h) * sl};
}

Geodetic GeodeticFromEcef(const Eigen::Vector3d& r_e) {
  double lat_deg, lon_deg, h;
  GeographicLib::Geocentric::WGS84().Reverse(r_e.x(), r_e.y(), r_e.z(), lat_deg, lon_deg, h);
  return {lat_deg * kDeg, lon_deg * kDeg, h};
}

Eigen::Matrix3d C_e_l(double lat, double lon) {
  const double sp = std::sin(lat), cp = std::cos(lat), sl = std::sin(lon), cl = std::cos(lon);
  Eigen::Matrix3d R;
  R << -sl, -sp * cl, cp * cl,  //
      cl, -sp * sl, cp * sl,    //
      0.0, cp, sp;
  return R;
}

Radii RadiiOfCurvature(double lat) {
  const double s = std::sin(lat);
  const double w2 = 1.0 - kE2 * s * s;
  const double w = std::sqrt(w2);
  return {kA * (1.0 - kE2) / (w2 * w), kA / w};
}

Eigen::Vector3d NormalGravity_l(double lat, double h) {
  double gy, gz;
  GeographicLib::NormalGravity::WGS84().Gravity(lat / kDeg, h, gy, gz);
  return {0.0, gy, gz};
}

double SomiglianaGravity(double lat) {
  constexpr double ge = 9.7803253359, k = 0.00193185265241;  // NIMA TR8350.2 eq. 4-1
  const double s2 = std::sin(lat) * std::sin(lat);
  return ge * (1.0 + k * s2) / std::sqrt(1.0 - kE2 * s2);
}

Eigen::Vector3d omega_ie_l(double lat) { return {0.0, kOmegaIe * std::cos(lat), kOmegaIe * std::sin(lat)}; }

Eigen::Vector3d omega_el_l(double lat, double h, const Eigen::Vector3d& v) {
  const Radii r = RadiiOfCurvature(lat);
  return {-v.y() / (r.M + h), v.x() / (r.N + h), v.x() * std::tan(lat) / (r.N + h)};
}

Eigen::Vector3d EnuOffset(const Geodetic& origin, const Geodetic& p) {
  return C_e_l(origin.lat, origin.lon).transpose() * (EcefFromGeodetic(p) - EcefFromGeodetic(origin));
}
Geodetic FromEnuOffset(const Geodetic& origin, const Eigen::Vector3d& d) {
  return GeodeticFromEcef(EcefFromGeodetic(origin) + C_e_l(origin.lat, origin.lon) * d);
}

}  // namespace dgpos::geodesy
