// Header-level RINEX inspection. The full RINEX reader (epochs, satellites, signals) comes
// with the GNSS module and replaces this file's body.
#include <sstream>

#include "dgpos/io/inspect.hpp"
#include "dgpos/io/text.hpp"

namespace dgpos::io {

Result<std::string> InspectRinex(const std::string& path) {
  auto text = ReadWholeFile(path);
  if (!text) return text.error();
  LineCursor cur(text.value());
  std::string_view line;
  std::ostringstream o;
  while (cur.Next(&line)) {
    if (line.size() < 61) continue;
    const std::string_view label = Trim(line.substr(60));
    if (label == "RINEX VERSION / TYPE")
      o << "type: RINEX " << Trim(line.substr(0, 9)) << " " << Trim(line.substr(20, 20)) << "\n";
    if (label == "END OF HEADER") {
      o << "header lines: " << cur.line_number() << " (epoch records not decoded yet)\n";
      return o.str();
    }
  }
  return Error{path, cur.line_number(), "header", "file ends before END OF HEADER (truncated RINEX?)"};
}

}  // namespace dgpos::io
