// dgpos demo --out DIR: simulate the bundled mission (the thesis' Cologne test flight) and
// process it end to end (issue 8). `make demo` runs this.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

#include "command.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"
#include "dgpos/io/config.hpp"
#include "dgpos/pipeline/run_mission.hpp"
#include "dgpos/pipeline/simulate_mission.hpp"
#include "dgpos/sim/scenario.hpp"
#include "results_table.hpp"

#ifndef DGPOS_DATA_DIR
#define DGPOS_DATA_DIR "data"
#endif

namespace {
struct Opts {
  std::string out = "out/demo", data = DGPOS_DATA_DIR, prefilter = "none";
  std::vector<std::string> sets;
};
}  // namespace

DGPOS_COMMAND("demo", "Simulate the bundled Cologne mission (thesis ch. 7) and process it end to end", [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("--out", o->out, "Output folder (mission/ and results/ inside)")->capture_default_str();
  sub.add_option("--data", o->data, "dgpos data folder holding demo/brdc1820.10n")->capture_default_str();
  sub.add_option("--prefilter", o->prefilter, "Prefilter method for the processing")->capture_default_str();
  sub.add_option("--set", o->sets, "Override a mission processing key, e.g. --set processing.smooth=false");
  return dgpos::cli::Runner([o]() {
    using namespace dgpos;
    sim::Scenario s = sim::DefaultScenario();
    // The thesis' reference station was about 35 km away; the camera had an 85 ms event delay
    // (thesis 6.2, Fig. 6.5) and a boresight of a few hundredths of a degree.
    const geodesy::Geodetic site{s.plan.site_lat, s.plan.site_lon, s.plan.ground_h_m};
    const geodesy::Geodetic base = geodesy::FromEnuOffset(site, Eigen::Vector3d(24750.0, 24750.0, 0.0));
    s.gnss.base_lat = base.lat;
    s.gnss.base_lon = base.lon;
    s.gnss.base_h_m = base.h + 2.0;
    s.camera.delay_s = 0.085;
    s.camera.boresight = Eigen::Vector3d(0.10, -0.05, 0.08) * kDeg;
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
    std::vector<std::string> sets = {"processing.prefilter=" + o->prefilter};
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
