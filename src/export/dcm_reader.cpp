#include "export/dcm_reader.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include "core/error.hpp"

namespace cf {

namespace {

// Largest count accepted for nx, ny or a block's n, m: ASAP2's axis-point
// counts are 16-bit, and this bounds what a corrupt header can ask for.
constexpr long kMaxCount = 65535;

struct Token {
  std::string text;  // without the quotes for a string
  bool quoted = false;
  long column = 0;  // 1-based
};

enum class Kind { festwert, block, curve, map, axis, text };

struct Keyword {
  const char* name;
  Kind kind;
};
constexpr Keyword kKeywords[] = {
    {"FESTWERT", Kind::festwert},        {"FESTWERTEBLOCK", Kind::block},
    {"KENNLINIE", Kind::curve},          {"FESTKENNLINIE", Kind::curve},
    {"GRUPPENKENNLINIE", Kind::curve},   {"KENNFELD", Kind::map},
    {"FESTKENNFELD", Kind::map},         {"GRUPPENKENNFELD", Kind::map},
    {"STUETZSTELLENVERTEILUNG", Kind::axis}, {"TEXTSTRING", Kind::text},
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  DcmFile run() {
    DcmFile f;
    std::set<std::string> names;
    while (next_line()) {
      const Token& k = tok_[0];
      if (k.quoted) fail(k, "\"" + k.text + "\": a line must start with a keyword");
      if (k.text == "KONSERVIERUNG_FORMAT") {
        expect_count(2, "KONSERVIERUNG_FORMAT <version>");
        if (!f.format_version.empty()) fail(k, "KONSERVIERUNG_FORMAT appears twice");
        if (tok_[1].text != "2.0") fail(tok_[1], "KONSERVIERUNG_FORMAT = " + tok_[1].text + ": only format 2.0 is read");
        f.format_version = tok_[1].text;
      } else if (k.text == "FUNKTIONEN") {
        expect_count(1, "FUNKTIONEN");
        functions(f);
      } else if (k.text == "VARIANTENKODIERUNG") {
        expect_count(1, "VARIANTENKODIERUNG");
        skip_block(k.text);
      } else if (k.text == "MODULKOPF") {
        continue;  // module header line: free text
      } else if (const Keyword* kw = keyword(k.text)) {
        DcmParameter p = parameter(*kw);
        if (!names.insert(p.name).second) {
          throw UserError(location(source_, p.line), p.name + " is defined twice");
        }
        f.parameters.push_back(std::move(p));
      } else {
        fail(k, k.text + ": unknown keyword");
      }
    }
    return f;
  }

 private:
  [[noreturn]] void fail(long column, const std::string& message) const {
    throw UserError(location(source_, line_no_, column), message);
  }
  [[noreturn]] void fail(const Token& t, const std::string& message) const { fail(t.column, message); }

  static const Keyword* keyword(const std::string& s) {
    for (const Keyword& k : kKeywords) {
      if (s == k.name) return &k;
    }
    return nullptr;
  }

  // Advances to the next line with content, tokenised into tok_. Returns false
  // at the end of the text.
  bool next_line() {
    while (pos_ < text_.size()) {
      const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
      std::string_view l = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_no_;
      if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
      tokenize(l);
      if (!tok_.empty()) return true;
    }
    return false;
  }

  void tokenize(std::string_view l) {
    tok_.clear();
    std::size_t i = 0;
    auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\f' || c == '\v'; };
    while (i < l.size() && blank(l[i])) ++i;
    if (i < l.size() && (l[i] == '*' || l[i] == '!' || l[i] == '.')) return;  // comment line
    while (i < l.size()) {
      if (blank(l[i])) {
        ++i;
        continue;
      }
      Token t;
      t.column = static_cast<long>(i) + 1;
      if (l[i] == '"') {
        const std::size_t close = l.find('"', i + 1);
        if (close == std::string_view::npos) fail(t.column, "string is not closed (missing '\"')");
        t.text = std::string(l.substr(i + 1, close - i - 1));
        t.quoted = true;
        i = close + 1;
      } else {
        const std::size_t start = i;
        while (i < l.size() && !blank(l[i]) && l[i] != '"') ++i;
        t.text = std::string(l.substr(start, i - start));
      }
      tok_.push_back(std::move(t));
    }
  }

  void expect_count(std::size_t n, const char* form) const {
    if (tok_.size() != n) {
      fail(tok_[0], tok_[0].text + ": expected \"" + form + "\" (" + std::to_string(n) + " items), found " +
                        std::to_string(tok_.size()));
    }
  }

  double number(const Token& t, const std::string& key) const {
    if (t.quoted) fail(t, key + " = \"" + t.text + "\": a number is expected, not a string");
    const char* b = t.text.data();
    const char* e = b + t.text.size();
    if (b != e && *b == '+') ++b;
    double v = 0;
    const auto r = std::from_chars(b, e, v);
    if (r.ec == std::errc::result_out_of_range) fail(t, key + " = " + t.text + ": outside the double range");
    if (r.ec != std::errc() || r.ptr != e) fail(t, key + " = " + t.text + ": not a number");
    if (!std::isfinite(v)) fail(t, key + " = " + t.text + ": must be finite");
    return v;
  }

  long count(const Token& t, const std::string& key) const {
    long v = 0;
    const char* e = t.text.data() + t.text.size();
    const auto r = std::from_chars(t.text.data(), e, v);
    if (t.quoted || r.ec != std::errc() || r.ptr != e || v < 1 || v > kMaxCount) {
      fail(t, key + " = " + t.text + ": must be a whole number in 1.." + std::to_string(kMaxCount));
    }
    return v;
  }

  std::string one_string(const std::string& key) const {
    if (tok_.size() != 2) fail(tok_[0], key + ": expected one quoted string");
    return tok_[1].text;
  }

  void functions(DcmFile& f) {
    const long start = line_no_;
    while (next_line()) {
      const Token& k = tok_[0];
      if (k.text == "END" && !k.quoted) return;
      if (k.text != "FKT" || k.quoted) fail(k, k.text + ": only FKT lines belong in a FUNKTIONEN block");
      if (tok_.size() < 2) fail(k, "FKT: the function name is missing");
      f.functions.push_back(tok_[1].text);
    }
    throw UserError(location(source_, start), "FUNKTIONEN block has no END");
  }

  // `what` by value: it usually names a token, and next_line() replaces the tokens.
  void skip_block(std::string what) {
    const long start = line_no_;
    while (next_line()) {
      if (tok_[0].text == "END" && !tok_[0].quoted) return;
    }
    throw UserError(location(source_, start), what + " block has no END");
  }

  DcmParameter parameter(const Keyword& kw) {
    DcmParameter p;
    p.keyword = kw.name;
    p.line = line_no_;
    const std::string key = p.keyword;
    long nx = 1, ny = 1;
    switch (kw.kind) {
      case Kind::festwert:
      case Kind::text:
        expect_count(2, (key + " <name>").c_str());
        break;
      case Kind::curve:
      case Kind::axis:
        expect_count(3, (key + " <name> <nx>").c_str());
        nx = count(tok_[2], key + " nx");
        break;
      case Kind::map:
        expect_count(4, (key + " <name> <nx> <ny>").c_str());
        nx = count(tok_[2], key + " nx");
        ny = count(tok_[3], key + " ny");
        break;
      case Kind::block:
        // "FESTWERTEBLOCK name n" or "FESTWERTEBLOCK name n @ m"
        if (tok_.size() == 5 && tok_[3].text == "@") {
          nx = count(tok_[2], key + " n");
          ny = count(tok_[4], key + " m");
        } else {
          expect_count(3, (key + " <name> <n> [@ <m>]").c_str());
          nx = count(tok_[2], key + " n");
        }
        break;
    }
    p.name = tok_[1].text;
    if (tok_[1].quoted || p.name.empty()) fail(tok_[1], key + ": the name must be a plain identifier");
    const std::string where = key + " " + p.name;

    bool has_value = false;
    std::size_t row_begin = 0;  // start of the current WERT row (maps)
    bool in_row = false;
    auto close_row = [&](const Token& t) {
      if (!in_row) return;
      const std::size_t got = p.values.size() - row_begin;
      if (got != static_cast<std::size_t>(nx)) {
        fail(t, where + ": WERT row for ST/Y " + std::to_string(p.y.size()) + " has " + std::to_string(got) +
                    " values, nx = " + std::to_string(nx));
      }
      in_row = false;
    };
    while (next_line()) {
      const Token& k = tok_[0];
      const std::string& w = k.text;
      if (k.quoted) fail(k, where + ": \"" + w + "\": a line must start with a keyword");
      if (w == "END") {
        if (tok_.size() != 1) fail(tok_[1], where + ": END takes nothing after it");
        close_row(k);
        finish(p, kw.kind, nx, ny, has_value, k);
        return p;
      }
      if (w == "LANGNAME") {
        p.langname = one_string(w);
      } else if (w == "DISPLAYNAME") {
        p.displayname = tok_.size() > 1 ? tok_[1].text : "";
      } else if (w == "FUNKTION") {
        for (std::size_t i = 1; i < tok_.size(); ++i) p.functions.push_back(tok_[i].text);
      } else if (w == "VAR") {
        continue;  // variant criterion of a variant-coded parameter
      } else if (w == "EINHEIT_X" || w == "EINHEIT_Y" || w == "EINHEIT_W") {
        if (w == "EINHEIT_X" && kw.kind != Kind::curve && kw.kind != Kind::map && kw.kind != Kind::axis) {
          fail(k, where + ": EINHEIT_X: this parameter has no X axis");
        }
        if (w == "EINHEIT_Y" && kw.kind != Kind::map) fail(k, where + ": EINHEIT_Y: this parameter has no Y axis");
        (w == "EINHEIT_X" ? p.unit_x : w == "EINHEIT_Y" ? p.unit_y : p.unit_w) = one_string(w);
      } else if (w == "ST/X") {
        if (kw.kind != Kind::curve && kw.kind != Kind::map && kw.kind != Kind::axis) {
          fail(k, where + ": ST/X: this parameter has no X axis");
        }
        for (std::size_t i = 1; i < tok_.size(); ++i) {
          if (p.x.size() >= static_cast<std::size_t>(nx)) fail(tok_[i], where + ": more than nx = " + std::to_string(nx) + " ST/X values");
          p.x.push_back(number(tok_[i], "ST/X"));
        }
      } else if (w == "ST/Y") {
        if (kw.kind != Kind::map) fail(k, where + ": ST/Y: only a map has a Y axis");
        if (tok_.size() != 2) fail(k, where + ": ST/Y takes exactly one breakpoint (then its WERT row)");
        close_row(k);
        if (p.y.size() >= static_cast<std::size_t>(ny)) fail(k, where + ": more than ny = " + std::to_string(ny) + " ST/Y lines");
        p.y.push_back(number(tok_[1], "ST/Y"));
        row_begin = p.values.size();
        in_row = true;
      } else if (w == "WERT") {
        if (kw.kind == Kind::map && !in_row) fail(k, where + ": WERT before the first ST/Y line");
        if (kw.kind == Kind::axis || kw.kind == Kind::text) fail(k, where + ": WERT: this parameter holds no values");
        const std::size_t cap = kw.kind == Kind::map ? row_begin + static_cast<std::size_t>(nx)
                                                     : static_cast<std::size_t>(nx * ny);
        for (std::size_t i = 1; i < tok_.size(); ++i) {
          if (p.values.size() >= cap) fail(tok_[i], where + ": more WERT values than the parameter holds (" + std::to_string(kw.kind == Kind::map ? nx : nx * ny) + ")");
          p.values.push_back(number(tok_[i], "WERT"));
        }
        has_value = true;
      } else if (w == "TEXT") {
        if (kw.kind != Kind::text && kw.kind != Kind::festwert) fail(k, where + ": TEXT: this parameter holds numbers");
        if (has_value) fail(k, where + ": a second value");
        p.text = one_string(w);
        has_value = true;
      } else if (w == "ST_TX/X" || w == "ST_TX/Y") {
        fail(k, where + ": " + w + ": text axes are not supported");
      } else {
        fail(k, where + ": " + w + ": unknown keyword inside a parameter");
      }
    }
    throw UserError(location(source_, p.line), where + " has no END");
  }

  void finish(const DcmParameter& p, Kind kind, long nx, long ny, bool has_value, const Token& end) const {
    const std::string where = p.keyword + " " + p.name;
    auto need = [&](std::size_t got, long want, const char* what) {
      if (got != static_cast<std::size_t>(want)) {
        fail(end, where + ": " + std::to_string(got) + " " + what + ", expected " + std::to_string(want));
      }
    };
    switch (kind) {
      case Kind::festwert:
        if (!has_value) fail(end, where + ": no WERT");
        if (p.text.empty()) need(p.values.size(), 1, "WERT values");
        break;
      case Kind::text:
        if (!has_value) fail(end, where + ": no TEXT");
        break;
      case Kind::block:
        need(p.values.size(), nx * ny, "WERT values");
        break;
      case Kind::curve:
        need(p.x.size(), nx, "ST/X values");
        need(p.values.size(), nx, "WERT values");
        break;
      case Kind::axis:
        need(p.x.size(), nx, "ST/X values");
        break;
      case Kind::map:
        need(p.x.size(), nx, "ST/X values");
        need(p.y.size(), ny, "ST/Y lines");
        break;
    }
  }

  std::string_view text_;
  std::string source_;
  std::size_t pos_ = 0;
  long line_no_ = 0;
  std::vector<Token> tok_;
};

}  // namespace

int DcmParameter::rank() const {
  if (!y.empty()) return 2;
  if (!x.empty() && !values.empty()) return 1;
  return 0;
}

const DcmParameter* DcmFile::find(std::string_view name) const {
  for (const DcmParameter& p : parameters) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

DcmFile parse_dcm(std::string_view text, const std::string& source) { return Parser(text, source).run(); }

DcmFile read_dcm(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw UserError(location(file), "cannot open the DCM file");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw UserError(location(file), "cannot read the DCM file");
  return parse_dcm(s.str(), file.generic_string());
}

}  // namespace cf
