// dgpos demo --out DIR: simulate the bundled mission (the thesis' Cologne test flight) and
// process it end to end (issue 8). `make demo` runs this.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

#include "command.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"
#include "dgpos/io/config.hpp"
#include "dgpos/io/sim_io.hpp"
#include "dgpos/pipeline/run_mission.hpp"
#include "dgpos/pipeline/simulate_mission.hpp"
#include "dgpos/sim/scenario.hpp"
#include "results_table.hpp"

#ifndef DGPOS_DATA_DIR
#define DGPOS_DATA_DIR "data"
#endif

namespace {
struct Opts {
  std::string out = "out/demo", data = DGPOS_DATA_DIR, prefilter = "ls+denoise";  // the thesis' best
  std::vector<std::string> sets, scenario_sets;
};
}  // namespace

DGPOS_COMMAND("demo", "Simulate the bundled Cologne mission (thesis ch. 7) and process it end to end", [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("--out", o->out, "Output folder (mission/ and results/ inside)")->capture_default_str();
  sub.add_option("--data", o->data, "dgpos data folder holding demo/brdc1820.10n")->capture_default_str();
  sub.add_option("--prefilter", o->prefilter, "Prefilter method for the processing")->capture_default_str();
  sub.add_option("--set", o->sets, "Override a mission processing key, e.g. --set processing.smooth=false");
  sub.add_option("--scenario-set", o->scenario_sets, "Override a simulation scenario key, e.g. --scenario-set seed=7");
  return dgpos::cli::Runner([o]() {
    using namespace dgpos;
    // The thesis' reference station was about 35 km away; the camera had an 85 ms event delay
    // (thesis 6.2, Fig. 6.5) and a boresight of a few hundredths of a degree. These demo
    // settings are scenario keys, so --scenario-set can change any of them.
    const sim::Scenario d = sim::DefaultScenario();
    const geodesy::Geodetic site{d.plan.site_lat, d.plan.site_lon, d.plan.ground_h_m};
    const geodesy::Geodetic base = geodesy::FromEnuOffset(site, Eigen::Vector3d(24750.0, 24750.0, 2.0));
    io::Config scfg;
    std::vector<std::string> ssets = {"gnss.base.lat_deg=" + std::to_string(base.lat / kDeg),
                                      "gnss.base.lon_deg=" + std::to_string(base.lon / kDeg),
                                      "gnss.base.h_m=" + std::to_string(base.h), "camera.delay_s=0.085",
                                      "camera.boresight_arcsec=[360, -180, 288]"};
    ssets.insert(ssets.end(), o->scenario_sets.begin(), o->scenario_sets.end());
    auto sst = scfg.SetAll(ssets);
    if (!sst) throw DataError(sst.error());
    auto sc = io::ScenarioFromConfig(scfg);
    if (!sc) throw DataError(sc.error());
    const sim::Scenario& s = sc.value();
    pipeline::SimulateMissionOptions so;
    so.nav_file = o->data + "/demo/brdc1820.10n";
    if (!std::filesystem::exists(so.nav_file))
      return cli::UsageError("demo", "bundled navigation file not found: " + so.nav_file + " (give --data)");
    const std::string mdir = o->out + "/mission", rdir = o->out + "/results";
    spdlog::info("simulating the demo mission '{}' into {}", s.name, mdir);
    pipeline::SimulatedMissionSummary sum;
    {
      ProgressBar bar("simulate", !cli::Globals().quiet);
      auto r = pipeline::SimulateMission(s, so, mdir, bar.fn());
      bar.Finish();
      if (!r) throw DataError(r.error());
      sum = r.value();
    }
    spdlog::info("{} IMU samples ({:.0f} min), {} GNSS epochs, {} photos in {} strips, {} control + {} check points, "
                 "base {:.1f} km away",
                 sum.imu_samples, sum.duration_s / 60.0, sum.gnss_epochs, sum.photos, sum.strips, sum.control_points,
                 sum.check_points, sum.baseline_km);
    auto c = io::Config::Load(sum.mission_yaml);
    if (!c) throw DataError(c.error());
    io::Config cfg = c.value();
    // The simulated strips are smooth (no turbulence), which leaves the delay weakly observable
    // in the attitude (the thesis' Fig. 6.5 method, also reported as delay_attitude_ms); the
    // lever arm is surveyed, so the perspective-centre residuals give the delay.
    std::vector<std::string> sets = {"processing.prefilter=" + o->prefilter, "processing.delay_from=positions"};
    sets.insert(sets.end(), o->sets.begin(), o->sets.end());
    auto st = cfg.SetAll(sets);
    if (!st) throw DataError(st.error());
    auto m = pipeline::MissionFromConfig(cfg);
    if (!m) throw DataError(m.error());
    pipeline::RunOptions ro;
    ro.quiet = cli::Globals().quiet;
    auto r = pipeline::RunMission(m.value(), rdir, ro);
    if (!r) throw DataError(r.error());
    cli::PrintResultsTable(r.value(), rdir);
    return 0;
  });
});
