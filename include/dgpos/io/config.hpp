#pragma once
/// @file
/// YAML configuration: loading with `--set key.path=value` overrides, relative paths resolved
/// against the config file's folder, and typed look-ups whose errors name FILE:LINE and the
/// dotted key. Units are named in keys (`gyro_arw_deg_sqrt_h`) and converted once by the
/// reader of each Options struct.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "dgpos/core/error.hpp"

namespace dgpos::io {

class Config {
 public:
  /// An empty config (all defaults); relative paths resolve against `base_dir`.
  explicit Config(std::string base_dir = ".");
  /// Parse a YAML file. Errors: unreadable file (line 0), YAML syntax (with its line).
  static Result<Config> Load(const std::string& path);
  /// Parse YAML text (for tests and built-in scenarios); `name` is used in messages.
  static Result<Config> FromString(const std::string& yaml, const std::string& name, const std::string& base_dir = ".");

  /// Apply "a.b.c=value"; value parsed as YAML (so "[1,2]" is a list, "3" a number).
  Result<bool> Set(const std::string& assignment);
  /// Apply several, stopping at the first error.
  Result<bool> SetAll(const std::vector<std::string>& assignments);

  bool Has(const std::string& key) const;
  /// Typed getters: `key` dotted ("imu.rate_hz"); the default when absent; DataError naming
  /// FILE:LINE:key when present with the wrong type.
  double GetDouble(const std::string& key, double def) const;
  int GetInt(const std::string& key, int def) const;
  bool GetBool(const std::string& key, bool def) const;
  std::string GetString(const std::string& key, const std::string& def) const;
  std::vector<double> GetDoubles(const std::string& key, const std::vector<double>& def) const;
  /// Required variants: DataError when absent.
  double RequireDouble(const std::string& key) const;
  std::string RequireString(const std::string& key) const;
  /// A path value resolved against the config's folder (absolute paths unchanged); "" if absent.
  std::string GetPath(const std::string& key) const;
  /// A file name or a list of file names, each resolved like GetPath; empty when the key is
  /// absent. Anything else is an error naming FILE:LINE:key.
  std::vector<std::string> GetPaths(const std::string& key) const;
  /// Resolve any path against the config's folder.
  std::string Resolve(const std::string& p) const;

  /// The node at `key` (an invalid/undefined node when absent).
  YAML::Node Node(const std::string& key) const;
  /// Line (1-based) of `key` in the file, 0 when unknown (set via --set or absent).
  int LineOf(const std::string& key) const;
  const YAML::Node& root() const { return root_; }
  YAML::Node& root() { return root_; }
  const std::string& path() const { return path_; }
  const std::string& base_dir() const { return base_dir_; }
  /// Throw the DataError for `key` with message `what` (names file and line).
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;
  /// The resolved config as YAML text (for summaries and "fully resolved scenario" files).
  std::string Dump() const;

 private:
  YAML::Node root_;
  std::string path_ = "<config>";
  std::string base_dir_ = ".";
};

}  // namespace dgpos::io
