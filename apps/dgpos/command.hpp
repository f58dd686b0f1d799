#pragma once
/// @file
/// The thin CLI's command registry. Each `cmd_<name>.cpp` in apps/dgpos registers one
/// subcommand with DGPOS_COMMAND: a setup function that declares its options on the CLI11
/// subcommand and returns the function that runs it. The runner returns the exit code;
/// throwing dgpos::DataError means bad input (the CLI prints FILE:LINE: ... and exits 2).
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace dgpos::cli {

/// Options every subcommand has.
struct GlobalOptions {
  bool quiet = false;    ///< no progress bar, warnings only
  bool verbose = false;  ///< debug logging
};
const GlobalOptions& Globals();

using Runner = std::function<int()>;
using Setup = std::function<Runner(CLI::App& sub)>;

struct CommandInfo {
  std::string name, description;
  Setup setup;
};

std::vector<CommandInfo>& Registry();

struct Registrar {
  Registrar(const char* name, const char* description, Setup setup) {
    Registry().push_back({name, description, std::move(setup)});
  }
};

/// Validate-style failure from a command: print "dgpos NAME: why" and return 2.
int UsageError(const std::string& command, const std::string& why);

}  // namespace dgpos::cli

#define DGPOS_CONCAT_INNER(a, b) a##b
#define DGPOS_CONCAT(a, b) DGPOS_CONCAT_INNER(a, b)
/// DGPOS_COMMAND("name", "one-line description", [](CLI::App& sub) -> Runner { ... });
#define DGPOS_COMMAND(NAME, DESC, SETUP) \
  static ::dgpos::cli::Registrar DGPOS_CONCAT(dgpos_cmd_registrar_, __LINE__)(NAME, DESC, SETUP)
