// dgpos run MISSION.yaml --out DIR: every stage of a mission (docs/pipeline.md).
#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>

#include "command.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/io/config.hpp"
#include "dgpos/pipeline/run_mission.hpp"
#include "results_table.hpp"

namespace {
struct Opts {
  std::string mission, out;
  std::vector<std::string> sets;
  bool no_report = false;
};
}  // namespace

DGPOS_COMMAND("run", "Process a mission end to end: GNSS, INS/GNSS filter + smoother, EO, georeferencing, report",
              [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("mission", o->mission, "Mission YAML (docs/pipeline.md)")->required();
  sub.add_option("--out", o->out, "Output folder")->required();
  sub.add_option("--set", o->sets, "Override a mission key, e.g. --set processing.prefilter=hann (repeatable)");
  sub.add_flag("--no-report", o->no_report, "Do not write report.html");
  return dgpos::cli::Runner([o]() {
    auto c = dgpos::io::Config::Load(o->mission);
    if (!c) throw dgpos::DataError(c.error());
    dgpos::io::Config cfg = c.value();
    auto s = cfg.SetAll(o->sets);
    if (!s) throw dgpos::DataError(s.error());
    auto m = dgpos::pipeline::MissionFromConfig(cfg);
    if (!m) throw dgpos::DataError(m.error());
    dgpos::pipeline::RunOptions ro;
    ro.quiet = dgpos::cli::Globals().quiet;
    ro.report = !o->no_report;
    ro.on_stage = [](const std::string& n) { spdlog::debug("stage {}", n); };
    auto r = dgpos::pipeline::RunMission(m.value(), o->out, ro);
    if (!r) throw dgpos::DataError(r.error());
    dgpos::cli::PrintResultsTable(r.value(), o->out);
    return 0;
  });
});
