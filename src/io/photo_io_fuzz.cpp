// libFuzzer target for the photo file readers (docs/photo.md §6): the first byte selects the
// reader, the rest is the file content. Every input must give a value or an Error, never a
// crash, hang or uncaught exception.
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

#include "dgpos/io/photo_io.hpp"

namespace {
const std::string& TempPath() {
  static const std::string p = [] {
    char tmpl[] = "/tmp/dgpos_photo_fuzz_XXXXXX";
    const int fd = mkstemp(tmpl);
    if (fd >= 0) close(fd);
    return std::string(tmpl);
  }();
  return p;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string& path = TempPath();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data + 1, 1, size - 1, f);
  std::fclose(f);
  using namespace dgpos;
  switch (data[0] % 7) {
    case 0: (void)io::ReadEvents(path); break;
    case 1: (void)io::ReadEoCsv(path); break;
    case 2: (void)io::ReadImagePoints(path); break;
    case 3: (void)io::ReadControlPoints(path); break;
    case 4: (void)io::ReadXyzDem(path); break;
    case 5: (void)io::ReadCamera(path); break;
    case 6: {
      photo::Camera c;
      (void)io::ApplyCalibJson(path, &c);
      break;
    }
  }
  return 0;
}
