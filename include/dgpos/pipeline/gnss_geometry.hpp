#pragma once
/// @file
/// The mission's real satellite geometry, epoch by epoch, from the DD sets the gnss stage
/// built (RtkEpochResult::sat_geometry): DOP per epoch, single-epoch GPS-only ADOP, and the
/// multi-epoch GPS-only and INS-aided ADOP over a fixing window starting at an epoch (thesis
/// ch. 5 on the flown constellation; docs/adop.md §7). Feeds summary.json and report.html.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dgpos/gnss/adop.hpp"
#include "dgpos/gnss/rtk.hpp"

namespace dgpos::pipeline {

struct GnssGeometryOptions {
  /// INS grades of the aided curves (Table 5.1 parameters), one series each.
  std::vector<gnss::ImuGrade> imus{gnss::ImuGrade::kNavigation};
  int window_epochs = 6;        ///< ADOP after this many epochs of a window (chart, summary)
  int max_epochs = 30;          ///< search limit of "epochs to reach the threshold"
  double adop_threshold = 0.3;  ///< thesis §5.3: "ADOP = 0.3 is a sufficient value"
  size_t max_windows = 600;     ///< windows start every ⌈N / max_windows⌉-th epoch
  double accel_mps2 = 0.1;      ///< vehicle acceleration A of the INS covariance propagation
};

/// Per-epoch and per-window geometry figures. NaN where undefined (fewer than 4 satellites
/// for DOP and ADOP, threshold not reached within the window); windows start only at
/// epochs with at least 4 satellites.
struct GnssGeometrySeries {
  std::vector<double> t_s;                 ///< since the first RTK epoch
  std::vector<int> num_sats, quality;
  std::vector<double> gdop, pdop, hdop, vdop;
  std::vector<double> adop_single;         ///< one epoch, GPS only (eq. 5.7: depends on m only)
  std::vector<double> w_t_s;               ///< window start times
  std::vector<int> w_num_sats;             ///< satellites kept through the window
  std::vector<double> w_adop_gps;          ///< GPS only after window_epochs (NaN if the set broke)
  std::vector<std::vector<double>> w_adop_ins;   ///< per options.imus
  std::vector<double> w_epochs_gps;        ///< epochs to the threshold, GPS only
  std::vector<std::vector<double>> w_epochs_ins; ///< per options.imus
  double nominal_dt_s = 0.0;               ///< median epoch interval
  GnssGeometryOptions options;
};

/// A window starting at epoch j keeps the satellites of epoch j and extends over the
/// following epochs while every one of them is still in the DD set and no epoch interval
/// exceeds 1.5 × the nominal one; the INS age at the window's k-th epoch is k × nominal dt
/// (INS initialised one interval before the window, as the thesis' t = 1 s at epoch 1).
GnssGeometrySeries ComputeGnssGeometry(const std::vector<gnss::RtkEpochResult>& rtk, const GnssGeometryOptions& opt);

/// Key figures for summary.json: PDOP median/max, epochs with fewer than 5 satellites,
/// median ADOPs and epochs to the threshold over the windows that reach it, and how many
/// do (first INS grade of the options).
nlohmann::json GnssGeometryFigures(const GnssGeometrySeries& g);

/// The Table 5.1 grade closest to a mission's `imu.grade` (ideal/navigation -> navigation,
/// tactical/consumer -> tactical).
gnss::ImuGrade AdopGradeForMission(const std::string& imu_grade);

}  // namespace dgpos::pipeline
