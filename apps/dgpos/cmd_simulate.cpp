// dgpos simulate: the flight simulator (docs/simulator.md).
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/io/atomic_file.hpp"
#include "dgpos/io/config.hpp"
#include "dgpos/io/imu_io.hpp"
#include "dgpos/io/progress.hpp"
#include "dgpos/io/sim_io.hpp"
#include "dgpos/io/trajectory_io.hpp"
#include "dgpos/pipeline/simulate_mission.hpp"
#include "dgpos/sim/flight.hpp"

namespace {
struct Opts {
  std::string scenario, grade, out, nav;
  std::vector<std::string> sets;
  bool flight_only = false;
};

void Check(const dgpos::Result<bool>& r) {
  if (!r) throw dgpos::DataError(r.error());
}

nlohmann::json TimeJson(dgpos::GpsTime t) { return {{"gps_week", t.Week()}, {"gps_sow", t.Sow()}}; }
}  // namespace

DGPOS_COMMAND("simulate", "Simulate a complete mission: flight, IMU of a grade, GNSS RINEX, photo block, mission.yaml",
              [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("scenario", o->scenario, "Scenario YAML (default: the thesis Cologne flight)");
  sub.add_option("--grade", o->grade, "IMU grade: ideal|navigation|tactical|consumer (overrides imu.grade)");
  sub.add_option("--set", o->sets, "Override a scenario key, e.g. --set site.lat_deg=46.5 (repeatable)")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub.add_option("--out", o->out, "Output folder (created)")->required();
  sub.add_option("--nav", o->nav,
                 "RINEX navigation file with real orbits for the GNSS simulation (default: gnss.nav_file of the "
                 "scenario if it exists, else the bundled data/demo/brdc1820.10n)");
  sub.add_flag("--flight-only", o->flight_only, "Only the flight (truth.csv, imu.txt), no GNSS/camera/mission.yaml");
  return dgpos::cli::Runner([o]() {
    dgpos::io::Config cfg;
    if (!o->scenario.empty()) {
      auto c = dgpos::io::Config::Load(o->scenario);
      if (!c) throw dgpos::DataError(c.error());
      cfg = c.value();
    }
    auto set = cfg.SetAll(o->sets);
    if (!set) throw dgpos::DataError(set.error());
    auto sc = dgpos::io::ScenarioFromConfig(cfg, o->grade);
    if (!sc) throw dgpos::DataError(sc.error());
    const dgpos::sim::Scenario& s = sc.value();
    std::error_code ec;
    std::filesystem::create_directories(o->out, ec);
    if (ec) return dgpos::cli::UsageError("simulate", "cannot create --out folder '" + o->out + "': " + ec.message());
    spdlog::info("simulating '{}' with a {} IMU at {} Hz, seed {}", s.name, s.grade, s.imu_rate_hz, s.seed);
    if (!o->flight_only) {
      // A complete mission: flight, GNSS (base + rover RINEX 3), photogrammetric block, mission.yaml.
      dgpos::pipeline::SimulateMissionOptions so;
      so.nav_file = !o->nav.empty() ? o->nav
                    : std::filesystem::exists(s.gnss.nav_file) ? s.gnss.nav_file
                                                               : std::string(DGPOS_DATA_DIR) + "/demo/brdc1820.10n";
      if (!std::filesystem::exists(so.nav_file))
        return dgpos::cli::UsageError("simulate", "navigation file not found: " + so.nav_file + " (give --nav)");
      dgpos::ProgressBar bar("simulate", !dgpos::cli::Globals().quiet);
      auto r = dgpos::pipeline::SimulateMission(s, so, o->out, bar.fn());
      bar.Finish();
      if (!r) throw dgpos::DataError(r.error());
      const auto& m = r.value();
      spdlog::info("{} IMU samples ({:.1f} min), {} GNSS epochs, {} photos in {} strips, {} control + {} check points; "
                   "mission file {}",
                   m.imu_samples, m.duration_s / 60.0, m.gnss_epochs, m.photos, m.strips, m.control_points,
                   m.check_points, m.mission_yaml);
      return 0;
    }
    dgpos::sim::FlightSimulation sim;
    {
      dgpos::ProgressBar bar("simulate", !dgpos::cli::Globals().quiet);
      sim = dgpos::sim::SimulateFlight(s, bar.fn());
      bar.Finish();
    }
    const std::string dir = o->out + "/";
    Check(dgpos::io::WriteTrajectoryCsv(dir + s.output.truth, sim.truth));
    Check(dgpos::io::WriteImuKfgins(dir + s.output.imu, sim.imu));
    Check(dgpos::io::WriteFileAtomic(dir + s.output.scenario, dgpos::io::ScenarioToYaml(s)));
    // Mission timeline for later stages (GNSS, camera, alignment).
    nlohmann::json j;
    j["scenario"] = s.name;
    j["imu_rate_hz"] = s.imu_rate_hz;
    j["imu_delay_s"] = s.imu.delay_s;
    j["static"] = {{"start", TimeJson(sim.static_start)}, {"end", TimeJson(sim.static_end)}};
    j["takeoff"] = TimeJson(sim.takeoff);
    j["landing"] = TimeJson(sim.landing);
    j["end"] = TimeJson(sim.end);
    for (const auto& w : sim.strips)
      j["strips"].push_back({{"line", w.line},
                             {"start", TimeJson(w.start)},
                             {"end", TimeJson(w.end)},
                             {"heading_deg", w.heading / dgpos::kDeg},
                             {"h_m", w.h_m}});
    Check(dgpos::io::WriteFileAtomic(dir + "flight.json", j.dump(2) + "\n"));
    spdlog::info("{} IMU samples over {:.1f} min, {} strips; static window sow {:.3f}..{:.3f}", sim.imu.size(),
                 dgpos::SecondsBetween(sim.end, sim.static_start) / 60.0, sim.strips.size(), sim.static_start.Sow(),
                 sim.static_end.Sow());
    return 0;
  });
});
