#pragma once
/// @file
/// The double-difference (DD) measurement model of code and carrier phase on L1/L2 (thesis
/// eq. 2.2-2.3), reusable by any filter whose state contains the rover antenna position and
/// single-difference (SD) ambiguities: the RTK filter here and the tightly coupled INS/GNSS
/// filter (fusion) both call DdEpoch::Linearize at their own linearisation point.
///
/// Ambiguity bookkeeping (docs/gnss.md §6): a filter carries one SD ambiguity state per
/// (satellite, frequency), N_sd = N_rover − N_base [cycles]. A DD phase row between satellite
/// s and reference satellite r reads λ(N_sd,s − N_sd,r), so a change of reference satellite
/// needs no state transformation and the DD correlation is carried by D (R_dd = D R_sd Dᵀ).
/// Only DD combinations are observable; ambiguity resolution works on them (rtk.hpp).
#include <array>
#include <string>
#include <vector>
#include <Eigen/Core>
#include "dgpos/gnss/ephemeris.hpp"
#include "dgpos/gnss/observation.hpp"

namespace dgpos::gnss {

/// Measurement noise and selection for the DD model.
struct DdOptions {
  double elevation_mask_rad = 10.0 * 3.14159265358979323846 / 180.0;
  /// Undifferenced zenith sigmas [m]; elevation model σ²(el) = σ0² (1 + 1/sin²el) / 2
  /// (= σ0² at zenith). Table 5.1 gives code 0.6 m, phase 3 mm for the thesis receivers.
  double code_sigma_m = 0.3;
  double phase_sigma_m = 0.003;
  bool use_l2 = true;
  bool use_code = true;
  bool use_phase = true;
  std::vector<SatId> excluded;   ///< satellites never used
  bool Validate(std::string* why) const;
};

/// An SD ambiguity's identity: satellite and frequency (0 = L1, 1 = L2).
struct AmbKey {
  SatId sat;
  int freq = 0;
  friend bool operator<(const AmbKey& a, const AmbKey& b) {
    return a.sat == b.sat ? a.freq < b.freq : a.sat < b.sat;
  }
  friend bool operator==(const AmbKey& a, const AmbKey& b) { return a.sat == b.sat && a.freq == b.freq; }
};

/// Wavelength [m] of frequency index `freq` (GPS L1/L2).
inline double Wavelength(int freq) { return freq == 0 ? kLambdaL1 : kLambdaL2; }

/// A satellite seen by both receivers at the epoch.
struct DdSatellite {
  SatId sat;
  SatState state_rover;          ///< at the rover's transmit time
  SatState state_base;           ///< at the base's transmit time
  double elevation_rad = 0.0;    ///< seen from the base (the rover's is similar on short baselines)
  double azimuth_rad = 0.0;
  double base_range_m = 0.0;     ///< computed geometric range base-satellite (Sagnac incl.)
  std::array<double, 2> sd_code_m{0, 0};      ///< SD code rover − base [m]
  std::array<double, 2> sd_phase_m{0, 0};     ///< SD phase rover − base, λφ [m]
  std::array<bool, 2> has_code{false, false};
  std::array<bool, 2> has_phase{false, false};
  std::array<double, 2> rover_doppler_hz{0, 0};
  std::array<bool, 2> lli{false, false};      ///< LLI set at rover or base
};

/// One DD row: satellite `sat` minus reference `ref`, on frequency `freq`.
struct DdRow {
  bool is_phase = true;
  int freq = 0;
  int sat_index = 0, ref_index = 0;  ///< into DdEpoch::sats()
  AmbKey amb_sat, amb_ref;           ///< SD ambiguities entering a phase row (+λ, −λ)
};

/// The model linearised at a rover position.
struct DdLinearization {
  /// Observed minus computed DD [m]. Phase rows: λφ_DD − ρ_DD (the ambiguity term
  /// λ(N_sd,s − N_sd,r) is the caller's: subtract it with its state estimate).
  Eigen::VectorXd residual_m;
  /// ∂(computed DD)/∂ r_rover_e: rows × 3 [m/m], geometric part (the troposphere height
  /// gradient, < 5e-4 m/m, is left out).
  Eigen::MatrixXd H_r_e;
  Eigen::MatrixXd R;       ///< DD covariance D R_sd Dᵀ [m²] (block per observable type)
  std::vector<DdRow> rows;
};

/// The DD data of one epoch: common satellites, reference satellites, SD observations.
class DdEpoch {
 public:
  /// Pair `rover` and `base` observations (same receiver time within 0.5 ms is the caller's
  /// job), compute satellite states from `nav` at each receiver's transmit time, keep GPS
  /// satellites with an ephemeris above the mask at the base position `r_base_e` [m], and
  /// choose each frequency's reference satellite (highest elevation with phase on it).
  static DdEpoch Build(const ObsEpoch& rover, const ObsEpoch& base, const NavData& nav,
                       const Eigen::Vector3d& r_base_e, const DdOptions& opt);

