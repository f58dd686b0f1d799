// ADOP without and with INS (thesis ch. 5, eq. 5.5-5.18; docs/adop.md).
#include "dgpos/gnss/adop.hpp"

#include <cmath>

#include <Eigen/Dense>

#include "dgpos/core/units.hpp"

namespace dgpos::gnss {
namespace {

// DD operator Dᵀ ((m−1)×m): satellite i+1 minus satellite 0 (the reference).
Eigen::MatrixXd DdOperator(int m) {
  Eigen::MatrixXd Dt = Eigen::MatrixXd::Zero(m - 1, m);
  for (int i = 0; i < m - 1; ++i) {
    Dt(i, 0) = -1.0;
    Dt(i, i + 1) = 1.0;
  }
  return Dt;
}

Eigen::MatrixXd LosMatrix(const std::vector<Eigen::Vector3d>& los) {
  Eigen::MatrixXd A(static_cast<int>(los.size()), 3);
  for (size_t i = 0; i < los.size(); ++i) A.row(static_cast<int>(i)) = -los[i].transpose();
  return A;
}

Eigen::Vector3d Los(double az_deg, double el_deg) {
  const double az = az_deg * kDeg, el = el_deg * kDeg;
  return Eigen::Vector3d(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
}

}  // namespace

InsErrorParams TableFiveOneParams(ImuGrade g) {
  InsErrorParams p;
  if (g == ImuGrade::kNavigation) {
    p.initial_position_sigma_m = 0.4;
    p.initial_velocity_sigma_mps = 0.02;
    p.initial_attitude_sigma_rad = 0.03 * kDeg;
    p.accel_bias_mps2 = 50.0 * kMicroG;
    p.gyro_bias_rps = 0.01 * kDegPerHour;
    p.accel_vrw = 0.001;                     // m/s/sqrt(Hz)
    p.gyro_arw = 0.001 * kDegPerHour;        // (deg/h)/sqrt(Hz) -> rad/sqrt(s)
    p.correlation_time_s = 2.0 * 3600.0;
  } else if (g == ImuGrade::kTactical) {
    p.initial_position_sigma_m = 0.6;
    p.initial_velocity_sigma_mps = 0.02;
    p.initial_attitude_sigma_rad = 0.35 * kDeg;
    p.accel_bias_mps2 = 200.0 * kMicroG;
    p.gyro_bias_rps = 1.0 * kDegPerHour;
    p.accel_vrw = 0.01;
    p.gyro_arw = 0.05 * kDegPerHour;
    p.correlation_time_s = 60.0;
  }
  return p;
}

bool AdopOptions::Validate(std::string* why) const {
  auto fail = [&](const char* w) {
    if (why) *why = w;
    return false;
  };
  if (num_sats < 4 || num_sats > 6) return fail("--sats must be 4, 5 or 6");
  if (!(accel_mps2 >= 0.0 && accel_mps2 < 100.0)) return fail("--accel must be in [0, 100) m/s^2");
  if (epochs < 1 || epochs > 100000) return fail("--epochs must be in 1..100000");
  if (!(dt_s > 0.0)) return fail("dt must be > 0");
  if (!(code_sigma_m > 0.0 && phase_sigma_m > 0.0 && wavelength_m > 0.0)) return fail("sigmas and wavelength must be > 0");
  return true;
}

std::vector<Eigen::Vector3d> AdopGeometry(int m, bool good) {
  // "Good"/"poor" as in the thesis (§5.2.3): the geometries at the minimum and maximum of
  // eq. 5.18's polynomial aK³ + bK² + cK + 1, i.e. small and large N = AᵀPA. A clustered
  // constellation (small N, weak code-only baseline) gains most from INS coordinates;
  // a well spread one (zenith + horizon ring) gains least. GPS-only ADOP (eq. 5.7) does not
  // depend on geometry at all.
  std::vector<Eigen::Vector3d> los;
  if (!good) {
    los.push_back(Los(0.0, 85.0));
    for (int i = 1; i < m; ++i) los.push_back(Los(360.0 * (i - 1) / (m - 1) + 20.0, i % 2 ? 30.0 : 45.0));
  } else {
    for (int i = 0; i < m; ++i) los.push_back(Los(20.0 + 90.0 * i / (m - 1), 25.0 + 45.0 * (i % 2) + 5.0 * i));
  }
  return los;
}

Eigen::MatrixXd AssembledAmbiguityCovariance(const std::vector<Eigen::Vector3d>& los_l, double code_sigma_m,
                                             double phase_sigma_m, double wavelength_m, double q_delta_m2,
                                             bool thesis_weighting) {
  const int m = static_cast<int>(los_l.size());
  const Eigen::MatrixXd Dt = DdOperator(m);
  const Eigen::MatrixXd A = LosMatrix(los_l);
  const Eigen::MatrixXd D = Dt.transpose();
  // P = D (DᵀD)⁻¹ Dᵀ (eq. 5.11), N = Aᵀ P A.
  const Eigen::MatrixXd P = D * (Dt * D).inverse() * Dt;
  const Eigen::Matrix3d N = A.transpose() * P * A;
  const double qp = 1.0 / (code_sigma_m * code_sigma_m);
  const double qd = q_delta_m2 > 0.0 ? 1.0 / q_delta_m2 : 0.0;
  Eigen::Matrix3d Qb;
  if (thesis_weighting) {
    // Eq. 5.12: scalar-weighted mean of the code baseline and the INS coordinates.
    Qb = (qp * N.inverse() + qd * Eigen::Matrix3d::Identity()) / ((qp + qd) * (qp + qd));
  } else {
    // Least squares: (q_p N + q_δ I)⁻¹.
    Qb = (qp * N + qd * Eigen::Matrix3d::Identity()).inverse();
  }
  // Eq. 5.14: Q_â = λ⁻² Dᵀ [σφ² I + A Q_b Aᵀ] D.
  const Eigen::MatrixXd mid = phase_sigma_m * phase_sigma_m * Eigen::MatrixXd::Identity(m, m) + A * Qb * A.transpose();
  return Dt * mid * D / (wavelength_m * wavelength_m);
}

double AdopClosedFormGps(int m, double sp, double sphi, double lambda) {
  return m * std::pow(sphi * sphi / (lambda * lambda), m - 1) * std::pow(1.0 + sp * sp / (sphi * sphi), 3);
}

double AdopClosedFormIns(const std::vector<Eigen::Vector3d>& los, double sp, double sphi, double lambda, double var_delta) {
  const int m = static_cast<int>(los.size());
  const double qp = 1.0 / (sp * sp), qf = 1.0 / (sphi * sphi), qd = var_delta > 0 ? 1.0 / var_delta : 0.0;
  const Eigen::MatrixXd A = LosMatrix(los);
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(m, m) - Eigen::MatrixXd::Constant(m, m, 1.0 / m);  // eq. 5.11
  const Eigen::Matrix3d N = A.transpose() * P * A;
  const double K = qf * qd / ((qp + qd) * (qp + qd) + qp * qf);
  const double a = N.determinant();
  const double b = N(0, 0) * N(2, 2) - N(0, 2) * N(2, 0) + N(1, 1) * N(2, 2) - N(1, 2) * N(2, 1) + N(0, 0) * N(1, 1) -
                   N(0, 1) * N(1, 0);  // sum of principal 2x2 minors
  const double c = N.trace();
  return m * std::pow(sphi * sphi / (lambda * lambda), m - 1) * std::pow(1.0 + qp * qf / ((qp + qd) * (qp + qd)), 3) *
         (a * K * K * K + b * K * K + c * K + 1.0);
}

std::vector<double> InsPositionVariance(const InsErrorParams& p, double accel_mps2, double dt_s, int steps) {
  // 15 states: δr(3) δv(3) ε(3) ∇(3) accel bias, d(3) gyro bias; local level, short-term form
  // (Earth rate and transport rate neglected over < 1 min; docs/adop.md §3):
  //   δṙ = δv,  δv̇ = f × ε + ∇ + w_v,  ε̇ = −d + w_ε,  ∇̇ = −∇/τ + w_∇,  ḋ = −d/τ + w_d.
  // f = (A, 0, g): the vehicle accelerates along x (east) at A.
  using Mat = Eigen::Matrix<double, 15, 15>;
  Mat F = Mat::Zero();
  F.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d f(accel_mps2, 0.0, kG0);
  Eigen::Matrix3d fx;
  fx << 0, -f.z(), f.y(), f.z(), 0, -f.x(), -f.y(), f.x(), 0;
  F.block<3, 3>(3, 6) = fx;  // δv̇ = f × ε  (ε: attitude error angles; sign convention irrelevant for variances)
  F.block<3, 3>(3, 9) = Eigen::Matrix3d::Identity();
  F.block<3, 3>(6, 12) = -Eigen::Matrix3d::Identity();
  const double tau = p.correlation_time_s;
  F.block<3, 3>(9, 9) = -Eigen::Matrix3d::Identity() / tau;
  F.block<3, 3>(12, 12) = -Eigen::Matrix3d::Identity() / tau;
  Mat Qc = Mat::Zero();
  Qc.block<3, 3>(3, 3) = p.accel_vrw * p.accel_vrw * Eigen::Matrix3d::Identity();
  Qc.block<3, 3>(6, 6) = p.gyro_arw * p.gyro_arw * Eigen::Matrix3d::Identity();
  // Gauss–Markov biases keep their Table 5.1 sigma: q = 2σ²/τ.
  Qc.block<3, 3>(9, 9) = 2.0 * p.accel_bias_mps2 * p.accel_bias_mps2 / tau * Eigen::Matrix3d::Identity();
  Qc.block<3, 3>(12, 12) = 2.0 * p.gyro_bias_rps * p.gyro_bias_rps / tau * Eigen::Matrix3d::Identity();
  Mat P = Mat::Zero();
  P.block<3, 3>(3, 3) = p.initial_velocity_sigma_mps * p.initial_velocity_sigma_mps * Eigen::Matrix3d::Identity();
  P.block<3, 3>(6, 6) = p.initial_attitude_sigma_rad * p.initial_attitude_sigma_rad * Eigen::Matrix3d::Identity();
  P.block<3, 3>(9, 9) = p.accel_bias_mps2 * p.accel_bias_mps2 * Eigen::Matrix3d::Identity();
  P.block<3, 3>(12, 12) = p.gyro_bias_rps * p.gyro_bias_rps * Eigen::Matrix3d::Identity();
  // Sub-steps of 10 ms: Φ = I + F h + (F h)²/2, Q_d = Φ Qc Φᵀ h (error < 1e-6 relative).
  const int sub = std::max(1, static_cast<int>(std::ceil(dt_s / 0.01)));
  const double h = dt_s / sub;
  const Mat Fh = F * h;
  const Mat Phi = Mat::Identity() + Fh + 0.5 * Fh * Fh;
  const Mat Qd = 0.5 * (Phi * Qc * Phi.transpose() + Qc) * h;
  std::vector<double> out;
  for (int k = 0; k < steps; ++k) {
    for (int s = 0; s < sub; ++s) P = Phi * P * Phi.transpose() + Qd;
    out.push_back(P.block<3, 3>(0, 0).trace() / 3.0);
  }
  return out;
}

std::vector<AdopEpoch> ComputeAdop(const AdopOptions& opt) {
  const auto los = AdopGeometry(opt.num_sats, opt.good_geometry);
  const int n = opt.num_sats - 1;
  const InsErrorParams p = TableFiveOneParams(opt.imu);
  std::vector<double> var;
  if (opt.imu != ImuGrade::kNone) {
    var = InsPositionVariance(p, opt.accel_mps2, opt.dt_s, opt.epochs);
    if (opt.absolute_ins_position)
      for (double& v : var) v += p.initial_position_sigma_m * p.initial_position_sigma_m;
  }
  std::vector<AdopEpoch> out;
  for (int k = 1; k <= opt.epochs; ++k) {
    AdopEpoch e;
    e.epoch = k;
    e.t_s = k * opt.dt_s;
    // K epochs of code and phase with an unchanged geometry act as one epoch with σ²/K
    // (eq. 5.6 accumulated; the kinematic baselines are re-estimated each epoch). The INS
    // coordinate observation is not averaged: its error at t_K is one realisation of a
    // slowly growing, strongly time-correlated error (docs/adop.md §2).
    const double sk = std::sqrt(static_cast<double>(k));
    const double sp = opt.code_sigma_m / sk, sf = opt.phase_sigma_m / sk;
    const Eigen::MatrixXd Qg = AssembledAmbiguityCovariance(los, sp, sf, opt.wavelength_m, 0.0, opt.thesis_weighting);
    e.adop_gps = std::pow(std::sqrt(Qg.determinant()), 1.0 / n);
    if (opt.imu == ImuGrade::kNone) {
      e.adop = e.adop_gps;
      e.adop_closed_form = std::pow(std::sqrt(AdopClosedFormGps(opt.num_sats, sp, sf, opt.wavelength_m)), 1.0 / n);
    } else {
      e.q_delta_m2 = var[k - 1];
      const Eigen::MatrixXd Qi = AssembledAmbiguityCovariance(los, sp, sf, opt.wavelength_m, e.q_delta_m2, opt.thesis_weighting);
      e.adop = std::pow(std::sqrt(Qi.determinant()), 1.0 / n);
      e.adop_closed_form = std::pow(std::sqrt(AdopClosedFormIns(los, sp, sf, opt.wavelength_m, e.q_delta_m2)), 1.0 / n);
    }
    // Search-space volume ∝ sqrt|Q_a|: GPS-only over INS-aided (Fig. 5.4).
    e.volume_ratio = std::pow(e.adop_gps / e.adop, n);
    out.push_back(e);
  }
  return out;
}

}  // namespace dgpos::gnss
