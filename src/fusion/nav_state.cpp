// Sensor-error correction of the IMU increments: docs/fusion.md sec. 1.
#include "dgpos/fusion/nav_state.hpp"

namespace dgpos::fusion {

ImuSample CorrectIncrements(const FilterState& x, const ImuSample& raw, double dt) {
  // measured = (1 + s) true + b  ->  true = (measured - b dt) / (1 + s)
  ImuSample c;
  c.t = raw.t;
  c.dtheta_b = (raw.dtheta_b - x.b_g * dt).cwiseQuotient(Eigen::Vector3d::Ones() + x.s_g);
  c.dv_b = (raw.dv_b - x.b_a * dt).cwiseQuotient(Eigen::Vector3d::Ones() + x.s_a);
  return c;
}

}  // namespace dgpos::fusion
