#pragma once
/// @file
/// Atmospheric delay models for code/phase modelling: Saastamoinen troposphere with the
/// standard atmosphere, Klobuchar (broadcast) ionosphere. docs/gnss.md §3.
#include "dgpos/core/time.hpp"
#include "dgpos/gnss/ephemeris.hpp"

namespace dgpos::gnss {

/// Saastamoinen (1972) slant tropospheric delay [m] at geodetic latitude `lat` [rad],
/// ellipsoidal height `h_m` [m] (used as orthometric), elevation `el` [rad], with the standard
/// atmosphere (p0 = 1013.25 hPa at sea level, T0 = 15 °C, 50 % humidity) and mapping 1/cos(z).
/// Zenith value 2.3-2.4 m at sea level; model error ~5 cm zenith. 0 below h = -100 m or
/// above 10 km, or for el <= 0.
double SaastamoinenDelay(double lat, double h_m, double el);

/// Klobuchar (IS-GPS-200 §20.3.3.5.2.5) L1 ionospheric delay [m] for receiver at `lat`, `lon`
/// [rad], satellite azimuth/elevation [rad], at GPS time `t`. Removes ~50 % of the delay RMS.
/// Returns 0 when `p.valid` is false.
double KlobucharDelay(const KlobucharParams& p, GpsTime t, double lat, double lon, double az, double el);

}  // namespace dgpos::gnss
