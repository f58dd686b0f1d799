#pragma once
/// @file
/// `dgpos run`: every stage of a mission in order (docs/pipeline.md):
///   read -> prefilter -> GNSS (DGPS) -> INS/GNSS filter + smoother -> trajectory
///   -> calibration (boresight, delay) -> exterior orientation -> georeferencing
///   -> check-point statistics -> summary.json + report.html
/// Outputs are staged and moved into the output folder only when every stage succeeded.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dgpos/core/error.hpp"
#include "dgpos/io/progress.hpp"
#include "dgpos/photo/camera.hpp"
#include "dgpos/pipeline/mission.hpp"

namespace dgpos::pipeline {

/// One stage's record: name, wall time, key figures.
struct StageRecord {
  std::string name;
  double seconds = 0.0;
  nlohmann::json figures = nlohmann::json::object();
};

/// Statistics of computed minus reference values, per component (thesis Tables 3.2, 7.x).
struct ComponentStats {
  int n = 0;
  double mean = 0.0, std = 0.0, rms = 0.0, max_dev = 0.0;
};
ComponentStats Stats(const std::vector<double>& d);

struct RunOptions {
  bool quiet = false;   ///< no progress bars
  bool report = true;   ///< write report.html
  /// Called with the stage name when a stage starts (for a progress display).
  std::function<void(const std::string&)> on_stage;
};

struct MissionResult {
  std::vector<StageRecord> stages;
  nlohmann::json summary;  ///< what summary.json holds
  /// EO minus reference at the exposure stations: roll, pitch, azimuth [rad]; E, N, H [m].
  std::map<std::string, ComponentStats> eo_vs_reference;
  std::map<std::string, ComponentStats> checkpoints;  ///< de, dn, dh [m]
  /// The camera the EO was computed with (after calibration when `processing.calibrate`).
  std::optional<photo::Camera> camera;
  /// The GNSS-IMU time offset at the end of the forward filter [s] (estimated or given).
  double time_offset_s = 0.0;
};

/// Process `m` into `out_dir` (created). Errors name the file and line of the bad input;
/// on error nothing is left in out_dir that was not there before, and the folders the run
/// created (out_dir and any missing parents) are removed again when still empty.
Result<MissionResult> RunMission(const MissionConfig& m, const std::string& out_dir, const RunOptions& opt = {});

}  // namespace dgpos::pipeline
