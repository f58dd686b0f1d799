#pragma once
// Shared by the io fuzz targets: parsers read files, so each input goes to a temp file.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace dgpos::io::fuzz {
inline std::string TempFileWith(const uint8_t* data, size_t size, const char* tag) {
  const std::string p = "/tmp/dgpos_fuzz_" + std::string(tag) + "_" + std::to_string(::getpid());
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (f) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return p;
}
}  // namespace dgpos::io::fuzz
