#include "export/ecu_naming.hpp"

#include <array>
#include <charconv>

namespace cf::ecu {

std::string symbol(const TableSet& set, const Table& t) { return set.name + "_" + t.name; }

const TableAxis& x_axis(const Table& t) { return t.axes.size() == 2 ? t.axes[1] : t.axes.at(0); }
const TableAxis& y_axis(const Table& t) { return t.axes.at(0); }

std::string number(double v) {
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);  // shortest round trip
  return std::string(buf.data(), r.ptr);
}

std::string one_line(std::string_view text, std::string_view drop, char replacement) {
  std::string s;
  for (char c : text) {
    if (c == '\n' || c == '\t') {
      s += ' ';
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      continue;
    } else if (drop.find(c) != std::string_view::npos) {
      s += replacement;
    } else {
      s += c;
    }
  }
  return s;
}

std::string comment(std::string_view text) {
  std::string s;
  for (char c : one_line(text)) {
    if (!s.empty() && ((s.back() == '*' && c == '/') || (s.back() == '/' && c == '*'))) s += ' ';
    s += c;
  }
  return s;
}

std::string generator(const TableSet& set) {
  const Provenance& p = set.provenance;
  std::string g = one_line(p.tool.empty() ? "calforge" : p.tool);
  if (!p.tool_version.empty()) g += " " + one_line(p.tool_version);
  return g;
}

}  // namespace cf::ecu
