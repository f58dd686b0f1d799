#include <cstdio>

#include "command.hpp"
#include "dgpos/io/inspect.hpp"

namespace {
struct Opts {
  std::string file, format;
};
}  // namespace

DGPOS_COMMAND("inspect", "Print what a data file is: type, time span, rate, gaps, epochs", [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("file", o->file, "File to inspect")->required();
  sub.add_option("--format", o->format,
                 "kfgins-imu|kfgins-gnss|binary-imu|rtklib|trajectory|rinex (default: detect)");
  return dgpos::cli::Runner([o]() {
    const std::string fmt = o->format == "kfgins" ? "kfgins-imu" : o->format;
    auto r = dgpos::io::Inspect(o->file, fmt);
    if (!r) throw dgpos::DataError(r.error());
    std::fputs(r.value().c_str(), stdout);
    return 0;
  });
});
