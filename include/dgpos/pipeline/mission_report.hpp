#pragma once
/// @file
/// What the mission report shows and how it is drawn (report.html): ground track with strips
/// and photo centres, altitude, GNSS fix status and satellites, IMU spectra before/after
/// prefiltering, noise-parameter evolution, position/attitude std, EO minus reference per
/// photo (thesis Figs 7.5, 7.6, 7.9), check-point residuals (Fig. 7.10), the stage table.
#include <array>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dgpos/core/imu.hpp"
#include "dgpos/core/trajectory.hpp"
#include "dgpos/gnss/rtk.hpp"
#include "dgpos/io/progress.hpp"
#include "dgpos/photo/exterior_orientation.hpp"
#include "dgpos/pipeline/compare.hpp"
#include "dgpos/pipeline/mission.hpp"
#include "dgpos/pipeline/run_mission.hpp"

namespace dgpos::pipeline {

/// A spectrum for the report: frequency [Hz] and amplitude per channel.
struct ReportSpectrum {
  std::string label;
  std::vector<double> f_hz;
  std::vector<std::vector<double>> amplitude;  ///< per channel (6: gyro x y z, accel x y z)
};
/// Noise parameters per moving window for one channel (Figs 4.9/4.10).
struct ReportNoiseTrack {
  std::string channel;
  std::vector<double> t_s, gamma, sigma2, sigma_w2;
};

struct MissionReportData {
  std::string mission_name, crs;
  const ImuSeries* imu_raw = nullptr;
  const GnssSolution* gnss = nullptr;
  std::vector<gnss::RtkEpochResult> rtk;
  const Trajectory* traj = nullptr;
  const Trajectory* forward = nullptr;
  std::vector<ReportSpectrum> spectra;         ///< before / after prefiltering
  std::vector<ReportNoiseTrack> noise;
  std::vector<double> truth_t;                 ///< [s] from the start
  std::vector<std::array<double, 6>> truth_err;  ///< E, N, U [m], roll, pitch, heading [rad]
  std::vector<photo::ExteriorOrientation> eo;
  std::vector<std::string> eo_diff_id;
  std::vector<std::array<double, 6>> eo_diff;  ///< E, N, H [m], roll, pitch, azimuth [rad]
  std::vector<std::string> cp_id;
  std::vector<Eigen::Vector3d> cp_diff;        ///< E, N, H [m]
  std::vector<double> delay_scan_s, delay_scan_cost;
  std::string delay_note;  ///< attitude delay estimate, or why it is not observable
  std::vector<StageRecord> stages;
  std::map<std::string, ComponentStats> eo_vs_reference, checkpoints;
  std::vector<std::string> notes;              ///< e.g. where the simulation differs from the thesis
  std::vector<CompareRow> compare;             ///< prefilter comparison (report.compare or OUT/compare.csv)
  std::vector<std::string> compare_notes;
};

/// The report document (self-contained HTML).
std::string RenderMissionReport(const MissionReportData& d);

/// The resolved mission configuration as JSON (for summary.json).
nlohmann::json MissionConfigJson(const MissionConfig& m);

/// Prefilter the IMU with `method` (see MissionConfig::prefilter) and the optional YAML
/// config; `static_s` > 0: the leading static span [s] where dither spikes are identified
/// (thesis 3.1). Fills the spectra and noise tracks of `rep`.
Result<ImuSeries> RunPrefilterStage(const ImuSeries& imu, const std::string& method, const std::string& config_path,
                                    double static_s, const ProgressFn& progress, MissionReportData* rep);

}  // namespace dgpos::pipeline
