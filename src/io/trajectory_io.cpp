#include "dgpos/io/trajectory_io.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <map>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/io/atomic_file.hpp"
#include "dgpos/io/text.hpp"

namespace dgpos::io {
namespace {

void Fixed(std::string* out, double v, int decimals) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  out->append(buf, r.ptr);
}

void AppendSow(std::string* out, GpsTime t) {
  const int64_t w_ns = kSecPerWeek * kNsPerSec;
  const int64_t rem = t.ns - static_cast<int64_t>(t.Week()) * w_ns;
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, rem / kNsPerSec);
  *r.ptr++ = '.';
  int64_t frac = rem % kNsPerSec;
  for (int k = 8; k >= 0; --k) { r.ptr[k] = static_cast<char>('0' + frac % 10); frac /= 10; }
  out->append(buf, r.ptr + 9);
}

}  // namespace

void AppendTrajectoryCsvLine(const TrajectoryRecord& r, bool with_sd, std::string* out) {
  char buf[16];
  auto e = std::to_chars(buf, buf + sizeof buf, r.t.Week());
  out->append(buf, e.ptr);
  out->push_back(',');
  AppendSow(out, r.t);
  out->push_back(',');
  Fixed(out, r.lat_rad / kDeg, 11); out->push_back(',');
  Fixed(out, r.lon_rad / kDeg, 11); out->push_back(',');
  Fixed(out, r.h_m, 4);
  for (int k = 0; k < 3; ++k) { out->push_back(','); Fixed(out, r.v_eb_l[k], 5); }
  const RollPitchHeading a = RollPitchHeadingFromC_l_b(r.C_l_b);
  out->push_back(','); Fixed(out, a.roll / kDeg, 8);
  out->push_back(','); Fixed(out, a.pitch / kDeg, 8);
  out->push_back(','); double hd = a.heading / kDeg; if (hd >= 360.0) hd -= 360.0; Fixed(out, hd, 8);
  if (with_sd) {
    const auto& s = *r.sd;
    for (int k = 0; k < 6; ++k) { out->push_back(','); Fixed(out, s[k], 5); }
    for (int k = 6; k < 9; ++k) { out->push_back(','); Fixed(out, s[k] / kDeg, 8); }
  }
}

Result<bool> WriteTrajectoryCsv(const std::string& path, const Trajectory& traj) {
  AtomicFile out(path);
  if (!out.ok()) return out.error();
  bool with_sd = !traj.records.empty();
  for (const auto& r : traj.records) with_sd = with_sd && r.sd.has_value();
  std::string buf;
  buf += "# dgpos trajectory: WGS-84 geodetic, ellipsoidal height, velocity ENU, roll/pitch/heading of FRD w.r.t. NED\n";
  buf += "# reference point: " + traj.reference_point + "\n";
  for (const auto& c : traj.comments) buf += "# " + c + "\n";
  buf += kTrajectoryColumns;
  if (with_sd) { buf += ','; buf += kTrajectorySdColumns; }
  buf += '\n';
  buf.reserve(1 << 20);
  for (const auto& r : traj.records) {
    AppendTrajectoryCsvLine(r, with_sd, &buf);
    buf += '\n';
    if (buf.size() > (1 << 20) - 512) { out.Write(buf); buf.clear(); }
  }
  out.Write(buf);
  return out.Commit();
}

