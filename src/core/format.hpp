// Number formatting for messages and reports.
#pragma once

#include <array>
#include <charconv>
#include <cstdio>
#include <string>

namespace cf {

// Shortest-ish human form: %.<digits>g ("1400", "0.0233", "-1e+09").
inline std::string num(double v, int digits = 6) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// printf("%.17g") in the C locale, whatever the process locale is: the
// round-trip form of the table hash's canonical text and of the CSV export.
inline std::string g17(double v) {
  std::array<char, 64> buf{};
  auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::general, 17);
  return std::string(buf.data(), r.ptr);
}

}  // namespace cf
