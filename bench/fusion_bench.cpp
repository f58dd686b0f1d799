// Benchmarks of the loosely coupled filter on drive-0708 (55 k IMU epochs at 100 Hz, 2 184 GNSS
// epochs): a plain mechanization pass over the same samples is the baseline measured in the
// same run, so the ratio Integrate / Mechanize is machine-independent. Timing never gates CI.
//   build/bench/dgpos_fusion_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/fusion/integrate.hpp"
#include "dgpos/fusion/tight_coupling.hpp"
#include "dgpos/gnss/rtk.hpp"
#include "dgpos/io/rinex.hpp"
#include "dgpos/sim/gnss_sim.hpp"
#include "dgpos/ins/mechanization.hpp"
#include "dgpos/io/config.hpp"
#include "dgpos/io/fusion_io.hpp"
#include "dgpos/io/gnss_solution_io.hpp"
#include "dgpos/io/imu_io.hpp"
#include "dgpos/sim/flight.hpp"
#include "dgpos/sim/scenario.hpp"

namespace {

using namespace dgpos;

struct Drive {
  bool ok = false;
  std::string why;
  dgpos::ImuSeries imu;
  dgpos::GnssSolution gnss;
  dgpos::io::IntegrateConfig cfg;
};

const Drive& Data() {
  static Drive d = [] {
    Drive x;
    const std::filesystem::path root = std::filesystem::path(__FILE__).parent_path().parent_path();
    auto c = dgpos::io::Config::Load((root / "configs/drive-0708.yaml").string());
    if (!c) {
      x.why = c.error().Message();
      return x;
    }
    x.cfg = dgpos::io::ReadIntegrateConfig(c.value());
    dgpos::io::ImuReadOptions ro;
    ro.gps_week = x.cfg.gps_week;
    ro.csv = x.cfg.imu_csv;
    auto imu = dgpos::io::ReadImu(x.cfg.imu_file, x.cfg.imu_format, ro);
    auto gnss = dgpos::io::ReadGnssSolution(x.cfg.gnss_file, x.cfg.gnss_format, x.cfg.gps_week);
    if (!imu || !gnss) {
      x.why = "drive-0708 data not found (../shared absent?)";
      return x;
    }
    x.imu = imu.value();
    x.gnss = gnss.value();
    x.ok = true;
    return x;
  }();
  return d;
}

void BM_PlainMechanization(benchmark::State& st) {
  const Drive& d = Data();
  if (!d.ok) {
    st.SkipWithError(d.why.c_str());
    return;
  }
  dgpos::ins::NavState x0;
  x0.t = d.imu.samples.front().t;
  x0.lat = d.gnss.fixes.front().lat_rad;
  x0.lon = d.gnss.fixes.front().lon_rad;
  x0.h = d.gnss.fixes.front().h_m;
  for (auto _ : st) {
    auto r = dgpos::ins::MechanizeSeries(x0, d.imu, {});
    benchmark::DoNotOptimize(r.data());
  }
  st.counters["imu_epochs"] = static_cast<double>(d.imu.size());
}
BENCHMARK(BM_PlainMechanization)->Unit(benchmark::kMillisecond);

void Integrate(benchmark::State& st, bool smooth, bool nhc) {
  const Drive& d = Data();
  if (!d.ok) {
    st.SkipWithError(d.why.c_str());
    return;
  }
  dgpos::fusion::Options o = d.cfg.options;
  o.smooth = smooth;
  o.nhc.enabled = nhc;
  size_t nodes = 0, bytes = 0;
  for (auto _ : st) {
    auto r = dgpos::fusion::IntegrateLooselyCoupled(d.imu, d.gnss, o);
    if (!r) {
      st.SkipWithError(r.error().Message().c_str());
      return;
    }
    nodes = r.value().smoother_nodes;
    bytes = r.value().smoother_bytes;
    benchmark::DoNotOptimize(r.value().smoothed.records.data());
  }
  st.counters["smoother_nodes"] = static_cast<double>(nodes);
  st.counters["smoother_MB"] = static_cast<double>(bytes) / 1e6;
}
void BM_LcForward(benchmark::State& st) { Integrate(st, false, false); }
void BM_LcForwardSmoother(benchmark::State& st) { Integrate(st, true, false); }
void BM_LcForwardSmootherNhc(benchmark::State& st) { Integrate(st, true, true); }
BENCHMARK(BM_LcForward)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LcForwardSmoother)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LcForwardSmootherNhc)->Unit(benchmark::kMillisecond);

// The default simulated thesis flight (50 min, 64 Hz, 20 min static, navigation grade as the
// simulator models it) with GNSS antenna positions at 1 Hz from the truth: LC forward + smoother.
void BM_LcSimFlight50min(benchmark::State& st) {
  static const auto data = [] {
    sim::Scenario sc = sim::DefaultScenario();
    sim::FlightSimulation f = sim::SimulateFlight(sc);
    GnssSolution g;
    for (size_t k = 0; k < f.truth.records.size(); k += 64) {
      const TrajectoryRecord& t = f.truth.records[k];
      GnssFix x{};
      x.t = t.t;
      x.lat_rad = t.lat_rad;
      x.lon_rad = t.lon_rad;
      x.h_m = t.h_m;
      x.sd_enu_m = Eigen::Vector3d::Constant(0.02);
      g.fixes.push_back(x);
    }
    return std::make_pair(f.imu, g);
  }();
  fusion::Options o;
  o.imu.gyro_arw = 0.002 * kDegPerSqrtHour;
  o.imu.accel_vrw = 0.03 * kMpsPerSqrtHour;
  o.imu.gyro_bias_sd = 0.01 * kDegPerHour;
  o.imu.accel_bias_sd = 50 * kMicroG;
  o.states.time_offset = true;  // the simulated sensor has an output delay
  for (auto _ : st) {
    auto r = fusion::IntegrateLooselyCoupled(data.first, data.second, o);
    if (!r) {
      st.SkipWithError(r.error().Message().c_str());
      return;
    }
    benchmark::DoNotOptimize(r.value().smoothed.records.data());
  }
  st.counters["imu_epochs"] = static_cast<double>(data.first.size());
}
BENCHMARK(BM_LcSimFlight50min)->Unit(benchmark::kMillisecond);

