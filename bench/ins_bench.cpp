// Mechanization throughput (issue 3: >= 2 M IMU epochs/s on one core). Baseline in the same
// run: BM_SumIncrements (touches the same samples, no navigation) and BM_ExpSO3 (one call of
// the rotation exponential the attitude update needs twice per step).
#include <benchmark/benchmark.h>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/ins/mechanization.hpp"
#include "dgpos/sim/flight.hpp"

namespace {

const dgpos::sim::FlightSimulation& Flight() {
  static const dgpos::sim::FlightSimulation sim = [] {
    dgpos::sim::Scenario s = dgpos::sim::DefaultScenario();
    s.imu = *dgpos::sim::GradeModel("ideal");
    s.imu_rate_hz = 100.0;
    return dgpos::sim::SimulateFlight(s);
  }();
  return sim;
}


void BM_Mechanize(benchmark::State& st) {
  const auto& sim = Flight();
  for (auto _ : st) {
    dgpos::ins::Mechanizer m(dgpos::ins::NavStateFromRecord(sim.truth.records[0]));
    for (const auto& s : sim.imu_ideal.samples) m.Step(s);
    benchmark::DoNotOptimize(m.state().lat);
  }
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(sim.imu_ideal.size()));
}
BENCHMARK(BM_Mechanize)->Unit(benchmark::kMillisecond);

void BM_SumIncrements(benchmark::State& st) {
  const auto& sim = Flight();
  for (auto _ : st) {
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
    for (const auto& s : sim.imu_ideal.samples) {
      a += s.dtheta_b;
      b += s.dv_b;
    }
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
  }
  st.SetItemsProcessed(st.iterations() * static_cast<int64_t>(sim.imu_ideal.size()));
}
BENCHMARK(BM_SumIncrements)->Unit(benchmark::kMillisecond);

void BM_ExpSO3(benchmark::State& st) {
  Eigen::Vector3d phi(1e-3, -2e-3, 5e-4);
  for (auto _ : st) {
    phi.x() += 1e-12;
    benchmark::DoNotOptimize(dgpos::ExpSO3(phi));
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_ExpSO3);

}  // namespace

BENCHMARK_MAIN();
