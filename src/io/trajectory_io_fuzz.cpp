// libFuzzer target: trajectory CSV and GNSS solution readers.
#include <cstdio>

#include "dgpos/io/gnss_solution_io.hpp"
#include "dgpos/io/trajectory_io.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string p = dgpos::io::fuzz::TempFileWith(data, size, "traj");
  (void)dgpos::io::ReadTrajectoryCsv(p);
  (void)dgpos::io::ReadRtklibPos(p);
  (void)dgpos::io::ReadGnssKfgins(p);
  std::remove(p.c_str());
  return 0;
}
