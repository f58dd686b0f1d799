#include "dgpos/io/config.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace dgpos::io {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> SplitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '.') { parts.push_back(cur); cur.clear(); } else cur += c;
  }
  parts.push_back(cur);
  return parts;
}

YAML::Node Walk(const YAML::Node& root, const std::string& key) {
  YAML::Node n;
  n.reset(root);
  for (const std::string& p : SplitKey(key)) {
    if (!n.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node child = n[p];
    if (!child) return YAML::Node(YAML::NodeType::Undefined);
    n.reset(child);
  }
  return n;
}

}  // namespace

Config::Config(std::string base_dir) : root_(YAML::NodeType::Map), base_dir_(std::move(base_dir)) {}

Result<Config> Config::FromString(const std::string& yaml, const std::string& name, const std::string& base_dir) {
  Config c(base_dir);
  c.path_ = name;
  try {
    c.root_ = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    return Error{name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "YAML: " + e.msg};
  }
  if (c.root_.IsNull()) c.root_ = YAML::Node(YAML::NodeType::Map);
  if (!c.root_.IsMap()) return Error{name, 1, "", "the top level must be a mapping of keys"};
  return c;
}

Result<Config> Config::Load(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path, 0, "", "cannot open config file"};
  std::stringstream ss;
  ss << in.rdbuf();
  const fs::path p(path);
  std::string dir = p.has_parent_path() ? p.parent_path().string() : std::string(".");
  return FromString(ss.str(), path, dir);
}

Result<bool> Config::Set(const std::string& a) {
  const size_t eq = a.find('=');
  if (eq == std::string::npos || eq == 0)
    return Error{"--set", 0, a, "expected key=value (dotted key, e.g. site.lat_deg=50.9)"};
  const std::string key = a.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(a.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    return Error{"--set", 0, key, "value is not valid YAML: " + e.msg};
  }
  const auto parts = SplitKey(key);
  YAML::Node n;
  n.reset(root_);
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    if (parts[i].empty()) return Error{"--set", 0, key, "empty key component"};
    YAML::Node child = n[parts[i]];
    if (!child || !child.IsMap()) {
      if (child && !child.IsNull() && !child.IsMap())
        return Error{"--set", 0, key, "'" + parts[i] + "' is not a section"};
      n[parts[i]] = YAML::Node(YAML::NodeType::Map);
      child = n[parts[i]];
    }
    n.reset(child);
  }
  n[parts.back()] = value;
  return true;
}

Result<bool> Config::SetAll(const std::vector<std::string>& as) {
  for (const auto& a : as) {
    auto r = Set(a);
    if (!r) return r;
  }
  return true;
}

YAML::Node Config::Node(const std::string& key) const { return Walk(root_, key); }
bool Config::Has(const std::string& key) const {
  YAML::Node n = Node(key);
  return n.IsDefined() && !n.IsNull();
}
int Config::LineOf(const std::string& key) const {
  YAML::Node n = Node(key);
  if (!n.IsDefined()) return 0;
  return n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
}
void Config::Fail(const std::string& key, const std::string& what) const {
  throw DataError(path_, LineOf(key), key, what);
}

#define DGPOS_CONFIG_GET(TYPE, NAME, DESC)                                            \
  TYPE Config::NAME(const std::string& key, TYPE def) const {                          \
    YAML::Node n = Node(key);                                                          \
    if (!n.IsDefined() || n.IsNull()) return def;                                      \
    try {                                                                              \
      return n.as<TYPE>();                                                             \
    } catch (const YAML::Exception&) {                                                 \
      Fail(key, std::string("expected ") + DESC + ", got '" + YAML::Dump(n) + "'");    \
    }                                                                                  \
  }
DGPOS_CONFIG_GET(double, GetDouble, "a number")
DGPOS_CONFIG_GET(int, GetInt, "an integer")
DGPOS_CONFIG_GET(bool, GetBool, "true or false")
#undef DGPOS_CONFIG_GET

std::string Config::GetString(const std::string& key, const std::string& def) const {
  YAML::Node n = Node(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  if (!n.IsScalar()) Fail(key, "expected a text value");
  return n.as<std::string>();
}

std::vector<double> Config::GetDoubles(const std::string& key, const std::vector<double>& def) const {
  YAML::Node n = Node(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  if (!n.IsSequence()) Fail(key, "expected a list of numbers like [1, 2, 3]");
  std::vector<double> v;
  for (const auto& e : n) {
    try {
      v.push_back(e.as<double>());
    } catch (const YAML::Exception&) {
      Fail(key, "expected a list of numbers, got element '" + YAML::Dump(e) + "'");
    }
  }
  return v;
}

double Config::RequireDouble(const std::string& key) const {
  if (!Has(key)) Fail(key, "required key is missing");
  return GetDouble(key, 0.0);
}
std::string Config::RequireString(const std::string& key) const {
  if (!Has(key)) Fail(key, "required key is missing");
  return GetString(key, "");
}

std::string Config::Resolve(const std::string& p) const {
  if (p.empty()) return p;
  fs::path q(p);
  if (q.is_absolute()) return p;
  return (fs::path(base_dir_) / q).lexically_normal().string();
}
std::string Config::GetPath(const std::string& key) const { return Resolve(GetString(key, "")); }

std::vector<std::string> Config::GetPaths(const std::string& key) const {
  std::vector<std::string> out;
  if (!Has(key)) return out;
  const YAML::Node n = Node(key);
  if (n.IsScalar()) {
    out.push_back(GetPath(key));
  } else if (n.IsSequence()) {
    for (const auto& e : n) {
      if (!e.IsScalar()) Fail(key, "expected a file name or a list of file names");
      out.push_back(Resolve(e.as<std::string>()));
    }
  } else {
    Fail(key, "expected a file name or a list of file names");
  }
  return out;
}

std::string Config::Dump() const {
  YAML::Emitter e;
  e << root_;
  return e.c_str();
}

}  // namespace dgpos::io
