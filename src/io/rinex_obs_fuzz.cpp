// libFuzzer target: RINEX observation parser (from memory). Any input must give a value or an
// Error, never a crash, hang or sanitizer report.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "dgpos/io/rinex.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto r = dgpos::io::ParseRinexObs(text, "fuzz.obs");
  if (r.ok()) (void)dgpos::io::FormatRinex3Obs(r.value());
  return 0;
}
