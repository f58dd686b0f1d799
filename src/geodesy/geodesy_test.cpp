// Geodesy and projections against golden values from python3-pyproj
// (data/golden/geodesy/pyproj_golden.csv, see its PROVENANCE.md) and closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/projection.hpp"
#include "dgpos/geodesy/wgs84.hpp"

namespace dgpos::geodesy {
namespace {

std::vector<std::vector<double>> Golden() {
  std::ifstream in(std::string(DGPOS_SOURCE_DIR) + "/data/golden/geodesy/pyproj_golden.csv");
  std::vector<std::vector<double>> rows;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) { header = true; continue; }
    std::vector<double> r;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) r.push_back(f == "nan" ? NAN : std::stod(f));
    rows.push_back(r);
  }
  return rows;
}

TEST(Geodesy, EcefAgainstPyproj) {
  const auto g = Golden();
  ASSERT_GE(g.size(), 30u);
  for (const auto& r : g) {
    const Eigen::Vector3d x = EcefFromGeodetic({r[0] * kDeg, r[1] * kDeg, r[2]});
    EXPECT_LT((x - Eigen::Vector3d(r[3], r[4], r[5])).norm(), 1e-6) << r[0] << " " << r[1];
    const Geodetic b = GeodeticFromEcef(Eigen::Vector3d(r[3], r[4], r[5]));
    EXPECT_NEAR(b.lat, r[0] * kDeg, 1e-12);  // 1e-12 rad = 6 µm
    if (std::abs(r[0]) < 89.99) EXPECT_NEAR(std::remainder(b.lon - r[1] * kDeg, 2 * kPi), 0.0, 1e-12);
    EXPECT_NEAR(b.h, r[2], 1e-6);
  }
}

TEST(Geodesy, TransverseMercatorAgainstPyproj) {
  const MapProjection tm = MapProjection::TransverseMercator(6.46 * kDeg);
  auto utm = MapProjection::FromDefinition("EPSG:32632");
  ASSERT_TRUE(utm.ok()) << utm.error().Message();
  for (const auto& r : Golden()) {
    if (std::abs(r[0]) > 89) continue;
    const GridPoint p = tm.Forward(r[0] * kDeg, r[1] * kDeg);
    EXPECT_NEAR(p.easting, r[6], 1e-4);
    EXPECT_NEAR(p.northing, r[7], 1e-4);
    const ProjectionFactors f = tm.Factors(r[0] * kDeg, r[1] * kDeg);
    EXPECT_NEAR(f.meridian_convergence, r[8] * kDeg, 1e-10);
    EXPECT_NEAR(f.point_scale, r[9], 1e-10);
    const auto [lat, lon] = tm.Inverse(p);
    EXPECT_NEAR(lat, r[0] * kDeg, 1e-11);
    EXPECT_NEAR(lon, r[1] * kDeg, 1e-11);
    if (!std::isnan(r[10])) {
      const GridPoint u = utm.value().Forward(r[0] * kDeg, r[1] * kDeg);
      EXPECT_NEAR(u.easting, r[10], 1e-4);
      EXPECT_NEAR(u.northing, r[11], 1e-4);
      const ProjectionFactors uf = utm.value().Factors(r[0] * kDeg, r[1] * kDeg);
      EXPECT_NEAR(uf.meridian_convergence, r[12] * kDeg, 1e-10);
      EXPECT_NEAR(uf.point_scale, r[13], 1e-10);
    }
  }
}

TEST(Geodesy, ConvergenceFirstOrderClosedForm) {
  // gamma ≈ dlon sin(lat) (+ O(dlon^3)); sign: positive east of the central meridian.
  const MapProjection tm = MapProjection::TransverseMercator(9.0 * kDeg);
  const double lat = 50.9 * kDeg, dlon = 0.05 * kDeg;
  EXPECT_NEAR(tm.Factors(lat, 9.0 * kDeg + dlon).meridian_convergence, dlon * std::sin(lat), 1e-9);
  EXPECT_NEAR(tm.Factors(lat, 9.0 * kDeg - dlon).meridian_convergence, -dlon * std::sin(lat), 1e-9);
}

TEST(Geodesy, UtmHelperAndBadDefinition) {
  const MapProjection u = MapProjection::Utm(32);
  EXPECT_NEAR(u.Forward(50.9 * kDeg, 9.0 * kDeg).easting, 500000.0, 1e-6);
  EXPECT_FALSE(MapProjection::FromDefinition("+proj=nonsense").ok());
  EXPECT_FALSE(MapProjection::FromDefinition("EPSG:4326").ok());  // geographic, not projected
}

