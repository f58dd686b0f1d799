#include "dgpos/pipeline/simulate_mission.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"
#include "dgpos/io/atomic_file.hpp"
#include "dgpos/io/imu_io.hpp"
#include "dgpos/io/photo_io.hpp"
#include "dgpos/io/rinex.hpp"
#include "dgpos/io/sim_io.hpp"
#include "dgpos/io/trajectory_io.hpp"
#include "dgpos/photo/camera.hpp"
#include "dgpos/sim/block_sim.hpp"
#include "dgpos/sim/flight.hpp"
#include "dgpos/sim/gnss_sim.hpp"

namespace dgpos::pipeline {
namespace fs = std::filesystem;

bool SimulateMissionOptions::Validate(std::string* why) const {
  auto fail = [&](const std::string& m) { if (why) *why = m; return false; };
  if (gnss && nav_file.empty()) return fail("a navigation file is needed to simulate GNSS");
  if (!(gnss_code_sigma_m > 0) || !(gnss_phase_sigma_m > 0)) return fail("GNSS noise must be > 0");
  if (max_sats < 0) return fail("max_sats must be >= 0");
  return true;
}

namespace {
#define DGPOS_TRY(expr)            \
  do {                             \
    auto _r = (expr);              \
    if (!_r) return _r.error();    \
  } while (0)
}  // namespace

Result<SimulatedMissionSummary> SimulateMission(const sim::Scenario& s, const SimulateMissionOptions& opt,
                                                const std::string& out_dir, const ProgressFn& progress) {
  std::string why;
  if (!s.Validate(&why)) return Error{"", 0, "scenario", why};
  if (!opt.Validate(&why)) return Error{"", 0, "simulate", why};
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return Error{out_dir, 0, "", "cannot create folder: " + ec.message()};
  const std::string dir = out_dir + "/";
  auto report = [&](double f) { if (progress) progress(f); };
  SimulatedMissionSummary sum;

  // 1. Flight: truth at the IMU rate and the erroneous IMU.
  const sim::FlightSimulation flight = sim::SimulateFlight(s, [&](double f) { report(0.4 * f); });
  DGPOS_TRY(io::WriteTrajectoryCsv(dir + "truth.csv", flight.truth));
  DGPOS_TRY(io::WriteImuKfgins(dir + "imu.txt", flight.imu));
  DGPOS_TRY(io::WriteFileAtomic(dir + "scenario.yaml", io::ScenarioToYaml(s)));
  sum.imu_samples = flight.imu.size();
  sum.strips = flight.strips.size();
  sum.duration_s = SecondsBetween(flight.end, flight.static_start);
  report(0.5);

  // 2. GNSS: base and rover observations on real orbits.
  const geodesy::Geodetic base{s.gnss.base_lat, s.gnss.base_lon, s.gnss.base_h_m};
  Eigen::Vector3d r_base_e = geodesy::EcefFromGeodetic(base);
  std::string nav_name;
  if (opt.gnss) {
    auto nav = io::ReadRinexNav(opt.nav_file);
    if (!nav) return nav.error();
    sim::GnssSimOptions g;
    g.interval_s = 1.0 / s.gnss.rate_hz;
    g.elevation_mask_rad = s.gnss.elevation_mask;
    g.code_sigma_m = opt.gnss_code_sigma_m;
    g.phase_sigma_m = opt.gnss_phase_sigma_m;
    g.iono_ppm = opt.iono_ppm;
    g.tropo_ppm = opt.tropo_ppm;
    g.max_sats = opt.max_sats;
    g.slip_rate_per_hour = opt.slip_rate_per_hour;
    g.l_ba_b_frd = C_rfu_frd().transpose() * s.gnss.l_ba_b;
    auto obs = sim::SimulateGnssObservations(flight.truth, nav.value(), base, g, s.seed + 1000);
    if (!obs) return obs.error();
    DGPOS_TRY(io::WriteRinex3Obs(dir + "base.obs", obs.value().base));
    DGPOS_TRY(io::WriteRinex3Obs(dir + "rover.obs", obs.value().rover));
    nav_name = fs::path(opt.nav_file).filename().string();
    std::error_code cec;
    fs::copy_file(opt.nav_file, dir + nav_name, fs::copy_options::overwrite_existing, cec);
    if (cec) return Error{opt.nav_file, 0, "", "cannot copy navigation file: " + cec.message()};
    sum.gnss_epochs = obs.value().rover.epochs.size();
    r_base_e = obs.value().r_base_e;
    const Eigen::Vector3d r_site = geodesy::EcefFromGeodetic({s.plan.site_lat, s.plan.site_lon, s.plan.ground_h_m});
    sum.baseline_km = (r_site - r_base_e).norm() / 1000.0;
  }
  report(0.7);

  // 3. Photogrammetric block over the strips. The processing camera file holds the nominal
  // mounting (lever arm known from the installation, boresight and delay unknown: they are
  // what `calibrate` recovers from the reference EO).
  photo::Camera cam_true;
  cam_true.focal_length_m = s.camera.focal_length_m;
  cam_true.format_m = Eigen::Vector2d(s.camera.format_m, s.camera.format_m);
  cam_true.l_bc_b = s.camera.l_bc_b;
  cam_true.delay_s = s.camera.delay_s;
  cam_true.boresight = photo::BoresightFromC_b_c(ExpSO3(s.camera.boresight) * photo::C_b_c0());
  if (opt.block) {
    sim::BlockSimOptions b;
    b.strips = flight.strips;
    b.forward_overlap = s.camera.forward_overlap;
    b.ground_height_m = s.plan.ground_h_m;
    b.nominal_flying_height_m = s.plan.strip_height_agl_m;
    b.seed = s.seed + 2000;
    auto block = sim::SimulateBlock(flight.truth, cam_true, b);
    if (!block) return block.error();
    const auto& B = block.value();
    auto frame = photo::MappingFrame::FromDefinition(B.crs);
    if (!frame) return frame.error();
    photo::Camera cam_nominal = cam_true;
    cam_nominal.delay_s = 0.0;
    cam_nominal.boresight = photo::OmegaPhiKappa{};
    DGPOS_TRY(io::WriteCamera(dir + "camera.yaml", cam_nominal,
                              {"nominal camera: lever arm from the installation; boresight and delay to be calibrated"}));
    DGPOS_TRY(io::WriteCamera(dir + "camera_true.yaml", cam_true, {"the simulated truth (not used by dgpos run)"}));
    DGPOS_TRY(io::WriteEvents(dir + "events.csv", B.events));
    DGPOS_TRY(io::WriteEoCsv(dir + "eo_truth.csv", B.eo_reference, B.crs));
    DGPOS_TRY(io::WriteEoCsv(dir + "eo_exact.csv", B.eo_exact, B.crs));
    DGPOS_TRY(io::WriteImagePoints(dir + "image_points.csv", B.image_points));
    DGPOS_TRY(io::WriteControlPoints(dir + "points.csv", B.points, frame.value()));
    sum.photos = B.events.size();
    for (const auto& p : B.points) (p.is_check ? sum.check_points : sum.control_points)++;
  }
  report(0.9);

  // 4. mission.yaml for `dgpos run`.
  YAML::Emitter y;
  y << YAML::Comment("dgpos mission, written by dgpos simulate (scenario '" + s.name + "', seed " +
                     std::to_string(s.seed) + ")");
  y << YAML::BeginMap;
  y << YAML::Key << "mission" << YAML::Value << YAML::BeginMap << YAML::Key << "name" << YAML::Value << s.name
    << YAML::Key << "gps_week" << YAML::Value << flight.static_start.Week() << YAML::EndMap;
  y << YAML::Key << "imu" << YAML::Value << YAML::BeginMap << YAML::Key << "file" << YAML::Value << "imu.txt"
    << YAML::Key << "format" << YAML::Value << "kfgins" << YAML::Key << "grade" << YAML::Value << s.grade
    << YAML::Key << "rate_hz" << YAML::Value << s.imu_rate_hz << YAML::EndMap;
  if (opt.gnss) {
    const Eigen::Vector3d l_frd = C_rfu_frd().transpose() * s.gnss.l_ba_b;
    y << YAML::Key << "gnss" << YAML::Value << YAML::BeginMap << YAML::Key << "rover" << YAML::Value << "rover.obs"
      << YAML::Key << "base" << YAML::Value << "base.obs" << YAML::Key << "nav" << YAML::Value << YAML::Flow
      << YAML::BeginSeq << nav_name << YAML::EndSeq << YAML::Key << "base_xyz_m" << YAML::Value << YAML::Flow
      << YAML::BeginSeq << r_base_e.x() << r_base_e.y() << r_base_e.z() << YAML::EndSeq << YAML::Key
      << "lever_arm_frd_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << l_frd.x() << l_frd.y() << l_frd.z()
      << YAML::EndSeq
      // The simulated receivers' noise and mask, so the DGPS weights them as simulated.
      << YAML::Key << "code_sigma_m" << YAML::Value << opt.gnss_code_sigma_m << YAML::Key << "phase_sigma_m"
      << YAML::Value << opt.gnss_phase_sigma_m << YAML::Key << "elevation_mask_deg" << YAML::Value
      << s.gnss.elevation_mask / kDeg << YAML::EndMap;
  }
  if (opt.block) {
    y << YAML::Key << "camera" << YAML::Value << "camera.yaml";
    y << YAML::Key << "events" << YAML::Value << "events.csv";
    y << YAML::Key << "image_points" << YAML::Value << "image_points.csv";
    y << YAML::Key << "checkpoints" << YAML::Value << "points.csv";
    y << YAML::Key << "reference_eo" << YAML::Value << "eo_truth.csv";
  }
  y << YAML::Key << "truth" << YAML::Value << "truth.csv";
  y << YAML::Key << "processing" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "static_window_sow" << YAML::Value << YAML::Flow << YAML::BeginSeq << flight.static_start.Sow()
    << flight.static_end.Sow() << YAML::EndSeq;
  y << YAML::Key << "calibrate" << YAML::Value << opt.block;
  // The simulated IMU's output delay (LTN-90-100-like, thesis 6.2) is unknown to the
  // processing: the filter estimates the GNSS-IMU time offset.
  y << YAML::Key << "estimate_time_offset" << YAML::Value << (s.imu.delay_s != 0.0);
  y << YAML::EndMap << YAML::EndMap;
  DGPOS_TRY(io::WriteFileAtomic(dir + "mission.yaml", std::string(y.c_str()) + "\n"));
  sum.mission_yaml = dir + "mission.yaml";
  report(1.0);
  return sum;
}

}  // namespace dgpos::pipeline
