#pragma once
/// @file
/// Kinematic/static DD carrier-phase positioning (thesis ch. 2.2, eq. 2.2-2.3): an extended
/// Kalman filter with rover position, velocity and one SD ambiguity per (satellite, frequency)
/// (dd_model.hpp), LAMBDA integer resolution of the DD ambiguities with a ratio test,
/// fix-and-hold, forward/backward/combined runs. docs/gnss.md §6-8.
#include <functional>
#include <map>
#include <string>
#include <vector>
#include <Eigen/Core>
#include "dgpos/gnss/ambiguity_states.hpp"
#include "dgpos/gnss/dd_model.hpp"
#include "dgpos/gnss/ephemeris.hpp"
#include "dgpos/gnss/observation.hpp"
#include "dgpos/core/trajectory.hpp"
#include "dgpos/gnss/spp.hpp"

namespace dgpos::gnss {

enum class RtkMode { kKinematic, kStatic };
enum class RtkDirection { kForward, kBackward, kCombined };
/// Differential ionosphere: ignored (short baselines), estimated as one SD slant delay state
/// per satellite (L1 metres; code +γ_f I, phase −γ_f I), or estimated when the baseline at
/// initialisation exceeds `iono_auto_baseline_m`.
enum class IonoMode { kOff, kEstimate, kAuto };

struct RtkOptions {
  RtkMode mode = RtkMode::kKinematic;
  RtkDirection direction = RtkDirection::kForward;
  DdOptions dd;
  SlipDetector::Options slip;
  SppOptions spp;
  double accel_psd = 1.0;             ///< kinematic: white acceleration PSD [m²/s³] per axis
  double amb_init_sigma_cyc = 30.0;   ///< initial SD ambiguity sigma [cycles]
  double amb_process_noise_cyc2ps = 1e-8;  ///< SD ambiguity random walk [cycles²/s]
  double ratio_threshold = 3.0;       ///< accept the fix when sqnorm2/sqnorm1 >= this
  int min_fix_dd = 4;                 ///< minimal number of DD ambiguities to attempt a fix
  bool fix_and_hold = true;           ///< feed fixed DDs back as pseudo-measurements
  int hold_after_epochs = 1;          ///< hold only after this many consecutive fixed epochs
  double hold_sigma_cyc = 0.001;
  double max_age_s = 30.0;            ///< base/rover epochs further apart are not paired
  double innovation_gate_m = 3.0;     ///< phase residuals above this reset that ambiguity
  IonoMode iono = IonoMode::kOff;     ///< kEstimate: experimental (float only on the 35-km tests)
  double iono_auto_baseline_m = 10e3;
  double iono_prior_ppm = 2.0;        ///< prior SD iono sigma: ppm × baseline / sin(el)
  double iono_process_noise_m2ps = 1e-7;  ///< SD iono random walk [m²/s]
  bool Validate(std::string* why) const;
};

/// Integer resolution of DD ambiguities carried as SD states of any filter (reusable by the
/// tightly coupled INS/GNSS filter): a = T x with one row per DD (+1 at the satellite's SD
/// state, −1 at the reference's), LAMBDA on (a, T P Tᵀ), ratio test, and the state and
/// covariance conditioned on the best integer vector z:
///   x_fix = x − P Tᵀ Q_a⁻¹ (a − z),  P_fix = P − P Tᵀ Q_a⁻¹ T P.
struct AmbiguityFix {
  bool fixed = false;        ///< ratio >= threshold
  double ratio = 0.0;        ///< sqnorm2 / sqnorm1
  Eigen::VectorXd z;         ///< best integer DD vector [cycles]
  Eigen::MatrixXd T;         ///< DD operator on the state (nd × n)
  Eigen::VectorXd x_fixed;   ///< conditioned state (valid when fixed)
  Eigen::MatrixXd P_fixed;   ///< conditioned covariance (valid when fixed)
};
/// `dd_pairs`: (state index of the satellite's SD ambiguity, of the reference's) per DD.
AmbiguityFix FixDdAmbiguities(const Eigen::VectorXd& x, const Eigen::MatrixXd& P,
                              const std::vector<std::pair<int, int>>& dd_pairs, double ratio_threshold);

/// Same for any integer combinations T x of the state (rows of integers), e.g. wide lanes.
AmbiguityFix FixAmbiguityCombination(const Eigen::VectorXd& x, const Eigen::MatrixXd& P, const Eigen::MatrixXd& T,
                                     double ratio_threshold);

/// Apply fixed DDs as pseudo-measurements T x = z with sigma `sigma_cyc` (fix-and-hold).
void HoldDdAmbiguities(const AmbiguityFix& fix, double sigma_cyc, Eigen::VectorXd* x, Eigen::MatrixXd* P);

/// One solution epoch (rover antenna phase centre).
struct RtkEpochResult {
  GpsTime t;
  Eigen::Vector3d r_e = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_e = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cov_r_e = Eigen::Matrix3d::Identity();
  int quality = 0;         ///< 1 fixed, 2 float, 5 single (SPP), 0 none
  int num_sats = 0;
  double ratio = 0.0;
  double age_s = 0.0;      ///< rover − base time [s]
  int num_dd = 0;          ///< DD phase rows used
  /// The satellites of the epoch's DD set (DdEpoch::sats(), num_sats of them): azimuth and
  /// elevation seen from the base [rad]. For DOP/ADOP of the mission's geometry.
  struct SatGeometry {
    SatId sat;
    double azimuth_rad = 0.0, elevation_rad = 0.0;
  };
  std::vector<SatGeometry> sat_geometry;
};

/// The filter, one epoch at a time (time may run backwards: a backward pass is the same
/// filter fed in reverse). Numeric only: no I/O, no printing.
class RtkFilter {
 public:
  explicit RtkFilter(const RtkOptions& opt);
  /// Process the rover epoch with the matching base epoch. `r_base_e` base antenna [m].
  RtkEpochResult Update(const ObsEpoch& rover, const ObsEpoch& base, const NavData& nav,
                        const Eigen::Vector3d& r_base_e);

