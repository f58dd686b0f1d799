#pragma once
/// @file
/// Line-oriented text parsing that knows where it is: every failure becomes an Error with the
/// file, the 1-based line and the field. Fast (std::from_chars, no per-line allocation).
#include <string>
#include <string_view>
#include <vector>

#include "dgpos/core/error.hpp"

namespace dgpos::io {

/// Whole file into memory. Error (line 0) when it cannot be opened or read.
Result<std::string> ReadWholeFile(const std::string& path);

/// Iterates the lines of a buffer, tracking the line number; strips a trailing '\r'.
class LineCursor {
 public:
  LineCursor(std::string_view text) : text_(text) {}  // NOLINT
  /// Next line into `line`; false at the end.
  bool Next(std::string_view* line);
  /// 1-based number of the line last returned.
  int line_number() const { return line_no_; }
  /// True when the last line returned was not terminated by '\n' (a truncated file ends so).
  bool last_unterminated() const { return unterminated_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int line_no_ = 0;
  bool unterminated_ = false;
};

/// Split on any run of the characters in `delims` (default: space, tab, comma); no empty
/// fields. Writes into `out` (cleared) to avoid allocation.
void SplitFields(std::string_view line, std::vector<std::string_view>* out, std::string_view delims = " \t,");
/// Split on every single `delim` (keeps empty fields; CSV without quoting).
void SplitExact(std::string_view line, char delim, std::vector<std::string_view>* out);

/// Parse a finite double; false on anything else (NaN and Inf are refused).
bool ParseDouble(std::string_view s, double* v);
/// Parse an int; false on anything else.
bool ParseInt(std::string_view s, long long* v);

/// Trim spaces and tabs at both ends.
std::string_view Trim(std::string_view s);
/// True if the line is empty or only white space.
bool IsBlank(std::string_view s);

}  // namespace dgpos::io
