// Simulator -> RTK on a 35-km baseline (the thesis' base distance), docs/gnss.md §10: the
// automatic ionosphere mode, partial wide-lane/L1 fixing and its wrong-fix protection.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>

#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"
#include "dgpos/gnss/rtk.hpp"
#include "dgpos/sim/gnss_sim.hpp"
#include "synthetic_constellation_test_util.hpp"

namespace dgpos::sim {
namespace {

constexpr double kLat0 = 50.9 * kDeg, kLon0 = 6.46 * kDeg, kH0 = 150.0;

// Circle of radius 1 km at 60 m/s, 900 m above the base, centred 24.75 km east and north
// of it (35 km, the demo's geometry); 10 Hz, level.
Trajectory FarCircle(GpsTime t0, double seconds) {
  return testing::CircleFlight(t0, seconds, {kLat0, kLon0, kH0}, Eigen::Vector3d(24750.0, 24750.0, 900.0), 1000.0, 60.0);
}

struct Score {
  int epochs = 0, fixed = 0, wrong = 0;
  double rms_fixed = 0.0;
};

Score Evaluate(const std::vector<gnss::RtkEpochResult>& res, const Trajectory& tr) {
  Score s;
  double s2 = 0.0;
  for (const auto& r : res) {
    ++s.epochs;
    if (r.quality != 1) continue;
    const auto rec = InterpolateTrajectory(tr, r.t).value();
    const Eigen::Vector3d truth = geodesy::EcefFromGeodetic({rec.lat_rad, rec.lon_rad, rec.h_m});  // lever arm 0
    const double e = (r.r_e - truth).norm();
    ++s.fixed;
    s.wrong += e > 0.05;
    s2 += e * e;
  }
  s.rms_fixed = s.fixed ? std::sqrt(s2 / s.fixed) : 0.0;
  return s;
}

class LongBaseline : public ::testing::Test {
 protected:
  static constexpr double kSeconds = 1500.0;  // 25 min at 1 Hz
  void Simulate(double iono_ppm, double tropo_ppm, uint64_t seed, double seconds = kSeconds) {
    t0_ = GpsTime::FromWeekSow(1590, 345600.0 + 3600.0);
    nav_ = testing::SyntheticConstellation(t0_);
    tr_ = FarCircle(t0_, seconds);
    GnssSimOptions o;
    o.iono_ppm = iono_ppm;
    o.tropo_ppm = tropo_ppm;
    auto out = SimulateGnssObservations(tr_, nav_, {kLat0, kLon0, kH0}, o, seed);
    ASSERT_TRUE(out.ok());
    obs_ = out.value();
  }
  std::vector<gnss::RtkEpochResult> Run(gnss::RtkOptions ro, gnss::RtkDirection dir = gnss::RtkDirection::kCombined) {
    ro.dd.code_sigma_m = 0.6;  // the simulator's (Table 5.1)
    ro.direction = dir;
    return gnss::ProcessRtk(obs_.rover, obs_.base, nav_, obs_.r_base_e, ro);
  }
  GpsTime t0_;
  gnss::NavData nav_;
  Trajectory tr_;
  GnssSimOutput obs_;
};

// 1 ppm of residual ionosphere (3.5 cm zenith per satellite at 35 km) and no residual
// troposphere: the plain short-baseline model (kOff) gives no correct fix, the default
// automatic mode (here without troposphere states, the data having none) fixes, forward,
// from ~15 min on (the first L1 fix needs the geometry to change), and combined with the
// backward pass a clear majority of the epochs; none of them wrong in either.
TEST_F(LongBaseline, IonosphereOnlyFixesWithoutWrongFixes) {
  Simulate(1.0, 0.0, 11);
  gnss::RtkOptions off;
  off.iono = gnss::IonoMode::kOff;
  const Score s_off = Evaluate(Run(off), tr_);
  EXPECT_EQ(s_off.fixed - s_off.wrong, 0) << "the short-baseline model should not fix 35 km correctly";
  gnss::RtkOptions ro;
  ASSERT_EQ(ro.iono, gnss::IonoMode::kAuto);  // the default
  ro.tropo_prior_ppm = 0.0;
  const Score f = Evaluate(Run(ro, gnss::RtkDirection::kForward), tr_);
  EXPECT_GT(f.fixed, 0);
  EXPECT_EQ(f.wrong, 0);
  const Score s = Evaluate(Run(ro), tr_);
  RecordProperty("fixed_permille", 1000 * s.fixed / s.epochs);
  RecordProperty("rms_fixed_mm", static_cast<int>(1000 * s.rms_fixed));
  EXPECT_GE(s.epochs, 1490);
  EXPECT_GE(s.fixed, s.epochs / 2);
  EXPECT_EQ(s.wrong, 0);
  EXPECT_LT(s.rms_fixed, 0.03);
}

// The demo's atmosphere (1 ppm ionosphere, 0.2 ppm relative zenith troposphere mapped by the
// Niell wet function, Gauss–Markov 1 h) on a 50-min circle of this synthetic constellation
// (7 satellites): with the one relative zenith state, the defaults (bootstrapped success
// bound 0.999) never validate an L1 set here (the bound stays below it) and nothing is fixed
// wrongly; with the bound at 0.99 the L1 ambiguities fix from ~28 min on (forward) with at
// most isolated epochs beyond 5 cm (no held wrong integer: those are 19-cm-class offsets
// lasting until the next reset). The demo's real geometry fixes with the defaults (§10).
TEST_F(LongBaseline, ZenithTroposphereFixesWithoutWrongFixes) {
  Simulate(1.0, 0.2, 12, 3000.0);
  const Score d = Evaluate(Run(gnss::RtkOptions{}), tr_);
  EXPECT_GE(d.epochs, 2990);
  EXPECT_EQ(d.wrong, 0);
  gnss::RtkOptions ro;
  ro.min_success_rate = 0.99;
  const Score s = Evaluate(Run(ro), tr_);
  RecordProperty("fixed_permille", 1000 * s.fixed / std::max(1, s.epochs));
  RecordProperty("rms_fixed_mm", static_cast<int>(1000 * s.rms_fixed));
  EXPECT_GE(s.fixed, 4 * s.epochs / 10);
  EXPECT_LE(s.wrong, 2);
  EXPECT_LT(s.rms_fixed, 0.03);
  // Without the zenith state the same data fix as often but the troposphere leaks into the
  // position: the state is what keeps the fixed solution within 5 cm.
  gnss::RtkOptions nt = ro;
  nt.tropo_prior_ppm = 0.0;
  const Score n = Evaluate(Run(nt), tr_);
  EXPECT_GT(n.wrong, 20 * std::max(1, s.wrong));
}

// The former simulator model (an independent 0.2 ppm slant bias per satellite, no common
// zenith part) is not what the zenith state describes: it must not produce wrong fixes
// (it stays float, or fixes correctly).
TEST_F(LongBaseline, PerSatelliteTroposphereGivesNoWrongFix) {
  t0_ = GpsTime::FromWeekSow(1590, 345600.0 + 3600.0);
  nav_ = testing::SyntheticConstellation(t0_);
  tr_ = FarCircle(t0_, kSeconds);
  GnssSimOptions o;
  o.tropo_ppm = 0.0;
  o.tropo_sat_ppm = 0.2;
  auto out = SimulateGnssObservations(tr_, nav_, {kLat0, kLon0, kH0}, o, 12);
  ASSERT_TRUE(out.ok());
  obs_ = out.value();
  const Score s = Evaluate(Run(gnss::RtkOptions{}), tr_);
  RecordProperty("fixed_permille", 1000 * s.fixed / std::max(1, s.epochs));
  EXPECT_GE(s.epochs, 1490);
  EXPECT_EQ(s.wrong, 0);
}

}  // namespace
}  // namespace dgpos::sim
