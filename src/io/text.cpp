#include "dgpos/io/text.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace dgpos::io {

Result<std::string> ReadWholeFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Error{path, 0, "", std::string("cannot open: ") + std::strerror(errno)};
  std::string s;
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  const bool bad = std::ferror(f);
  std::fclose(f);
  if (bad) return Error{path, 0, "", "read error"};
  return s;
}

bool LineCursor::Next(std::string_view* line) {
  if (pos_ >= text_.size()) return false;
  size_t e = text_.find('\n', pos_);
  unterminated_ = e == std::string_view::npos;
  if (unterminated_) e = text_.size();
  std::string_view l = text_.substr(pos_, e - pos_);
  if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
  *line = l;
  pos_ = e + 1;
  ++line_no_;
  return true;
}

void SplitFields(std::string_view line, std::vector<std::string_view>* out, std::string_view delims) {
  out->clear();
  size_t i = 0;
  const size_t n = line.size();
  while (i < n) {
    while (i < n && delims.find(line[i]) != std::string_view::npos) ++i;
    if (i >= n) break;
    size_t j = i;
    while (j < n && delims.find(line[j]) == std::string_view::npos) ++j;
    out->push_back(line.substr(i, j - i));
    i = j;
  }
}

void SplitExact(std::string_view line, char delim, std::vector<std::string_view>* out) {
  out->clear();
  size_t i = 0;
  while (true) {
    size_t j = line.find(delim, i);
    if (j == std::string_view::npos) {
      out->push_back(Trim(line.substr(i)));
      return;
    }
    out->push_back(Trim(line.substr(i, j - i)));
    i = j + 1;
  }
}

bool ParseDouble(std::string_view s, double* v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = b + s.size();
  auto r = std::from_chars(b, e, *v);
  if (r.ec != std::errc() || r.ptr != e) {
    // Fortran-style exponent "1.0D+03" (RINEX navigation files).
    std::string tmp(s);
    for (char& c : tmp)
      if (c == 'D' || c == 'd') c = 'E';
    auto r2 = std::from_chars(tmp.data(), tmp.data() + tmp.size(), *v);
    if (r2.ec != std::errc() || r2.ptr != tmp.data() + tmp.size()) return false;
  }
  return std::isfinite(*v);
}

bool ParseInt(std::string_view s, long long* v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool IsBlank(std::string_view s) { return Trim(s).empty(); }

}  // namespace dgpos::io
