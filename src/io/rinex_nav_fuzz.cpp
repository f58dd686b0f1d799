// libFuzzer target: RINEX navigation parser (from memory).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "dgpos/io/rinex.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto r = dgpos::io::ParseRinexNav(text, "fuzz.nav");
  (void)r;
  return 0;
}
