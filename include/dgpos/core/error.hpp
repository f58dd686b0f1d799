#pragma once
/// @file
/// The three error channels of dgpos (see docs/architecture.md):
///  - programmer error: DGPOS_CHECK aborts with file, line and the failed condition;
///  - configuration: `Options::Validate(std::string* why)` returns false and names the constraint;
///  - data: readers return `Result<T>` whose error carries file, line, field and what was wrong;
///    code deep inside a reader may throw `DataError`, which readers turn into a Result.
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

#define DGPOS_CHECK(cond)                                                                     \
  do {                                                                                        \
    if (!(cond)) {                                                                            \
      std::fprintf(stderr, "%s:%d: DGPOS_CHECK failed: %s\n", __FILE__, __LINE__, #cond);     \
      std::abort();                                                                           \
    }                                                                                         \
  } while (0)

namespace dgpos {

/// Where and what went wrong in a data file. `line` is 1-based (0: whole file / no line),
/// `field` names the column or key (may be empty).
struct Error {
  std::string file;
  int line = 0;
  std::string field;
  std::string what;

  /// "FILE:LINE: field 'F': what" (parts left out when unknown).
  std::string Message() const {
    std::string s = file.empty() ? std::string("<input>") : file;
    if (line > 0) s += ":" + std::to_string(line);
    s += ": ";
    if (!field.empty()) s += "field '" + field + "': ";
    s += what;
    return s;
  }
};

/// Exception form of Error, for deep parsing code and for the CLI boundary (exit code 2).
class DataError : public std::runtime_error {
 public:
  explicit DataError(Error e) : std::runtime_error(e.Message()), error_(std::move(e)) {}
  DataError(std::string file, int line, std::string field, std::string what)
      : DataError(Error{std::move(file), line, std::move(field), std::move(what)}) {}
  const Error& error() const { return error_; }

 private:
  Error error_;
};

/// Value or Error. `ok()` tells which; `value()` on an error throws DataError (so a caller
/// that does not check still fails loudly, naming file and line).
template <class T>
class Result {
 public:
  Result(T v) : v_(std::move(v)) {}          // NOLINT(google-explicit-constructor)
  Result(Error e) : v_(std::move(e)) {}      // NOLINT(google-explicit-constructor)
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  const T& value() const& {
    if (!ok()) throw DataError(error());
    return std::get<0>(v_);
  }
  T& value() & {
    if (!ok()) throw DataError(error());
    return std::get<0>(v_);
  }
  T&& value() && {
    if (!ok()) throw DataError(error());
    return std::get<0>(std::move(v_));
  }
  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

}  // namespace dgpos
