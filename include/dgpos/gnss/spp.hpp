#pragma once
/// @file
/// Single point positioning (code, L1 or ionosphere-free) for initialisation and base sanity
/// checks, and Doppler velocity. Weighted least squares, Saastamoinen + Klobuchar, elevation
/// mask. docs/gnss.md §4.
#include <vector>
#include <Eigen/Core>
#include "dgpos/core/error.hpp"
#include "dgpos/gnss/ephemeris.hpp"
#include "dgpos/gnss/observation.hpp"

namespace dgpos::gnss {

struct SppOptions {
  double elevation_mask_rad = 10.0 * 3.14159265358979323846 / 180.0;
  double code_sigma_m = 0.6;        ///< zenith code sigma [m] (Table 5.1), scaled by 1/sin(el)
  bool use_klobuchar = true;
  bool use_troposphere = true;
  std::vector<SatId> excluded;      ///< satellites never used
  bool Validate(std::string* why) const;
};

struct SppSolution {
  bool ok = false;
  Eigen::Vector3d r_e = Eigen::Vector3d::Zero();  ///< antenna position [m]
  double clock_m = 0.0;                           ///< receiver clock bias × c [m]
  Eigen::Vector3d v_e = Eigen::Vector3d::Zero();  ///< Doppler velocity [m/s] (if valid_velocity)
  bool valid_velocity = false;
  double clock_drift_mps = 0.0;
  Eigen::Matrix3d cov_r_e = Eigen::Matrix3d::Identity();  ///< position covariance [m²]
  int num_sats = 0;
  double gdop = 0.0;
  double rms_residual_m = 0.0;
};

/// SPP of one epoch (GPS, L1 C/A code with TGD and Klobuchar), starting from `r0_e` (zeros:
/// Earth centre; converges in ~6 iterations). Velocity from L1 Doppler when >= 4 Dopplers.
/// Accuracy: a few metres (broadcast orbits/clocks, Klobuchar).
SppSolution SinglePointPosition(const ObsEpoch& epoch, const NavData& nav, const SppOptions& opt,
                                const Eigen::Vector3d& r0_e = Eigen::Vector3d::Zero());

}  // namespace dgpos::gnss
