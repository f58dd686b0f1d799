#include "dgpos/sim/block_sim.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"
#include "dgpos/photo/georef.hpp"

namespace dgpos::sim {

using photo::Camera;
using photo::ExteriorOrientation;

bool StripDetectOptions::Validate(std::string* why) const {
  if (!(max_course_rate_rad_s > 0 && max_roll_rad > 0 && max_vertical_speed_mps > 0 && min_speed_mps >= 0 &&
        min_duration_s > 0 && min_height_above_ground_m >= 0)) {
    if (why) *why = "strip detection limits must be positive";
    return false;
  }
  return true;
}

bool BlockSimOptions::Validate(std::string* why) const {
  auto fail = [&](const char* s) {
    if (why) *why = s;
    return false;
  };
  if (!(forward_overlap >= 0.0 && forward_overlap < 0.95)) return fail("forward_overlap must be in [0, 0.95)");
  if (!(nominal_flying_height_m > 0)) return fail("nominal_flying_height_m must be > 0");
  if (!(terrain_amplitude_m >= 0 && terrain_wavelength_m > 0)) return fail("terrain amplitude >= 0, wavelength > 0");
  if (n_control < 0 || n_check < 0 || n_control + n_check > 100000) return fail("point counts must be in [0, 1e5]");
  if (!(field_size_m.minCoeff() > 0)) return fail("field_size_m must be > 0");
  if (!(pixel_noise_px >= 0)) return fail("pixel_noise_px must be >= 0");
  if (!(image_margin_m >= 0)) return fail("image_margin_m must be >= 0");
  if (!(eo_sigma_pos_m.minCoeff() >= 0 && eo_sigma_att_rad.minCoeff() >= 0)) return fail("EO sigmas must be >= 0");
  for (const auto& s : strips)
    if (!(s.end > s.start)) return fail("each strip window needs end > start");
  return detect.Validate(why);
}

bool DemoFlightOptions::Validate(std::string* why) const {
  if (n_strips < 2 || n_strips % 2 || !(speed_mps > 10) || !(strip_length_m > 100) || !(strip_spacing_m > 10) ||
      !(rate_hz >= 1) || !(turbulence_rad >= 0 && turbulence_rad < 0.2)) {
    if (why) *why = "demo flight: n_strips even >= 2, speed > 10 m/s, strip length > 100 m, spacing > 10 m, rate >= 1 Hz";
    return false;
  }
  return true;
}

namespace {
double Course(const TrajectoryRecord& r) { return std::atan2(r.v_eb_l.x(), r.v_eb_l.y()); }

// Candidate mask without the height condition.
std::vector<char> StraightLevel(const Trajectory& tr, const StripDetectOptions& o) {
  const auto& r = tr.records;
  std::vector<char> ok(r.size(), 0);
  size_t lo = 0, hi = 0;
  for (size_t i = 0; i < r.size(); ++i) {
    while (SecondsBetween(r[i].t, r[lo].t) > 1.0) ++lo;
    hi = std::max(hi, i);
    while (hi + 1 < r.size() && SecondsBetween(r[hi + 1].t, r[i].t) <= 1.0) ++hi;
    const double dt = SecondsBetween(r[hi].t, r[lo].t);
    const double rate = dt > 0 ? std::abs(WrapPi(Course(r[hi]) - Course(r[lo]))) / dt : 1e9;
    const double speed = r[i].v_eb_l.head<2>().norm();
    const RollPitchHeading a = RollPitchHeadingFromC_l_b(r[i].C_l_b);
    ok[i] = rate <= o.max_course_rate_rad_s && std::abs(a.roll) <= o.max_roll_rad &&
            std::abs(r[i].v_eb_l.z()) <= o.max_vertical_speed_mps && speed >= o.min_speed_mps;
  }
  return ok;
}

std::vector<StripWindow> Runs(const Trajectory& tr, const std::vector<char>& ok, double min_s) {
  std::vector<StripWindow> out;
  const auto& r = tr.records;
  size_t i = 0;
  while (i < r.size()) {
    if (!ok[i]) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j + 1 < r.size() && ok[j + 1]) ++j;
    if (SecondsBetween(r[j].t, r[i].t) >= min_s) out.push_back({r[i].t, r[j].t});
    i = j + 1;
  }
  return out;
}

double CandidateMedianHeight(const Trajectory& tr, const StripDetectOptions& o) {
  const std::vector<char> ok = StraightLevel(tr, o);
  std::vector<double> h;
  for (size_t i = 0; i < ok.size(); ++i)
    if (ok[i]) h.push_back(tr.records[i].h_m);
  if (h.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(h.begin(), h.begin() + h.size() / 2, h.end());
  return h[h.size() / 2];
}

std::string Id(const char* prefix, int k, int width) {
  char b[32];
  std::snprintf(b, sizeof b, "%s%0*d", prefix, width, k);
  return b;
}
}  // namespace

std::vector<StripWindow> FindStrips(const Trajectory& traj, double ground_h_m, const StripDetectOptions& o) {
  std::vector<char> ok = StraightLevel(traj, o);
  for (size_t i = 0; i < ok.size(); ++i)
    ok[i] = ok[i] && traj.records[i].h_m - ground_h_m >= o.min_height_above_ground_m;
  return Runs(traj, ok, o.min_duration_s);
}

Result<Block> SimulateBlock(const Trajectory& truth, const Camera& cam, const BlockSimOptions& o) {
  std::string why;
  if (!o.Validate(&why)) return Error{"", 0, "block", why};
  if (!cam.Validate(&why)) return Error{"", 0, "camera", why};
  if (truth.records.size() < 2) return Error{"", 0, "trajectory", "needs at least two records"};
  Block b;
  b.ground_height_m = o.ground_height_m;
  if (std::isnan(b.ground_height_m)) {
    const double hm = CandidateMedianHeight(truth, o.detect);
    if (std::isnan(hm)) return Error{"", 0, "trajectory", "no straight, level segment found"};
    b.ground_height_m = hm - o.nominal_flying_height_m;
  }
  b.strips = o.strips.empty() ? FindStrips(truth, b.ground_height_m, o.detect) : o.strips;
  if (b.strips.empty())
    return Error{"", 0, "trajectory", "no strip: no straight, level segment of >= " +
                                          std::to_string(o.detect.min_duration_s) + " s at altitude"};
  // Mapping frame.
  std::vector<photo::CameraEvent> none;
  b.crs = o.crs.empty() ? photo::MappingFrame::MissionTmDefinition(photo::MissionCentralMeridian(truth, none)) : o.crs;
  auto frame_r = photo::MappingFrame::FromDefinition(b.crs);
  if (!frame_r.ok()) return frame_r.error();
  const photo::MappingFrame& frame = frame_r.value();
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  const int64_t delay_ns = SecondsToNs(cam.delay_s);
  // Exposures.
  for (size_t s = 0; s < b.strips.size(); ++s) {
    const StripWindow& w = b.strips[s];
    if (w.start < truth.records.front().t || w.end > truth.records.back().t)
      return Error{"", 0, "strips", "strip " + std::to_string(s + 1) + " outside the trajectory"};
    double v = 0, hh = 0;
    int n = 0;
    for (const auto& r : truth.records)
      if (r.t >= w.start && r.t <= w.end) v += r.v_eb_l.norm(), hh += r.h_m - b.ground_height_m, ++n;
    if (n == 0 || v <= 0 || hh <= 0) continue;
    v /= n, hh /= n;
    const double base = (1.0 - o.forward_overlap) * cam.format_m.x() * hh / cam.focal_length_m;
    const int64_t dt = SecondsToNs(base / v);
    const int64_t span = w.end - w.start;
    const int count = static_cast<int>(span / dt) + 1;
    const GpsTime first = w.start + (span - (count - 1) * dt) / 2;
    for (int k = 0; k < count; ++k) {
      const GpsTime t_exp = first + k * dt;
      auto pose = photo::InterpolatePose(truth, t_exp);
      if (!pose.ok()) return pose.error();
      ExteriorOrientation eo = photo::EoFromPose(pose.value(), cam, frame);
      eo.photo_id = "S" + std::to_string(s + 1) + "_" + Id("", k + 1, 3);
      eo.t_exposure = t_exp;
      eo.t_event = t_exp - delay_ns;
      b.events.push_back({eo.photo_id, eo.t_event});
      ExteriorOrientation ref = eo;
      ref.easting_m += o.eo_sigma_pos_m.x() * nd(rng);
      ref.northing_m += o.eo_sigma_pos_m.y() * nd(rng);
      ref.h_m += o.eo_sigma_pos_m.z() * nd(rng);
      ref.opk_m.omega += o.eo_sigma_att_rad.x() * nd(rng);
      ref.opk_m.phi += o.eo_sigma_att_rad.y() * nd(rng);
      ref.opk_m.kappa += o.eo_sigma_att_rad.z() * nd(rng);
      Eigen::Matrix<double, 6, 1> sd;
      sd << o.eo_sigma_pos_m, o.eo_sigma_att_rad;
      ref.sd = sd;
      photo::CompleteEoFromMap(&ref, frame);
      b.eo_exact.push_back(eo);
      b.eo_reference.push_back(ref);
    }
  }
  if (b.eo_exact.size() < 2) return Error{"", 0, "strips", "fewer than two exposures"};
  // Field: centred on the camera centres, axes along their principal direction.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double lat0 = 0, lon0 = 0;
  for (const auto& e : b.eo_exact) lat0 += e.lat_rad, lon0 += e.lon_rad;
  lat0 /= b.eo_exact.size(), lon0 /= b.eo_exact.size();
  const geodesy::Geodetic origin{lat0, lon0, b.ground_height_m};
  std::vector<Eigen::Vector2d> xy;
  for (const auto& e : b.eo_exact) xy.push_back(geodesy::EnuOffset(origin, {e.lat_rad, e.lon_rad, e.h_m}).head<2>());
  for (const auto& p : xy) mean += p;
  mean /= xy.size();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : xy) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const Eigen::Vector2d u = es.eigenvectors().col(1), wv = es.eigenvectors().col(0);
  double umin = 1e300, umax = -1e300, wmin = 1e300, wmax = -1e300;
  for (const auto& p : xy) {
    const double a = (p - mean).dot(u), c = (p - mean).dot(wv);
    umin = std::min(umin, a), umax = std::max(umax, a), wmin = std::min(wmin, c), wmax = std::max(wmax, c);
  }
  const double hu = std::min(0.5 * o.field_size_m.x(), 0.5 * (umax - umin));
  const double hw = std::min(0.5 * o.field_size_m.y(), std::max(0.5 * (wmax - wmin), 200.0));
  const Eigen::Vector2d cu = mean + 0.5 * (umax + umin) * u + 0.5 * (wmax + wmin) * wv;
  auto terrain = [&](const Eigen::Vector2d& p) {
    const double L = o.terrain_wavelength_m, A = o.terrain_amplitude_m;
    return b.ground_height_m + A * std::sin(kTwoPi * p.x() / L + 0.3) * std::cos(kTwoPi * p.y() / (1.3 * L) + 1.1) +
           0.3 * A * std::sin(kTwoPi * (p.x() + p.y()) / (0.4 * L));
  };
  std::uniform_real_distribution<double> ua(-hu, hu), uw(-hw, hw);
  const double sigma_img = o.pixel_noise_px * cam.pixel_size_m;
  const int total = o.n_control + o.n_check;
  int attempts = 0;
  while (static_cast<int>(b.points.size()) < total) {
    if (++attempts > 1000 * std::max(total, 1))
      return Error{"", 0, "block", "could not place the ground points seen in >= 2 images (block too small?)"};
    const Eigen::Vector2d p = cu + ua(rng) * u + uw(rng) * wv;
    geodesy::Geodetic g = geodesy::FromEnuOffset(origin, {p.x(), p.y(), 0.0});
    g.h = terrain(p);
    const Eigen::Vector3d r = geodesy::EcefFromGeodetic(g);
    std::vector<photo::ImagePoint> seen;
    const bool is_check = static_cast<int>(b.points.size()) >= o.n_control;
    const int k = is_check ? static_cast<int>(b.points.size()) - o.n_control + 1 : static_cast<int>(b.points.size()) + 1;
    const std::string id = Id(is_check ? "CHK" : "GCP", k, 3);
    for (const auto& e : b.eo_exact) {
      Eigen::Vector2d m;
      if (!photo::ProjectToImage(e, cam, r, &m) || !photo::InsideFormat(cam, m, o.image_margin_m)) continue;
      seen.push_back({e.photo_id, id, m});
    }
    if (seen.size() < 2) continue;
    for (auto& s : seen) s.xy_m += sigma_img * Eigen::Vector2d(nd(rng), nd(rng));
    b.image_points.insert(b.image_points.end(), seen.begin(), seen.end());
    b.points.push_back({id, g.lat, g.lon, g.h, is_check});
  }
  return b;
}

