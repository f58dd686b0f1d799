// ADOP (thesis ch. 5): closed forms against the numeric determinant, INS covariance
// propagation against closed-form error growth, and the thesis' epoch counts.
#include "dgpos/gnss/adop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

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
      EXPECT_NEAR(Q.determinant() / cf, 1.0, 1e-8);  // one-quadrant geometry: cond(N) ~ 1e3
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

TEST(Adop, ThesisEpochCountsNavigationThreeAndSixTacticalNoGain) {
  // Thesis §5.3 (Fig. 5.2/5.3, 5 satellites, ADOP 0.3): navigation grade "3 seconds when a
  // favorable geometry exists", "about 6 seconds" in poor geometry; tactical grade "would not
  // speed up the validation process". Model: eq. 5.18 with K q_p, K q_φ, K q_δ(t_K) (default).
  for (bool good : {true, false}) {
    for (double accel : {0.01, 0.1, 1.0}) {
      AdopOptions o;
      o.num_sats = 5;
      o.epochs = 40;
      o.good_geometry = good;
      o.accel_mps2 = accel;
      o.imu = ImuGrade::kTactical;
      const int k_tac = EpochsToReach(ComputeAdop(o), 0.3);
      o.imu = ImuGrade::kNavigation;
      const auto nav = ComputeAdop(o);
      const int k_nav = EpochsToReach(nav, 0.3);
      EXPECT_EQ(k_nav, good ? 3 : 6) << accel;
      EXPECT_GE(k_tac, 11) << accel;
      EXPECT_GT(nav[2].volume_ratio, 5.0);                  // thesis: ~50 over 3 s (Fig. 5.4)
      EXPECT_LT(nav.back().volume_ratio, 1.5);              // "after approximately 30 s ... approaches unity"
      EXPECT_GT(nav.back().volume_ratio, 1.0);              // "a small improvement ... will always remain"
      for (const auto& e : nav) EXPECT_NEAR(e.adop / e.adop_closed_form, 1.0, 1e-8);  // eq. 5.18 vs determinant
    }
  }
}

TEST(Adop, AccumulationAlternativesAreOrdered) {
  // sum (independent INS coordinates every epoch) >= repeated (thesis) >= once in strength.
  for (bool good : {true, false}) {
    AdopOptions o;
    o.imu = ImuGrade::kNavigation;
    o.good_geometry = good;
    o.epochs = 30;
    o.ins_accumulation = InsAccumulation::kSum;
    const auto s = ComputeAdop(o);
    o.ins_accumulation = InsAccumulation::kRepeated;
    const auto r = ComputeAdop(o);
    o.ins_accumulation = InsAccumulation::kOnce;
    const auto n = ComputeAdop(o);
    for (size_t k = 0; k < r.size(); ++k) {
      EXPECT_LE(s[k].adop, r[k].adop * (1 + 1e-9)) << k;
      EXPECT_LE(r[k].adop, n[k].adop * (1 + 1e-9)) << k;
      EXPECT_LE(n[k].adop, n[k].adop_gps * (1 + 1e-9)) << k;
    }
    EXPECT_NEAR(s[0].adop, r[0].adop, 1e-12);  // one epoch: all three coincide
    EXPECT_NEAR(r[0].adop, n[0].adop, 1e-12);
  }
}

TEST(Adop, OverEpochsEqualsSyntheticResultOnItsGeometry) {
  for (int m : {4, 5, 6})
    for (bool good : {true, false})
      for (bool thesis : {true, false})
        for (auto acc : {InsAccumulation::kRepeated, InsAccumulation::kSum})
          for (auto imu : {ImuGrade::kNone, ImuGrade::kNavigation, ImuGrade::kTactical}) {
            AdopOptions o;
            o.num_sats = m;
            o.good_geometry = good;
            o.thesis_weighting = thesis;
            o.ins_accumulation = acc;
            o.imu = imu;
            o.epochs = 15;
            const auto ref = ComputeAdop(o);
            std::vector<std::vector<Eigen::Vector3d>> los(o.epochs, AdopGeometry(m, good));
            std::vector<double> t;
            for (const auto& e : ref) t.push_back(e.t_s);
            const auto got = AdopOverEpochs(los, t, InsCoordinateVariance(o, t), o);
            ASSERT_EQ(got.size(), ref.size());
            for (size_t k = 0; k < ref.size(); ++k) {
              EXPECT_NEAR(got[k].adop_gps / ref[k].adop_gps, 1.0, 1e-8);
              EXPECT_NEAR(got[k].adop / ref[k].adop, 1.0, 1e-8) << m << good << thesis << k;
              EXPECT_DOUBLE_EQ(got[k].q_delta_m2, ref[k].q_delta_m2);
            }
          }
}

