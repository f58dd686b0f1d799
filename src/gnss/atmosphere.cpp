// Saastamoinen troposphere and Klobuchar ionosphere (docs/gnss.md §3).
#include "dgpos/gnss/atmosphere.hpp"

#include <algorithm>
#include <cmath>

#include "dgpos/core/units.hpp"

namespace dgpos::gnss {

double SaastamoinenDelay(double lat, double h_m, double el) {
  if (el <= 0.0 || h_m < -100.0 || h_m > 1e4) return 0.0;
  const double h = std::max(0.0, h_m);
  // Standard atmosphere: pressure [hPa], temperature [K], 50 % relative humidity.
  const double p = 1013.25 * std::pow(1.0 - 2.2557e-5 * h, 5.2568);
  const double T = 15.0 - 6.5e-3 * h + 273.16;
  const double e = 6.108 * 0.5 * std::exp((17.15 * T - 4684.0) / (T - 38.45));
  const double z = kPi / 2.0 - el;
  const double dry = 0.0022768 * p / (1.0 - 0.00266 * std::cos(2.0 * lat) - 0.00028 * h / 1e3) / std::cos(z);
  const double wet = 0.002277 * (1255.0 / T + 0.05) * e / std::cos(z);
  return dry + wet;
}

double KlobucharDelay(const KlobucharParams& p, GpsTime t, double lat, double lon, double az, double el) {
  if (!p.valid || el <= 0.0) return 0.0;
  // IS-GPS-200 20.3.3.5.2.5, angles in semicircles.
  const double E = el / kPi;
  const double psi = 0.0137 / (E + 0.11) - 0.022;
  double phi_i = lat / kPi + psi * std::cos(az);
  if (phi_i > 0.416) phi_i = 0.416;
  if (phi_i < -0.416) phi_i = -0.416;
  const double lam_i = lon / kPi + psi * std::sin(az) / std::cos(phi_i * kPi);
  const double phi_m = phi_i + 0.064 * std::cos((lam_i - 1.617) * kPi);
  double tl = 43200.0 * lam_i + t.Sow();
  tl = std::fmod(tl, 86400.0);
  if (tl < 0) tl += 86400.0;
  const double F = 1.0 + 16.0 * std::pow(0.53 - E, 3);
  double amp = p.alpha[0] + phi_m * (p.alpha[1] + phi_m * (p.alpha[2] + phi_m * p.alpha[3]));
  double per = p.beta[0] + phi_m * (p.beta[1] + phi_m * (p.beta[2] + phi_m * p.beta[3]));
  if (amp < 0) amp = 0;
  if (per < 72000.0) per = 72000.0;
  const double x = kTwoPi * (tl - 50400.0) / per;
  const double delay_s = std::abs(x) < 1.57 ? F * (5e-9 + amp * (1.0 - x * x / 2.0 + x * x * x * x / 24.0)) : F * 5e-9;
  return kSpeedOfLight * delay_s;
}

double NiellWetMapping(double lat, double el) {
  // Niell (1996), Table 3 (wet): a, b, c at |lat| = 15, 30, 45, 60, 75 deg.
  static constexpr double kA[5] = {5.8021897e-4, 5.6794847e-4, 5.8118019e-4, 5.9727542e-4, 6.1641693e-4};
  static constexpr double kB[5] = {1.4275268e-3, 1.5138625e-3, 1.4572752e-3, 1.5007428e-3, 1.7599082e-3};
  static constexpr double kC[5] = {4.3472961e-2, 4.6729510e-2, 4.3908931e-2, 4.4626982e-2, 5.4736038e-2};
  const double u = std::min(4.0, std::max(0.0, (std::abs(lat) / kDeg - 15.0) / 15.0));
  const int i = std::min(3, static_cast<int>(u));
  const double w = u - i;
  const double a = kA[i] + w * (kA[i + 1] - kA[i]);
  const double b = kB[i] + w * (kB[i + 1] - kB[i]);
  const double c = kC[i] + w * (kC[i + 1] - kC[i]);
  const double s = std::sin(std::max(el, 1.0 * kDeg));
  return (1.0 + a / (1.0 + b / (1.0 + c))) / (s + a / (s + b / (s + c)));
}

double GradientMapping(double el) {
  const double e = std::max(el, 1.0 * kDeg);
  return 1.0 / (std::sin(e) * std::tan(e) + 0.0032);
}

}  // namespace dgpos::gnss
