#pragma once
/// @file
/// IMU error models of the flight simulator (docs/simulator.md "IMU errors"). Everything SI
/// and radians; grade presets are written in user units in data/grades/*.yaml and in
/// GradeModel() through the named unit constants. Error terms (per axis unless said):
/// constant bias, first-order Gauss–Markov bias, scale factor, non-orthogonality, white
/// noise (ARW / VRW), 1/f^γ noise (Kasdin 1995, thesis eq. 4.6), quantization with carried
/// residual, aliased dither spikes (gyros, thesis Fig. 3.2), engine/propeller vibration
/// (thesis 4.5.1) and a constant sensor output delay.
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dgpos/core/imu.hpp"
#include "dgpos/core/time.hpp"

namespace dgpos::sim {

/// Errors of one sensor triad (three gyros or three accelerometers). "unit" below is rad/s
/// for gyros and m/s^2 for accelerometers; "increment unit" rad or m/s.
struct TriadErrors {
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();  ///< constant bias [unit]
  double gm_sigma = 0.0;                           ///< Gauss–Markov bias 1-sigma [unit]
  double gm_tau_s = 3600.0;                        ///< its correlation time [s]
  Eigen::Vector3d scale = Eigen::Vector3d::Zero(); ///< scale-factor error [-] (1e-6 = 1 ppm)
  /// Non-orthogonality: off-diagonal coupling [rad]; output_i += m(i,j) * input_j. Diagonal ignored.
  Eigen::Matrix3d nonorth = Eigen::Matrix3d::Zero();
  double white = 0.0;  ///< white-noise density [unit/sqrt(Hz)] = random walk [incr. unit/sqrt(s)]
  /// 1/f^γ noise added to each increment (thesis eq. 4.6, PSD ∝ 1/f^γ): Kasdin filter of
  /// exponent gamma driven by white noise of std `powerlaw_sigma` per sample [increment unit].
  Eigen::Vector3d powerlaw_gamma = Eigen::Vector3d::Constant(-2.0);
  Eigen::Vector3d powerlaw_sigma = Eigen::Vector3d::Zero();
  double quantum = 0.0;  ///< output quantum [increment unit]; 0 = none
  /// Vibration amplitude in flight [unit], per axis (sinusoid at vibration_hz).
  Eigen::Vector3d vibration = Eigen::Vector3d::Zero();
};

struct ImuErrorModel {
  TriadErrors gyro, accel;
  std::vector<double> dither_hz;   ///< aliased dither frequencies [Hz] (gyros)
  double dither_amplitude = 0.0;   ///< rate amplitude of each spike [rad/s]
  double vibration_hz = 16.0;      ///< propeller frequency (1000 RPM ≈ 16 Hz)
  double vibration_ground_scale = 0.5;  ///< vibration on the ground with engines running, relative to flight
  double delay_s = 0.0;            ///< sensor output delay: the sample tagged t measures (t_prev - d, t - d]

  /// True when every term is zero (the ideal IMU).
  bool IsIdeal() const;
  bool Validate(std::string* why) const;
};

/// Preset of a grade: "ideal", "navigation" (Litton LTN-90-100-like dithered RLG, 64 Hz),
/// "tactical" (C-MIGITS II-like quartz rate sensors, 100 Hz), "consumer" (MEMS, 100 Hz).
/// Values in docs/simulator.md table 1 and data/grades/<grade>.yaml. nullopt if unknown.
std::optional<ImuErrorModel> GradeModel(const std::string& grade);
/// Nominal IMU rate of a grade [Hz] (64 for navigation, 100 otherwise).
double GradeRateHz(const std::string& grade);

/// Vibration level as a function of time: 0 engines off, vibration_ground_scale on the
/// ground with engines on, 1 in the air. Piecewise constant windows [from, to).
struct VibrationWindow {
  GpsTime from, to;
  double level = 1.0;
};

/// Apply the error terms to ideal increments (delay excluded: the simulator generates the
/// delayed ideal increments itself, see SimulateFlight). Deterministic: the same seed and
/// input give bit-identical output (own normal generator on std::mt19937_64, docs/simulator.md
/// "Seeds"). Each term draws from its own stream so that switching one term off does not
/// change the others.
ImuSeries ApplyImuErrors(const ImuSeries& ideal, const ImuErrorModel& model, uint64_t seed,
                         const std::vector<VibrationWindow>& vibration = {});

/// Standard normal draws, bit-reproducible across platforms (Box–Muller on mt19937_64).
class NormalRng {
 public:
  explicit NormalRng(uint64_t seed);
  double operator()();
  double Uniform();  ///< in [0, 1)

 private:
  std::mt19937_64 engine_;  // the standard fixes its output sequence exactly
  bool have_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace dgpos::sim
