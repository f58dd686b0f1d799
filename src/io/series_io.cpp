#include "dgpos/io/series_io.hpp"

#include <charconv>
#include <cstdio>

#include "dgpos/io/atomic_file.hpp"
#include "dgpos/io/text.hpp"

namespace dgpos::io {
namespace {
// Shortest round-trip representation.
void AppendDouble(std::string* s, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s->append(buf, r.ptr);
}
}  // namespace

Result<std::vector<double>> ReadSeries(const std::string& path) {
  auto text = ReadWholeFile(path);
  if (!text) return text.error();
  std::vector<double> v;
  LineCursor cur(text.value());
  std::string_view line;
  while (cur.Next(&line)) {
    const std::string_view t = Trim(line);
    if (t.empty() || t[0] == '#') continue;
    double x;
    if (!ParseDouble(t, &x))
      return Error{path, cur.line_number(), "value", "not a finite number: '" + std::string(t.substr(0, 40)) + "'"};
    v.push_back(x);
  }
  if (v.empty()) return Error{path, 0, "value", "no values in the file"};
  return v;
}

Result<bool> WriteSeries(const std::string& path, const std::vector<double>& values) {
  std::string s;
  s.reserve(values.size() * 24);
  for (double x : values) {
    AppendDouble(&s, x);
    s.push_back('\n');
  }
  return WriteFileAtomic(path, s);
}

Result<bool> WriteColumnsCsv(const std::string& path, const std::vector<std::string>& header,
                             const std::vector<std::vector<double>>& columns) {
  DGPOS_CHECK(header.size() == columns.size());
  const size_t n = columns.empty() ? 0 : columns[0].size();
  for (const auto& c : columns) DGPOS_CHECK(c.size() == n);
  std::string s;
  for (size_t j = 0; j < header.size(); ++j) s += (j ? "," : "") + header[j];
  s += '\n';
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < columns.size(); ++j) {
      if (j) s.push_back(',');
      AppendDouble(&s, columns[j][i]);
    }
    s.push_back('\n');
  }
  return WriteFileAtomic(path, s);
}

Result<bool> WriteNoiseParamsCsv(const std::string& path, const std::vector<NoiseParamRow>& rows) {
  std::vector<std::vector<double>> c(4);
  for (const auto& r : rows) {
    c[0].push_back(r.t_s);
    c[1].push_back(r.gamma);
    c[2].push_back(r.sigma2);
    c[3].push_back(r.sigma_w2);
  }
  return WriteColumnsCsv(path, {"t_s", "gamma", "sigma2", "sigma_w2"}, c);
}

}  // namespace dgpos::io
