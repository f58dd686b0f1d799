#pragma once
/// @file
/// Measurement models of the loosely coupled filter (docs/fusion.md sec. 5): each gives the
/// predicted measurement h(x) from the nominal state and the Jacobian H = dh/d(dx) w.r.t. the
/// error state (estimate minus truth), so that  h(x^) - h(x) ~= H dx. Every H is checked
/// against central differences of h in src/fusion/measurements_test.cpp.
#include <Eigen/Core>

#include "dgpos/fusion/error_model.hpp"
#include "dgpos/fusion/nav_state.hpp"

namespace dgpos::fusion {

/// A linearised measurement: residual r = h(x^) - z_measured, to be explained by H dx.
struct Linearized {
  Eigen::VectorXd residual;
  Eigen::MatrixXd H;
};

/// Antenna position r_a = r_b + C_l_b l_ba_b (+ v_eb_l * time offset), expressed as an ENU
/// offset [m] from the reference point `ref` (lat, lon, h [rad, rad, m]) with the local
/// curvilinear approximation (dN = (M+h) dlat, dE = (N+h) cos(lat) dlon; exact to 1e-9 m
/// per metre of offset squared over R, i.e. < 1 µm for the < 100 m offsets it is used for).
/// `dt_extrap_s` extrapolates the IMU position linearly (the fix lies between IMU samples).
Eigen::Vector3d PredictAntennaPositionEnu(const FilterState& x, double ref_lat, double ref_lon, double ref_h,
                                          double dt_extrap_s);
Linearized GnssPosition(const StateLayout& L, const FilterState& x, double lat, double lon, double h,
                        double dt_extrap_s);

/// Antenna velocity v_a = v_eb_l + C_l_b (omega_ib_b x l_ba_b) [m/s, ENU] (Earth rate and
/// transport rate in the lever-arm term neglected: < 1e-5 m/s for a 1 m arm).
/// `raw_omega_ib_b` is the measured rate [rad/s]; the state's bias and scale factor are
/// removed inside, so H has gyro-bias and scale-factor columns.
Eigen::Vector3d PredictAntennaVelocity(const FilterState& x, const Eigen::Vector3d& raw_omega_ib_b);
Linearized GnssVelocity(const StateLayout& L, const FilterState& x, const Eigen::Vector3d& raw_omega_ib_b,
                        const Eigen::Vector3d& v_meas_l);

/// Zero-velocity update: h = v_eb_l.
Linearized Zupt(const StateLayout& L, const FilterState& x);

/// Non-holonomic constraint: lateral (x) and vertical (z) components of the vehicle-frame
/// velocity C_v_b C_b_l v_eb_l are zero (v = vehicle RFU axes).
Eigen::Vector2d PredictNhc(const FilterState& x, const Eigen::Matrix3d& C_v_b);
Linearized Nhc(const StateLayout& L, const FilterState& x, const Eigen::Matrix3d& C_v_b);

}  // namespace dgpos::fusion