Result<Trajectory> ReadTrajectoryCsv(const std::string& path) {
  auto text = ReadWholeFile(path);
  if (!text) return text.error();
  LineCursor cur(text.value());
  std::string_view line;
  std::vector<std::string_view> f;
  Trajectory traj;
  traj.reference_point.clear();
  bool have_header = false;
  std::map<std::string, int> col;
  std::vector<std::string> names;
  static const char* kReq[] = {"gps_week", "gps_sow", "lat_deg", "lon_deg", "h_m", "ve_mps",
                               "vn_mps", "vu_mps", "roll_deg", "pitch_deg", "heading_deg"};
  static const char* kSd[] = {"sd_e_m", "sd_n_m", "sd_u_m", "sd_ve_mps", "sd_vn_mps", "sd_vu_mps",
                              "sd_roll_deg", "sd_pitch_deg", "sd_heading_deg"};
  int req[11], sd[9];
  bool has_sd = false;
  size_t ncols = 0;
  while (cur.Next(&line)) {
    const std::string_view tl = Trim(line);
    if (tl.empty()) continue;
    if (tl.front() == '#') {
      std::string_view c = Trim(tl.substr(1));
      const std::string_view key = "reference point:";
      if (c.substr(0, key.size()) == key) traj.reference_point = std::string(Trim(c.substr(key.size())));
      else if (c.substr(0, 17) != "dgpos trajectory:") traj.comments.emplace_back(c);
      continue;
    }
    SplitExact(tl, ',', &f);
    if (!have_header) {
      for (size_t i = 0; i < f.size(); ++i) col[std::string(f[i])] = static_cast<int>(i);
      for (int k = 0; k < 11; ++k) {
        auto it = col.find(kReq[k]);
        if (it == col.end()) return Error{path, cur.line_number(), kReq[k], "header lacks the mandatory column"};
        req[k] = it->second;
      }
      has_sd = true;
      for (int k = 0; k < 9; ++k) {
        auto it = col.find(kSd[k]);
        if (it == col.end()) has_sd = false; else sd[k] = it->second;
      }
      ncols = f.size();
      have_header = true;
      continue;
    }
    if (f.size() != ncols)
      return Error{path, cur.line_number(), "", "expected " + std::to_string(ncols) + " columns as in the header, found " +
                                                   std::to_string(f.size())};
    double v[11];
    for (int k = 0; k < 11; ++k)
      if (!ParseDouble(f[req[k]], &v[k]))
        return Error{path, cur.line_number(), kReq[k], "not a finite number: '" + std::string(f[req[k]]) + "'"};
    TrajectoryRecord r;
    if (v[0] != std::floor(v[0]) || v[0] < 0) return Error{path, cur.line_number(), "gps_week", "not a week number"};
    r.t = GpsTime::FromWeekSow(static_cast<int>(v[0]), v[1]);
    r.lat_rad = v[2] * kDeg;
    r.lon_rad = v[3] * kDeg;
    r.h_m = v[4];
    if (std::abs(v[2]) > 90.0) return Error{path, cur.line_number(), "lat_deg", "latitude outside [-90, 90]"};
    r.v_eb_l = Eigen::Vector3d(v[5], v[6], v[7]);
    r.C_l_b = C_l_b_FromRollPitchHeading({v[8] * kDeg, v[9] * kDeg, v[10] * kDeg});
    if (has_sd) {
      Eigen::Matrix<double, 9, 1> s;
      for (int k = 0; k < 9; ++k)
        if (!ParseDouble(f[sd[k]], &s[k]))
          return Error{path, cur.line_number(), kSd[k], "not a finite number: '" + std::string(f[sd[k]]) + "'"};
      for (int k = 6; k < 9; ++k) s[k] *= kDeg;
      r.sd = s;
    }
    if (!traj.records.empty() && r.t <= traj.records.back().t)
      return Error{path, cur.line_number(), "gps_sow",
                   r.t == traj.records.back().t ? "duplicate time tag" : "time goes backwards"};
    traj.records.push_back(r);
  }
  if (!have_header) return Error{path, 0, "", "no header line (expected " + std::string(kTrajectoryColumns) + ")"};
  if (traj.reference_point.empty()) traj.reference_point = "IMU centre";
  return traj;
}

Result<bool> WriteSbet(const std::string& path, const Trajectory& traj) {
  AtomicFile out(path);
  if (!out.ok()) return out.error();
  const auto& R = traj.records;
  for (size_t i = 0; i < R.size(); ++i) {
    const TrajectoryRecord& r = R[i];
    const RollPitchHeading a = RollPitchHeadingFromC_l_b(r.C_l_b);
    double rec[17] = {r.t.Sow(), r.lat_rad, r.lon_rad, r.h_m, r.v_eb_l.y(), r.v_eb_l.x(), -r.v_eb_l.z(),
                      a.roll, a.pitch, a.heading, 0.0, 0, 0, 0, 0, 0, 0};
    if (R.size() > 1) {
      // Body acceleration and angular rate by central differences (one-sided at the ends), FRD.
      const size_t i0 = i == 0 ? 0 : i - 1, i1 = i + 1 < R.size() ? i + 1 : i;
      const double dt = SecondsBetween(R[i1].t, R[i0].t);
      const Eigen::Matrix3d C_frd_l = C_rfu_frd().transpose() * r.C_l_b.transpose();
      const Eigen::Vector3d acc_l = (R[i1].v_eb_l - R[i0].v_eb_l) / dt;
      const Eigen::Vector3d acc_f = C_frd_l * acc_l;
      const Eigen::Vector3d rot_b = LogSO3(R[i0].C_l_b.transpose() * R[i1].C_l_b) / dt;  // in b (RFU)
      const Eigen::Vector3d rot_f = C_rfu_frd().transpose() * rot_b;
      for (int k = 0; k < 3; ++k) { rec[11 + k] = acc_f[k]; rec[14 + k] = rot_f[k]; }
    }
    out.Write(rec, sizeof rec);
  }
  return out.Commit();
}

}  // namespace dgpos::io