// Tight coupling on the same 50-min 64 Hz simulated flight: rover/base L1/L2 observations at
// 1 Hz on the real 2010-07-01 orbits (base at the site centre), the simulator's navigation-grade
// IMU (55 ms output delay: time-offset state), forward + smoother. The LC run on the GPS-only
// RTK solution of the same observations is the baseline of the ratio (same run, same data).
struct TcMission {
  bool ok = false;
  std::string why;
  ImuSeries imu;
  gnss::ObsData rover, base;
  gnss::NavData nav;
  Eigen::Vector3d r_base_e = Eigen::Vector3d::Zero(), l_ba_b = Eigen::Vector3d::Zero();
  GnssSolution rtk;
};
const TcMission& TcData() {
  static const TcMission m = [] {
    TcMission x;
    const std::filesystem::path root = std::filesystem::path(__FILE__).parent_path().parent_path();
    sim::Scenario sc = sim::DefaultScenario();
    // The scenario's nav file is relative to the repository root; DGPOS_SHARED_DIR first.
    std::string nav_path = (root / sc.gnss.nav_file).string();
    if (const char* sd = std::getenv("DGPOS_SHARED_DIR")) nav_path = std::string(sd) + "/data/brdc-2010-182/brdc1820.10n";
    else if (!std::filesystem::exists(nav_path)) nav_path = sc.gnss.nav_file;
    auto nav = io::ReadRinexNav(nav_path);
    if (!nav) {
      x.why = nav.error().Message();
      return x;
    }
    x.nav = nav.value();
    const sim::FlightSimulation f = sim::SimulateFlight(sc);
    sim::GnssSimOptions g;
    g.l_ba_b_frd = C_rfu_frd().transpose() * sc.gnss.l_ba_b;
    auto obs = sim::SimulateGnssObservations(f.truth, x.nav, {sc.gnss.base_lat, sc.gnss.base_lon, sc.gnss.base_h_m}, g, 7);
    if (!obs) {
      x.why = obs.error().Message();
      return x;
    }
    x.imu = f.imu;
    x.rover = obs.value().rover;
    x.base = obs.value().base;
    x.r_base_e = obs.value().r_base_e;
    x.l_ba_b = sc.gnss.l_ba_b;
    gnss::RtkOptions ro;
    ro.direction = gnss::RtkDirection::kForward;
    x.rtk = gnss::ToGnssSolution(gnss::ProcessRtk(x.rover, x.base, x.nav, x.r_base_e, ro));
    x.ok = true;
    return x;
  }();
  return m;
}
fusion::Options TcBenchOptions(const TcMission& m) {
  fusion::Options o;
  o.imu.gyro_arw = 0.002 * kDegPerSqrtHour;
  o.imu.accel_vrw = 0.03 * kMpsPerSqrtHour;
  o.imu.gyro_bias_sd = 0.01 * kDegPerHour;
  o.imu.accel_bias_sd = 50 * kMicroG;
  o.states.time_offset = true;
  o.l_ba_b = m.l_ba_b;
  return o;
}
void BM_TcSimFlight50min(benchmark::State& st) {
  const TcMission& m = TcData();
  if (!m.ok) {
    st.SkipWithError(m.why.c_str());
    return;
  }
  const fusion::Options o = TcBenchOptions(m);
  size_t fixed = 0, epochs = 0;
  for (auto _ : st) {
    auto r = fusion::IntegrateTightlyCoupled(m.imu, m.rover, m.base, m.nav, m.r_base_e, o, fusion::TightOptions{});
    if (!r) {
      st.SkipWithError(r.error().Message().c_str());
      return;
    }
    fixed = 0;
    for (const auto& e : r.value().tc_epochs) fixed += e.fixed ? 1 : 0;
    epochs = r.value().tc_epochs.size();
    benchmark::DoNotOptimize(r.value().smoothed.records.data());
  }
  st.counters["imu_epochs"] = static_cast<double>(m.imu.size());
  st.counters["gnss_epochs"] = static_cast<double>(epochs);
  st.counters["fixed_pct"] = epochs ? 100.0 * static_cast<double>(fixed) / static_cast<double>(epochs) : 0.0;
}
void BM_LcSimFlight50minSameData(benchmark::State& st) {
  const TcMission& m = TcData();
  if (!m.ok) {
    st.SkipWithError(m.why.c_str());
    return;
  }
  const fusion::Options o = TcBenchOptions(m);
  for (auto _ : st) {
    auto r = fusion::IntegrateLooselyCoupled(m.imu, m.rtk, o);
    if (!r) {
      st.SkipWithError(r.error().Message().c_str());
      return;
    }
    benchmark::DoNotOptimize(r.value().smoothed.records.data());
  }
  st.counters["imu_epochs"] = static_cast<double>(m.imu.size());
}
BENCHMARK(BM_LcSimFlight50minSameData)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TcSimFlight50min)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
