#include "export/a2l_update.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <vector>

#include "core/error.hpp"

namespace cf {

namespace {

// One A2L token: a word or a quoted string (quotes kept), with its place.
struct Token {
  std::string text;
  std::size_t begin = 0, end = 0;  // byte offsets in the file
  long line = 0;
};

// ASAP2 lexing: whitespace, /* */ and // comments, "strings" (with \" or ""
// inside), and words.
std::vector<Token> tokens(std::string_view a, const std::string& source) {
  std::vector<Token> t;
  long line = 1;
  for (std::size_t i = 0; i < a.size();) {
    const char c = a[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
    } else if (a.compare(i, 2, "/*") == 0) {
      const std::size_t e = a.find("*/", i + 2);
      if (e == std::string_view::npos) throw UserError(location(source, line), "comment /* is never closed");
      line += static_cast<long>(std::count(a.begin() + static_cast<std::ptrdiff_t>(i),
                                           a.begin() + static_cast<std::ptrdiff_t>(e), '\n'));
      i = e + 2;
    } else if (a.compare(i, 2, "//") == 0) {
      while (i < a.size() && a[i] != '\n') ++i;
    } else if (c == '"') {
      std::size_t e = i + 1;
      const long start = line;
      for (;; ++e) {
        if (e >= a.size()) throw UserError(location(source, start), "string \" is never closed");
        if (a[e] == '\n') ++line;
        if (a[e] == '\\' && e + 1 < a.size()) {
          ++e;
        } else if (a[e] == '"') {
          if (e + 1 < a.size() && a[e + 1] == '"') {
            ++e;
          } else {
            break;
          }
        }
      }
      t.push_back({std::string(a.substr(i, e + 1 - i)), i, e + 1, start});
      i = e + 1;
    } else {
      std::size_t e = i;
      while (e < a.size() && a[e] != ' ' && a[e] != '\t' && a[e] != '\r' && a[e] != '\n' &&
             a.compare(e, 2, "/*") != 0 && a.compare(e, 2, "//") != 0 && a[e] != '"')
        ++e;
      t.push_back({std::string(a.substr(i, e - i)), i, e, line});
      i = e;
    }
  }
  return t;
}

// Bytes of an ASAP2 data type; 0 for an unknown one.
std::size_t type_size(const std::string& t) {
  static const std::map<std::string, std::size_t> sizes = {
      {"UBYTE", 1},        {"SBYTE", 1},        {"UWORD", 2},        {"SWORD", 2},
      {"ULONG", 4},        {"SLONG", 4},        {"A_UINT64", 8},     {"A_INT64", 8},
      {"FLOAT16_IEEE", 2}, {"FLOAT32_IEEE", 4}, {"FLOAT64_IEEE", 8}};
  const auto it = sizes.find(t);
  return it == sizes.end() ? 0 : it->second;
}

std::optional<unsigned long long> integer(const std::string& s) {
  if (s.empty()) return std::nullopt;
  try {
    std::size_t used = 0;
    const unsigned long long v = std::stoull(s, &used, 0);
    if (used != s.size()) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// What a RECORD_LAYOUT stores: FNC_VALUES' type, AXIS_PTS_<dim> and
// NO_AXIS_PTS_<dim> types per dimension (0 = X ... 4 = 5).
struct Layout {
  std::size_t fnc = 0;
  std::size_t axis_pts[5] = {0, 0, 0, 0, 0};
  std::size_t no_axis_pts[5] = {0, 0, 0, 0, 0};
  std::string unsupported;  // a keyword the size check does not know
  long line = 0;
};

int dim_index(const std::string& suffix) {
  static const char* dims[5] = {"X", "Y", "Z", "4", "5"};
  for (int k = 0; k < 5; ++k) {
    if (suffix == dims[k]) return k;
  }
  return -1;
}

// An object whose address is set: a CHARACTERISTIC or an AXIS_PTS.
struct Object {
  std::string kind, name, type, layout;
  std::size_t address_token = 0;  // index into the tokens
  long line = 0;
  std::vector<unsigned long long> axis_points;  // MaxAxisPoints per AXIS_DESCR, or AXIS_PTS's own
  std::vector<unsigned long long> matrix_dim;
  std::optional<unsigned long long> number;
  std::string symbol;
  unsigned long long offset = 0;
};

std::string hex(unsigned long long v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%llX", v);
  return buf;
}

std::string unquote(const std::string& s) {
  return s.size() >= 2 && s.front() == '"' && s.back() == '"' ? s.substr(1, s.size() - 2) : s;
}

class Updater {
 public:
  Updater(std::string_view a2l, const std::string& source, const ElfSymbols& syms, const std::string& elf)
      : a_(a2l), source_(source), syms_(syms), elf_(elf), t_(tokens(a2l, source)) {}

  std::string run() {
    parse();
    std::vector<std::pair<std::size_t, std::pair<std::size_t, std::string>>> edits;  // begin -> (end, text)
    for (const Object& o : objects_) {
      const auto address = resolve(o);
      if (!address) continue;
      const Token& at = t_[o.address_token];
      std::size_t end = at.end;
      // Drop a placeholder comment right after the address on the same line.
      std::size_t k = end;
      while (k < a_.size() && (a_[k] == ' ' || a_[k] == '\t')) ++k;
      if (a_.compare(k, 14, "/* placeholder") == 0) {
        const std::size_t close = a_.find("*/", k);
        if (close != std::string_view::npos && a_.substr(k, close - k).find('\n') == std::string_view::npos) {
          end = close + 2;
        }
      }
      edits.push_back({at.begin, {end, hex(*address)}});
    }
    problems_.throw_if_any();
    std::string out;
    std::size_t from = 0;
    std::sort(edits.begin(), edits.end());
    for (const auto& [begin, e] : edits) {
      out.append(a_.substr(from, begin - from));
      out += e.second;
      from = e.first;
    }
    out.append(a_.substr(from));
    return out;
  }

 private:
  std::string where(long line) const { return location(source_, line); }
  const std::string& tok(std::size_t i) const {
    static const std::string none;
    return i < t_.size() ? t_[i].text : none;
  }
  bool begins(std::size_t i, const char* kind) const { return tok(i) == "/begin" && tok(i + 1) == kind; }
  // Index of the "/end" closing the block opened at i (nested blocks skipped).
  std::size_t block_end(std::size_t i) const {
    int depth = 0;
    for (std::size_t k = i; k < t_.size(); ++k) {
      if (t_[k].text == "/begin") ++depth;
      if (t_[k].text == "/end" && --depth == 0) return k;
    }
    throw UserError(where(t_[i].line), "/begin " + tok(i + 1) + " " + tok(i + 2) + " has no /end");
  }

  void parse() {
    for (std::size_t i = 0; i < t_.size(); ++i) {
      if (begins(i, "RECORD_LAYOUT")) {
        i = record_layout(i);
      } else if (begins(i, "CHARACTERISTIC")) {
        i = characteristic(i);
      } else if (begins(i, "AXIS_PTS")) {
        i = axis_pts(i);
      }
    }
  }

  std::size_t record_layout(std::size_t i) {
    const std::size_t end = block_end(i);
    Layout l;
    l.line = t_[i].line;
    const std::string name = tok(i + 2);
    for (std::size_t k = i + 3; k < end; ++k) {
      const std::string& w = tok(k);
      if (w == "FNC_VALUES") {
        l.fnc = type_size(tok(k + 2));
        if (l.fnc == 0) l.unsupported = "FNC_VALUES data type " + tok(k + 2);
        k += 4;
      } else if (w.rfind("AXIS_PTS_", 0) == 0 && dim_index(w.substr(9)) >= 0) {
        const std::size_t s = type_size(tok(k + 2));
        if (s == 0) l.unsupported = w + " data type " + tok(k + 2);
        l.axis_pts[dim_index(w.substr(9))] = s;
        k += 4;
      } else if (w.rfind("NO_AXIS_PTS_", 0) == 0 && dim_index(w.substr(12)) >= 0) {
        const std::size_t s = type_size(tok(k + 2));
        if (s == 0) l.unsupported = w + " data type " + tok(k + 2);
        l.no_axis_pts[dim_index(w.substr(12))] = s;
        k += 2;
      } else if (w.rfind("ALIGNMENT_", 0) == 0) {
        k += 1;  // packed records of calforge need none; a layout with gaps is caught by the size check
      } else if (w.empty() || w[0] == '"' || integer(w)) {
        continue;
      } else if (l.unsupported.empty()) {
        l.unsupported = w;
      }
    }
    layouts_[name] = l;
    return end;
  }

  // Optional parts shared by CHARACTERISTIC and AXIS_PTS.
  void optional_parts(std::size_t from, std::size_t end, Object& o) {
    for (std::size_t k = from; k < end; ++k) {
      if (begins(k, "AXIS_DESCR")) {
        const std::size_t e = block_end(k);
        const auto n = integer(tok(k + 5));
        if (!n) problems_.add(where(t_[k].line), o.kind + " " + o.name + ": AXIS_DESCR MaxAxisPoints = " + tok(k + 5) +
                                                     ": not an integer");
        o.axis_points.push_back(n.value_or(0));
        k = e + 1;
      } else if (tok(k) == "SYMBOL_LINK") {
        o.symbol = unquote(tok(k + 1));
        const auto off = integer(tok(k + 2));
        if (!off) problems_.add(where(t_[k].line), o.kind + " " + o.name + ": SYMBOL_LINK offset = " + tok(k + 2) +
                                                       ": not an integer");
        o.offset = off.value_or(0);
        k += 2;
      } else if (tok(k) == "MATRIX_DIM") {
        for (std::size_t m = k + 1; m < end && integer(tok(m)); ++m) o.matrix_dim.push_back(*integer(tok(m)));
      } else if (tok(k) == "NUMBER") {
        o.number = integer(tok(k + 1));
      }
    }
  }

  std::size_t characteristic(std::size_t i) {
    const std::size_t end = block_end(i);
    Object o;
    o.kind = "CHARACTERISTIC";
    o.name = tok(i + 2);
    o.line = t_[i].line;
    o.type = tok(i + 4);
    o.address_token = i + 5;
    o.layout = tok(i + 6);
    if (i + 11 > end) {
      problems_.add(where(o.line), "CHARACTERISTIC " + o.name + ": fewer than its 9 required parameters");
      return end;
    }
    optional_parts(i + 11, end, o);
    objects_.push_back(o);
    return end;
  }

  std::size_t axis_pts(std::size_t i) {
    const std::size_t end = block_end(i);
    Object o;
    o.kind = "AXIS_PTS";
    o.name = tok(i + 2);
    o.line = t_[i].line;
    o.type = "AXIS_PTS";
    o.address_token = i + 4;
    o.layout = tok(i + 6);
    if (i + 12 > end) {
      problems_.add(where(o.line), "AXIS_PTS " + o.name + ": fewer than its 9 required parameters");
      return end;
    }
    const auto n = integer(tok(i + 9));
    o.axis_points.push_back(n.value_or(0));
    optional_parts(i + 12, end, o);
    objects_.push_back(o);
    return end;
  }

  // The bytes the A2L describes for `o`, or nullopt (a problem added).
  std::optional<unsigned long long> size_of(const Object& o) {
    const std::string what = o.kind + " " + o.name;
    const auto it = layouts_.find(o.layout);
    if (it == layouts_.end()) {
      problems_.add(where(o.line), what + ": RECORD_LAYOUT " + o.layout + " is not in the file");
      return std::nullopt;
    }
    const Layout& l = it->second;
    if (!l.unsupported.empty()) {
      problems_.add(where(o.line), what + ": RECORD_LAYOUT " + o.layout + " holds " + l.unsupported +
                                       ", which the size check does not know");
      return std::nullopt;
    }
    unsigned long long bytes = 0, cells = 1;
    for (std::size_t d = 0; d < 5; ++d) {
      const bool stored = l.axis_pts[d] != 0 || l.no_axis_pts[d] != 0;
      if (stored && d >= o.axis_points.size()) {
        problems_.add(where(o.line), what + ": RECORD_LAYOUT " + o.layout + " stores axis " + std::to_string(d + 1) +
                                         ", the object describes " + std::to_string(o.axis_points.size()));
        return std::nullopt;
      }
      if (d < o.axis_points.size()) {
        bytes += l.axis_pts[d] * o.axis_points[d] + l.no_axis_pts[d];
        cells *= o.axis_points[d];
      }
    }
    if (o.kind == "AXIS_PTS") return bytes;
    if (o.type == "VAL_BLK" || o.type == "ASCII") {
      cells = 1;
      if (!o.matrix_dim.empty()) {
        for (auto m : o.matrix_dim) cells *= m;
      } else if (o.number) {
        cells = *o.number;
      }
    }
    return bytes + cells * l.fnc;
  }

  std::optional<unsigned long long> resolve(const Object& o) {
    const std::string what = o.kind + " " + o.name;
    if (!integer(tok(o.address_token))) {
      problems_.add(where(t_[o.address_token].line),
                    what + ": address = " + tok(o.address_token) + ": not an integer (a malformed " + o.kind + ")");
      return std::nullopt;
    }
    const std::string sym = o.symbol.empty() ? o.name : o.symbol;
    const auto size = size_of(o);
    const auto it = syms_.by_name.find(sym);
    if (it == syms_.by_name.end()) {
      problems_.add(where(o.line), what + ": symbol " + sym + " is not in the symbol table of " + elf_);
      return std::nullopt;
    }
    if (it->second.size() != 1) {
      problems_.add(where(o.line), what + ": symbol " + sym + " is defined " + std::to_string(it->second.size()) +
                                       " times in " + elf_ + " (at different addresses)");
      return std::nullopt;
    }
    const ElfSymbol& s = it->second.front();
    if (!size) return std::nullopt;
    const bool fits = o.offset == 0 ? s.size == *size : o.offset <= s.size && *size <= s.size - o.offset;
    if (!fits) {
      problems_.add(where(o.line),
                    what + ": symbol " + sym + " in " + elf_ + " is " + std::to_string(s.size) + " bytes, its " +
                        "RECORD_LAYOUT " + o.layout + " describes " + std::to_string(*size) +
                        (o.offset == 0 ? "" : " at offset " + std::to_string(o.offset)));
      return std::nullopt;
    }
    return s.address + o.offset;
  }

  std::string_view a_;
  std::string source_;
  const ElfSymbols& syms_;
  std::string elf_;
  std::vector<Token> t_;
  std::map<std::string, Layout> layouts_;
  std::vector<Object> objects_;
  Problems problems_;
};

}  // namespace

std::string a2l_with_addresses(std::string_view a2l, const std::string& a2l_source, const ElfSymbols& symbols,
                               const std::string& elf_source) {
  return Updater(a2l, a2l_source, symbols, elf_source).run();
}

}  // namespace cf
