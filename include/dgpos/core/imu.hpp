#pragma once
/// @file
/// Raw IMU data as dgpos holds it inside: angular and velocity increments in the body frame
/// b = RFU (thesis: x right, y forward, z up). Readers convert FRD files at the edge.
#include <vector>

#include <Eigen/Core>

#include "dgpos/core/time.hpp"

namespace dgpos {

/// One IMU sample. The increments integrate omega_ib_b and f_ib_b over (t_prev, t], where
/// t_prev is the previous sample's tag: the tag is the END of the interval.
struct ImuSample {
  GpsTime t;
  Eigen::Vector3d dtheta_b = Eigen::Vector3d::Zero();  ///< angular increment [rad], b = RFU
  Eigen::Vector3d dv_b = Eigen::Vector3d::Zero();      ///< velocity (specific-force) increment [m/s], b = RFU
};

/// A record of IMU samples in strictly increasing time.
struct ImuSeries {
  std::vector<ImuSample> samples;
  double nominal_rate_hz = 0.0;  ///< from the median interval; 0 when fewer than 2 samples
  /// Time shift already applied to the tags [ns] (e.g. an FIR group delay removed, or a
  /// sensor output delay corrected); recorded so every stage can say what it did.
  int64_t tag_shift_ns = 0;

  bool empty() const { return samples.empty(); }
  size_t size() const { return samples.size(); }
};

/// Median sample interval [s] of a series (0 when fewer than 2 samples).
double MedianInterval(const std::vector<GpsTime>& t);

/// Gaps: spans where the interval exceeds `factor` times the nominal one.
struct TimeGap {
  GpsTime from, to;  ///< last tag before and first tag after the gap
};
std::vector<TimeGap> FindGaps(const std::vector<GpsTime>& t, double nominal_interval_s, double factor = 1.5);

}  // namespace dgpos
