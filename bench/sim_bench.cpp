// Simulator speed (issue 3: the default 50-min mission in <= 5 s). Baseline in the same run:
// BM_MechanizeFlight (free-inertial navigation of the same samples).
#include <benchmark/benchmark.h>

#include "dgpos/ins/mechanization.hpp"
#include "dgpos/sim/flight.hpp"

namespace {

void BM_SimulateDefaultMission(benchmark::State& st) {
  const dgpos::sim::Scenario s = dgpos::sim::DefaultScenario();  // navigation grade, 64 Hz, all error terms
  size_t n = 0;
  for (auto _ : st) {
    const auto sim = dgpos::sim::SimulateFlight(s);
    n = sim.imu.size();
    benchmark::DoNotOptimize(sim.imu.samples.back().dv_b);
  }
  st.counters["samples"] = static_cast<double>(n);
}
BENCHMARK(BM_SimulateDefaultMission)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_SimulateIdealMission(benchmark::State& st) {
  dgpos::sim::Scenario s = dgpos::sim::DefaultScenario();
  s.imu = *dgpos::sim::GradeModel("ideal");
  for (auto _ : st) benchmark::DoNotOptimize(dgpos::sim::SimulateFlight(s).imu.size());
}
BENCHMARK(BM_SimulateIdealMission)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_MechanizeFlight(benchmark::State& st) {
  static const auto sim = dgpos::sim::SimulateFlight(dgpos::sim::DefaultScenario());
  for (auto _ : st) {
    dgpos::ins::Mechanizer m(dgpos::ins::NavStateFromRecord(sim.truth.records[0]));
    for (const auto& x : sim.imu.samples) m.Step(x);
    benchmark::DoNotOptimize(m.state().lat);
  }
}
BENCHMARK(BM_MechanizeFlight)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
