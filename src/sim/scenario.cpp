// Scenario defaults (the thesis test flight) and validation. docs/simulator.md "Scenario file".
#include "dgpos/sim/scenario.hpp"

#include <cmath>

#include "dgpos/core/units.hpp"

namespace dgpos::sim {

bool FlightPlan::Validate(std::string* why) const {
  auto fail = [&](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  if (!(std::abs(site_lat) < 85.0 * kDeg)) return fail("site.lat_deg must be within +-85 deg");
  if (!std::isfinite(site_lon) || !std::isfinite(ground_h_m)) return fail("site position must be finite");
  if (!(static_s >= 0.0)) return fail("static.duration_s must be >= 0");
  if (!(final_static_s >= 0.0)) return fail("static.final_s must be >= 0");
  if (!(taxi_speed_mps > 0.0 && rotate_speed_mps > taxi_speed_mps)) return fail("need 0 < taxi speed < rotate speed");
  if (!(climb_speed_mps > 0.0 && climb_rate_mps > 0.0 && climb_rate_mps < climb_speed_mps))
    return fail("need 0 < climb rate < climb speed");
  if (!(max_bank > 1.0 * kDeg && max_bank < 60.0 * kDeg)) return fail("turns.max_bank_deg must be in (1, 60)");
  if (!(roll_in_s > 0.5)) return fail("turns.roll_in_s must be > 0.5");
  if (!(run_in_m >= 0.0)) return fail("strips.run_in_m must be >= 0");
  if (!(strip_height_agl_m > 50.0)) return fail("strips.height_agl_m must be > 50");
  if (!(strip_speed_mps > 20.0 && strip_speed_mps < 300.0)) return fail("strips.speed_mps must be in (20, 300)");
  if (!(strip_spacing_m > 0.0)) return fail("strips.spacing_m must be > 0");
  if (line_lengths_m.empty()) return fail("strips.line_lengths_m must not be empty");
  for (double l : line_lengths_m)
    if (!(l > 0.0)) return fail("strips.line_lengths_m must be > 0");
  for (int i : strip_order)
    if (i < 0 || i >= static_cast<int>(line_lengths_m.size())) return fail("strips.order names a line that does not exist");
  if (figure_eights < 0) return fail("figure_eights must be >= 0");
  if (!(descent_rate_mps > 0.0 && approach_speed_mps > descent_rate_mps && approach_speed_mps > rotate_speed_mps * 0.9))
    return fail("need 0 < descent rate < approach speed, approach speed near or above rotate speed");
  if (!std::isfinite(angle_of_attack) || std::abs(angle_of_attack) > 15.0 * kDeg)
    return fail("aircraft.angle_of_attack_deg must be within +-15");
  return true;
}

bool Scenario::Validate(std::string* why) const {
  if (!(imu_rate_hz >= 10.0 && imu_rate_hz <= 2000.0)) {
    if (why) *why = "imu.rate_hz must be in [10, 2000]";
    return false;
  }
  std::string w;
  if (!imu.Validate(&w)) {
    if (why) *why = "imu.errors: " + w;
    return false;
  }
  if (!plan.Validate(why)) return false;
  if (!(camera.photo_scale > 0 && camera.focal_length_m > 0 && camera.format_m > 0 && camera.forward_overlap >= 0 &&
        camera.forward_overlap < 1 && camera.side_overlap >= 0 && camera.side_overlap < 1)) {
    if (why) *why = "camera: scale, focal length, format > 0 and overlaps in [0, 1)";
    return false;
  }
  if (!(gnss.rate_hz > 0.0 && gnss.code_noise_m >= 0.0 && gnss.phase_noise_m >= 0.0)) {
    if (why) *why = "gnss: rate > 0 and noise >= 0";
    return false;
  }
  return true;
}

Scenario DefaultScenario() {
  Scenario s;
  s.name = "thesis-cologne-1995";
  s.start = GpsTime::FromWeekSow(1590, 381600.0);  // 2010-07-01 10:00:00 GPST
  s.seed = 19950701;
  s.grade = "navigation";
  s.imu = *GradeModel("navigation");
  s.imu_rate_hz = GradeRateHz("navigation");
  FlightPlan& p = s.plan;
  p.site_lat = 50.9 * kDeg;
  p.site_lon = 6.46 * kDeg;
  p.ground_h_m = 150.0;  // ~100 m above sea level + ~47 m geoid (Rhineland)
  p.airport_east_m = -4000.0;
  p.airport_north_m = -7000.0;
  p.runway_heading = 0.0;
  p.static_s = 1200.0;
  p.static_engines_on = false;
  p.final_static_s = 60.0;
  p.angle_of_attack = 2.0 * kDeg;
  p.max_bank = 25.0 * kDeg;
  p.strip_heading = 90.0 * kDeg;  // the 4 km side of the field runs east-west
  p.strip_height_agl_m = 900.0;
  p.strip_speed_mps = 60.0;
  s.camera = CameraScenario{};
  // Side spacing for 60 % side overlap at 1:6000 with the 23 cm format: (1 - 0.6) * 0.23 * 6000.
  p.strip_spacing_m = (1.0 - s.camera.side_overlap) * s.camera.format_m * s.camera.photo_scale;
  p.line_lengths_m = {4000.0, 3500.0, 3000.0, 2200.0, 1200.0};
  p.strip_order = {0, 1, 2, 3, 4, 1, 2, 3};  // 8 strips, lines 1-3 repeated
  s.gnss.base_lat = p.site_lat;
  s.gnss.base_lon = p.site_lon;
  s.gnss.base_h_m = p.ground_h_m + 2.0;
  s.gnss.nav_file = "../shared/data/brdc-2010-182/brdc1820.10n";
  s.gnss.rate_hz = 1.0;
  s.gnss.elevation_mask = 10.0 * kDeg;
  s.gnss.l_ba_b = Eigen::Vector3d(0.0, 0.5, 1.6);
  s.camera.l_bc_b = Eigen::Vector3d(0.0, 0.2, -0.3);
  return s;
}

}  // namespace dgpos::sim
