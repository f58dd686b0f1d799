#pragma once
/// @file
/// Test helper (not installed): a 24-satellite GPS constellation, 6 planes at 55°, circular
/// orbits and perfect clocks (IS-GPS-200 ephemeris fields), so simulator tests need no files.
#include "dgpos/core/units.hpp"
#include "dgpos/gnss/ephemeris.hpp"

namespace dgpos::sim::testing {

inline gnss::NavData SyntheticConstellation(GpsTime toe) {
  gnss::NavData nav;
  int prn = 1;
  for (int p = 0; p < 6; ++p)
    for (int k = 0; k < 4; ++k) {
      gnss::Ephemeris e;
      e.sat = gnss::SatId{gnss::System::kGps, prn++};
      e.toe = e.toc = toe;
      e.sqrt_a = 5153.7;
      e.i0 = 55.0 * kDeg;
      e.omega0 = p * 60.0 * kDeg;
      e.m0 = (k * 90.0 + p * 15.0) * kDeg;
      e.fit_interval_h = 4.0;
      e.sv_accuracy_m = 2.0;
      nav.eph.push_back(e);
    }
  return nav;
}

}  // namespace dgpos::sim::testing
