#pragma once
// The short results table `dgpos run` and `dgpos demo` print.
#include <cstdio>
#include <string>

#include "dgpos/core/units.hpp"
#include "dgpos/pipeline/run_mission.hpp"

namespace dgpos::cli {

inline void PrintResultsTable(const pipeline::MissionResult& r, const std::string& out) {
  std::printf("\n%-18s %9s\n", "stage", "time [s]");
  double total = 0;
  for (const auto& s : r.stages) {
    std::printf("%-18s %9.3f\n", s.name.c_str(), s.seconds);
    total += s.seconds;
  }
  std::printf("%-18s %9.3f\n", "total", total);
  if (!r.eo_vs_reference.empty()) {
    std::printf("\nEO minus reference at the exposure stations (n = %d)\n", r.eo_vs_reference.begin()->second.n);
    std::printf("%-10s %10s %10s %10s %10s\n", "", "mean", "std", "rms", "max dev");
    for (const char* k : {"east_m", "north_m", "height_m"}) {
      auto it = r.eo_vs_reference.find(k);
      if (it == r.eo_vs_reference.end()) continue;
      const auto& s = it->second;
      std::printf("%-10s %10.3f %10.3f %10.3f %10.3f  m\n", k, s.mean, s.std, s.rms, s.max_dev);
    }
    for (const char* k : {"roll_rad", "pitch_rad", "azimuth_rad"}) {
      auto it = r.eo_vs_reference.find(k);
      if (it == r.eo_vs_reference.end()) continue;
      const auto& s = it->second;
      std::printf("%-10.*s %10.1f %10.1f %10.1f %10.1f  arcsec\n", static_cast<int>(std::string(k).size() - 4), k,
                  s.mean / kArcsec, s.std / kArcsec, s.rms / kArcsec, s.max_dev / kArcsec);
    }
  }
  if (!r.checkpoints.empty()) {
    std::printf("\nCheck points without ground control (n = %d)\n", r.checkpoints.begin()->second.n);
    std::printf("%-10s %10s %10s %10s %10s\n", "", "mean", "std", "rms", "max dev");
    for (const auto& [k, s] : r.checkpoints)
      std::printf("%-10s %10.3f %10.3f %10.3f %10.3f  m\n", k.c_str(), s.mean, s.std, s.rms, s.max_dev);
  }
  std::printf("\nresults in %s/ (report: %s/report.html)\n", out.c_str(), out.c_str());
}

}  // namespace dgpos::cli