Trajectory DemoBlockFlight(const DemoFlightOptions& o) {
  std::string why;
  DGPOS_CHECK(o.Validate(&why));
  // Path in the tangent plane at the centre: segments (straight or left semicircle).
  struct Seg {
    Eigen::Vector2d p0;
    double course0;  // clockwise from north
    double length;
    double radius;   // 0: straight; > 0: left (counter-clockwise) turn
  };
  std::vector<int> order;
  for (int i = 0; i < o.n_strips / 2; ++i) order.push_back(i), order.push_back(i + o.n_strips / 2);
  auto y_of = [&](int k) { return (k - 0.5 * (o.n_strips - 1)) * o.strip_spacing_m; };
  std::vector<Seg> segs;
  const double L = o.strip_length_m;
  for (size_t j = 0; j < order.size(); ++j) {
    const bool east = j % 2 == 0;
    const double y = y_of(order[j]);
    segs.push_back({Eigen::Vector2d(east ? -L / 2 : L / 2, y), east ? kPi / 2 : -kPi / 2, L, 0.0});
    if (j + 1 < order.size()) {
      const double R = 0.5 * std::abs(y_of(order[j + 1]) - y);
      segs.push_back({Eigen::Vector2d(east ? L / 2 : -L / 2, y), east ? kPi / 2 : -kPi / 2, kPi * R, R});
    }
  }
  double total = 0;
  for (const auto& s : segs) total += s.length;
  const geodesy::Geodetic c{o.lat_rad, o.lon_rad, o.h_m};
  const Eigen::Matrix3d C_e_l0 = geodesy::C_e_l(o.lat_rad, o.lon_rad);
  Trajectory tr;
  tr.reference_point = "IMU centre";
  tr.comments.push_back("dgpos demo block flight: " + std::to_string(o.n_strips) + " interleaved strips");
  const double T = total / o.speed_mps;
  const int n = static_cast<int>(T * o.rate_hz);
  size_t si = 0;
  double s_begin = 0;
  const double a = o.turbulence_rad;
  for (int k = 0; k <= n; ++k) {
    const double t = k / o.rate_hz;
    const double s = std::min(t * o.speed_mps, total);
    while (si + 1 < segs.size() && s > s_begin + segs[si].length) s_begin += segs[si].length, ++si;
    const Seg& g = segs[si];
    const double ds = s - s_begin;
    Eigen::Vector2d p;
    double course = g.course0, bank = 0.0;
    if (g.radius == 0.0) {
      p = g.p0 + ds * Eigen::Vector2d(std::sin(course), std::cos(course));
    } else {
      // Left turn: centre to the left of the course.
      const Eigen::Vector2d left(-std::cos(g.course0), std::sin(g.course0));
      const Eigen::Vector2d centre = g.p0 + g.radius * left;
      const double ang = ds / g.radius;  // turned angle (counter-clockwise)
      course = g.course0 - ang;
      const Eigen::Vector2d right_of_course(std::cos(course), -std::sin(course));
      p = centre + g.radius * right_of_course;
      bank = -std::atan(o.speed_mps * o.speed_mps / (g.radius * kG0));  // left wing down
    }
    TrajectoryRecord r;
    r.t = o.t0 + static_cast<int64_t>(std::llround(t * 1e9));
    const geodesy::Geodetic gp = geodesy::FromEnuOffset(c, {p.x(), p.y(), 0.0});
    r.lat_rad = gp.lat, r.lon_rad = gp.lon, r.h_m = gp.h;
    const Eigen::Vector3d v_tp(o.speed_mps * std::sin(course), o.speed_mps * std::cos(course), 0.0);
    r.v_eb_l = geodesy::C_e_l(gp.lat, gp.lon).transpose() * C_e_l0 * v_tp;
    RollPitchHeading att;
    att.roll = bank + a * std::sin(kTwoPi * 0.31 * t) + 0.4 * a * std::sin(kTwoPi * 0.83 * t + 1.0);
    att.pitch = 1.0 * kDeg + 0.5 * a * std::sin(kTwoPi * 0.23 * t + 0.5) + 0.2 * a * std::sin(kTwoPi * 0.61 * t);
    att.heading = Wrap2Pi(course + 0.4 * a * std::sin(kTwoPi * 0.17 * t + 2.0));
    r.C_l_b = C_l_b_FromRollPitchHeading(att);
    tr.records.push_back(r);
  }
  return tr;
}

}  // namespace dgpos::sim
