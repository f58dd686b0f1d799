#include "dgpos/fusion/nav_state.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/geodesy/wgs84.hpp"

namespace dgpos::fusion {
namespace {

using Eigen::Vector3d;

// Stationary on the ellipsoid, exact increments (omega_ib_b = C_b_l omega_ie_l, f_ib_b = -C_b_l g_l):
// 1 h at 100 Hz must stay within 1 cm and 0.01 arcsec (closed form: no motion at all).
TEST(Strapdown, StationaryOneHourHoldsPosition) {
  NavState x;
  x.lat = 40.0966 * kDeg;
  x.lon = -105.1474 * kDeg;
  x.h = 1601.0;
  x.C_l_b = C_l_b_FromRollPitchHeading({0.02, -0.1, 1.0});
  const NavState x0 = x;
  const Vector3d w_b = x.C_l_b.transpose() * geodesy::omega_ie_l(x.lat);
  const Vector3d f_b = -(x.C_l_b.transpose() * geodesy::NormalGravity_l(x.lat, x.h));
  const int64_t dt_ns = 10'000'000;
  Strapdown m;
  for (int k = 0; k < 360000; ++k) m.Step(x.t + dt_ns, w_b * 0.01, f_b * 0.01, &x);
  const Vector3d d = geodesy::EnuOffset({x0.lat, x0.lon, x0.h}, {x.lat, x.lon, x.h});
  EXPECT_LT(d.head<2>().norm(), 0.01);
  EXPECT_LT(std::abs(d.z()), 0.01);
  EXPECT_LT(LogSO3(x.C_l_b * x0.C_l_b.transpose()).norm(), 0.01 * kArcsec);
  EXPECT_LT(x.v_eb_l.norm(), 1e-5);
}

// Constant specific force along the body forward axis, level, heading north, short enough
// that Earth rate and curvature matter below 1e-4: v = a t, s = a t^2 / 2.
TEST(Strapdown, ConstantAccelerationClosedForm) {
  NavState x;
  x.lat = 10.0 * kDeg;
  x.h = 100.0;
  const double a = 2.0;
  const Vector3d w_b = x.C_l_b.transpose() * geodesy::omega_ie_l(x.lat);
  Strapdown m;
  const NavState x0 = x;
  for (int k = 0; k < 1000; ++k) {
    const Vector3d f_b = Vector3d(0, a, 0) - geodesy::NormalGravity_l(x.lat, x.h);
    m.Step(x.t + 10'000'000, w_b * 0.01, f_b * 0.01, &x);
  }
  const Vector3d d = geodesy::EnuOffset({x0.lat, x0.lon, x0.h}, {x.lat, x.lon, x.h});
  // Coriolis over 10 s at 20 m/s: 2 w sin(lat) v t^2/6 ~ 5e-3 m east; along-track exact.
  EXPECT_NEAR(d.y(), 0.5 * a * 100.0, 0.02);
  EXPECT_NEAR(x.v_eb_l.y(), a * 10.0, 2e-3);
  EXPECT_LT(std::abs(d.x()), 0.02);
}

}  // namespace
}  // namespace dgpos::fusion
