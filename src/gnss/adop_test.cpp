// ADOP (thesis ch. 5): closed forms against the numeric determinant, INS covariance
// propagation against closed-form error growth, and the thesis' epoch counts.
#include "dgpos/gnss/adop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "dgpos/core/units.hpp"
#include "dgpos/gnss/observation.hpp"

namespace dgpos::gnss {
namespace {

int EpochsToReach(const std::vector<AdopEpoch>& r, double level) {
  for (const auto& e : r)
    if (e.adop <= level) return e.epoch;
  return -1;
}

TEST(Adop, GpsOnlyClosedFormEqualsNumericDeterminant) {
  for (int m : {4, 5, 6, 8})
    for (bool good : {true, false}) {
      const auto los = AdopGeometry(std::min(m, 6), good);
      const Eigen::MatrixXd Q = AssembledAmbiguityCovariance(los, 0.6, 0.003, kLambdaL1, 0.0);
      const double cf = AdopClosedFormGps(static_cast<int>(los.size()), 0.6, 0.003, kLambdaL1);
      EXPECT_NEAR(Q.determinant() / cf, 1.0, 1e-9);
    }
}

TEST(Adop, InsClosedFormEqualsNumericDeterminantOnRandomGeometries) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const int m = 4 + trial % 5;
    std::vector<Eigen::Vector3d> los;
    for (int i = 0; i < m; ++i) {
      const double az = 2 * kPi * u(rng), el = (10.0 + 80.0 * u(rng)) * kDeg;
      los.emplace_back(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
    }
    const double qd = std::pow(10.0, -4.0 + 4.0 * u(rng));
    const Eigen::MatrixXd Q = AssembledAmbiguityCovariance(los, 0.6, 0.003, kLambdaL1, qd);
    EXPECT_NEAR(Q.determinant() / AdopClosedFormIns(los, 0.6, 0.003, kLambdaL1, qd), 1.0, 1e-8) << trial;
  }
}

TEST(Adop, LeastSquaresWeightingNeverWorseThanThesisWeighting) {
  const auto los = AdopGeometry(5, false);
  for (double qd : {1e-4, 1e-2, 0.16, 1.0}) {
    const double dt = AssembledAmbiguityCovariance(los, 0.6, 0.003, kLambdaL1, qd, true).determinant();
    const double dl = AssembledAmbiguityCovariance(los, 0.6, 0.003, kLambdaL1, qd, false).determinant();
    EXPECT_LE(dl, dt * (1 + 1e-12));
  }
}

TEST(Adop, GpsOnlyFiveSatellitesNeedTwelveEpochs) {
  AdopOptions o;
  o.imu = ImuGrade::kNone;
  o.num_sats = 5;
  o.epochs = 40;
  const auto r = ComputeAdop(o);
  // Thesis §5.3: "12 epochs of GPS data are needed to achieve" ADOP 0.3 (5 satellites).
  EXPECT_EQ(EpochsToReach(r, 0.3), 12);
  // Eq. 5.7 accumulated: ADOP_K = ADOP_1 / sqrt(K).
  EXPECT_NEAR(r[8].adop, r[0].adop / 3.0, 1e-10);  // determinant of a 4x4 at 1e-15: 1e-11 relative
  EXPECT_NEAR(r[0].adop, r[0].adop_closed_form, 1e-10);
}

TEST(Adop, TacticalGivesAlmostNoGainNavigationGradeHelps) {
  for (bool good : {true, false}) {
    AdopOptions o;
    o.num_sats = 5;
    o.epochs = 40;
    o.good_geometry = good;
    o.imu = ImuGrade::kTactical;
    const int k_tac = EpochsToReach(ComputeAdop(o), 0.3);
    o.imu = ImuGrade::kNavigation;
    const auto nav = ComputeAdop(o);
    const int k_nav = EpochsToReach(nav, 0.3);
    EXPECT_GE(k_tac, 11);  // thesis: "would not speed up the validation process"
    EXPECT_LT(k_nav, 12);  // thesis: 3 s (good) / 6 s (poor); this model: see docs/adop.md
    EXPECT_GT(nav[0].volume_ratio, 5.0);
    EXPECT_LT(nav.back().volume_ratio, 1.1);  // "after approximately 30 s the ratio approaches unity"
    RecordProperty(good ? "nav_good_epochs" : "nav_poor_epochs", k_nav);
  }
}

TEST(InsPositionVariance, ClosedFormErrorGrowth) {
  // Initial velocity error only: σ = σv t on every axis.
  InsErrorParams p;
  p.initial_velocity_sigma_mps = 0.02;
  p.correlation_time_s = 1e12;
  auto v = InsPositionVariance(p, 0.0, 1.0, 10);
  EXPECT_NEAR(std::sqrt(v[9]), 0.2, 1e-6);
  // Accelerometer bias (random constant): σ = ½ b t².
  p = InsErrorParams{};
  p.accel_bias_mps2 = 1e-3;
  p.correlation_time_s = 1e12;
  v = InsPositionVariance(p, 0.0, 1.0, 10);
  EXPECT_NEAR(std::sqrt(v[9]), 0.5 * 1e-3 * 100.0, 1e-6);
  // Tilt error ε: horizontal σ = ½ g ε t², vertical unaffected -> mean variance 2/3 of it.
  p = InsErrorParams{};
  p.initial_attitude_sigma_rad = 1e-4;
  p.correlation_time_s = 1e12;
  v = InsPositionVariance(p, 0.0, 1.0, 10);
  const double h = 0.5 * kG0 * 1e-4 * 100.0;
  EXPECT_NEAR(v[9], 2.0 / 3.0 * h * h, 1e-6 * h * h);
  // Velocity random walk q: σ² = q t³ / 3.
  p = InsErrorParams{};
  p.accel_vrw = 0.01;
  p.correlation_time_s = 1e12;
  v = InsPositionVariance(p, 0.0, 1.0, 10);
  EXPECT_NEAR(v[9], 1e-4 * 1000.0 / 3.0, 1e-3 * 1e-4 * 1000.0 / 3.0);
}

TEST(Adop, OptionsValidate) {
  AdopOptions o;
  std::string why;
  EXPECT_TRUE(o.Validate(&why));
  o.num_sats = 3;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_NE(why.find("sats"), std::string::npos);
}

}  // namespace
}  // namespace dgpos::gnss
