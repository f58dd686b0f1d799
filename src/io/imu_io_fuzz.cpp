// libFuzzer target: every IMU reader must return a value or an Error, never crash.
#include <cstdio>

#include "dgpos/io/imu_io.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string p = dgpos::io::fuzz::TempFileWith(data, size, "imu");
  (void)dgpos::io::ReadImuKfgins(p, {});
  (void)dgpos::io::ReadImuBinary(p);
  dgpos::io::ImuCsvFormat f;
  (void)dgpos::io::ReadImuCsv(p, f, {});
  // Columns by header name (the header line is untrusted input too).
  f.delimiter = ';';
  f.time_name = "t";
  f.gyro_names = {"wx", "wy", "\"wz\""};
  (void)dgpos::io::ReadImuCsv(p, f, {});
  std::remove(p.c_str());
  return 0;
}
