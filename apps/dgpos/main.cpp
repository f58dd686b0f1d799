// dgpos — direct georeferencing of airborne imagery by INS/DGPS. Thin CLI: parse -> Validate
// -> run -> write. Subcommands live in cmd_*.cpp and register themselves (command.hpp).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <exception>

#include "command.hpp"
#include "dgpos/core/error.hpp"
#include "dgpos/version.hpp"

namespace dgpos::cli {
namespace {
GlobalOptions g_opts;
}
const GlobalOptions& Globals() { return g_opts; }
std::vector<CommandInfo>& Registry() {
  static std::vector<CommandInfo> r;
  return r;
}
int UsageError(const std::string& command, const std::string& why) {
  std::fprintf(stderr, "dgpos %s: %s\n", command.c_str(), why.c_str());
  return 2;
}
}  // namespace dgpos::cli

int main(int argc, char** argv) {
  using namespace dgpos::cli;
  auto logger = spdlog::stderr_color_mt("dgpos");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%l] %v");

  CLI::App app{"dgpos " DGPOS_VERSION_STRING
               " — post-processing for direct georeferencing of airborne imagery by INS/DGPS\n"
               "(J. Skaloud, 1999). Run 'dgpos <command> --help' for each command."};
  app.require_subcommand(1);
  app.set_version_flag("--version", DGPOS_VERSION_STRING);
  GlobalOptions& g = const_cast<GlobalOptions&>(Globals());
  auto& reg = Registry();
  std::sort(reg.begin(), reg.end(), [](const CommandInfo& a, const CommandInfo& b) { return a.name < b.name; });
  Runner selected;
  for (auto& c : reg) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    sub->add_flag("-q,--quiet", g.quiet, "No progress bar; only warnings and errors");
    sub->add_flag("-v,--verbose", g.verbose, "Debug logging");
    Runner run = c.setup(*sub);
    sub->callback([run, &selected]() { selected = run; });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  spdlog::set_level(g.verbose ? spdlog::level::debug : (g.quiet ? spdlog::level::warn : spdlog::level::info));
  if (!selected) return 2;
  try {
    return selected();
  } catch (const dgpos::DataError& e) {
    std::fprintf(stderr, "dgpos: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dgpos: internal error: %s\n", e.what());
    return 3;
  }
}
