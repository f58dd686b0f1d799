#pragma once
/// @file
/// The prefilter comparison of thesis Table 3.2 / Figs 3.4 and 7.7: rerun a mission under each
/// prefilter and with the conventional (CKF) and adaptive (AKF) Kalman filter, and tabulate
/// the attitude at the exposure stations against the reference EO (docs/pipeline.md
/// "Comparison", docs/thesis-reproduction.md).
#include <functional>
#include <string>
#include <vector>

#include "dgpos/core/error.hpp"
#include "dgpos/pipeline/mission.hpp"
#include "dgpos/pipeline/run_mission.hpp"

namespace dgpos::report {
class HtmlReport;
}

namespace dgpos::pipeline {

/// One run of the comparison: prefilter method, Kalman filter (ckf|akf), attitude minus
/// reference at the exposure stations [rad].
struct CompareRow {
  std::string method, filter;
  ComponentStats azimuth, roll, pitch;
};

/// What the calibration run of CompareOptions::calibration == "once" found.
struct CompareCalibration {
  bool fixed = false;            ///< false: each variant calibrated itself
  std::string method;            ///< prefilter of the calibration run
  double camera_delay_s = 0.0, time_offset_s = 0.0;
  double boresight_rad[3] = {0, 0, 0};  ///< omega, phi, kappa
  bool camera_calibrated = false, time_offset_estimated = false;
};

struct CompareOptions {
  std::vector<std::string> methods;                ///< empty: all (PrefilterMethods())
  std::vector<std::string> filters = {"ckf", "akf"};
  /// "once" (the thesis' processing, ch. 6.3 and 7.2): one calibration run with the mission's
  /// own processing estimates the camera delay and boresight (when `processing.calibrate`)
  /// and the GNSS-IMU time offset (when `processing.estimate_time_offset`); every variant
  /// then runs with these held fixed, so a prefilter's lag or bias shows in its row.
  /// "each": every variant re-estimates them (a constant lag of the prefilter is absorbed).
  std::string calibration = "once";
  bool quiet = true;
  /// Called after each run with its row (for a progress table).
  std::function<void(const CompareRow&)> on_row;
};

/// Run `m` once per (filter, method) into `out_dir`/runs/<method>-<filter>/ (no report.html
/// per run). Fails when the mission has no reference EO or no photo matched it.
Result<std::vector<CompareRow>> RunCompare(const MissionConfig& m, const std::string& out_dir,
                                           const CompareOptions& opt, CompareCalibration* calib = nullptr);
/// Notes for compare.html / the report saying how the comparison was processed.
std::vector<std::string> CompareNotes(const CompareCalibration& c);

/// compare.csv: method,filter, then mean,std,rms,maxdev [arcsec] of azimuth, roll, pitch, n_photos.
std::string CompareCsv(const std::vector<CompareRow>& rows);
/// Read a compare.csv written by CompareCsv; errors name FILE:LINE:field.
Result<std::vector<CompareRow>> ReadCompareCsv(const std::string& path);

/// The comparison section (table and bar chart of RMS per method) added to a report.
void AddCompareSection(report::HtmlReport& r, const std::vector<CompareRow>& rows);
/// compare.html: a self-contained document with the comparison section and `notes`.
std::string RenderCompareReport(const std::string& mission_name, const std::vector<CompareRow>& rows,
                                const std::vector<std::string>& notes);

}  // namespace dgpos::pipeline
