// Satellite clock relativistic term, Saastamoinen, Klobuchar, slip detector, DD covariance.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "dgpos/core/units.hpp"
#include "dgpos/gnss/atmosphere.hpp"
#include "dgpos/gnss/dd_model.hpp"
#include "dgpos/gnss/ephemeris.hpp"

namespace dgpos::gnss {
namespace {

Ephemeris TestEph() {
  Ephemeris e;
  e.sat = {System::kGps, 5};
  e.toe = e.toc = GpsTime::FromWeekSow(1590, 345600.0);
  e.sqrt_a = 5153.7;
  e.e = 0.01;
  e.i0 = 0.96;
  e.m0 = 0.3;
  e.af0 = 1e-4;
  e.af1 = 1e-11;
  return e;
}

TEST(Ephemeris, RelativisticClockTermMatchesIcdConstant) {
  const Ephemeris e = TestEph();
  const GpsTime t = e.toe + 1000 * kNsPerSec;
  // IS-GPS-200 20.3.3.3.3.1: F = −4.442807633e−10 s/m^1/2; Δt_r = F e sqrt(A) sin(E_k).
  const double n = std::sqrt(3.986005e14 / std::pow(e.sqrt_a, 6));
  const double M = e.m0 + n * 1000.0;
  double E = M;
  for (int i = 0; i < 50; ++i) E = M + e.e * std::sin(E);
  const double expected = e.af0 + e.af1 * 1000.0 + -4.442807633e-10 * e.e * e.sqrt_a * std::sin(E);
  EXPECT_NEAR(SatelliteClock(e, t), expected, 1e-17);
}

TEST(Ephemeris, CircularOrbitRadiusAndVelocity) {
  Ephemeris e = TestEph();
  e.e = 0.0;
  const auto s = SatellitePosition(e, e.toe + 500 * kNsPerSec);
  EXPECT_NEAR(s.r_e.norm(), e.sqrt_a * e.sqrt_a, 1e-6);
  // ECEF speed of a circular orbit: inertial speed sqrt(mu/a) combined with Earth rotation.
  const Eigen::Vector3d w(0, 0, 7.2921151467e-5);
  const Eigen::Vector3d v_i = s.v_e + w.cross(s.r_e);
  EXPECT_NEAR(v_i.norm(), std::sqrt(3.986005e14 / (e.sqrt_a * e.sqrt_a)), 1e-5);
}

TEST(Ephemeris, SelectionHonoursFitIntervalAndHealth) {
  NavData nav;
  nav.eph.push_back(TestEph());
  Ephemeris sick = TestEph();
  sick.toe = sick.toe + 3600 * kNsPerSec;
  sick.sv_health = 1;
  nav.eph.push_back(sick);
  EXPECT_EQ(SelectEphemeris(nav, {System::kGps, 5}, nav.eph[0].toe + 3000 * kNsPerSec), &nav.eph[0]);
  EXPECT_EQ(SelectEphemeris(nav, {System::kGps, 5}, nav.eph[0].toe + 3 * 3600 * kNsPerSec), nullptr);
  EXPECT_EQ(SelectEphemeris(nav, {System::kGps, 6}, nav.eph[0].toe), nullptr);
}

TEST(Troposphere, SaastamoinenZenithAndMapping) {
  // Standard atmosphere at sea level: dry 2.3 m, wet ~0.1 m (Saastamoinen 1972).
  const double z = SaastamoinenDelay(45.0 * kDeg, 0.0, kPi / 2);
  EXPECT_GT(z, 2.35);
  EXPECT_LT(z, 2.50);
  EXPECT_NEAR(SaastamoinenDelay(45.0 * kDeg, 0.0, 30.0 * kDeg) / z, 2.0, 1e-9);
  EXPECT_LT(SaastamoinenDelay(45.0 * kDeg, 2000.0, kPi / 2), 0.8 * z);
  EXPECT_EQ(SaastamoinenDelay(45.0 * kDeg, 0.0, -0.1), 0.0);
}

TEST(Troposphere, NiellWetMappingLimits) {
  // Zenith: exactly 1 (the numerator normalises the continued fraction); above 20 deg the
  // wet mapping is 1/sin(el) within 1 % (a flat-Earth atmosphere); lower it falls below
  // 1/sin(el) (Earth curvature) and decreases monotonically with elevation.
  for (double lat : {0.0, 30.0, 51.1, 80.0}) {
    EXPECT_NEAR(NiellWetMapping(lat * kDeg, kPi / 2), 1.0, 1e-12);
    double prev = 1e9;
    for (double el = 3.0; el <= 90.0; el += 1.0) {
      const double m = NiellWetMapping(lat * kDeg, el * kDeg);
      EXPECT_LT(m, prev);
      prev = m;
      if (el >= 20.0) {
        EXPECT_NEAR(m * std::sin(el * kDeg), 1.0, 0.01) << el;
      }
      if (el <= 10.0) {
        EXPECT_LT(m * std::sin(el * kDeg), 0.995) << el;
      }
    }
  }
  // Symmetric in latitude; interpolated between the tabulated 45 and 60 deg rows.
  EXPECT_EQ(NiellWetMapping(-51.1 * kDeg, 0.2), NiellWetMapping(51.1 * kDeg, 0.2));
  const double m45 = NiellWetMapping(45 * kDeg, 0.2), m60 = NiellWetMapping(60 * kDeg, 0.2);
  const double m51 = NiellWetMapping(51.1 * kDeg, 0.2);
  EXPECT_GE(m51, std::min(m45, m60));
  EXPECT_LE(m51, std::max(m45, m60));
  // Gradient mapping: cot(el)/sin(el)-like, 1/(sin tan + 0.0032).
  EXPECT_NEAR(GradientMapping(45 * kDeg), 1.0 / (std::sqrt(0.5) + 0.0032), 1e-12);
  EXPECT_LT(GradientMapping(kPi / 2), 1e-6);
}

TEST(Ionosphere, KlobucharNightValueIsFiveNanoseconds) {
  KlobucharParams p;
  p.valid = true;
  p.alpha[0] = 1e-8;
  p.beta[0] = 1e5;
  // Receiver at lon 0, lat 0, zenith; GPS time 02:00 local (sow 7200 s): night term F·5 ns.
  const GpsTime t = GpsTime::FromWeekSow(1590, 7200.0);
  const double F = 1.0 + 16.0 * std::pow(0.53 - 0.5, 3);
  EXPECT_NEAR(KlobucharDelay(p, t, 0.0, 0.0, 0.0, kPi / 2), F * 5e-9 * kSpeedOfLight, 1e-9);
  // At 14:00 local the cosine term peaks: 5 ns + amplitude.
  const GpsTime noon = GpsTime::FromWeekSow(1590, 50400.0);
  const double phi_m = 0.064 * std::cos(-1.617 * kPi);
  const double amp = 1e-8;  // alpha[0] only (phi_m powers multiply zeros)
  (void)phi_m;
  EXPECT_NEAR(KlobucharDelay(p, noon, 0.0, 0.0, 0.0, kPi / 2), F * (5e-9 + amp) * kSpeedOfLight, 1e-9);
  p.valid = false;
  EXPECT_EQ(KlobucharDelay(p, t, 0.0, 0.0, 0.0, kPi / 2), 0.0);
}

ObsEpoch Epoch(double t_s, double l1, double l2, double p1, double p2, int lli = 0) {
  ObsEpoch e;
  e.t = GpsTime::FromWeekSow(1590, 1000.0 + t_s);
  SatObservation s;
  s.sat = {System::kGps, 3};
  s.phase_cyc = {l1, l2};
  s.code_m = {p1, p2};
  s.lli = {lli, 0};
  e.sats.push_back(s);
  return e;
}

TEST(SlipDetector, LliGeometryFreeAndGap) {
  SlipDetector d;
  const double rho = 2.2e7;
  auto ph = [&](double r, double f) { return r / (f == 1 ? kLambdaL1 : kLambdaL2); };
  auto s = d.Update(Epoch(0, ph(rho, 1), ph(rho, 2), rho, rho));
  EXPECT_TRUE(s[0][0]);  // first sight
  s = d.Update(Epoch(1, ph(rho + 800, 1), ph(rho + 800, 2), rho + 800, rho + 800));
  EXPECT_FALSE(s[0][0]);
  EXPECT_FALSE(s[0][1]);
  // One-cycle slip on L2 only: GF jumps by λ2 = 24 cm.
  s = d.Update(Epoch(2, ph(rho + 1600, 1), ph(rho + 1600, 2) + 1, rho + 1600, rho + 1600));
  EXPECT_TRUE(s[0][1]);
  s = d.Update(Epoch(3, ph(rho + 2400, 1), ph(rho + 2400, 2) + 1, rho + 2400, rho + 2400, 1));
  EXPECT_TRUE(s[0][0]);  // LLI
  s = d.Update(Epoch(4, ph(rho + 3200, 1), ph(rho + 3200, 2) + 1, rho + 3200, rho + 3200));
  EXPECT_FALSE(s[0][0]);
  s = d.Update(Epoch(400, ph(rho, 1), ph(rho, 2) + 1, rho, rho));
  EXPECT_TRUE(s[0][0]);  // 396 s gap > max_gap
}

}  // namespace
}  // namespace dgpos::gnss
