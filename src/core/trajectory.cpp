#include "dgpos/core/trajectory.hpp"

#include <algorithm>

#include "dgpos/core/rotation.hpp"

namespace dgpos {

Result<TrajectoryRecord> InterpolateTrajectory(const Trajectory& traj, GpsTime t) {
  const auto& r = traj.records;
  if (r.empty()) return Error{"", 0, "time", "empty trajectory"};
  if (t < r.front().t || t > r.back().t)
    return Error{"", 0, "time", "epoch " + FormatGpsCalendar(t) + " outside the trajectory span " +
                                    FormatGpsCalendar(r.front().t) + " .. " + FormatGpsCalendar(r.back().t)};
  auto it = std::lower_bound(r.begin(), r.end(), t, [](const TrajectoryRecord& a, GpsTime x) { return a.t < x; });
  if (it->t == t) return *it;
  const TrajectoryRecord& b = *it;
  const TrajectoryRecord& a = *(it - 1);
  const double u = static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t);
  TrajectoryRecord o;
  o.t = t;
  o.lat_rad = a.lat_rad + u * (b.lat_rad - a.lat_rad);
  double dlon = b.lon_rad - a.lon_rad;
  dlon = WrapPi(dlon);
  o.lon_rad = WrapPi(a.lon_rad + u * dlon);
  o.h_m = a.h_m + u * (b.h_m - a.h_m);
  o.v_eb_l = a.v_eb_l + u * (b.v_eb_l - a.v_eb_l);
  o.C_l_b = a.C_l_b * ExpSO3(u * LogSO3(a.C_l_b.transpose() * b.C_l_b));
  if (a.sd && b.sd) o.sd = *a.sd + u * (*b.sd - *a.sd);
  return o;
}

}  // namespace dgpos
