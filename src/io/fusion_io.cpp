#include "dgpos/io/fusion_io.hpp"

#include <cstdio>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/io/atomic_file.hpp"

namespace dgpos::io {

namespace {
Eigen::Vector3d Vec3(const Config& c, const std::string& key, const Eigen::Vector3d& def) {
  const std::vector<double> v = c.GetDoubles(key, {def.x(), def.y(), def.z()});
  if (v.size() != 3) c.Fail(key, "expected a list of 3 numbers");
  return {v[0], v[1], v[2]};
}
}  // namespace

IntegrateConfig ReadIntegrateConfig(const Config& c) {
  IntegrateConfig r;
  fusion::Options& o = r.options;
  r.mode = c.GetString("mode", r.mode);
  if (r.mode != "lc" && r.mode != "tc") c.Fail("mode", "must be lc or tc");
  r.gps_week = c.GetInt("gps_week", 0);
  r.imu_file = c.GetPath("imu.file");
  r.imu_format = c.GetString("imu.format", r.imu_format);
  if (!IsImuFormat(r.imu_format)) c.Fail("imu.format", "unknown IMU format '" + r.imu_format + "' (kfgins, binary, csv)");
  r.imu_csv = ImuCsvFormatFromConfig(c, "imu.csv");
  r.gnss_file = c.GetPath("gnss.file");
  r.gnss_format = c.GetString("gnss.format", r.gnss_format);
  r.out_file = c.GetPath("output.file");
  r.log_file = c.GetPath("output.log");

  // Lever arm in the FRD axes users measure in -> b = RFU, once.
  o.l_ba_b = C_rfu_frd() * Vec3(c, "gnss.lever_arm_frd_m", Eigen::Vector3d::Zero());
  o.gnss_sd_scale = c.GetDouble("gnss.sd_scale", o.gnss_sd_scale);
  o.gnss_sd_floor_m = c.GetDouble("gnss.sd_floor_m", o.gnss_sd_floor_m);
  o.use_gnss_velocity = c.GetBool("gnss.use_velocity", o.use_gnss_velocity);
  o.time_offset_s = c.GetDouble("gnss.time_offset_s", o.time_offset_s);

  fusion::ImuErrorSpec& s = o.imu;
  s.gyro_arw = c.GetDouble("imu_errors.gyro_arw_deg_sqrt_h", 0.0) * kDegPerSqrtHour;
  s.accel_vrw = c.GetDouble("imu_errors.accel_vrw_mps_sqrt_h", 0.0) * kMpsPerSqrtHour;
  s.gyro_bias_sd = c.GetDouble("imu_errors.gyro_bias_sd_deg_h", 0.0) * kDegPerHour;
  s.gyro_bias_tau_s = c.GetDouble("imu_errors.gyro_bias_tau_s", 0.0);
  if (c.Has("imu_errors.accel_bias_sd_mgal"))
    s.accel_bias_sd = c.GetDouble("imu_errors.accel_bias_sd_mgal", 0.0) * kMilliGal;
  else
    s.accel_bias_sd = c.GetDouble("imu_errors.accel_bias_sd_ug", 0.0) * kMicroG;
  s.accel_bias_tau_s = c.GetDouble("imu_errors.accel_bias_tau_s", 0.0);
  s.gyro_sf_sd = c.GetDouble("imu_errors.gyro_sf_sd_ppm", 0.0) * kPpm;
  s.accel_sf_sd = c.GetDouble("imu_errors.accel_sf_sd_ppm", 0.0) * kPpm;
  s.sf_tau_s = c.GetDouble("imu_errors.sf_tau_s", 0.0);

  o.states.scale_factors = c.GetBool("states.scale_factors", false);
  o.states.lever_arm = c.GetBool("states.lever_arm", false);
  o.states.time_offset = c.GetBool("states.time_offset", false);

  fusion::InitialSd& i = o.initial;
  i.position_m = c.GetDouble("initial_sd.position_m", i.position_m);
  i.velocity_mps = c.GetDouble("initial_sd.velocity_mps", i.velocity_mps);
  i.roll_pitch_rad = c.GetDouble("initial_sd.roll_pitch_deg", i.roll_pitch_rad / kDeg) * kDeg;
  i.heading_rad = c.GetDouble("initial_sd.heading_deg", i.heading_rad / kDeg) * kDeg;
  i.lever_arm_m = c.GetDouble("initial_sd.lever_arm_m", i.lever_arm_m);
  i.time_offset_s = c.GetDouble("initial_sd.time_offset_s", i.time_offset_s);

  fusion::AlignmentOptions& a = o.alignment;
  if (c.Has("alignment.static_sow")) {
    const std::vector<double> w = c.GetDoubles("alignment.static_sow", {});
    if (w.size() != 2 || !(w[1] > w[0])) c.Fail("alignment.static_sow", "expected [start, end] seconds of week, end > start");
    a.static_from = GpsTime::FromWeekSow(r.gps_week, w[0]);
    a.static_to = GpsTime::FromWeekSow(r.gps_week, w[1]);
  }
  a.auto_static = c.GetBool("alignment.auto_static", a.auto_static);
  a.min_static_s = c.GetDouble("alignment.min_static_s", a.min_static_s);
  a.static_speed_mps = c.GetDouble("alignment.static_speed_mps", a.static_speed_mps);
  a.course_min_speed_mps = c.GetDouble("alignment.course_min_speed_mps", a.course_min_speed_mps);

  o.propagation_interval_s = c.GetDouble("filter.propagation_interval_s", o.propagation_interval_s);
  const std::string phi = c.GetString("filter.phi", "taylor2");
  if (phi == "taylor2")
    o.phi = fusion::PhiMethod::kTaylor2;
  else if (phi == "vanloan")
    o.phi = fusion::PhiMethod::kVanLoan;
  else
    c.Fail("filter.phi", "must be taylor2 or vanloan");
  o.gate.probability = c.GetDouble("filter.gate_probability", o.gate.probability);
  o.gate.max_consecutive_rejects = c.GetInt("filter.max_consecutive_rejects", o.gate.max_consecutive_rejects);
  o.zupt = c.GetBool("filter.zupt", o.zupt);
  o.zupt_sd_mps = c.GetDouble("filter.zupt_sd_mps", o.zupt_sd_mps);
  o.zupt_interval_s = c.GetDouble("filter.zupt_interval_s", o.zupt_interval_s);

  o.nhc.enabled = c.GetBool("nhc.enabled", o.nhc.enabled);
  o.nhc.sd_mps = c.GetDouble("nhc.sd_mps", o.nhc.sd_mps);
  o.nhc.interval_s = c.GetDouble("nhc.interval_s", o.nhc.interval_s);
  o.nhc.min_speed_mps = c.GetDouble("nhc.min_speed_mps", o.nhc.min_speed_mps);
  {
    // IMU body attitude w.r.t. the vehicle axes as roll, pitch, yaw [deg] (aerospace 3-2-1,
    // FRD): the same algebra as C_l_b from roll/pitch/heading with the vehicle as "level".
    const Eigen::Vector3d m = Vec3(c, "nhc.mount_rpy_deg", Eigen::Vector3d::Zero()) * kDeg;
    o.nhc.C_v_b = C_l_b_FromRollPitchHeading({m.x(), m.y(), m.z()});
  }
  o.adaptive.enabled = c.GetBool("adaptive.enabled", o.adaptive.enabled);
  o.adaptive.window = c.GetInt("adaptive.window", o.adaptive.window);
  o.adaptive.min_scale = c.GetDouble("adaptive.min_scale", o.adaptive.min_scale);
  o.smooth = c.GetBool("smoother.enabled", o.smooth);
  o.smoother_node_interval_s = c.GetDouble("smoother.node_interval_s", o.smoother_node_interval_s);

  // Tight coupling: DD model, ambiguity resolution and slip tests (user units: deg, m, cycles).
  r.rover_file = c.GetPath("tc.rover_file");
  r.base_file = c.GetPath("tc.base_file");
  r.nav_files = c.GetPaths("tc.nav_file");
  if (c.Has("tc.base_xyz_m")) {
    r.base_xyz_m = Vec3(c, "tc.base_xyz_m", Eigen::Vector3d::Zero());
    if (r.base_xyz_m.norm() < 6.0e6 || r.base_xyz_m.norm() > 6.5e6) c.Fail("tc.base_xyz_m", "expected ECEF X, Y, Z [m] near the Earth's surface");
    r.has_base_xyz = true;
  }
  fusion::TightOptions& t = r.tight;
  gnss::RtkOptions& k = t.rtk;
  k.dd.elevation_mask_rad = c.GetDouble("tc.elevation_mask_deg", k.dd.elevation_mask_rad / kDeg) * kDeg;
  k.spp.elevation_mask_rad = k.dd.elevation_mask_rad;
  k.dd.code_sigma_m = c.GetDouble("tc.code_sigma_m", k.dd.code_sigma_m);
  k.dd.phase_sigma_m = c.GetDouble("tc.phase_sigma_m", k.dd.phase_sigma_m);
  k.dd.use_l2 = c.GetBool("tc.use_l2", k.dd.use_l2);
  k.ratio_threshold = c.GetDouble("tc.ratio_threshold", k.ratio_threshold);
  k.min_fix_dd = c.GetInt("tc.min_fix_dd", k.min_fix_dd);
  k.fix_and_hold = c.GetBool("tc.fix_and_hold", k.fix_and_hold);
  k.hold_after_epochs = c.GetInt("tc.hold_after_epochs", k.hold_after_epochs);
  k.hold_sigma_cyc = c.GetDouble("tc.hold_sigma_cyc", k.hold_sigma_cyc);
  k.amb_init_sigma_cyc = c.GetDouble("tc.amb_init_sigma_cyc", k.amb_init_sigma_cyc);
  k.max_age_s = c.GetDouble("tc.max_age_s", k.max_age_s);
  k.innovation_gate_m = c.GetDouble("tc.innovation_gate_m", k.innovation_gate_m);
  t.slip_threshold_m = c.GetDouble("tc.slip_threshold_m", t.slip_threshold_m);
  k.slip.gf_threshold_m = c.GetDouble("tc.receiver_slip.gf_threshold_m", k.slip.gf_threshold_m);
  k.slip.mw_threshold_cyc = c.GetDouble("tc.receiver_slip.mw_threshold_cyc", k.slip.mw_threshold_cyc);
  k.slip.doppler_threshold_cyc = c.GetDouble("tc.receiver_slip.doppler_threshold_cyc", k.slip.doppler_threshold_cyc);
  k.slip.max_gap_s = c.GetDouble("tc.receiver_slip.max_gap_s", k.slip.max_gap_s);
  t.slip_max_interval_s = c.GetDouble("tc.slip_max_interval_s", t.slip_max_interval_s);

  std::string why;
  if (!o.Validate(&why)) c.Fail("", why);
  if (!t.Validate(&why)) c.Fail("tc", why);
  return r;
}

Result<bool> WriteFilterLog(const std::string& path, const std::vector<fusion::UpdateLog>& log) {
  AtomicFile f(path);
  if (!f.ok()) return f.error();
  std::string s =
      "gps_week,gps_sow,kind,dim,innov_1,innov_2,innov_3,innov_sd_1,innov_sd_2,innov_sd_3,nis,threshold,accepted,"
      "forced,sd_horizontal_m,sd_heading_deg,sd_level_deg\n";
  char buf[512];
  for (const fusion::UpdateLog& u : log) {
    std::snprintf(buf, sizeof buf, "%d,%.6f,%s,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%d,%.6g,%.6g,%.6g\n",
                  u.t.Week(), u.t.Sow(), fusion::UpdateKindName(u.kind), u.dim, u.innovation(0), u.innovation(1),
                  u.innovation(2), u.innovation_sd(0), u.innovation_sd(1), u.innovation_sd(2), u.nis, u.threshold,
                  u.accepted ? 1 : 0, u.forced ? 1 : 0, u.sd_horizontal_m, u.sd_heading_rad / kDeg,
                  u.sd_level_rad / kDeg);
    s += buf;
    if (s.size() > (1 << 20)) {
      f.Write(s);
      s.clear();
    }
  }
  f.Write(s);
  return f.Commit();
}

}  // namespace dgpos::io