  GpsTime t() const { return t_; }
  const std::vector<DdSatellite>& sats() const { return sats_; }
  /// Index into sats() of frequency `freq`'s reference satellite, −1 when none.
  int reference(int freq) const { return ref_[freq]; }
  /// Mark satellite `sat`'s frequency `freq` phase unusable at this epoch (slip detector
  /// verdict the filter prefers to drop rather than reset). Reference is re-chosen.
  void DropPhase(SatId sat, int freq);
  const Eigen::Vector3d& r_base_e() const { return r_base_e_; }

  /// Residuals, DD covariance and design rows at rover antenna position `r_rover_e` [m]
  /// (ECEF, any linearisation point within ~1 km: the model is re-evaluated, not extrapolated).
  /// Rows: phase L1, phase L2, code L1, code L2, each over the non-reference satellites.
  DdLinearization Linearize(const Eigen::Vector3d& r_rover_e) const;

  /// Number of DD phase rows on `freq`.
  int NumPhaseDd(int freq) const;

 private:
  void ChooseReferences();
  GpsTime t_;
  std::vector<DdSatellite> sats_;
  std::array<int, 2> ref_{-1, -1};
  Eigen::Vector3d r_base_e_ = Eigen::Vector3d::Zero();
  DdOptions opt_;
};

/// Per-receiver cycle-slip detector (docs/gnss.md §7): LLI bit 0, geometry-free phase jump
/// (L1−L2 in metres, threshold `gf_threshold_m` after a linear prediction), Melbourne–Wübbena
/// wide-lane jump (> `mw_threshold_cyc` from its running mean), Doppler-predicted phase
/// (|Δφ − D·Δt| > `doppler_threshold_cyc`), and data gaps longer than `max_gap_s`.
class SlipDetector {
 public:
  struct Options {
    double gf_threshold_m = 0.05;
    double mw_threshold_cyc = 4.0;
    double doppler_threshold_cyc = 10.0;
    double max_gap_s = 120.0;
  };
  SlipDetector() = default;
  explicit SlipDetector(const Options& o) : opt_(o) {}
  /// Process one epoch (any time direction, monotone); returns per satellite in `epoch.sats`
  /// order the slip flags of L1 and L2 (L2 is flagged with L1 when the GF/MW test fires).
  std::vector<std::array<bool, 2>> Update(const ObsEpoch& epoch);
  /// Melbourne–Wübbena running mean [wide-lane cycles] of `sat`, and its sample count.
  bool WideLane(SatId sat, double* mean_cyc, int* n) const;

 private:
  struct Track {
    GpsTime t;
    bool valid = false;
    double phase1 = 0, phase2 = 0, doppler1 = 0;
    double gf_m = 0, gf_prev_m = 0, gf_dt_prev = 0;
    bool gf_has_prev = false;
    double mw_mean = 0;
    int mw_n = 0;
  };
  Options opt_;
  std::vector<std::pair<SatId, Track>> tracks_;
  Track* Find(SatId s);
};

}  // namespace dgpos::gnss
