// Number formatting for messages and reports.
#pragma once

#include <cstdio>
#include <string>

namespace cf {

// Shortest-ish human form: %.<digits>g ("1400", "0.0233", "-1e+09").
inline std::string num(double v, int digits = 6) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

}  // namespace cf
