#pragma once
/// @file
/// Tightly coupled (centralised, thesis ch. 5) INS/GNSS integration: the closed-loop error
/// state of the loosely coupled filter (15/21 states + lever arm + time offset) augmented by
/// one SD ambiguity state per (satellite, frequency), updated with the double differences of
/// code and carrier phase (gnss::DdEpoch) at the antenna r_IMU + C_l_b l_ba_b; INS-aided LAMBDA
/// fixing with ratio test and fix-and-hold (gnss::FixDdAmbiguities), INS-predicted cycle-slip
/// detection, updates with any number of satellites >= 2. docs/fusion.md "Tight coupling".
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "dgpos/core/error.hpp"
#include "dgpos/core/imu.hpp"
#include "dgpos/fusion/error_model.hpp"
#include "dgpos/fusion/integrate.hpp"
#include "dgpos/fusion/nav_state.hpp"
#include "dgpos/fusion/options.hpp"
#include "dgpos/gnss/dd_model.hpp"
#include "dgpos/gnss/ephemeris.hpp"
#include "dgpos/gnss/observation.hpp"
#include "dgpos/gnss/rtk.hpp"

namespace dgpos::fusion {

/// GNSS side of the tightly coupled filter. `rtk` supplies the DD model (mask, code/phase
/// sigmas, L2), the receiver slip detectors, the ambiguity prior and process noise, the ratio
/// threshold, min_fix_dd, fix-and-hold and the base pairing age; it also configures the RTK
/// pass that gives the initial position and heading (alignment).
struct TightOptions {
  gnss::RtkOptions rtk;
  /// INS-predicted slip test: a satellite's DD phase change between epochs minus the change of
  /// the DD range predicted from the INS antenna positions, beyond this [m], resets the SD
  /// ambiguity (the median over satellites absorbs a reference-satellite slip).
  double slip_threshold_m = 0.05;
  /// Longest interval over which the INS prediction is trusted for the slip test [s].
  double slip_max_interval_s = 5.0;
  bool Validate(std::string* why) const;
};

/// The DD model at the INS-predicted antenna: `dd.residual_m` (observed - computed, the
/// ambiguity term left out), `dd.R`, `dd.rows` as from gnss::DdEpoch::Linearize; H_ins
/// (rows x L.n) = d(computed DD)/d(error state) through the antenna position
/// r_a = r_b + C_l_b l_ba_b + v (dt_extrap - time offset): position, velocity (time offset
/// extrapolation), attitude, lever arm and time-offset columns.
struct TcLinearization {
  gnss::DdLinearization dd;
  Eigen::MatrixXd H_ins;
  Eigen::Vector3d r_antenna_e = Eigen::Vector3d::Zero();
};
TcLinearization LinearizeDd(const StateLayout& L, const FilterState& x, const gnss::DdEpoch& dd, double dt_extrap_s);

/// Run the tightly coupled filter. `r_base_e` base antenna ECEF [m]. The initial position and
/// heading (alignment, as in the loosely coupled filter) come from a forward RTK pass
/// (gnss::RtkFilter) over the data up to the first epochs at speed. Errors: no overlap, no usable
/// GNSS epochs, alignment impossible. IntegrationResult::tc_epochs has one line per GNSS epoch.
Result<IntegrationResult> IntegrateTightlyCoupled(const ImuSeries& imu, const gnss::ObsData& rover,
                                                  const gnss::ObsData& base, const gnss::NavData& nav,
                                                  const Eigen::Vector3d& r_base_e, const Options& opt,
                                                  const TightOptions& tc,
                                                  const std::function<void(double)>& progress = {});

}  // namespace dgpos::fusion
