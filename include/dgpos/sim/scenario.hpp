#pragma once
/// @file
/// A flight-simulation scenario: where and when, the flight plan, the IMU and its errors, and
/// the GNSS, camera and mission sections later stages read. Everything here is SI and
/// radians; the YAML file (io/sim_io.hpp, docs/simulator.md "Scenario file") is in user
/// units and converted once on load. The default scenario is the thesis test flight (ch. 7.1).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dgpos/core/time.hpp"
#include "dgpos/sim/imu_errors.hpp"

namespace dgpos::sim {

/// Flight plan of a photogrammetric mission (docs/simulator.md "Flight plan").
struct FlightPlan {
  // --- Site: the centre of the photogrammetric block (thesis: Cologne test field).
  double site_lat = 0.0, site_lon = 0.0;  ///< [rad]
  double ground_h_m = 0.0;                ///< ellipsoidal height of the terrain and the airfield [m]
  // --- Airfield, relative to the site centre in the site's local ENU plane.
  double airport_east_m = 0.0, airport_north_m = 0.0;
  double runway_heading = 0.0;  ///< [rad] clockwise from north
  // --- Static alignment on the ground.
  double static_s = 1200.0;
  bool static_engines_on = false;
  double final_static_s = 60.0;  ///< standstill after landing
  // --- Ground roll and climb.
  double taxi_speed_mps = 6.0, taxi_s = 40.0;
  double rotate_speed_mps = 38.0;
  double climb_speed_mps = 45.0, climb_rate_mps = 4.0;
  double angle_of_attack = 0.0;  ///< pitch above the flight path in the air [rad]
  // --- Figure-eight manoeuvre (in-flight alignment, thesis 6.4): `figure_eights` pairs of
  // opposite 360° turns after reaching the strip altitude.
  int figure_eights = 1;
  // --- Turns.
  double max_bank = 0.0;         ///< [rad]
  double roll_in_s = 6.0;        ///< time to establish the turn rate [s]
  double run_in_m = 600.0;       ///< straight flight before each strip [m]
  // --- Strips.
  double strip_heading = 0.0;    ///< direction of the first strip [rad], clockwise from north
  double strip_height_agl_m = 900.0;
  double strip_speed_mps = 60.0;
  double strip_spacing_m = 552.0;  ///< distance between adjacent lines (60 % side overlap at 1:6000)
  std::vector<double> line_lengths_m;  ///< length of each line, indexed by line number
  std::vector<int> strip_order;        ///< lines in the order flown (repeats allowed)
  // --- Descent.
  double descent_rate_mps = 3.0, approach_speed_mps = 45.0;

  bool Validate(std::string* why) const;
};

/// GNSS section (read by sim/gnss_sim, issue of the GNSS engineer).
struct GnssScenario {
  double base_lat = 0.0, base_lon = 0.0, base_h_m = 0.0;  ///< reference station [rad, rad, m]
  std::string nav_file;            ///< RINEX navigation file (broadcast ephemeris), path
  double rate_hz = 1.0;            ///< rover/base observation rate
  double elevation_mask = 0.0;     ///< [rad]
  double code_noise_m = 0.3, phase_noise_m = 0.003;  ///< 1-sigma at zenith
  Eigen::Vector3d l_ba_b = Eigen::Vector3d::Zero();  ///< lever arm IMU -> antenna, b = RFU [m]
};

/// Camera section (read by sim/block_sim, issue of the photogrammetry engineer).
struct CameraScenario {
  double photo_scale = 6000.0;       ///< 1:photo_scale
  double focal_length_m = 0.153;     ///< Zeiss RMK A 15/23
  double format_m = 0.23;            ///< square image format side
  double forward_overlap = 0.8, side_overlap = 0.6;
  double delay_s = 0.0;              ///< shutter-pulse delay (mid-exposure minus event tag)
  Eigen::Vector3d l_bc_b = Eigen::Vector3d::Zero();  ///< lever arm IMU -> camera, b = RFU [m]
  Eigen::Vector3d boresight = Eigen::Vector3d::Zero();  ///< small rotation vector b -> c [rad]
};

/// Mission output section: file names inside the output folder.
struct MissionOutput {
  std::string truth = "truth.csv";
  std::string imu = "imu.txt";
  std::string scenario = "scenario.yaml";
};

/// The whole scenario.
struct Scenario {
  std::string name = "thesis-cologne-1995";
  GpsTime start;          ///< first epoch of the static alignment
  uint64_t seed = 0;      ///< every random draw derives from it (docs/simulator.md "Seeds")
  double imu_rate_hz = 64.0;
  std::string grade = "navigation";
  ImuErrorModel imu;      ///< errors of the simulated IMU (SI)
  FlightPlan plan;
  GnssScenario gnss;
  CameraScenario camera;
  MissionOutput output;

  bool Validate(std::string* why) const;
};

/// The thesis test flight (ch. 7.1): P68C at ~900 m over a 4 x 2 km field near Cologne
/// (50.9 N, 6.46 E), 8 strips (3 repeated) 1–4 km long, 20 min engines-off static alignment,
/// navigation-grade IMU at 64 Hz; placed on 2010-07-01 10:00 GPST (week 1590, sow 381600) so
/// that /work/shared/data/brdc-2010-182 covers it.
Scenario DefaultScenario();

}  // namespace dgpos::sim
