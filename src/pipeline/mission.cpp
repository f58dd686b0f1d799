#include "dgpos/pipeline/mission.hpp"

#include <set>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/sim/imu_errors.hpp"

namespace dgpos::pipeline {

bool MissionConfig::Validate(std::string* why) const {
  auto fail = [&](const std::string& m) { if (why) *why = m; return false; };
  if (imu_file.empty()) return fail("imu.file is required");
  if (gnss_solution_file.empty() && rover_obs.empty()) return fail("need gnss.solution or gnss.rover + gnss.base + gnss.nav");
  if (!rover_obs.empty() && (base_obs.empty() || nav_files.empty()))
    return fail("gnss.rover needs gnss.base and gnss.nav");
  static const std::set<std::string> kPre = {"none", "butterworth", "dither", "bartlett", "hann", "hamming",
                                             "blackman", "kaiser", "remez", "ls", "ls+denoise"};
  for (const auto& c : report_compare_methods)
    if (!kPre.count(c)) return fail("report.compare: '" + c + "' is not a prefilter method");
  if (!kPre.count(prefilter)) return fail("processing.prefilter '" + prefilter + "' is not one of none, butterworth, "
                                          "dither, bartlett, hann, hamming, blackman, kaiser, remez, ls, ls+denoise");
  if (integration != "lc" && integration != "tc") return fail("processing.integration must be lc or tc");
  if (calibrate && reference_eo_file.empty()) return fail("processing.calibrate needs reference_eo");
  if (report_compare && reference_eo_file.empty()) return fail("report.compare needs reference_eo");
  if (delay_from != "attitude" && delay_from != "positions") return fail("processing.delay_from must be attitude or positions");
  if (!image_points_file.empty() && !HasPhoto()) return fail("image_points need camera and events");
  if (static_window_sow && !(static_window_sow->second > static_window_sow->first))
    return fail("processing.static_window_sow must be [start, end] with end > start");
  return fusion.Validate(why);
}

std::optional<fusion::ImuErrorSpec> FilterSpecForGrade(const std::string& grade) {
  auto m = sim::GradeModel(grade);
  if (!m) return std::nullopt;
  fusion::ImuErrorSpec s;
  // White noise densities; a floor keeps the ideal grade's filter well conditioned.
  s.gyro_arw = std::max(m->gyro.white, 1e-4 * kDegPerSqrtHour);
  s.accel_vrw = std::max(m->accel.white, 1e-4 * kMpsPerSqrtHour);
  // Bias: constant part plus Gauss-Markov part as one GM state; 1/f noise adds to it.
  const double gb = std::max(m->gyro.bias.norm() / std::sqrt(3.0), m->gyro.gm_sigma);
  const double ab = std::max(m->accel.bias.norm() / std::sqrt(3.0), m->accel.gm_sigma);
  s.gyro_bias_sd = std::max(gb, 1e-4 * kDegPerHour);
  s.accel_bias_sd = std::max(ab, 1.0 * kMicroG);
  s.gyro_bias_tau_s = std::max(m->gyro.gm_tau_s, 3600.0);
  s.accel_bias_tau_s = std::max(m->accel.gm_tau_s, 3600.0);
  s.gyro_sf_sd = std::max(m->gyro.scale.norm() / std::sqrt(3.0), 1e-6);
  s.accel_sf_sd = std::max(m->accel.scale.norm() / std::sqrt(3.0), 1e-6);
  s.sf_tau_s = 36000.0;
  return s;
}

Result<MissionConfig> MissionFromConfig(const io::Config& cfg) {
  static const std::set<std::string> kTop = {"mission", "imu", "gnss", "camera", "events", "image_points",
                                             "checkpoints", "reference_eo", "dem", "height_m", "truth", "processing",
                                             "integration", "report"};
  for (const auto& kv : cfg.root()) {
    const std::string k = kv.first.as<std::string>();
    if (!kTop.count(k)) cfg.Fail(k, "unknown key (see docs/pipeline.md)");
  }
  MissionConfig m;
  m.path = cfg.path();
  m.name = cfg.GetString("mission.name", m.name);
  m.gps_week = cfg.GetInt("mission.gps_week", 0);
  m.imu_file = cfg.GetPath("imu.file");
  m.imu_format = cfg.GetString("imu.format", m.imu_format);
  if (!io::IsImuFormat(m.imu_format)) cfg.Fail("imu.format", "unknown IMU format '" + m.imu_format + "' (kfgins, binary, csv)");
  if (cfg.Has("imu.csv") && m.imu_format != "csv") cfg.Fail("imu.csv", "a column map needs imu.format: csv");
  if (m.imu_format == "csv") m.imu_csv = io::ImuCsvFormatFromConfig(cfg, "imu.csv");
  m.imu_grade = cfg.GetString("imu.grade", m.imu_grade);
  m.gnss_solution_file = cfg.GetPath("gnss.solution");
  m.gnss_solution_format = cfg.GetString("gnss.solution_format", m.gnss_solution_format);
  m.rover_obs = cfg.GetPath("gnss.rover");
  m.base_obs = cfg.GetPath("gnss.base");
  m.nav_files = cfg.GetPaths("gnss.nav");
  if (cfg.Has("gnss.base_xyz_m")) {
    const auto v = cfg.GetDoubles("gnss.base_xyz_m", {});
    if (v.size() != 3) cfg.Fail("gnss.base_xyz_m", "expected [X, Y, Z] in metres");
    m.base_xyz_m = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  if (cfg.Has("gnss.lever_arm_frd_m")) {
    const auto v = cfg.GetDoubles("gnss.lever_arm_frd_m", {});
    if (v.size() != 3) cfg.Fail("gnss.lever_arm_frd_m", "expected [forward, right, down] in metres");
    m.l_ba_frd_m = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  // DGPS processing of the receivers: their noise (zenith, undifferenced) and the fixing rules.
  m.rtk.direction = gnss::RtkDirection::kCombined;
  m.rtk.dd.code_sigma_m = cfg.GetDouble("gnss.code_sigma_m", m.rtk.dd.code_sigma_m);
  m.rtk.dd.phase_sigma_m = cfg.GetDouble("gnss.phase_sigma_m", m.rtk.dd.phase_sigma_m);
  m.rtk.dd.elevation_mask_rad = cfg.GetDouble("gnss.elevation_mask_deg", m.rtk.dd.elevation_mask_rad / kDeg) * kDeg;
  m.rtk.ratio_threshold = cfg.GetDouble("gnss.ratio_threshold", m.rtk.ratio_threshold);
  {
    const std::string iono = cfg.GetString("gnss.iono", "auto");
    if (iono == "auto") m.rtk.iono = gnss::IonoMode::kAuto;
    else if (iono == "off") m.rtk.iono = gnss::IonoMode::kOff;
    else if (iono == "estimate") m.rtk.iono = gnss::IonoMode::kEstimate;
    else cfg.Fail("gnss.iono", "expected auto, off or estimate");
  }
  if (std::string why; !m.rtk.Validate(&why)) cfg.Fail("gnss", why);
  m.camera_file = cfg.GetPath("camera");
  m.events_file = cfg.GetPath("events");
  m.image_points_file = cfg.GetPath("image_points");
  m.checkpoints_file = cfg.GetPath("checkpoints");
  m.reference_eo_file = cfg.GetPath("reference_eo");
  m.dem_file = cfg.GetPath("dem");
  m.truth_file = cfg.GetPath("truth");
  if (cfg.Has("height_m")) m.ground_height_m = cfg.GetDouble("height_m", 0.0);
  m.prefilter = cfg.GetString("processing.prefilter", m.prefilter);
  m.prefilter_config = cfg.GetPath("processing.prefilter_config");
  m.integration = cfg.GetString("processing.integration", m.integration);
  m.smooth = cfg.GetBool("processing.smooth", m.smooth);
  m.adaptive = cfg.GetBool("processing.adaptive", m.adaptive);
  m.calibrate = cfg.GetBool("processing.calibrate", m.calibrate);
  m.delay_from = cfg.GetString("processing.delay_from", m.delay_from);
  m.crs = cfg.GetString("processing.crs", "");
  if (cfg.Has("report.compare")) {
    const YAML::Node n = cfg.Node("report.compare");
    if (n.IsSequence()) {
      for (const auto& e : n) m.report_compare_methods.push_back(e.as<std::string>());
      m.report_compare = true;
    } else {
      m.report_compare = cfg.GetBool("report.compare", false);
    }
  }
  if (cfg.Has("processing.static_window_sow")) {
    const auto v = cfg.GetDoubles("processing.static_window_sow", {});
    if (v.size() != 2) cfg.Fail("processing.static_window_sow", "expected [start_sow, end_sow]");
    m.static_window_sow = std::make_pair(v[0], v[1]);
  }
  auto spec = FilterSpecForGrade(m.imu_grade);
  if (!spec) cfg.Fail("imu.grade", "unknown grade '" + m.imu_grade + "' (ideal, navigation, tactical, consumer)");
  m.fusion.imu = *spec;
  m.fusion.l_ba_b = C_rfu_frd() * m.l_ba_frd_m;
  m.fusion.smooth = m.smooth;
  // GNSS-IMU time offset (the LTN-90-100 outputs ~55 ms late, thesis 6.2) and lever arm as
  // filter states, on request.
  m.fusion.states.time_offset = cfg.GetBool("processing.estimate_time_offset", false);
  m.fusion.states.lever_arm = cfg.GetBool("processing.estimate_lever_arm", false);
  m.fusion.adaptive.enabled = m.adaptive;
  if (m.static_window_sow) {
    m.fusion.alignment.static_from = GpsTime::FromWeekSow(m.gps_week, m.static_window_sow->first);
    m.fusion.alignment.static_to = GpsTime::FromWeekSow(m.gps_week, m.static_window_sow->second);
  }
  std::string why;
  if (!m.Validate(&why)) return Error{cfg.path(), 0, "", why};
  return m;
}

}  // namespace dgpos::pipeline
