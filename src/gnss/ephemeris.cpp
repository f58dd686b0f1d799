// Broadcast orbit and clock, IS-GPS-200 Table 20-IV (docs/gnss.md §2).
#include "dgpos/gnss/ephemeris.hpp"

#include <cmath>
#include <cstdlib>

#include "dgpos/core/units.hpp"

namespace dgpos::gnss {
namespace {

constexpr double kMuGps = 3.986005e14;        // IS-GPS-200 [m^3/s^2]
constexpr double kMuGal = 3.986004418e14;     // Galileo OS ICD
constexpr double kMuBds = 3.986004418e14;     // BDS ICD (CGCS2000)
constexpr double kOmegaGps = 7.2921151467e-5; // IS-GPS-200 [rad/s]
constexpr double kOmegaBds = 7.292115e-5;

double Mu(System s) {
  switch (s) {
    case System::kGalileo: return kMuGal;
    case System::kBeidou: return kMuBds;
    default: return kMuGps;
  }
}

struct Kepler {
  Eigen::Vector3d r_e;
  double E = 0.0;
};

// Position at t (orbit only) and eccentric anomaly.
Kepler OrbitAt(const Ephemeris& eph, GpsTime t) {
  const double mu = Mu(eph.sat.sys);
  const double omega_e = eph.sat.sys == System::kBeidou ? kOmegaBds : kOmegaGps;
  const double a = eph.sqrt_a * eph.sqrt_a;
  const double tk = SecondsBetween(t, eph.toe);
  const double n = std::sqrt(mu / (a * a * a)) + eph.delta_n;
  const double M = eph.m0 + n * tk;
  double E = M;
  for (int i = 0; i < 30; ++i) {
    const double dE = (M - E + eph.e * std::sin(E)) / (1.0 - eph.e * std::cos(E));
    E += dE;
    if (std::abs(dE) < 1e-14) break;
  }
  const double sinE = std::sin(E), cosE = std::cos(E);
  const double nu = std::atan2(std::sqrt(1.0 - eph.e * eph.e) * sinE, cosE - eph.e);
  const double phi = nu + eph.omega;
  const double s2 = std::sin(2.0 * phi), c2 = std::cos(2.0 * phi);
  const double u = phi + eph.cus * s2 + eph.cuc * c2;
  const double r = a * (1.0 - eph.e * cosE) + eph.crs * s2 + eph.crc * c2;
  const double inc = eph.i0 + eph.idot * tk + eph.cis * s2 + eph.cic * c2;
  const double xp = r * std::cos(u), yp = r * std::sin(u);
  const double toe_sow = eph.toe.Sow();
  const double Om = eph.omega0 + (eph.omega_dot - omega_e) * tk - omega_e * toe_sow;
  const double cO = std::cos(Om), sO = std::sin(Om), ci = std::cos(inc), si = std::sin(inc);
  Kepler k;
  k.r_e = Eigen::Vector3d(xp * cO - yp * ci * sO, xp * sO + yp * ci * cO, yp * si);
  k.E = E;
  return k;
}

double ClockAt(const Ephemeris& eph, GpsTime t, double E) {
  const double dt = SecondsBetween(t, eph.toc);
  // Relativistic term, IS-GPS-200 20.3.3.3.3.1: F e sqrt(A) sin(E), F = -2 sqrt(mu)/c^2.
  const double F = -2.0 * std::sqrt(Mu(eph.sat.sys)) / (kSpeedOfLight * kSpeedOfLight);
  return eph.af0 + eph.af1 * dt + eph.af2 * dt * dt + F * eph.e * eph.sqrt_a * std::sin(E);
}

}  // namespace

const Ephemeris* SelectEphemeris(const NavData& nav, SatId sat, GpsTime t) {
  const Ephemeris* best = nullptr;
  double best_dt = 0.0;
  for (const auto& e : nav.eph) {
    if (e.sat != sat) continue;
    if (e.sv_health != 0.0 && sat.sys == System::kGps) continue;
    const double half = std::max(2.0, 0.5 * (e.fit_interval_h > 0 ? e.fit_interval_h : 4.0)) * 3600.0 + 60.0;
    const double dt = std::abs(SecondsBetween(t, e.toe));
    if (dt > half) continue;
    if (!best || dt < best_dt) {
      best = &e;
      best_dt = dt;
    }
  }
  return best;
}

double SatelliteClock(const Ephemeris& eph, GpsTime t_tx) { return ClockAt(eph, t_tx, OrbitAt(eph, t_tx).E); }

SatState SatellitePosition(const Ephemeris& eph, GpsTime t_tx) {
  SatState s;
  const Kepler k = OrbitAt(eph, t_tx);
  s.r_e = k.r_e;
  // Velocity by central difference (h = 0.05 s: truncation < 1e-7 m/s, rounding < 1e-6 m/s).
  const int64_t h_ns = 50'000'000;
  const Eigen::Vector3d rp = OrbitAt(eph, t_tx + h_ns).r_e, rm = OrbitAt(eph, t_tx - h_ns).r_e;
  s.v_e = (rp - rm) / (2.0 * 0.05);
  s.clock_s = ClockAt(eph, t_tx, k.E);
  const double cp = ClockAt(eph, t_tx + h_ns, OrbitAt(eph, t_tx + h_ns).E);
  const double cm = ClockAt(eph, t_tx - h_ns, OrbitAt(eph, t_tx - h_ns).E);
  s.clock_drift = (cp - cm) / 0.1;
  const double ura = eph.sv_accuracy_m > 0 ? eph.sv_accuracy_m : 2.0;
  s.var_m2 = ura * ura;
  return s;
}

std::optional<SatState> SatelliteAtReception(const NavData& nav, SatId sat, GpsTime t_rx, double code_m) {
  if (code_m <= 0.0) return std::nullopt;
  const Ephemeris* eph = SelectEphemeris(nav, sat, t_rx);
  if (!eph) return std::nullopt;
  GpsTime t_tx = t_rx - SecondsToNs(code_m / kSpeedOfLight);
  double dts = 0.0;
  for (int i = 0; i < 2; ++i) dts = SatelliteClock(*eph, t_tx - SecondsToNs(dts));
  t_tx = t_tx - SecondsToNs(dts);
  SatState s = SatellitePosition(*eph, t_tx);
  return s;
}

Geometry ComputeGeometry(const SatState& sat, const Eigen::Vector3d& r_rx_e) {
  Geometry g;
  double tau = (sat.r_e - r_rx_e).norm() / kSpeedOfLight;
  Eigen::Vector3d r_rot = sat.r_e;
  for (int i = 0; i < 2; ++i) {
    const double a = kOmegaGps * tau;
    const double c = std::cos(a), s = std::sin(a);
    r_rot = Eigen::Vector3d(c * sat.r_e.x() + s * sat.r_e.y(), -s * sat.r_e.x() + c * sat.r_e.y(), sat.r_e.z());
    tau = (r_rot - r_rx_e).norm() / kSpeedOfLight;
  }
  const Eigen::Vector3d d = r_rot - r_rx_e;
  g.range_m = d.norm();
  g.los_e = d / g.range_m;
  g.r_sat_rx_e = r_rot;
  // Elevation/azimuth in the local level of the receiver (geodetic normal).
  const double p = std::hypot(r_rx_e.x(), r_rx_e.y());
  if (r_rx_e.norm() < 1e3) {
    g.elevation_rad = kPi / 2;
    return g;
  }
  const double lon = std::atan2(r_rx_e.y(), r_rx_e.x());
  // Geodetic latitude by two fixed-point steps (sufficient for elevation: < 1e-9 rad).
  const double e2 = 6.69437999014e-3;
  double lat = std::atan2(r_rx_e.z(), p * (1 - e2));
  for (int i = 0; i < 4; ++i) {
    const double N = 6378137.0 / std::sqrt(1 - e2 * std::sin(lat) * std::sin(lat));
    const double h = p / std::cos(lat) - N;
    lat = std::atan2(r_rx_e.z(), p * (1 - e2 * N / (N + h)));
  }
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  const double e = -so * g.los_e.x() + co * g.los_e.y();
  const double n = -sl * co * g.los_e.x() - sl * so * g.los_e.y() + cl * g.los_e.z();
  const double u = cl * co * g.los_e.x() + cl * so * g.los_e.y() + sl * g.los_e.z();
  g.elevation_rad = std::asin(std::max(-1.0, std::min(1.0, u)));
  g.azimuth_rad = std::atan2(e, n);
  if (g.azimuth_rad < 0) g.azimuth_rad += kTwoPi;
  return g;
}

}  // namespace dgpos::gnss