 private:
  void Predict(double dt);
  /// SD ambiguity [cycles] (k.freq 0/1) or SD ionosphere [m] (k.freq == kIonoFreq).
  void AddOrResetAmbiguity(const AmbKey& k, double value_cyc, double sigma) { amb_.AddOrReset(k, value_cyc, sigma, &x_, &P_); }
  int StateIndex(const AmbKey& k) const { return amb_.Index(k); }
  RtkOptions opt_;
  Eigen::VectorXd x_;     ///< [r_e(3), v_e(3), SD ambiguities [cycles]]
  Eigen::MatrixXd P_;
  AmbiguityStates amb_{6};   ///< ambiguity (or ionosphere, freq == kIonoFreq) of state 6 + i
  static constexpr int kIonoFreq = -1;
  bool initialised_ = false;
  bool estimate_iono_ = false;
  int consecutive_fixes_ = 0;
  GpsTime t_prev_;
  SlipDetector rover_slip_, base_slip_;
};

/// Rover epochs (index, flag <= 1) with the base epoch nearest in time within `max_age_s`
/// (index), in rover order.
std::vector<std::pair<size_t, size_t>> PairRoverBase(const ObsData& rover, const ObsData& base, double max_age_s);

/// Whole-file processing: pair rover and base epochs by time tag, run forward, backward or
/// both and combine (fixed epochs preferred, else covariance-weighted mean).
/// `progress` (may be empty) receives the fraction done.
std::vector<RtkEpochResult> ProcessRtk(const ObsData& rover, const ObsData& base, const NavData& nav,
                                       const Eigen::Vector3d& r_base_e, const RtkOptions& opt,
                                       const std::function<void(double)>& progress = {});

/// Combine forward and backward results of the same epochs (matched by time).
std::vector<RtkEpochResult> CombineForwardBackward(const std::vector<RtkEpochResult>& fwd,
                                                   const std::vector<RtkEpochResult>& bwd);

/// Results as loose-coupling fixes (geodetic, ENU sigmas, Q, ns, ratio); epochs with
/// quality 0 are left out.
GnssSolution ToGnssSolution(const std::vector<RtkEpochResult>& r);

}  // namespace dgpos::gnss
