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

/// Niell (1996) wet mapping function m_w(el) at geodetic latitude `lat` [rad] (coefficients
/// tabulated at 15, 30, 45, 60, 75 deg, linearly interpolated, constant beyond): the
/// continued fraction (1 + a/(1 + b/(1 + c))) / (sin el + a/(sin el + b/(sin el + c))).
/// m_w(90 deg) = 1; ~1/sin(el) above 20 deg. Elevations below 1 deg are clamped to 1 deg.
double NiellWetMapping(double lat, double el);

/// Chen & Herring (1997) gradient mapping 1 / (sin el tan el + 0.0032): the slant delay of
/// horizontal gradients G_N, G_E [m] is m_g(el) (G_N cos az + G_E sin az). Clamped at 1 deg.
double GradientMapping(double el);

}  // namespace dgpos::gnss
