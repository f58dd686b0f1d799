#include "dgpos/core/imu.hpp"

#include <algorithm>

namespace dgpos {

double MedianInterval(const std::vector<GpsTime>& t) {
  if (t.size() < 2) return 0.0;
  std::vector<int64_t> d(t.size() - 1);
  for (size_t i = 1; i < t.size(); ++i) d[i - 1] = t[i] - t[i - 1];
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return static_cast<double>(d[d.size() / 2]) * 1e-9;
}

std::vector<TimeGap> FindGaps(const std::vector<GpsTime>& t, double nominal_interval_s, double factor) {
  std::vector<TimeGap> gaps;
  const double lim = nominal_interval_s * factor;
  for (size_t i = 1; i < t.size(); ++i)
    if (SecondsBetween(t[i], t[i - 1]) > lim) gaps.push_back({t[i - 1], t[i]});
  return gaps;
}

}  // namespace dgpos
