// ADOP without and with INS (thesis ch. 5, eq. 5.5-5.18; docs/adop.md).
#include "dgpos/gnss/adop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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
  // eq. 5.18's polynomial aK³ + bK² + cK + 1, i.e. small and large N = AᵀPA, among
  // realistic constellations above a 10° mask. Small N (satellites in one quadrant of the
  // sky: a weak code-only baseline) gains most from INS coordinates; a constellation spread
  // over the sky gains least. These two reproduce the minimum and maximum of the polynomial
  // over 3000 random 5-satellite constellations (docs/adop.md §4). GPS-only ADOP (eq. 5.7)
  // does not depend on geometry at all.
  std::vector<Eigen::Vector3d> los;
  for (int i = 0; i < m; ++i) {
    if (good) los.push_back(Los(40.0 * i / (m - 1), i % 2 ? 38.0 : 16.0));
    else los.push_back(Los(360.0 * i / m + 20.0, i % 2 ? 64.0 : 12.0));
  }
  return los;
}

Eigen::Vector3d LosFromAzEl(double az, double el) {
  return Eigen::Vector3d(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
}

std::optional<Dop> ComputeDop(const std::vector<Eigen::Vector3d>& los) {
  const int m = static_cast<int>(los.size());
  if (m < 4) return std::nullopt;
  Eigen::MatrixXd G(m, 4);
  for (int i = 0; i < m; ++i) G.row(i) << -los[i].transpose(), 1.0;
  const Eigen::Matrix4d GtG = G.transpose() * G;
  // Rank check on the eigenvalues (a singular geometry, e.g. all satellites on one cone).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(GtG, Eigen::EigenvaluesOnly);
  if (!(es.eigenvalues()(0) > 1e-10 * es.eigenvalues()(3))) return std::nullopt;
  const Eigen::Matrix4d Q = GtG.inverse();
  Dop d;
  d.hdop = std::sqrt(Q(0, 0) + Q(1, 1));
  d.vdop = std::sqrt(Q(2, 2));
  d.pdop = std::sqrt(Q(0, 0) + Q(1, 1) + Q(2, 2));
  d.tdop = std::sqrt(Q(3, 3));
  d.gdop = std::sqrt(Q.trace());
  return d;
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

namespace {

// Covariance propagation of the 15-state short-term INS error model, in the local level
// (Earth rate and transport rate neglected over < 1 min; docs/adop.md §3):
//   δṙ = δv,  δv̇ = f × ε + ∇ + w_v,  ε̇ = −d + w_ε,  ∇̇ = −∇/τ + w_∇,  ḋ = −d/τ + w_d.
// States δr(3) δv(3) ε(3) ∇(3) accel bias, d(3) gyro bias; f = (A, 0, g): the vehicle
// accelerates along x (east) at A.
class InsCovariance {
 public:
  using Mat = Eigen::Matrix<double, 15, 15>;
  InsCovariance(const InsErrorParams& p, double accel_mps2) {
    F_.setZero();
    F_.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity();
    const Eigen::Vector3d f(accel_mps2, 0.0, kG0);
    Eigen::Matrix3d fx;
    fx << 0, -f.z(), f.y(), f.z(), 0, -f.x(), -f.y(), f.x(), 0;
    F_.block<3, 3>(3, 6) = fx;  // δv̇ = f × ε  (sign convention irrelevant for variances)
    F_.block<3, 3>(3, 9) = Eigen::Matrix3d::Identity();
    F_.block<3, 3>(6, 12) = -Eigen::Matrix3d::Identity();
    const double tau = p.correlation_time_s;
    F_.block<3, 3>(9, 9) = -Eigen::Matrix3d::Identity() / tau;
    F_.block<3, 3>(12, 12) = -Eigen::Matrix3d::Identity() / tau;
    Qc_.setZero();
    Qc_.block<3, 3>(3, 3) = p.accel_vrw * p.accel_vrw * Eigen::Matrix3d::Identity();
    Qc_.block<3, 3>(6, 6) = p.gyro_arw * p.gyro_arw * Eigen::Matrix3d::Identity();
    // Gauss–Markov biases keep their Table 5.1 sigma: q = 2σ²/τ.
    Qc_.block<3, 3>(9, 9) = 2.0 * p.accel_bias_mps2 * p.accel_bias_mps2 / tau * Eigen::Matrix3d::Identity();
    Qc_.block<3, 3>(12, 12) = 2.0 * p.gyro_bias_rps * p.gyro_bias_rps / tau * Eigen::Matrix3d::Identity();
    P_.setZero();
    P_.block<3, 3>(3, 3) = p.initial_velocity_sigma_mps * p.initial_velocity_sigma_mps * Eigen::Matrix3d::Identity();
    P_.block<3, 3>(6, 6) = p.initial_attitude_sigma_rad * p.initial_attitude_sigma_rad * Eigen::Matrix3d::Identity();
    P_.block<3, 3>(9, 9) = p.accel_bias_mps2 * p.accel_bias_mps2 * Eigen::Matrix3d::Identity();
    P_.block<3, 3>(12, 12) = p.gyro_bias_rps * p.gyro_bias_rps * Eigen::Matrix3d::Identity();
  }
  // Sub-steps of <= 10 ms: Φ = I + F h + (F h)²/2, Q_d = (Φ Qc Φᵀ + Qc) h / 2 (error < 1e-6 relative).
  void Advance(double dt_s) {
    if (!(dt_s > 0.0)) return;
    const int sub = std::max(1, static_cast<int>(std::ceil(dt_s / 0.01 - 1e-9)));
    const double h = dt_s / sub;
    if (h != h_) {
      h_ = h;
      const Mat Fh = F_ * h;
      Phi_ = Mat::Identity() + Fh + 0.5 * Fh * Fh;
      Qd_ = 0.5 * (Phi_ * Qc_ * Phi_.transpose() + Qc_) * h;
    }
    for (int s = 0; s < sub; ++s) P_ = Phi_ * P_ * Phi_.transpose() + Qd_;
  }
  double PositionVariance() const { return P_.block<3, 3>(0, 0).trace() / 3.0; }

 private:
  Mat F_, Qc_, P_, Phi_, Qd_;
  double h_ = -1.0;
};

}  // namespace

std::vector<double> InsPositionVariance(const InsErrorParams& p, double accel_mps2, double dt_s, int steps) {
  InsCovariance c(p, accel_mps2);
  std::vector<double> out;
  for (int k = 0; k < steps; ++k) {
    c.Advance(dt_s);
    out.push_back(c.PositionVariance());
  }
  return out;
}

std::vector<double> InsCoordinateVariance(const AdopOptions& opt, const std::vector<double>& t_s) {
  std::vector<double> out(t_s.size(), 0.0);
  if (opt.imu == ImuGrade::kNone) return out;
  const InsErrorParams p = TableFiveOneParams(opt.imu);
  const double r0 = opt.absolute_ins_position ? p.initial_position_sigma_m * p.initial_position_sigma_m : 0.0;
  InsCovariance c(p, opt.accel_mps2);
  double t = 0.0;
  for (size_t i = 0; i < t_s.size(); ++i) {
    if (t_s[i] < t) throw std::invalid_argument("InsCoordinateVariance: times must increase");
    c.Advance(t_s[i] - t);
    t = t_s[i];
    out[i] = c.PositionVariance() + r0;
  }
  return out;
}

std::vector<AdopEpoch> ComputeAdop(const AdopOptions& opt) {
  const auto los = AdopGeometry(opt.num_sats, opt.good_geometry);
  const int n = opt.num_sats - 1;
  std::vector<double> t;
  for (int k = 1; k <= opt.epochs; ++k) t.push_back(k * opt.dt_s);
  const std::vector<double> var = InsCoordinateVariance(opt, t);
  const bool ins = opt.imu != ImuGrade::kNone;
  Eigen::MatrixXd info_sum = Eigen::MatrixXd::Zero(n, n);  // kSum: Σ_i Q_â,1(q_δ(t_i))⁻¹
  std::vector<AdopEpoch> out;
  for (int k = 1; k <= opt.epochs; ++k) {
    AdopEpoch e;
    e.epoch = k;
    e.t_s = t[k - 1];
    // K epochs of code and phase with an unchanged geometry act as one epoch with σ²/K
    // (eq. 5.6 accumulated; the kinematic baselines are re-estimated each epoch).
    const double sk = std::sqrt(static_cast<double>(k));
    const double sp = opt.code_sigma_m / sk, sf = opt.phase_sigma_m / sk;
    const Eigen::MatrixXd Qg = AssembledAmbiguityCovariance(los, sp, sf, opt.wavelength_m, 0.0, opt.thesis_weighting);
    e.adop_gps = std::pow(std::sqrt(Qg.determinant()), 1.0 / n);
    if (!ins) {
      e.adop = e.adop_gps;
      e.adop_closed_form = std::pow(std::sqrt(AdopClosedFormGps(opt.num_sats, sp, sf, opt.wavelength_m)), 1.0 / n);
    } else {
      e.q_delta_m2 = var[k - 1];
      if (opt.ins_accumulation == InsAccumulation::kSum) {
        info_sum += AssembledAmbiguityCovariance(los, opt.code_sigma_m, opt.phase_sigma_m, opt.wavelength_m, e.q_delta_m2,
                                                 opt.thesis_weighting)
                        .inverse();
        e.adop = std::pow(std::sqrt(1.0 / info_sum.determinant()), 1.0 / n);
        e.adop_closed_form = std::numeric_limits<double>::quiet_NaN();  // no closed form for a sum
      } else {
        // kRepeated: K INS coordinates of variance q_δ(t_K) pool to q_δ(t_K)/K, like the
        // code and phase (eq. 5.18 with K q_p, K q_φ, K q_δ). kOnce: one of q_δ(t_K).
        const double q = opt.ins_accumulation == InsAccumulation::kRepeated ? e.q_delta_m2 / k : e.q_delta_m2;
        const Eigen::MatrixXd Qi = AssembledAmbiguityCovariance(los, sp, sf, opt.wavelength_m, q, opt.thesis_weighting);
        e.adop = std::pow(std::sqrt(Qi.determinant()), 1.0 / n);
        e.adop_closed_form = std::pow(std::sqrt(AdopClosedFormIns(los, sp, sf, opt.wavelength_m, q)), 1.0 / n);
      }
    }
    // Search-space volume ∝ sqrt|Q_a|: GPS-only over INS-aided (Fig. 5.4).
    e.volume_ratio = std::pow(e.adop_gps / e.adop, n);
    out.push_back(e);
  }
  return out;
}

namespace {

// The geometry-dependent parts of eq. 5.14 for one epoch, so that Q_â,1(q_δ) costs one
// n×n assembly: Q_â = λ⁻² [σφ² DᵀD + k2 DᵀQD + k3 DᵀAAᵀD] (thesis weighting) or
// λ⁻² [σφ² DᵀD + DᵀA (q_p N + q_δ I)⁻¹ AᵀD] (least squares).
struct EpochGeometry {
  Eigen::MatrixXd DtD, DtQD, DtAAtD, DtA;
  Eigen::Matrix3d N;
};

EpochGeometry MakeEpochGeometry(const std::vector<Eigen::Vector3d>& los) {
  const int m = static_cast<int>(los.size());
  const Eigen::MatrixXd Dt = DdOperator(m);
  const Eigen::MatrixXd A = LosMatrix(los);
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(m, m) - Eigen::MatrixXd::Constant(m, m, 1.0 / m);  // eq. 5.11
  EpochGeometry g;
  g.N = A.transpose() * P * A;
  g.DtA = Dt * A;
  g.DtD = Dt * Dt.transpose();
  g.DtQD = g.DtA * g.N.inverse() * g.DtA.transpose();
  g.DtAAtD = g.DtA * g.DtA.transpose();
  return g;
}

Eigen::MatrixXd EpochAmbiguityCovariance(const EpochGeometry& g, const AdopOptions& o, double q_delta_m2) {
  const double qp = 1.0 / (o.code_sigma_m * o.code_sigma_m);
  const double qd = q_delta_m2 > 0.0 ? 1.0 / q_delta_m2 : 0.0;
  Eigen::MatrixXd M = o.phase_sigma_m * o.phase_sigma_m * g.DtD;
  if (o.thesis_weighting) {
    const double s = (qp + qd) * (qp + qd);
    M += (qp / s) * g.DtQD + (qd / s) * g.DtAAtD;
  } else {
    const Eigen::Matrix3d Qb = (qp * g.N + qd * Eigen::Matrix3d::Identity()).inverse();
    M += g.DtA * Qb * g.DtA.transpose();
  }
  return M / (o.wavelength_m * o.wavelength_m);
}

double AdopFromInformation(const Eigen::MatrixXd& info) {
  const int n = static_cast<int>(info.rows());
  return std::pow(1.0 / info.determinant(), 0.5 / n);
}

}  // namespace

std::vector<AdopEpoch> AdopOverEpochs(const std::vector<std::vector<Eigen::Vector3d>>& los_enu,
                                      const std::vector<double>& t_s, const std::vector<double>& q_delta_m2,
                                      const AdopOptions& opt) {
  if (los_enu.size() != t_s.size() || los_enu.size() != q_delta_m2.size())
    throw std::invalid_argument("AdopOverEpochs: los, t and q_delta sizes differ");
  if (opt.ins_accumulation == InsAccumulation::kOnce)
    throw std::invalid_argument("AdopOverEpochs: the 'once' INS accumulation needs a constant geometry (ComputeAdop)");
  std::vector<AdopEpoch> out;
  if (los_enu.empty()) return out;
  const size_t m = los_enu.front().size();
  if (m < 2) throw std::invalid_argument("AdopOverEpochs: fewer than 2 satellites");
  const int n = static_cast<int>(m) - 1;
  std::vector<EpochGeometry> geo;
  for (const auto& l : los_enu) {
    if (l.size() != m) throw std::invalid_argument("AdopOverEpochs: the satellite count changes within the window");
    geo.push_back(MakeEpochGeometry(l));
  }
  Eigen::MatrixXd info_gps = Eigen::MatrixXd::Zero(n, n), info_sum = Eigen::MatrixXd::Zero(n, n);
  for (size_t k = 0; k < geo.size(); ++k) {
    AdopEpoch e;
    e.epoch = static_cast<int>(k) + 1;
    e.t_s = t_s[k];
    e.q_delta_m2 = q_delta_m2[k];
    info_gps += EpochAmbiguityCovariance(geo[k], opt, 0.0).inverse();
    e.adop_gps = AdopFromInformation(info_gps);
    if (!(e.q_delta_m2 > 0.0)) {
      e.adop = e.adop_gps;
    } else if (opt.ins_accumulation == InsAccumulation::kSum) {
      info_sum += EpochAmbiguityCovariance(geo[k], opt, e.q_delta_m2).inverse();
      e.adop = AdopFromInformation(info_sum);
    } else {  // kRepeated: every epoch of the window with the INS variance at its end
      Eigen::MatrixXd info = Eigen::MatrixXd::Zero(n, n);
      for (size_t i = 0; i <= k; ++i) info += EpochAmbiguityCovariance(geo[i], opt, e.q_delta_m2).inverse();
      e.adop = AdopFromInformation(info);
    }
    e.adop_closed_form = std::numeric_limits<double>::quiet_NaN();
    e.volume_ratio = std::pow(e.adop_gps / e.adop, n);
    out.push_back(e);
  }
  return out;
}

}  // namespace dgpos::gnss
