#pragma once
/// @file
/// Bookkeeping of SD ambiguity (or other per-satellite) states appended to a filter's state
/// vector: add or reset a state as satellites come, slip or re-acquire, remove states of
/// satellites not seen for a while. Shared by the RTK filter (rtk.cpp) and the tightly coupled
/// INS/GNSS filter (fusion/tight_coupling.cpp). docs/gnss.md §6.
#include <map>
#include <set>
#include <vector>

#include <Eigen/Core>

#include "dgpos/core/time.hpp"
#include "dgpos/gnss/dd_model.hpp"

namespace dgpos::gnss {

/// The states `offset + i` of a filter (x, P) are the SD quantities keys()[i].
class AmbiguityStates {
 public:
  explicit AmbiguityStates(int offset = 0) : offset_(offset) {}
  int offset() const { return offset_; }
  const std::vector<AmbKey>& keys() const { return keys_; }
  int size() const { return static_cast<int>(keys_.size()); }
  /// State index of `k` (offset included), -1 when absent.
  int Index(const AmbKey& k) const;
  /// Append `k` (or reset it when present) with value `value` and sigma `sigma`, its
  /// correlations with every other state zeroed.
  void AddOrReset(const AmbKey& k, double value, double sigma, Eigen::VectorXd* x, Eigen::MatrixXd* P);
  /// Remove state index `idx` (>= offset) from x and P.
  void Remove(int idx, Eigen::VectorXd* x, Eigen::MatrixXd* P);
  /// Note that `k` was observed at `t`.
  void Touch(const AmbKey& k, GpsTime t) { last_seen_[k] = t; }
  /// Remove every state not touched within `max_gap_s` of `t` (either time direction).
  void RemoveUnseen(GpsTime t, double max_gap_s, Eigen::VectorXd* x, Eigen::MatrixXd* P);

 private:
  int offset_ = 0;
  std::vector<AmbKey> keys_;
  std::map<AmbKey, GpsTime> last_seen_;
};

/// Float SD ambiguity from phase minus code [cycles] (the code of the same frequency, or L1's).
double InitialSdAmbiguity(const DdSatellite& s, int freq);

/// SD ambiguities flagged by per-receiver slip detectors (`SlipDetector::Update` outputs in
/// the epochs' satellite order) at either receiver.
std::set<AmbKey> SlippedAmbiguities(const ObsEpoch& rover, const std::vector<std::array<bool, 2>>& slips_rover,
                                    const ObsEpoch& base, const std::vector<std::array<bool, 2>>& slips_base);

}  // namespace dgpos::gnss