TEST(Geodesy, RotationToLocalLevelIsThesisMatrix) {
  const double lat = 0.7, lon = 0.2;
  const Eigen::Matrix3d R = C_e_l(lat, lon);
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  // Up column equals the ellipsoid normal; east column is horizontal.
  EXPECT_LT((R.col(2) - Eigen::Vector3d(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat))).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(R(2, 0), 0.0);
  // North is the direction of increasing latitude: finite difference of r_e.
  const Eigen::Vector3d dn = EcefFromGeodetic({lat + 1e-7, lon, 0}) - EcefFromGeodetic({lat - 1e-7, lon, 0});
  EXPECT_LT((dn.normalized() - R.col(1)).norm(), 1e-8);
}

TEST(Geodesy, RadiiClosedForms) {
  const Radii eq = RadiiOfCurvature(0.0), po = RadiiOfCurvature(kPi / 2);
  EXPECT_NEAR(eq.N, kA, 1e-9);
  EXPECT_NEAR(eq.M, kA * (1 - kE2), 1e-9);
  const double b = kA * (1 - kF);
  EXPECT_NEAR(po.M, kA * kA / b, 1e-6);
  EXPECT_NEAR(po.N, kA * kA / b, 1e-6);
  // M from the derivative of the meridian arc: d(arc)/dlat by finite differences of r_e.
  const double lat = 0.9;
  const Eigen::Vector3d d = EcefFromGeodetic({lat + 1e-6, 0, 0}) - EcefFromGeodetic({lat - 1e-6, 0, 0});
  EXPECT_NEAR(d.norm() / 2e-6, RadiiOfCurvature(lat).M, 1e-3);
}

TEST(Geodesy, NormalGravity) {
  // On the ellipsoid, GeographicLib equals Somigliana (NIMA TR8350.2): 9.7803253359 at the
  // equator, 9.8321849378 at the poles.
  EXPECT_NEAR(NormalGravity_l(0, 0).z(), -9.7803253359, 1e-9);
  EXPECT_NEAR(NormalGravity_l(kPi / 2 - 1e-9, 0).norm(), 9.8321849378, 1e-8);
  for (double latd : {10.0, 50.9, 70.0})
    EXPECT_NEAR(NormalGravity_l(latd * kDeg, 0).norm(), SomiglianaGravity(latd * kDeg), 1e-9);
  // Free-air gradient about -3.086e-6 s^-2 at low heights.
  const double lat = 50.9 * kDeg;
  const double grad = (NormalGravity_l(lat, 1000).norm() - NormalGravity_l(lat, 0).norm()) / 1000.0;
  EXPECT_NEAR(grad, -3.086e-6, 0.01e-6);
}

TEST(Geodesy, EarthAndTransportRate) {
  const double lat = 50.9 * kDeg;
  EXPECT_NEAR(omega_ie_l(lat).norm(), kOmegaIe, 1e-18);
  EXPECT_NEAR(omega_ie_l(lat).y(), kOmegaIe * std::cos(lat), 1e-18);
  // Flying north at 100 m/s: rotation about east of -v/(M+h).
  const Radii r = RadiiOfCurvature(lat);
  const Eigen::Vector3d w = omega_el_l(lat, 900, Eigen::Vector3d(0, 100, 0));
  EXPECT_NEAR(w.x(), -100 / (r.M + 900), 1e-18);
  EXPECT_DOUBLE_EQ(w.y(), 0.0);
  // Flying east: the latitude of the transport rate is the geodetic one.
  const Eigen::Vector3d we = omega_el_l(lat, 900, Eigen::Vector3d(100, 0, 0));
  EXPECT_NEAR(we.z() / we.y(), std::tan(lat), 1e-12);
}

TEST(Geodesy, EnuOffsetRoundTrip) {
  const Geodetic o{50.9 * kDeg, 6.46 * kDeg, 100};
  const Eigen::Vector3d d(1234.5, -2345.6, 789.0);
  const Geodetic p = FromEnuOffset(o, d);
  EXPECT_LT((EnuOffset(o, p) - d).norm(), 1e-8);
}

}  // namespace
}  // namespace dgpos::geodesy