TEST(Adop, OverEpochsEqualsBatchLeastSquaresOnChangingGeometry) {
  // Oracle: the whole K-epoch kinematic system solved at once, unknowns a (n) and b_i (3 per
  // epoch), DD phase and code with covariance σ² DᵀD, an INS coordinate of b_i with
  // variance q_i; Q_â is the a-block of the inverse normal matrix (least-squares weighting).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int m = 6, n = m - 1, K = 5;
  std::vector<double> az0(m), el0(m);
  for (int i = 0; i < m; ++i) { az0[i] = 2 * kPi * u(rng); el0[i] = (15.0 + 70.0 * u(rng)) * kDeg; }
  std::vector<std::vector<Eigen::Vector3d>> los(K);
  std::vector<double> t(K), q(K);
  for (int k = 0; k < K; ++k) {
    for (int i = 0; i < m; ++i) los[k].push_back(LosFromAzEl(az0[i] + 0.05 * k, el0[i] + 0.02 * k * (i % 2 ? 1 : -1)));
    t[k] = k + 1.0;
    q[k] = 0.01 * (k + 1) * (k + 1);
  }
  AdopOptions o;
  o.thesis_weighting = false;
  o.ins_accumulation = InsAccumulation::kSum;
  const auto got = AdopOverEpochs(los, t, q, o);
  const double lam = o.wavelength_m, sp = o.code_sigma_m, sf = o.phase_sigma_m;
  Eigen::MatrixXd Dt = Eigen::MatrixXd::Zero(n, m);
  for (int i = 0; i < n; ++i) { Dt(i, 0) = -1; Dt(i, i + 1) = 1; }
  const Eigen::MatrixXd W = (Dt * Dt.transpose()).inverse();
  for (int kk = 1; kk <= K; ++kk) {
    const int u_n = n + 3 * kk;
    Eigen::MatrixXd Nrm = Eigen::MatrixXd::Zero(u_n, u_n);
    for (int k = 0; k < kk; ++k) {
      Eigen::MatrixXd A(m, 3);
      for (int i = 0; i < m; ++i) A.row(i) = -los[k][i].transpose();
      // Phase rows: [λ I | DᵀA], code rows: [0 | DᵀA], INS rows: [0 | I].
      Eigen::MatrixXd Hf = Eigen::MatrixXd::Zero(n, u_n), Hp = Eigen::MatrixXd::Zero(n, u_n), Hi = Eigen::MatrixXd::Zero(3, u_n);
      Hf.leftCols(n) = lam * Eigen::MatrixXd::Identity(n, n);
      Hf.block(0, n + 3 * k, n, 3) = Dt * A;
      Hp.block(0, n + 3 * k, n, 3) = Dt * A;
      Hi.block(0, n + 3 * k, 3, 3) = Eigen::Matrix3d::Identity();
      Nrm += Hf.transpose() * W * Hf / (sf * sf) + Hp.transpose() * W * Hp / (sp * sp) + Hi.transpose() * Hi / q[k];
    }
    const Eigen::MatrixXd Qa = Nrm.inverse().topLeftCorner(n, n);
    EXPECT_NEAR(got[kk - 1].adop / std::pow(std::sqrt(Qa.determinant()), 1.0 / n), 1.0, 1e-6) << kk;
  }
  o.ins_accumulation = InsAccumulation::kOnce;
  EXPECT_THROW(AdopOverEpochs(los, t, q, o), std::invalid_argument);
}

TEST(Dop, ZenithPlusRingClosedForm) {
  // Zenith + k satellites evenly spread at elevation e: GᵀG is block diagonal, HDOP² =
  // 4/(k cos²e), VDOP² = (k+1)/(k(1−sin e)²), TDOP² = (k sin²e+1)/(k(1−sin e)²).
  for (int k : {3, 4, 7})
    for (double e_deg : {5.0, 20.0, 45.0}) {
      const double e = e_deg * kDeg, s = std::sin(e), c = std::cos(e);
      std::vector<Eigen::Vector3d> los{LosFromAzEl(0.3, kPi / 2)};
      for (int i = 0; i < k; ++i) los.push_back(LosFromAzEl(0.7 + 2 * kPi * i / k, e));
      const auto d = ComputeDop(los);
      ASSERT_TRUE(d.has_value());
      const double h2 = 4.0 / (k * c * c), v2 = (k + 1.0) / (k * (1 - s) * (1 - s)), t2 = (k * s * s + 1) / (k * (1 - s) * (1 - s));
      EXPECT_NEAR(d->hdop, std::sqrt(h2), 1e-9 * std::sqrt(h2));
      EXPECT_NEAR(d->vdop, std::sqrt(v2), 1e-9 * std::sqrt(v2));
      EXPECT_NEAR(d->tdop, std::sqrt(t2), 1e-9 * std::sqrt(t2));
      EXPECT_NEAR(d->pdop, std::sqrt(h2 + v2), 1e-9 * std::sqrt(h2 + v2));
      EXPECT_NEAR(d->gdop, std::sqrt(h2 + v2 + t2), 1e-9 * std::sqrt(h2 + v2 + t2));
    }
}

TEST(Dop, RotationInvariantAndRejectsTooFewOrDegenerate) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> az(7), el(7);
  for (int i = 0; i < 7; ++i) { az[i] = 2 * kPi * u(rng); el[i] = (10 + 80 * u(rng)) * kDeg; }
  std::vector<Eigen::Vector3d> a, b;
  for (int i = 0; i < 7; ++i) { a.push_back(LosFromAzEl(az[i], el[i])); b.push_back(LosFromAzEl(az[i] + 1.1, el[i])); }
  const auto da = ComputeDop(a), db = ComputeDop(b);
  ASSERT_TRUE(da && db);
  EXPECT_NEAR(da->hdop, db->hdop, 1e-9);
  EXPECT_NEAR(da->vdop, db->vdop, 1e-9);
  EXPECT_NEAR(da->gdop, db->gdop, 1e-9);
  a.resize(3);
  EXPECT_FALSE(ComputeDop(a).has_value());
  std::vector<Eigen::Vector3d> cone;  // all on one elevation ring: vertical and clock inseparable
  for (int i = 0; i < 6; ++i) cone.push_back(LosFromAzEl(i * 1.0, 30 * kDeg));
  EXPECT_FALSE(ComputeDop(cone).has_value());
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
