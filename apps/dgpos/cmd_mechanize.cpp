// dgpos mechanize: free-inertial strapdown navigation of an IMU record (docs/ins.md).
#include <spdlog/spdlog.h>

#include <memory>

#include "command.hpp"
#include "imu_options.hpp"
#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/io/imu_io.hpp"
#include "dgpos/io/progress.hpp"
#include "dgpos/io/text.hpp"
#include "dgpos/io/trajectory_io.hpp"
#include "dgpos/ins/mechanization.hpp"

namespace {
struct Opts {
  std::string imu, format = "kfgins", imu_csv, init, init_from, out;
  int gps_week = -1;
  double aid_height = 0.0;
  bool aid = false;
  bool allow_gaps = false;
};
}  // namespace

DGPOS_COMMAND("mechanize", "Free-inertial strapdown mechanization of an IMU file (docs/ins.md)", [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("--imu", o->imu, "IMU file")->required();
  sub.add_option("--imu-format", o->format, std::string(dgpos::cli::kImuFormatHelp) + "; default kfgins");
  sub.add_option("--imu-csv", o->imu_csv, dgpos::cli::kImuCsvHelp);
  auto* init = sub.add_option("--init", o->init, "Initial LAT,LON,H,ROLL,PITCH,HEADING (deg, m), at rest");
  auto* from = sub.add_option("--init-from", o->init_from, "Initial state interpolated from a trajectory CSV");
  init->excludes(from);
  sub.add_option("--gps-week", o->gps_week, "GPS week of the IMU tags (default: from --init-from, else required for kfgins)");
  sub.add_option("--aid-height", o->aid_height, "Hold the vertical channel at this height [m] (default: free-inertial)")
      ->each([o](const std::string&) { o->aid = true; });
  sub.add_flag("--allow-gaps", o->allow_gaps,
               "Continue over gaps up to 1 s (the lost increments are lost motion); default: refuse");
  sub.add_option("--out", o->out, "Output trajectory CSV")->required();
  return dgpos::cli::Runner([o]() {
    using namespace dgpos;
    if (o->init.empty() == o->init_from.empty())
      return cli::UsageError("mechanize", "give exactly one of --init and --init-from");
    ins::NavState s0;
    Trajectory ref;
    if (!o->init_from.empty()) {
      auto r = io::ReadTrajectoryCsv(o->init_from);
      if (!r) throw DataError(r.error());
      ref = std::move(r).value();
      if (ref.records.empty()) throw DataError(o->init_from, 0, "", "trajectory has no records");
      if (o->gps_week < 0) o->gps_week = ref.records.front().t.Week();
    } else {
      std::vector<std::string_view> f;
      io::SplitFields(o->init, &f, ",");
      if (f.size() != 6) return cli::UsageError("mechanize", "--init needs LAT,LON,H,ROLL,PITCH,HEADING");
      double v[6];
      for (int i = 0; i < 6; ++i)
        if (!io::ParseDouble(f[i], &v[i]))
          return cli::UsageError("mechanize", "--init: field " + std::to_string(i + 1) + " is not a number");
      s0.lat = v[0] * kDeg;
      s0.lon = v[1] * kDeg;
      s0.h = v[2];
      s0.C_l_b = C_l_b_FromRollPitchHeading({v[3] * kDeg, v[4] * kDeg, v[5] * kDeg});
    }
    io::ImuReadOptions ro;
    if (auto why = cli::ApplyImuFormat(o->format, o->imu_csv, &ro); !why.empty()) return cli::UsageError("mechanize", why);
    if (o->format != "binary" && ro.csv.time_kind == "sow" && o->gps_week < 0)
      return cli::UsageError("mechanize", "--gps-week is needed for files tagged in seconds of week with --init");
    ro.gps_week = o->gps_week < 0 ? 0 : o->gps_week;
    auto imu_r = io::ReadImu(o->imu, o->format, ro);
    if (!imu_r) throw DataError(imu_r.error());
    const ImuSeries& imu = imu_r.value();
    if (imu.size() < 2) throw DataError(o->imu, 0, "", "fewer than 2 IMU samples");
    {
      std::vector<GpsTime> tags;
      tags.reserve(imu.size());
      for (const auto& x : imu.samples) tags.push_back(x.t);
      const auto gaps = FindGaps(tags, 1.0 / imu.nominal_rate_hz, 1.5);
      for (const auto& g : gaps) {
        const std::string what = "gap of " + std::to_string(SecondsBetween(g.to, g.from)) + " s after GPS sow " +
                                 std::to_string(g.from.Sow()) + " (nominal interval " +
                                 std::to_string(1.0 / imu.nominal_rate_hz) + " s)";
        if (!o->allow_gaps) throw DataError(o->imu, 0, "t", what + "; increments are missing (use --allow-gaps to go on)");
        spdlog::warn("{}: {}", o->imu, what);
      }
    }
    if (!o->init_from.empty()) {
      auto r = InterpolateTrajectory(ref, imu.samples.front().t);
      if (!r) throw DataError(r.error());
      s0 = ins::NavStateFromRecord(r.value());
    }
    s0.t = imu.samples.front().t;
    ins::MechanizerOptions mo;
    if (o->aid) mo.aiding_height_m = o->aid_height;
    std::string why;
    if (!mo.Validate(&why)) return cli::UsageError("mechanize", why);
    Trajectory out;
    out.reference_point = "IMU centre";
    out.comments.push_back("dgpos mechanize: free-inertial from " + o->imu);
    out.records.reserve(imu.size());
    auto push = [&](const ins::NavState& s) { out.records.push_back(ins::RecordFromNavState(s)); };
    push(s0);
    ins::Mechanizer m(s0, mo);
    ProgressBar bar("mechanize", !cli::Globals().quiet);
    for (size_t i = 1; i < imu.size(); ++i) {
      const ins::StepStatus st = m.Step(imu.samples[i]);
      if (st != ins::StepStatus::kOk) {
        // The reader guarantees increasing time; a refused step is a gap.
        throw DataError(o->imu, 0, "t",
                        "gap of " + std::to_string(SecondsBetween(imu.samples[i].t, imu.samples[i - 1].t)) +
                            " s before sample " + std::to_string(i + 1) + " (GPS sow " +
                            std::to_string(imu.samples[i].t.Sow()) + "); free-inertial navigation stops at gaps");
      }
      push(m.state());
      if (i % 4096 == 0) bar.Update(static_cast<double>(i) / static_cast<double>(imu.size()));
    }
    bar.Finish();
    auto w = io::WriteTrajectoryCsv(o->out, out);
    if (!w) throw DataError(w.error());
    spdlog::info("mechanized {} samples ({:.1f} min) to {}", imu.size(),
                 SecondsBetween(imu.samples.back().t, imu.samples.front().t) / 60.0, o->out);
    return 0;
  });
});
