#pragma once
// Test helpers: MaxAbsDiff, and reading golden files of blocks "@name" + one value per line
// (scripts/oracles/signal_*.py, wavelet_*.py). Header-only, used by *_test.cpp only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace dgpos::testing {

inline std::map<std::string, std::vector<double>> ReadGolden(const std::string& path) {
  std::map<std::string, std::vector<double>> blocks;
  std::ifstream in(path);
  std::string line, cur;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '@') {
      cur = line.substr(1);
      blocks[cur];
    } else {
      blocks[cur].push_back(std::stod(line));
    }
  }
  return blocks;
}

/// Largest |a_i - b_i|; records a failure when the lengths differ.
inline double MaxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double m = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

inline std::string GoldenPath(const std::string& rel) { return std::string(DGPOS_SOURCE_DIR) + "/data/golden/" + rel; }

}  // namespace dgpos::testing
