// Foundation I/O speed (issue 2): IMU text parsing >= 50 MB/s; trajectory CSV writing
// >= 1 M records/s. Each is paired with a baseline measured in the same run:
//  - BM_BaselineLineScan: read the same file and count its lines (memchr) — the I/O ceiling;
//  - BM_BaselineSnprintfCsv: the same trajectory fields formatted with snprintf.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

#include "dgpos/core/rotation.hpp"
#include "dgpos/core/units.hpp"
#include "dgpos/io/imu_io.hpp"
#include "dgpos/io/text.hpp"
#include "dgpos/io/trajectory_io.hpp"

namespace {
using namespace dgpos;

const std::string& ImuFile() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() / "dgpos_bench_imu.txt").string();
    ImuSeries s;
    std::mt19937_64 rng(1);
    std::normal_distribution<double> g(0, 1e-3);
    GpsTime t = GpsTime::FromWeekSow(1590, 300000.0);
    for (int i = 0; i < 200000; ++i) {  // ~ 100k s of 64 Hz data would be larger; 200k lines ≈ 24 MB
      t = t + 15'625'000;
      s.samples.push_back({t, Eigen::Vector3d(g(rng), g(rng), g(rng)), Eigen::Vector3d(g(rng), g(rng), 0.15 + g(rng))});
    }
    (void)io::WriteImuKfgins(p, s);
    return p;
  }();
  return path;
}

void BM_ParseImuKfgins(benchmark::State& st) {
  const std::string& p = ImuFile();
  const auto bytes = std::filesystem::file_size(p);
  for (auto _ : st) {
    auto r = io::ReadImuKfgins(p, {1590});
    benchmark::DoNotOptimize(r.value().samples.data());
  }
  st.SetBytesProcessed(static_cast<int64_t>(st.iterations()) * static_cast<int64_t>(bytes));
}
BENCHMARK(BM_ParseImuKfgins)->Unit(benchmark::kMillisecond);

void BM_BaselineLineScan(benchmark::State& st) {
  const std::string& p = ImuFile();
  const auto bytes = std::filesystem::file_size(p);
  for (auto _ : st) {
    auto text = io::ReadWholeFile(p);
    const std::string& s = text.value();
    size_t n = 0;
    for (const char* c = s.data(); (c = static_cast<const char*>(std::memchr(c, '\n', s.data() + s.size() - c)));) {
      ++n;
      ++c;
    }
    benchmark::DoNotOptimize(n);
  }
  st.SetBytesProcessed(static_cast<int64_t>(st.iterations()) * static_cast<int64_t>(bytes));
}
BENCHMARK(BM_BaselineLineScan)->Unit(benchmark::kMillisecond);

Trajectory BenchTrajectory(int n) {
  Trajectory t;
  t.records.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    TrajectoryRecord& r = t.records[static_cast<size_t>(i)];
    r.t = GpsTime::FromWeekSow(1590, 300000.0 + i / 64.0);
    r.lat_rad = (50.9 + 1e-6 * i) * kDeg;
    r.lon_rad = 6.46 * kDeg;
    r.h_m = 900.0 + 1e-3 * i;
    r.v_eb_l = Eigen::Vector3d(60, 1, 0.1);
    r.C_l_b = C_l_b_FromRollPitchHeading({0.01, 0.02, 1.0 + 1e-6 * i});
  }
  return t;
}

void BM_WriteTrajectoryCsv(benchmark::State& st) {
  const Trajectory t = BenchTrajectory(200000);
  const std::string p = (std::filesystem::temp_directory_path() / "dgpos_bench_traj.csv").string();
  for (auto _ : st) benchmark::DoNotOptimize(io::WriteTrajectoryCsv(p, t).ok());
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations()) * 200000);
  std::remove(p.c_str());
}
BENCHMARK(BM_WriteTrajectoryCsv)->Unit(benchmark::kMillisecond);

void BM_BaselineSnprintfCsv(benchmark::State& st) {
  const Trajectory t = BenchTrajectory(200000);
  const std::string p = (std::filesystem::temp_directory_path() / "dgpos_bench_traj_base.csv").string();
  for (auto _ : st) {
    std::FILE* f = std::fopen(p.c_str(), "wb");
    char buf[512];
    for (const auto& r : t.records) {
      const RollPitchHeading a = RollPitchHeadingFromC_l_b(r.C_l_b);
      const int n = std::snprintf(buf, sizeof buf, "%d,%.9f,%.11f,%.11f,%.4f,%.5f,%.5f,%.5f,%.8f,%.8f,%.8f\n", r.t.Week(),
                                  r.t.Sow(), r.lat_rad / kDeg, r.lon_rad / kDeg, r.h_m, r.v_eb_l.x(), r.v_eb_l.y(),
                                  r.v_eb_l.z(), a.roll / kDeg, a.pitch / kDeg, a.heading / kDeg);
      std::fwrite(buf, 1, static_cast<size_t>(n), f);
    }
    std::fclose(f);
  }
  st.SetItemsProcessed(static_cast<int64_t>(st.iterations()) * 200000);
  std::remove(p.c_str());
}
BENCHMARK(BM_BaselineSnprintfCsv)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
