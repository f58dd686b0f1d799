// libFuzzer target: YAML config loading, typed look-ups and --set overrides.
#include <cstdio>

#include "dgpos/io/config.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto c = dgpos::io::Config::FromString(text, "fuzz.yaml");
  if (c.ok()) {
    dgpos::io::Config cfg = c.value();
    try {
      (void)cfg.GetDouble("a.b", 0.0);
      (void)cfg.GetDoubles("list", {});
      (void)cfg.GetString("name", "");
    } catch (const dgpos::DataError&) {
    }
    (void)cfg.Set(text.substr(0, 64));
  }
  return 0;
}
