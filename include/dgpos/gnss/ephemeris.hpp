#pragma once
/// @file
/// GPS (and Galileo/QZSS/BeiDou Keplerian) broadcast ephemerides and satellite position/clock
/// at transmit time (IS-GPS-200 Table 20-IV, with the relativistic clock correction), plus the
/// receiver-to-satellite geometry with Earth rotation during signal travel (docs/gnss.md §2).
#include <optional>
#include <vector>
#include <Eigen/Core>
#include "dgpos/core/time.hpp"
#include "dgpos/gnss/observation.hpp"

namespace dgpos::gnss {

/// Keplerian broadcast ephemeris (GPS LNAV layout; Galileo/QZSS/BeiDou use the same fields,
/// BeiDou times are converted to GPST on reading). Units: SI and radians (the RINEX
/// semicircles are not used; RINEX stores radians already).
struct Ephemeris {
  SatId sat;
  GpsTime toc;                 ///< clock reference epoch
  GpsTime toe;                 ///< ephemeris reference epoch (full week resolved)
  double af0 = 0, af1 = 0, af2 = 0;        ///< clock bias [s], drift [s/s], drift rate [s/s^2]
  double iode = 0, crs = 0, delta_n = 0, m0 = 0;
  double cuc = 0, e = 0, cus = 0, sqrt_a = 0;
  double cic = 0, omega0 = 0, cis = 0;
  double i0 = 0, crc = 0, omega = 0, omega_dot = 0;
  double idot = 0;
  double sv_accuracy_m = 0, sv_health = 0, tgd_s = 0, iodc = 0;
  double fit_interval_h = 4.0;
};

/// GLONASS broadcast record (parsed, not processed).
struct GlonassEphemeris {
  SatId sat;
  GpsTime toc;
  double tau_n = 0, gamma_n = 0;
  Eigen::Vector3d r_e = Eigen::Vector3d::Zero(), v_e = Eigen::Vector3d::Zero(), a_e = Eigen::Vector3d::Zero();
  int health = 0, freq_num = 0;
};

/// Klobuchar coefficients (ION ALPHA / ION BETA, or GPSA/GPSB in RINEX 3).
struct KlobucharParams {
  double alpha[4] = {0, 0, 0, 0};
  double beta[4] = {0, 0, 0, 0};
  bool valid = false;
};

/// A navigation file (or several merged).
struct NavData {
  std::vector<Ephemeris> eph;              ///< Keplerian records, in file order
  std::vector<GlonassEphemeris> glo;
  KlobucharParams klobuchar;
  int leap_seconds = 0;
};

/// The ephemeris of `sat` to use at `t`: healthy, |t - toe| within the fit interval
/// (half of it either side, 2 h minimum), nearest toe. nullptr when none.
const Ephemeris* SelectEphemeris(const NavData& nav, SatId sat, GpsTime t);

/// Satellite state at the transmit time, in the ECEF frame of that instant.
struct SatState {
  Eigen::Vector3d r_e = Eigen::Vector3d::Zero();  ///< antenna phase centre ~ CoM [m]
  Eigen::Vector3d v_e = Eigen::Vector3d::Zero();  ///< velocity in ECEF [m/s]
  double clock_s = 0.0;        ///< satellite clock offset incl. relativistic term, without TGD [s]
  double clock_drift = 0.0;    ///< [s/s]
  double var_m2 = 0.0;         ///< URA variance [m^2]
};

/// Satellite position/velocity/clock at GPS time `t_tx` (transmit, satellite time corrected)
/// from broadcast ephemeris, IS-GPS-200 Table 20-IV; relativistic clock term
/// F e sqrt(A) sin(E) included (Δt_r, IS-GPS-200 §20.3.3.3.3.1). Velocity by central
/// differences (h = 50 ms, < 1e-6 m/s). Accuracy: that of the broadcast orbit (~1 m), exact
/// w.r.t. the ICD.
SatState SatellitePosition(const Ephemeris& eph, GpsTime t_tx);

/// Satellite clock offset [s] (polynomial + relativistic term) at the transmit time `t_tx`.
double SatelliteClock(const Ephemeris& eph, GpsTime t_tx);

/// Satellite state for a receiver that tagged its pseudorange `code_m` at `t_rx`:
/// t_tx = t_rx - P/c - dt_sv (iterated twice), sat position at t_tx.
/// nullopt when no usable ephemeris.
std::optional<SatState> SatelliteAtReception(const NavData& nav, SatId sat, GpsTime t_rx, double code_m);

/// Receiver-satellite geometry with the Earth rotation during signal travel (Sagnac):
/// the satellite position is rotated by R3(ω_ie τ) into the ECEF frame of reception.
struct Geometry {
  double range_m = 0.0;                               ///< |r_sat - r_rx| after rotation [m]
  Eigen::Vector3d los_e = Eigen::Vector3d::Zero();    ///< unit vector receiver -> satellite
  double elevation_rad = 0.0, azimuth_rad = 0.0;
  Eigen::Vector3d r_sat_rx_e = Eigen::Vector3d::Zero();  ///< satellite position in reception ECEF
};
/// Geometry of `sat` (state at transmit) seen from `r_rx_e` [m] (ECEF).
Geometry ComputeGeometry(const SatState& sat, const Eigen::Vector3d& r_rx_e);

}  // namespace dgpos::gnss
