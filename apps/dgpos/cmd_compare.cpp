// dgpos compare MISSION.yaml --out DIR: rerun a mission under each prefilter and CKF vs AKF,
// and tabulate the attitude at the exposure stations against the reference EO (thesis
// Table 3.2 and Fig. 7.7).
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "command.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/io/atomic_file.hpp"
#include "dgpos/io/config.hpp"
#include "dgpos/pipeline/prefilter_stage.hpp"
#include "dgpos/pipeline/run_mission.hpp"

namespace {
struct Opts {
  std::string mission, out;
  std::vector<std::string> sets, methods;
  bool no_akf = false;
};
}  // namespace

DGPOS_COMMAND("compare", "Rerun a mission under every prefilter and CKF vs AKF; write compare.csv (thesis Table 3.2)",
              [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("mission", o->mission, "Mission YAML with a reference EO")->required();
  sub.add_option("--out", o->out, "Output folder (compare.csv, runs/<method>-<filter>/)")->required();
  sub.add_option("--set", o->sets, "Override a mission key for every run (repeatable)");
  sub.add_option("--methods", o->methods, "Prefilter methods (default: all eleven)")->delimiter(',');
  sub.add_flag("--no-akf", o->no_akf, "Only the conventional Kalman filter");
  return dgpos::cli::Runner([o]() {
    using namespace dgpos;
    auto c = io::Config::Load(o->mission);
    if (!c) throw DataError(c.error());
    const std::vector<std::string> methods = o->methods.empty() ? pipeline::PrefilterMethods() : o->methods;
    std::string csv =
        "method,filter,azimuth_mean_arcsec,azimuth_std_arcsec,azimuth_rms_arcsec,azimuth_maxdev_arcsec,"
        "roll_mean_arcsec,roll_std_arcsec,roll_rms_arcsec,roll_maxdev_arcsec,"
        "pitch_mean_arcsec,pitch_std_arcsec,pitch_rms_arcsec,pitch_maxdev_arcsec,n_photos\n";
    std::vector<std::string> filters = {"ckf"};
    if (!o->no_akf) filters.push_back("akf");
    std::printf("%-12s %-4s %12s %12s %12s\n", "method", "kf", "azimuth rms", "roll rms", "pitch rms");
    for (const auto& f : filters) {
      for (const auto& meth : methods) {
        io::Config cfg = c.value();
        std::vector<std::string> sets = o->sets;
        sets.push_back("processing.prefilter=" + meth);
        sets.push_back(std::string("processing.adaptive=") + (f == "akf" ? "true" : "false"));
        auto s = cfg.SetAll(sets);
        if (!s) throw DataError(s.error());
        auto m = pipeline::MissionFromConfig(cfg);
        if (!m) throw DataError(m.error());
        if (m.value().reference_eo_file.empty())
          return cli::UsageError("compare", "the mission has no reference_eo to compare with");
        pipeline::RunOptions ro;
        ro.quiet = true;
        ro.report = false;
        std::string tag = meth;
        for (char& ch : tag) if (ch == '+') ch = '_';
        auto r = pipeline::RunMission(m.value(), o->out + "/runs/" + tag + "-" + f, ro);
        if (!r) throw DataError(r.error());
        const auto& e = r.value().eo_vs_reference;
        auto row = [&](const char* k) {
          const auto& st = e.at(k);
          char b[160];
          std::snprintf(b, sizeof b, "%.3f,%.3f,%.3f,%.3f", st.mean / kArcsec, st.std / kArcsec, st.rms / kArcsec,
                        st.max_dev / kArcsec);
          return std::string(b);
        };
        if (!e.count("azimuth_rad")) return cli::UsageError("compare", "no photos matched the reference EO");
        csv += meth + "," + f + "," + row("azimuth_rad") + "," + row("roll_rad") + "," + row("pitch_rad") + "," +
               std::to_string(e.at("azimuth_rad").n) + "\n";
        std::printf("%-12s %-4s %12.2f %12.2f %12.2f\n", meth.c_str(), f.c_str(), e.at("azimuth_rad").rms / kArcsec,
                    e.at("roll_rad").rms / kArcsec, e.at("pitch_rad").rms / kArcsec);
        std::fflush(stdout);
      }
    }
    auto w = io::WriteFileAtomic(o->out + "/compare.csv", csv);
    if (!w) throw DataError(w.error());
    std::printf("written %s/compare.csv\n", o->out.c_str());
    return 0;
  });
});
