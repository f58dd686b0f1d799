// dgpos compare MISSION.yaml --out DIR: rerun a mission under each prefilter and CKF vs AKF,
// and tabulate the attitude at the exposure stations against the reference EO (thesis
// Table 3.2 and Figs 3.4, 7.7); writes DIR/compare.csv and DIR/compare.html.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>

#include "command.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/io/atomic_file.hpp"
#include "dgpos/io/config.hpp"
#include "dgpos/pipeline/compare.hpp"

namespace {
struct Opts {
  std::string mission, out, calibration = "once";
  std::vector<std::string> sets, methods;
  bool no_akf = false;
};
}  // namespace

DGPOS_COMMAND("compare", "Rerun a mission under every prefilter and CKF vs AKF; write compare.csv and compare.html (thesis Table 3.2)",
              [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("mission", o->mission, "Mission YAML with a reference EO")->required();
  sub.add_option("--out", o->out, "Output folder (compare.csv, compare.html, runs/<method>-<filter>/)")->required();
  sub.add_option("--set", o->sets, "Override a mission key for every run (repeatable)");
  sub.add_option("--methods", o->methods, "Prefilter methods (default: all eleven)")->delimiter(',');
  sub.add_option("--calibration", o->calibration,
                 "once: camera delay/boresight and GNSS-IMU time offset calibrated in one run with the mission's "
                 "prefilter, then fixed (the thesis' processing); each: every run re-estimates them")
      ->check(CLI::IsMember({"once", "each"}))
      ->capture_default_str();
  sub.add_flag("--no-akf", o->no_akf, "Only the conventional Kalman filter");
  return dgpos::cli::Runner([o]() {
    using namespace dgpos;
    auto c = io::Config::Load(o->mission);
    if (!c) throw DataError(c.error());
    io::Config cfg = c.value();
    auto s = cfg.SetAll(o->sets);
    if (!s) throw DataError(s.error());
    auto m = pipeline::MissionFromConfig(cfg);
    if (!m) throw DataError(m.error());
    if (m.value().reference_eo_file.empty())
      return cli::UsageError("compare", "the mission has no reference_eo to compare with");
    pipeline::CompareOptions co;
    co.methods = o->methods;
    co.calibration = o->calibration;
    if (o->no_akf) co.filters = {"ckf"};
    co.on_row = [](const pipeline::CompareRow& r) {
      std::printf("%-12s %-4s %12.2f %12.2f %12.2f %12.2f\n", r.method.c_str(), r.filter.c_str(),
                  r.azimuth.rms / kArcsec, r.azimuth.mean / kArcsec, r.roll.rms / kArcsec, r.pitch.rms / kArcsec);
      std::fflush(stdout);
    };
    std::printf("%-12s %-4s %12s %12s %12s %12s\n", "method", "kf", "azimuth rms", "azimuth mean", "roll rms",
                "pitch rms");
    pipeline::CompareCalibration cal;
    auto rows = pipeline::RunCompare(m.value(), o->out, co, &cal);
    if (!rows) throw DataError(rows.error());
    for (const auto& n : pipeline::CompareNotes(cal)) std::printf("%s\n", n.c_str());
    auto w = io::WriteFileAtomic(o->out + "/compare.csv", pipeline::CompareCsv(rows.value()));
    if (!w) throw DataError(w.error());
    w = io::WriteFileAtomic(o->out + "/compare.html",
                            pipeline::RenderCompareReport(m.value().name, rows.value(), pipeline::CompareNotes(cal)));
    if (!w) throw DataError(w.error());
    std::printf("written %s/compare.csv and %s/compare.html\n", o->out.c_str(), o->out.c_str());
    return 0;
  });
});
