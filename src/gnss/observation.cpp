#include "dgpos/gnss/observation.hpp"

#include <cstdio>

namespace dgpos::gnss {

bool IsSystemLetter(char c) {
  return c == 'G' || c == 'R' || c == 'E' || c == 'C' || c == 'J' || c == 'S' || c == 'I';
}

std::string SatId::ToString() const {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%c%02d", static_cast<char>(sys), prn);
  return buf;
}

}  // namespace dgpos::gnss
