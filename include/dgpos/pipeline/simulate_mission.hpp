#pragma once
/// @file
/// A complete simulated mission (issue 8): the flight simulator (truth + IMU), the GNSS
/// simulator (base + rover RINEX 3 on real broadcast orbits) and the photogrammetric block
/// simulator (camera events, reference EO, image points, control and check points), written
/// to one folder with a `mission.yaml` that `dgpos run` processes.
#include <string>

#include "dgpos/core/error.hpp"
#include "dgpos/io/progress.hpp"
#include "dgpos/sim/scenario.hpp"

namespace dgpos::pipeline {

struct SimulateMissionOptions {
  std::string nav_file;         ///< RINEX navigation file with real orbits covering the flight
  bool gnss = true;             ///< simulate GNSS observations
  bool block = true;            ///< simulate the photogrammetric block
  /// GNSS simulator knobs not in the scenario (thesis ch. 5/7 defaults).
  double gnss_code_sigma_m = 0.6, gnss_phase_sigma_m = 0.003;
  double iono_ppm = 1.0, tropo_ppm = 0.2;
  int max_sats = 0;             ///< 0 = all visible (weak constellations by a mask or this)
  double slip_rate_per_hour = 0.0;
  bool Validate(std::string* why) const;
};

struct SimulatedMissionSummary {
  std::string mission_yaml;  ///< path of the written mission.yaml
  size_t imu_samples = 0, gnss_epochs = 0, photos = 0, control_points = 0, check_points = 0, strips = 0;
  double duration_s = 0.0;
  double baseline_km = 0.0;
};

/// Simulate everything for `scenario` into `out_dir` (created). Every file is written
/// atomically; mission.yaml last. Deterministic in scenario.seed.
Result<SimulatedMissionSummary> SimulateMission(const sim::Scenario& scenario, const SimulateMissionOptions& opt,
                                                const std::string& out_dir, const ProgressFn& progress = {});

}  // namespace dgpos::pipeline
