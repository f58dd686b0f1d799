// Pipeline benchmarks: DOP/ADOP of a mission's satellite geometry (docs/adop.md §7).
#include <benchmark/benchmark.h>

#include "dgpos/pipeline/gnss_geometry.hpp"

namespace {

// 3447 one-second RTK epochs (the demo's length) with m satellites slowly moving over the sky;
// DOP per epoch and at most 600 fixing windows, GPS only + navigation and tactical INS (report).
void BM_MissionGnssGeometry(benchmark::State& st) {
  const int m = static_cast<int>(st.range(0)), n = 3447;
  std::vector<dgpos::gnss::RtkEpochResult> r(n);
  for (int i = 0; i < n; ++i) {
    r[i].t = dgpos::GpsTime::FromWeekSow(2000, 1000.0 + i);
    r[i].quality = 2;
    r[i].num_sats = m;
    for (int s = 0; s < m; ++s)
      r[i].sat_geometry.push_back({dgpos::gnss::SatId{dgpos::gnss::System::kGps, s + 1}, 0.7 * s + 1e-4 * i, 0.2 + 0.12 * s});
  }
  dgpos::pipeline::GnssGeometryOptions o;
  o.imus = {dgpos::gnss::ImuGrade::kNavigation, dgpos::gnss::ImuGrade::kTactical};
  for (auto _ : st) benchmark::DoNotOptimize(dgpos::pipeline::ComputeGnssGeometry(r, o));
}
BENCHMARK(BM_MissionGnssGeometry)->Arg(9)->Arg(5)->Arg(4)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
