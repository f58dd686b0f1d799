// GNSS benchmarks (timing never gates CI). Data from DGPOS_SHARED_DIR (default ../shared).
//   GEONET hour (120 epochs, 30 s), LAMBDA n = 10, simulated 50-min 1 Hz flight (8 satellites).
// Baselines in the same run: reading the RINEX files (BM_GeonetReadRinex) and the LtDL
// factorisation alone (BM_LtdlN10).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>

#include "dgpos/core/units.hpp"
#include "dgpos/gnss/lambda.hpp"
#include "dgpos/gnss/rtk.hpp"
#include "dgpos/io/rinex.hpp"
#include "dgpos/sim/gnss_sim.hpp"

namespace {

std::string Shared() {
  const char* e = std::getenv("DGPOS_SHARED_DIR");
  return e ? e : "../shared";
}

const Eigen::Vector3d kBase(-3978241.958, 3382840.234, 3649900.853);

void BM_GeonetReadRinex(benchmark::State& st) {
  const std::string d = Shared() + "/data/geonet-0759-3040/";
  if (!std::filesystem::exists(d + "07590920.05o")) return st.SkipWithError("shared data absent");
  for (auto _ : st) {
    auto r = dgpos::io::ReadRinexObs(d + "07590920.05o");
    auto b = dgpos::io::ReadRinexObs(d + "30400920.05o");
    auto n = dgpos::io::ReadRinexNav(d + "07590920.05n");
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(b);
    benchmark::DoNotOptimize(n);
  }
}
BENCHMARK(BM_GeonetReadRinex)->Unit(benchmark::kMillisecond);

void GeonetRtk(benchmark::State& st, dgpos::gnss::RtkDirection dir, bool include_read) {
  const std::string d = Shared() + "/data/geonet-0759-3040/";
  if (!std::filesystem::exists(d + "07590920.05o")) return st.SkipWithError("shared data absent");
  auto rover = dgpos::io::ReadRinexObs(d + "07590920.05o").value();
  auto base = dgpos::io::ReadRinexObs(d + "30400920.05o").value();
  auto nav = dgpos::io::ReadRinexNav(d + "07590920.05n").value();
  dgpos::gnss::RtkOptions o;
  o.direction = dir;
  for (auto _ : st) {
    if (include_read) {
      rover = dgpos::io::ReadRinexObs(d + "07590920.05o").value();
      base = dgpos::io::ReadRinexObs(d + "30400920.05o").value();
      nav = dgpos::io::ReadRinexNav(d + "07590920.05n").value();
    }
    auto r = dgpos::gnss::ProcessRtk(rover, base, nav, kBase, o);
    benchmark::DoNotOptimize(r);
  }
}
void BM_GeonetRtkForward(benchmark::State& st) { GeonetRtk(st, dgpos::gnss::RtkDirection::kForward, false); }
void BM_GeonetRtkCombined(benchmark::State& st) { GeonetRtk(st, dgpos::gnss::RtkDirection::kCombined, false); }
void BM_GeonetRtkCombinedWithRead(benchmark::State& st) { GeonetRtk(st, dgpos::gnss::RtkDirection::kCombined, true); }
BENCHMARK(BM_GeonetRtkForward)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeonetRtkCombined)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeonetRtkCombinedWithRead)->Unit(benchmark::kMillisecond);

// A DD-like n = 10 problem (RTKLIB's published vector 2 scaled to realistic float values).
struct Problem {
  Eigen::VectorXd a;
  Eigen::MatrixXd Q;
};
Problem Random10(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd A(10, 10);
  for (int i = 0; i < 100; ++i) A(i) = g(rng);
  Problem p;
  p.Q = 0.05 * A * A.transpose() + 1e-3 * Eigen::MatrixXd::Identity(10, 10);
  p.a = Eigen::VectorXd(10);
  for (int i = 0; i < 10; ++i) p.a(i) = 100.0 * g(rng);
  return p;
}
void BM_LambdaN10(benchmark::State& st) {
  const Problem p = Random10(3);
  for (auto _ : st) {
    auto r = dgpos::gnss::Lambda(p.a, p.Q, 2);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_LambdaN10)->Unit(benchmark::kMicrosecond);
void BM_LtdlN10(benchmark::State& st) {
  const Problem p = Random10(3);
  Eigen::MatrixXd L;
  Eigen::VectorXd d;
  for (auto _ : st) {
    benchmark::DoNotOptimize(dgpos::gnss::LtdlDecomposition(p.Q, &L, &d));
  }
}
BENCHMARK(BM_LtdlN10)->Unit(benchmark::kMicrosecond);

// Simulated flight: 50 min at 1 Hz, 8 satellites, real orbits of 2010-07-01, 10 km baseline.
void BM_SimulatedFlightRtk(benchmark::State& st) {
  const std::string navf = Shared() + "/data/brdc-2010-182/brdc1820.10n";
  if (!std::filesystem::exists(navf)) return st.SkipWithError("shared data absent");
  const auto nav = dgpos::io::ReadRinexNav(navf).value();
  using dgpos::kDeg;
  const dgpos::geodesy::Geodetic base{51.08 * kDeg, -114.13 * kDeg, 1100.0};
  dgpos::Trajectory tr;
  const dgpos::GpsTime t0 = dgpos::GpsTime::FromWeekSow(1590, 349200.0);
  const double w = 2.0 * dgpos::kPi / 400.0;
  for (int i = 0; i <= 3000 * 10; ++i) {  // 10 Hz truth, smooth 12-km flight lines, up to 94 m/s
    const double t = 0.1 * i;
    const Eigen::Vector3d d(2000.0 + 6000.0 * (1.0 - std::cos(w * t)), 5000.0, 1500.0);
    const auto g = dgpos::geodesy::FromEnuOffset(base, d);
    dgpos::TrajectoryRecord r;
    r.t = t0 + dgpos::SecondsToNs(t);
    r.lat_rad = g.lat;
    r.lon_rad = g.lon;
    r.h_m = g.h;
    r.v_eb_l = Eigen::Vector3d(6000.0 * w * std::sin(w * t), 0, 0);
    tr.records.push_back(r);
  }
  dgpos::sim::GnssSimOptions so;
  so.max_sats = 8;
  auto sim = dgpos::sim::SimulateGnssObservations(tr, nav, base, so, 11).value();
  dgpos::gnss::RtkOptions o;
  o.direction = dgpos::gnss::RtkDirection::kForward;
  o.dd.code_sigma_m = 0.6;
  o.accel_psd = 10.0;
  int nfix = 0;
  for (auto _ : st) {
    auto r = dgpos::gnss::ProcessRtk(sim.rover, sim.base, nav, sim.r_base_e, o);
    nfix = 0;
    for (const auto& e : r) nfix += e.quality == 1;
    benchmark::DoNotOptimize(r);
  }
  st.counters["epochs"] = static_cast<double>(sim.rover.epochs.size());
  st.counters["fixed"] = nfix;
}
BENCHMARK(BM_SimulatedFlightRtk)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
