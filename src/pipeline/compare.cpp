#include "dgpos/pipeline/compare.hpp"

#include <cstdio>

#include "dgpos/core/units.hpp"
#include "dgpos/io/photo_io.hpp"
#include "dgpos/io/text.hpp"
#include "dgpos/pipeline/prefilter_stage.hpp"

namespace dgpos::pipeline {

Result<std::vector<CompareRow>> RunCompare(const MissionConfig& mission, const std::string& out_dir,
                                           const CompareOptions& opt, CompareCalibration* calib_out) {
  if (mission.reference_eo_file.empty())
    return Error{mission.path, 0, "reference_eo", "the comparison needs a reference EO (thesis Table 3.2)"};
  if (opt.calibration != "once" && opt.calibration != "each")
    return Error{mission.path, 0, "calibration", "'" + opt.calibration + "' is not once or each"};
  const std::vector<std::string>& methods = opt.methods.empty() ? PrefilterMethods() : opt.methods;
  MissionConfig base = mission;
  CompareCalibration cal;
  cal.method = mission.prefilter;
  cal.camera_calibrated = mission.calibrate;
  cal.time_offset_estimated = mission.fusion.states.time_offset;
  if (opt.calibration == "once" && (mission.calibrate || mission.fusion.states.time_offset)) {
    RunOptions ro;
    ro.quiet = opt.quiet;
    ro.report = false;
    auto r = RunMission(mission, out_dir + "/runs/calibration", ro);
    if (!r) return r.error();
    if (!r.value().camera) return Error{mission.path, 0, "camera", "the calibration run computed no EO"};
    const photo::Camera& cam = *r.value().camera;
    cal.fixed = true;
    cal.camera_delay_s = cam.delay_s;
    cal.boresight_rad[0] = cam.boresight.omega;
    cal.boresight_rad[1] = cam.boresight.phi;
    cal.boresight_rad[2] = cam.boresight.kappa;
    cal.time_offset_s = r.value().time_offset_s;
    if (mission.calibrate) {
      const std::string cam_file = out_dir + "/camera_calibrated.yaml";
      auto w = io::WriteCamera(cam_file, cam, {"camera delay and boresight calibrated once by dgpos compare with "
                                               "prefilter " + mission.prefilter + " (runs/calibration)"});
      if (!w) return w.error();
      base.camera_file = cam_file;
      base.calibrate = false;
    }
    if (mission.fusion.states.time_offset) {
      base.fusion.states.time_offset = false;
      base.fusion.time_offset_s = cal.time_offset_s;
    }
  }
  if (calib_out) *calib_out = cal;
  std::vector<CompareRow> rows;
  for (const auto& f : opt.filters) {
    if (f != "ckf" && f != "akf") return Error{base.path, 0, "filter", "'" + f + "' is not ckf or akf"};
    for (const auto& meth : methods) {
      MissionConfig m = base;
      m.prefilter = meth;
      m.adaptive = f == "akf";
      RunOptions ro;
      ro.quiet = opt.quiet;
      ro.report = false;
      std::string tag = meth;
      for (char& ch : tag)
        if (ch == '+') ch = '_';
      auto r = RunMission(m, out_dir + "/runs/" + tag + "-" + f, ro);
      if (!r) return r.error();
      const auto& e = r.value().eo_vs_reference;
      if (!e.count("azimuth_rad") || e.at("azimuth_rad").n == 0)
        return Error{base.reference_eo_file, 0, "", "no photo matched the reference EO"};
      CompareRow row{meth, f, e.at("azimuth_rad"), e.at("roll_rad"), e.at("pitch_rad")};
      if (opt.on_row) opt.on_row(row);
      rows.push_back(row);
    }
  }
  return rows;
}

std::vector<std::string> CompareNotes(const CompareCalibration& c) {
  char b[400];
  std::vector<std::string> n;
  if (c.fixed) {
    std::snprintf(b, sizeof b,
                  "Calibrated once, as in the thesis (ch. 6.3, 7.2), from a run with prefilter '%s': camera delay "
                  "%.1f ms, boresight %.4f / %.4f / %.4f deg, GNSS-IMU time offset %.1f ms%s. Every variant below "
                  "uses these fixed values, so a prefilter's lag or bias shows in its row.",
                  c.method.c_str(), c.camera_delay_s * 1e3, c.boresight_rad[0] / kDeg, c.boresight_rad[1] / kDeg,
                  c.boresight_rad[2] / kDeg, c.time_offset_s * 1e3, c.time_offset_estimated ? "" : " (given)");
    n.push_back(b);
  } else {
    n.push_back(std::string("Each variant ") +
                (c.camera_calibrated ? "calibrates its own camera delay and boresight" : "uses the mission's camera") +
                (c.time_offset_estimated ? " and estimates its own GNSS-IMU time offset" : "") +
                ": a constant lag of a prefilter is absorbed (not the thesis' processing).");
  }
  return n;
}

namespace {
const char* kHeader =
    "method,filter,azimuth_mean_arcsec,azimuth_std_arcsec,azimuth_rms_arcsec,azimuth_maxdev_arcsec,"
    "roll_mean_arcsec,roll_std_arcsec,roll_rms_arcsec,roll_maxdev_arcsec,"
    "pitch_mean_arcsec,pitch_std_arcsec,pitch_rms_arcsec,pitch_maxdev_arcsec,n_photos";

std::string Cells(const ComponentStats& s) {
  char b[160];
  std::snprintf(b, sizeof b, "%.3f,%.3f,%.3f,%.3f", s.mean / kArcsec, s.std / kArcsec, s.rms / kArcsec,
                s.max_dev / kArcsec);
  return b;
}
}  // namespace

std::string CompareCsv(const std::vector<CompareRow>& rows) {
  std::string csv = std::string(kHeader) + "\n";
  for (const auto& r : rows)
    csv += r.method + "," + r.filter + "," + Cells(r.azimuth) + "," + Cells(r.roll) + "," + Cells(r.pitch) + "," +
           std::to_string(r.azimuth.n) + "\n";
  return csv;
}

Result<std::vector<CompareRow>> ReadCompareCsv(const std::string& path) {
  auto text = io::ReadWholeFile(path);
  if (!text) return text.error();
  io::LineCursor cur(text.value());
  std::string_view line;
  std::vector<std::string_view> f;
  std::vector<std::string> names;
  if (!cur.Next(&line) || io::Trim(line) != kHeader)
    return Error{path, 1, "", "expected the compare.csv header '" + std::string(kHeader) + "'"};
  io::SplitExact(kHeader, ',', &f);
  for (auto s : f) names.emplace_back(s);
  std::vector<CompareRow> rows;
  while (cur.Next(&line)) {
    if (io::IsBlank(line)) continue;
    io::SplitExact(io::Trim(line), ',', &f);
    if (f.size() != names.size())
      return Error{path, cur.line_number(), "", "expected " + std::to_string(names.size()) + " fields, found " +
                                                    std::to_string(f.size())};
    CompareRow r;
    r.method = std::string(f[0]);
    r.filter = std::string(f[1]);
    double v[12];
    for (int k = 0; k < 12; ++k)
      if (!io::ParseDouble(f[2 + k], &v[k]))
        return Error{path, cur.line_number(), names[2 + k], "not a number: '" + std::string(f[2 + k]) + "'"};
    long long n = 0;
    if (!io::ParseInt(f[14], &n) || n < 0) return Error{path, cur.line_number(), "n_photos", "not a count"};
    ComponentStats* st[3] = {&r.azimuth, &r.roll, &r.pitch};
    for (int c = 0; c < 3; ++c) {
      st[c]->mean = v[4 * c] * kArcsec;
      st[c]->std = v[4 * c + 1] * kArcsec;
      st[c]->rms = v[4 * c + 2] * kArcsec;
      st[c]->max_dev = v[4 * c + 3] * kArcsec;
      st[c]->n = static_cast<int>(n);
    }
    rows.push_back(r);
  }
  if (rows.empty()) return Error{path, 0, "", "no rows"};
  return rows;
}

}  // namespace dgpos::pipeline
