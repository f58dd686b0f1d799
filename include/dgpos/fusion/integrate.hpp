#pragma once
/// @file
/// Loosely coupled (decentralised, thesis ch. 5) INS/GNSS integration: the closed-loop
/// error-state filter driven by IMU increments and a GNSS position/velocity solution, with
/// ZUPT in static periods, optional non-holonomic constraints, alignment in the filter and an
/// RTS smoother. This is the entry point the pipeline calls. docs/fusion.md.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dgpos/core/error.hpp"
#include "dgpos/core/imu.hpp"
#include "dgpos/core/trajectory.hpp"
#include "dgpos/fusion/nav_state.hpp"
#include "dgpos/fusion/options.hpp"

namespace dgpos::fusion {

/// Kind of a filter update.
/// kGnssDd: DD code + phase (tight coupling); kAmbHold: fixed DD ambiguities held.
enum class UpdateKind { kGnssPosition, kGnssVelocity, kZupt, kNhc, kGnssDd, kAmbHold };
const char* UpdateKindName(UpdateKind k);

/// One line of the filter log: the update's health and the state sigmas after it.
struct UpdateLog {
  GpsTime t;
  UpdateKind kind = UpdateKind::kGnssPosition;
  int dim = 0;
  Eigen::Vector3d innovation = Eigen::Vector3d::Zero();  ///< first `dim` used
  Eigen::Vector3d innovation_sd = Eigen::Vector3d::Zero();///< sqrt(diag S)
  double nis = 0.0, threshold = 0.0;
  bool accepted = false, forced = false;
  double sd_horizontal_m = 0.0;   ///< sqrt(P_EE + P_NN) after the update
  double sd_heading_rad = 0.0;    ///< sqrt(P_phiU) after the update
  double sd_level_rad = 0.0;      ///< sqrt((P_phiE + P_phiN) / 2)
};

/// How the filter was started.
struct AlignmentReport {
  std::string method;          ///< "static levelling + GNSS track heading" or "in-motion ..."
  GpsTime start;               ///< first filter epoch
  GpsTime static_from, static_to;  ///< static window used (equal when none)
  double roll_rad = 0.0, pitch_rad = 0.0, heading_rad = 0.0;  ///< initial (roll/pitch/heading FRD/NED)
  double heading_sd_rad = 0.0;
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();  ///< initial, from the static mean
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();  ///< initial (along the up axis only)
  std::string note;            ///< e.g. why gyrocompassing was not used
};

/// One GNSS epoch of the tightly coupled filter.
struct TcEpochInfo {
  GpsTime t;
  int num_sats = 0;        ///< common satellites above the mask
  int num_phase_dd = 0;    ///< DD phase rows used
  int num_code_dd = 0;
  bool accepted = false;   ///< DD update passed the gate
  bool fixed = false;      ///< ratio test passed (held when fix-and-hold)
  double ratio = 0.0;
  int ins_slips = 0;       ///< SD ambiguities reset by the INS-predicted slip test
  int receiver_slips = 0;  ///< reset by the receiver slip detectors (LLI, GF, MW, Doppler)
};

struct IntegrationResult {
  /// At the IMU rate, IMU centre, with sd. With the time-offset state the records are
  /// expressed in the GNSS time scale (the state at IMU time tag - offset; a comment says so)
  /// and the last |offset| seconds are dropped.
  Trajectory forward;
  Trajectory smoothed;  ///< empty unless Options::smooth
  std::vector<UpdateLog> log;
  AlignmentReport alignment;
  std::vector<TimeGap> imu_gaps;  ///< reported, integrated across (increments are not invented)
  FilterState final_state;           ///< last forward state (sensor error estimates included)
  size_t smoother_nodes = 0;
  size_t smoother_bytes = 0;      ///< memory held for the smoother (nodes + nominal records)
  size_t gnss_used = 0, gnss_rejected = 0;
  std::vector<TcEpochInfo> tc_epochs;  ///< tight coupling only
};

/// Run the loosely coupled filter over the overlap of `imu` and `gnss`.
/// Errors (DataError-style, no file): no overlap, too few GNSS epochs, no speed to align the
/// heading. `progress` gets fractions in [0, 1] (forward 0–0.8, smoother 0.8–1).
Result<IntegrationResult> IntegrateLooselyCoupled(const ImuSeries& imu, const GnssSolution& gnss,
                                                  const Options& opt,
                                                  const std::function<void(double)>& progress = {});

}  // namespace dgpos::fusion
