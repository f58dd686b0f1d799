#pragma once
/// @file
/// Photogrammetric block simulation (thesis ch. 7; docs/photo.md §7): from a truth
/// trajectory, camera exposures along the strips with a forward overlap, camera events
/// carrying the camera delay, the exact EO and a reference EO with the accuracy of a
/// bundle adjustment (the role photogrammetry plays in ch. 7: 3.5/3.5/2 cm, 8"/8"/3"),
/// 47 control + 50 check points on a smooth terrain in the 4 x 2 km field, image
/// measurements by collinearity with distortion and pixel noise, visibility by footprint.
/// Also a built-in smooth block flight (8 interleaved strips) for tests and demos.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dgpos/core/error.hpp"
#include "dgpos/core/trajectory.hpp"
#include "dgpos/sim/flight.hpp"
#include "dgpos/photo/camera.hpp"
#include "dgpos/photo/exterior_orientation.hpp"
#include "dgpos/photo/points.hpp"

namespace dgpos::sim {

/// A photogrammetric strip: [begin, end] of straight, level flight.
// StripWindow (start, end, heading, height, line) comes from the flight simulator.

struct StripDetectOptions {
  double max_course_rate_rad_s = 2.0 * 0.017453292519943295;  ///< |d course/dt| over ±1 s [rad/s]
  double max_roll_rad = 10.0 * 0.017453292519943295;          ///< |roll| [rad]
  double max_vertical_speed_mps = 3.0;
  double min_speed_mps = 20.0;
  double min_duration_s = 15.0;
  double min_height_above_ground_m = 300.0;
  bool Validate(std::string* why) const;
};

/// Straight, level segments at altitude (course rate, roll, vertical speed, speed and height
/// above `ground_h_m` within the limits, for at least min_duration_s).
std::vector<StripWindow> FindStrips(const Trajectory& traj, double ground_h_m, const StripDetectOptions& opts = {});

struct BlockSimOptions {
  std::vector<StripWindow> strips;  ///< empty: FindStrips
  StripDetectOptions detect;
  double forward_overlap = 0.8;     ///< thesis 7.1: 80 %
  /// Mean terrain height (ellipsoidal) [m]; NaN: median trajectory height of the candidate
  /// strips minus nominal_flying_height_m.
  double ground_height_m = std::numeric_limits<double>::quiet_NaN();
  double nominal_flying_height_m = 900.0;  ///< thesis 7.1
  double terrain_amplitude_m = 15.0, terrain_wavelength_m = 1500.0;
  int n_control = 47, n_check = 50;        ///< thesis 7.1 / 7.3
  Eigen::Vector2d field_size_m{4000.0, 2000.0};  ///< along / across the strips, capped by the block
  double pixel_noise_px = 0.3;     ///< image noise 1-sigma in camera pixels
  double image_margin_m = 0.005;   ///< measurements kept this far inside the format
  /// Reference (bundle adjustment) EO 1-sigma: E, N, h [m] and ω, φ, κ of C_m_c [rad].
  Eigen::Vector3d eo_sigma_pos_m{0.035, 0.035, 0.02};
  Eigen::Vector3d eo_sigma_att_rad{8.0 * 4.84813681109536e-6, 8.0 * 4.84813681109536e-6, 3.0 * 4.84813681109536e-6};
  uint64_t seed = 1;
  std::string crs;  ///< mapping frame; "" = mission TM (photo::MappingFrame::MissionTmDefinition)
  bool Validate(std::string* why) const;
};

struct Block {
  std::vector<StripWindow> strips;
  std::vector<photo::CameraEvent> events;               ///< recorded tags = exposure - delay
  std::vector<photo::ExteriorOrientation> eo_exact;     ///< true camera EO at exposure
  std::vector<photo::ExteriorOrientation> eo_reference; ///< eo_exact + bundle-adjustment noise (sd set)
  std::vector<photo::ControlPoint> points;              ///< control first, then check
  std::vector<photo::ImagePoint> image_points;          ///< noisy measurements of all points
  double ground_height_m = 0.0;
  std::string crs;
};

/// Simulate the block over `truth` with the true camera (its delay, lever arm, boresight,
/// distortion). Deterministic for a seed. Errors: no strips, too few visible points.
Result<Block> SimulateBlock(const Trajectory& truth, const photo::Camera& camera_true, const BlockSimOptions& opts);

/// The smooth block flight: strips along east of `strip_length_m`, `n_strips` (even) spaced
/// `strip_spacing_m`, flown interleaved (0, n/2, 1, n/2+1, ...) with left semicircle turns in
/// coordinated bank; attitude turbulence of `turbulence_rad` amplitude (0.2-0.8 Hz).
struct DemoFlightOptions {
  double lat_rad = 50.9 * 0.017453292519943295, lon_rad = 6.46 * 0.017453292519943295;  ///< block centre
  double h_m = 1000.0;
  double speed_mps = 70.0;
  int n_strips = 8;
  double strip_length_m = 4600.0, strip_spacing_m = 300.0;
  double turbulence_rad = 1.0 * 0.017453292519943295;
  double rate_hz = 100.0;
  GpsTime t0 = GpsTime::FromNs(int64_t{809} * 604800 * 1000000000LL + int64_t{381600} * 1000000000LL);
  bool Validate(std::string* why) const;
};
Trajectory DemoBlockFlight(const DemoFlightOptions& opts = {});

}  // namespace dgpos::sim
