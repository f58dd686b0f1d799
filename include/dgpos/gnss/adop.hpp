#pragma once
/// @file
/// Ambiguity Dilution Of Precision (Teunissen 1997; thesis ch. 5, eq. 5.5-5.18): GPS-only
/// over K epochs and INS-aided, where the INS supplies coordinates with a cofactor q_δ
/// obtained by covariance propagation of a 15-state INS error model (Table 5.1). The
/// closed forms (eq. 5.7, 5.17/5.18) are checked against the determinant of the assembled
/// float-ambiguity covariance (docs/adop.md). Also DOP from line-of-sight vectors and ADOP
/// over a window of epochs of a real (changing) satellite geometry.
#include <optional>
#include <string>
#include <vector>
#include <Eigen/Core>

namespace dgpos::gnss {

/// Grade of the inertial system in Table 5.1.
enum class ImuGrade { kNone, kNavigation, kTactical };

/// Table 5.1 INS error parameters (SI units).
struct InsErrorParams {
  double gyro_bias_rps = 0;        ///< gyro drift (random constant + 1st-order GM) [rad/s]
  double gyro_arw = 0;             ///< angle random walk [rad/sqrt(s)]
  double accel_bias_mps2 = 0;      ///< accelerometer bias [m/s²]
  double accel_vrw = 0;            ///< velocity random walk [m/s/sqrt(s)]
  double correlation_time_s = 3600.0;   ///< Gauss–Markov correlation time of the biases
  double initial_attitude_sigma_rad = 0;  ///< initial attitude sigma, all three axes [rad]
  double initial_position_sigma_m = 0;    ///< Table 5.1 "Position" (used when absolute)
  double initial_velocity_sigma_mps = 0;  ///< Table 5.1 "Velocity" (Doppler)
};
/// Table 5.1 parameters of a grade (kNone: all zero).
InsErrorParams TableFiveOneParams(ImuGrade g);

/// How the INS coordinate observation enters a K-epoch ADOP (docs/adop.md §2).
enum class InsAccumulation {
  /// Thesis (default): eq. 5.17/5.18 with all three weights accumulated over the K epochs,
  /// K q_p, K q_φ and K q_δ(t_K): every epoch carries code, phase and an INS coordinate of
  /// the variance at t_K, i.e. Q_â(K) = Q_â,1(q_δ(t_K)) / K and ADOP_K = ADOP_1(t_K)/√K.
  kRepeated,
  /// Every epoch i its own, independent INS coordinate of variance q_δ(t_i):
  /// Q_â(K)⁻¹ = Σ_i Q_â,1(q_δ(t_i))⁻¹ (strongest: ignores the INS error's time correlation).
  kSum,
  /// One INS coordinate of variance q_δ(t_K) with the K-epoch pooled code and phase (σ²/K):
  /// the INS error treated as one realisation (weakest; the model before the thesis check).
  kOnce,
};

struct AdopOptions {
  ImuGrade imu = ImuGrade::kNone;
  int num_sats = 5;                  ///< m satellites -> n = m−1 DD ambiguities (one frequency)
  bool good_geometry = true;         ///< good: well spread satellites; poor: clustered
  double accel_mps2 = 0.1;           ///< vehicle acceleration A driving the INS error growth
  int epochs = 30;                   ///< K epochs
  double dt_s = 1.0;                 ///< epoch interval
  double code_sigma_m = 0.6;         ///< Table 5.1
  double phase_sigma_m = 0.003;      ///< Table 5.1
  double wavelength_m = 0.19029367;  ///< L1
  /// true (default): the INS position error carries Table 5.1's initial position sigma
  /// (0.4 m / 0.6 m from the float DD solution); false: coordinate differences whose error
  /// starts at 0 (δ = Δx − Δx⁰ of eq. 5.9 with a perfectly known start).
  bool absolute_ins_position = true;
  /// Eq. 5.12's scalar-weighted baseline (thesis) or the least-squares one.
  bool thesis_weighting = true;
  InsAccumulation ins_accumulation = InsAccumulation::kRepeated;
  bool Validate(std::string* why) const;
};

struct AdopEpoch {
  int epoch = 0;               ///< 1..K
  double t_s = 0.0;            ///< epoch·dt: time since the INS was initialised
  double adop_gps = 0.0;       ///< GPS only, eq. 5.5 with 5.6 accumulated over epochs
  double adop = 0.0;           ///< with the configured IMU (== adop_gps for kNone)
  double adop_closed_form = 0.0;   ///< eq. 5.7 (GPS) / 5.18 (INS); NaN where none exists (kSum, AdopOverEpochs)
  double q_delta_m2 = 0.0;     ///< INS coordinate variance per axis at t_K [m²] (0: no INS)
  double volume_ratio = 1.0;   ///< search-space volume GPS-only / INS-aided (Fig. 5.4)
};

/// Satellite line-of-sight unit vectors (local ENU, receiver to satellite) of the two
/// geometries: the extremes of eq. 5.18's polynomial over realistic constellations above a
/// 10° mask (docs/adop.md §4): good = one sky quadrant (small N), poor = spread over the sky.
std::vector<Eigen::Vector3d> AdopGeometry(int num_sats, bool good_geometry);

/// Float DD ambiguity covariance [cycles²] of one epoch assembled as a matrix (eq. 5.14):
/// Q_â = λ⁻² Dᵀ [σφ² I + A Q_b Aᵀ] D, with the baseline covariance Q_b of code + INS
/// coordinates (variance `q_delta_m2` per axis, 0 = no INS): eq. 5.12's scalar-weighted
/// mean when `thesis_weighting`, else the least-squares (q_p N + q_δ I)⁻¹. Its numeric
/// determinant checks the closed forms (eq. 5.7, 5.17/5.18).
Eigen::MatrixXd AssembledAmbiguityCovariance(const std::vector<Eigen::Vector3d>& los_l, double code_sigma_m,
                                             double phase_sigma_m, double wavelength_m, double q_delta_m2,
                                             bool thesis_weighting = true);

/// Eq. 5.17/5.18: |Q_â| with an INS coordinate observation of variance `q_delta_m2` [m²].
double AdopClosedFormIns(const std::vector<Eigen::Vector3d>& los_l, double code_sigma_m, double phase_sigma_m,
                         double wavelength_m, double q_delta_m2);

/// Eq. 5.7: |Q_â| = m (σφ²/λ²)^(m−1) (1 + σp²/σφ²)^3 for m satellites, one epoch.
double AdopClosedFormGps(int num_sats, double code_sigma_m, double phase_sigma_m, double wavelength_m);

/// Position variance [m²] per axis of a free-inertial INS after t seconds of the 15-state
/// error model (position, velocity, attitude, accel bias, gyro bias) at acceleration A.
/// Covariance propagation with the given parameters (docs/adop.md §3).
std::vector<double> InsPositionVariance(const InsErrorParams& p, double accel_mps2, double dt_s, int steps);

/// INS coordinate variance per axis [m²] at times `t_s` (> 0, increasing) since the INS
/// was last initialised: tr(P_rr)/3 of InsPositionVariance, plus Table 5.1's initial
/// position variance when `opt.absolute_ins_position`. All zero for ImuGrade::kNone.
std::vector<double> InsCoordinateVariance(const AdopOptions& opt, const std::vector<double>& t_s);

/// The ADOP curve over K epochs of the synthetic geometry AdopGeometry(num_sats, good).
std::vector<AdopEpoch> ComputeAdop(const AdopOptions& opt);

/// ADOP after each epoch of a window over a real geometry: `los_enu[i]` are the unit
/// line-of-sight vectors of the same m satellites (same order) at epoch i, `t_s[i]` the time
/// since the window start (the first epoch; its INS age), `q_delta_m2[i]` the INS coordinate
/// variance at epoch i (0 = GPS only). Kinematic: the baseline is re-estimated every epoch,
/// so epoch informations add, Q_â(K)⁻¹ = Σ_i Q_â,1,i⁻¹, with the INS variance of the
/// accumulation mode (kRepeated: q_δ at the last epoch for all; kSum: each its own).
/// Uses opt's sigmas, wavelength, weighting and accumulation; kOnce is not defined for a
/// changing geometry (std::invalid_argument). Constant geometry: equals ComputeAdop.
std::vector<AdopEpoch> AdopOverEpochs(const std::vector<std::vector<Eigen::Vector3d>>& los_enu,
                                      const std::vector<double>& t_s, const std::vector<double>& q_delta_m2,
                                      const AdopOptions& opt);

/// Dilution of precision of a single-receiver position + clock solution.
struct Dop {
  double gdop = 0, pdop = 0, hdop = 0, vdop = 0, tdop = 0;
};
/// DOP from unit line-of-sight vectors (local ENU, receiver to satellite), unit weights:
/// Q = (GᵀG)⁻¹ with rows G_i = (−los_iᵀ, 1). nullopt with fewer than 4 satellites or a
/// singular geometry.
std::optional<Dop> ComputeDop(const std::vector<Eigen::Vector3d>& los_enu);

/// Unit line-of-sight vector (ENU) from azimuth (from north, clockwise) and elevation [rad].
Eigen::Vector3d LosFromAzEl(double azimuth_rad, double elevation_rad);

}  // namespace dgpos::gnss
