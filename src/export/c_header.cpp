#include "export/c_header.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <string_view>

#include "core/error.hpp"
#include "export/ecu_naming.hpp"

namespace cf {

namespace {

std::string upper(std::string s) {
  for (char& c : s) {
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  }
  return s;
}

// %.9g of a float (9 significant digits always round-trip single precision).
std::string g9(float v) {
  std::array<char, 64> buf{};
  auto r = std::to_chars(buf.data(), buf.data() + buf.size(), static_cast<double>(v),
                         std::chars_format::general, 9);
  return std::string(buf.data(), r.ptr);
}

// Text safe inside a /* */ comment: no "*/", "/*" (-Wcomment) or "??" (trigraphs
// under -std=c99), one string per line.
std::vector<std::string> comment_lines(std::string_view text) {
  std::vector<std::string> lines(1);
  for (char c : text) {
    if (c == '\n') {
      lines.emplace_back();
      continue;
    }
    if (c == '\r') continue;
    std::string& l = lines.back();
    const char prev = l.empty() ? '\0' : l.back();
    if ((prev == '*' && c == '/') || (prev == '/' && c == '*') || (prev == '?' && c == '?')) l += ' ';
    l += c;
  }
  return lines;
}

std::string one_line(std::string_view text) {
  std::string s;
  for (const auto& l : comment_lines(text)) s += (s.empty() ? "" : " ") + l;
  return s;
}

class Writer {
 public:
  Writer(const TableSet& set, const CHeaderOptions& opt)
      : set_(set), opt_(opt), prefix_(set.name + "_"), macro_prefix_(upper(set.name) + "_") {}

  std::string run() {
    check_floats();
    banner();
    const std::string guard = "CALFORGE_" + upper(set_.name) + (calib() ? "_CALIB_H" : "_H");
    s_ += "#ifndef " + claim(guard) + "\n";
    s_ += "#define " + guard + "\n\n";
    s_ += "#include \"cf_lut.h\"\n\n";
    s_ += "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
    s_ += "/* Marks arrays and scalars a translation unit may leave unused. */\n";
    s_ += "#ifndef CF_GEN_UNUSED\n#if defined(__GNUC__)\n#define CF_GEN_UNUSED __attribute__((unused))\n";
    s_ += "#else\n#define CF_GEN_UNUSED\n#endif\n#endif\n";
    if (calib()) calib_section_macro();
    axes();
    if (calib()) {
      calib_tables();
    } else {
      tables();
    }
    problems_.throw_if_any();
    s_ += "\n#ifdef __cplusplus\n}  /* extern \"C\" */\n#endif\n\n";
    s_ += "#endif /* " + guard + " */\n";
    return s_;
  }

 private:
  bool calib() const { return opt_.storage == CStorage::calib; }
  const char* storage() const { return "static const"; }
  std::string define_macro() const { return macro_prefix_ + "CALIB_DEFINE"; }

  void calib_section_macro() {
    s_ += "\n/* Calibration memory: every table below is a const volatile object with\n";
    s_ += " * external linkage, placed by CF_CALIB_SECTION (define it before the include\n";
    s_ += " * to choose another section or compiler attribute). Exactly one .c file\n";
    s_ += " * defines " + define_macro() + " before including this header; it holds the\n";
    s_ += " * definitions, every other file sees extern declarations. The layout of each\n";
    s_ += " * record is the RECORD_LAYOUT of the A2L fragment of the same tables. */\n";
    s_ += "#ifndef CF_CALIB_SECTION\n#if defined(__GNUC__)\n";
    s_ += "#define CF_CALIB_SECTION __attribute__((section(\".cf_calib\")))\n";
    s_ += "#else\n#define CF_CALIB_SECTION\n#endif\n#endif\n";
  }

  // Records a generated identifier; a second use (e.g. table "x_lookup" next to
  // the lookup of table "x") is a problem, not a header that fails to compile.
  std::string claim(const std::string& id) {
    if (!ids_.insert(id).second) {
      problems_.add("table set " + set_.name, "generated C identifier " + id + " is used twice; rename a table or axis");
    }
    return id;
  }

  void check_floats() {
    const std::string where = "table set " + set_.name;
    auto in_range = [](double v) { return std::isfinite(static_cast<float>(v)); };
    std::set<std::string> checked;
    for (const Table& t : set_.tables) {
      for (std::size_t k = 0; k < t.values.size(); ++k) {
        if (!in_range(t.values[k])) {
          problems_.add(where + ": table " + t.name,
                        "value #" + std::to_string(k) + " is outside the float range (|v| > 3.40282347e+38)");
          break;
        }
      }
      for (const TableAxis& a : t.axes) {
        if (!checked.insert(a.name).second) continue;
        const auto& b = a.breakpoints;
        for (std::size_t i = 0; i < b.size(); ++i) {
          if (!in_range(b[i])) {
            problems_.add(where + ": axis " + a.name, "breakpoint #" + std::to_string(i) +
                                                          " is outside the float range");
            break;
          }
          if (i > 0 && !(static_cast<float>(b[i]) > static_cast<float>(b[i - 1]))) {
            problems_.add(where + ": axis " + a.name,
                          "breakpoints #" + std::to_string(i - 1) + " and #" + std::to_string(i) +
                              " are equal when rounded to float (" + g9(static_cast<float>(b[i])) +
                              "): the float axis would not be strictly increasing");
            break;
          }
        }
      }
    }
    problems_.throw_if_any();
  }

  void banner() {
    const Provenance& p = set_.provenance;
    s_ += "/* " + set_.name + ": calibration tables.\n";
    if (!set_.description.empty()) {
      s_ += " *\n";
      for (const auto& l : comment_lines(set_.description)) s_ += l.empty() ? " *\n" : " * " + l + "\n";
    }
    s_ += " *\n * Generated by " + one_line(p.tool.empty() ? "calforge" : p.tool);
    if (!p.tool_version.empty()) s_ += " " + one_line(p.tool_version);
    s_ += ". Do not edit: regenerate it from the config.\n";
    s_ += " *   table set:       " + set_.name + "\n";
    if (!p.config_name.empty()) s_ += " *   config:          " + one_line(p.config_name) + "\n";
    if (!p.inputs_sha256.empty()) s_ += " *   inputs SHA-256:  " + one_line(p.inputs_sha256) + "\n";
    for (const auto& [key, value] : p.settings) s_ += " *   " + one_line(key) + " = " + one_line(value) + "\n";
    s_ += " *   content SHA-256: " + set_.content_sha256() + "\n";
    s_ += " *\n";
    s_ += " * Values are single-precision floats. 2-D tables are row-major with the\n";
    s_ += " * second axis varying fastest. The _lookup functions interpolate linearly\n";
    s_ += " * and CLAMP outside an axis: the edge value is returned, never extrapolated.\n";
    s_ += " */\n";
  }

  void numbers(const std::vector<double>& v, std::size_t begin, std::size_t end, const std::string& indent) {
    const std::size_t per_line = opt_.numbers_per_line > 0 ? static_cast<std::size_t>(opt_.numbers_per_line) : 8;
    for (std::size_t k = begin; k < end; ++k) {
      s_ += (k - begin) % per_line == 0 ? indent : " ";
      s_ += c_float_literal(static_cast<float>(v[k]));
      s_ += ',';
      if ((k - begin) % per_line == per_line - 1 || k + 1 == end) s_ += '\n';
    }
  }

  std::string axis_array(const std::string& axis) const { return prefix_ + axis; }
  std::string axis_macro(const std::string& axis) const { return macro_prefix_ + upper(axis) + "_N"; }

  void axes() {
    std::set<std::string> done;
    bool first = true;
    for (const Table& t : set_.tables) {
      for (const TableAxis& a : t.axes) {
        if (!done.insert(a.name).second) continue;
        if (first) {
          s_ += calib() ? "\n/* ---- axis sizes (each record below holds its own breakpoints) ---- */\n"
                        : "\n/* ---- axes (breakpoints, strictly increasing) ---- */\n";
        }
        first = false;
        s_ += "\n/* " + a.name + " [" + one_line(a.unit) + "]";
        if (!a.description.empty()) s_ += ": " + one_line(a.description);
        s_ += " */\n";
        s_ += "#define " + claim(axis_macro(a.name)) + " " + std::to_string(a.breakpoints.size()) + "\n";
        if (calib()) continue;  // each calibration record carries its own axes
        s_ += storage() + std::string(" float ") + claim(axis_array(a.name)) + "[" + axis_macro(a.name) +
              "] CF_GEN_UNUSED = {\n";
        numbers(a.breakpoints, 0, a.breakpoints.size(), "    ");
        s_ += "};\n";
      }
    }
  }

  void table_comment(const Table& t) {
    s_ += "\n/* " + t.name + " [" + one_line(t.unit) + "]";
    if (t.description.empty()) {
      s_ += "\n";
    } else {
      const auto lines = comment_lines(t.description);
      s_ += ": " + lines[0] + "\n";
      for (std::size_t i = 1; i < lines.size(); ++i) s_ += lines[i].empty() ? " *\n" : " *   " + lines[i] + "\n";
    }
    if (t.axes.empty()) {
      s_ += " * scalar\n";
    } else if (t.axes.size() == 1) {
      const TableAxis& a = t.axes[0];
      s_ += " * axis: " + a.name + " [" + one_line(a.unit) + "] (" + axis_macro(a.name) + " points)\n";
      s_ += " * layout: v[i] is the value at " + a.name + "[i]\n";
    } else if (t.axes.size() == 3) {
      const TableAxis& a0 = t.axes[0];
      const TableAxis& a1 = t.axes[1];
      const TableAxis& a2 = t.axes[2];
      s_ += " * axes: " + a0.name + " [" + one_line(a0.unit) + "] (planes, k) x " + a1.name + " [" +
            one_line(a1.unit) + "] (rows, i) x " + a2.name + " [" + one_line(a2.unit) + "] (columns, j)\n";
      s_ += " * layout: row-major, " + a2.name + " fastest: v[(k*" + axis_macro(a1.name) + " + i)*" +
            axis_macro(a2.name) + " + j] is the value at (" + a0.name + "[k], " + a1.name + "[i], " + a2.name +
            "[j])\n";
    } else {
      const TableAxis& a0 = t.axes[0];
      const TableAxis& a1 = t.axes[1];
      s_ += " * axes: " + a0.name + " [" + one_line(a0.unit) + "] (rows, i) x " + a1.name + " [" +
            one_line(a1.unit) + "] (columns, j)\n";
      s_ += " * layout: row-major, " + a1.name + " fastest: v[i*" + axis_macro(a1.name) +
            " + j] is the value at (" + a0.name + "[i], " + a1.name + "[j])\n";
    }
    for (const auto& [k, v] : t.attributes) s_ += " * " + one_line(k) + ": " + one_line(v) + "\n";
    s_ += " */\n";
  }

  void tables() {
    if (!set_.tables.empty()) s_ += "\n/* ---- tables ---- */\n";
    for (const Table& t : set_.tables) {
      table_comment(t);
      const std::string array = claim(prefix_ + t.name);
      if (t.axes.empty()) {
        s_ += storage() + std::string(" float ") + array + " CF_GEN_UNUSED = " +
              c_float_literal(static_cast<float>(t.values.at(0))) + ";\n";
        continue;
      }
      std::string dims = axis_macro(t.axes[0].name);
      for (std::size_t d = 1; d < t.axes.size(); ++d) dims += " * " + axis_macro(t.axes[d].name);
      s_ += storage() + std::string(" float ") + array + "[" + dims + "] CF_GEN_UNUSED = {\n";
      if (t.axes.size() == 1) {
        numbers(t.values, 0, t.values.size(), "    ");
      } else if (t.axes.size() == 3) {
        const TableAxis& a0 = t.axes[0];
        const TableAxis& a1 = t.axes[1];
        const std::size_t n2 = t.axes[2].breakpoints.size();
        for (std::size_t k = 0; k < a0.breakpoints.size(); ++k)
          for (std::size_t i = 0; i < a1.breakpoints.size(); ++i) {
            const std::size_t row = k * a1.breakpoints.size() + i;
            s_ += "    /* k = " + std::to_string(k) + ", i = " + std::to_string(i) + ": " + a0.name + " = " +
                  g9(static_cast<float>(a0.breakpoints[k])) + ", " + a1.name + " = " +
                  g9(static_cast<float>(a1.breakpoints[i])) + " */\n";
            numbers(t.values, row * n2, (row + 1) * n2, "    ");
          }
      } else {
        const TableAxis& a0 = t.axes[0];
        const std::size_t n1 = t.axes[1].breakpoints.size();
        for (std::size_t i = 0; i < a0.breakpoints.size(); ++i) {
          s_ += "    /* i = " + std::to_string(i) + ": " + a0.name + " = " +
                g9(static_cast<float>(a0.breakpoints[i])) + " */\n";
          numbers(t.values, i * n1, (i + 1) * n1, "    ");
        }
      }
      s_ += "};\n";
      lookup(t, array);
    }
  }

  // The records of CStorage::calib: declarations and lookups for every file,
  // definitions (with the initialisers) under <SET>_CALIB_DEFINE.
  void calib_tables() {
    if (!set_.tables.empty()) s_ += "\n/* ---- tables (calibration records) ---- */\n";
    std::string defs;
    for (const Table& t : set_.tables) {
      table_comment(t);
      const std::string obj = claim(prefix_ + t.name);
      if (t.axes.empty()) {
        s_ += "extern const volatile float " + obj + ";\n";
        defs += "CF_CALIB_SECTION const volatile float " + obj + " = " +
                c_float_literal(static_cast<float>(t.values.at(0))) + ";\n";
        continue;
      }
      const std::string rec = claim(obj + "_rec");
      const TableAxis& x = ecu::x_axis(t);
      s_ += "struct " + rec + " {\n";
      s_ += "    float x[" + axis_macro(x.name) + "]; /* X: " + x.name + " [" + one_line(x.unit) + "] */\n";
      std::string vdims = axis_macro(x.name);
      if (t.axes.size() == 2) {
        const TableAxis& y = ecu::y_axis(t);
        s_ += "    float y[" + axis_macro(y.name) + "]; /* Y: " + y.name + " [" + one_line(y.unit) + "] */\n";
        vdims = axis_macro(y.name) + " * " + axis_macro(x.name);
        s_ += "    float v[" + vdims + "]; /* v[i*" + axis_macro(x.name) + " + j] at (y[i], x[j]): X fastest */\n";
      } else {
        s_ += "    float v[" + vdims + "]; /* v[i] at x[i] */\n";
      }
      s_ += "};\n";
      s_ += "extern const volatile struct " + rec + " " + obj + ";\n";
      calib_lookup(t, obj);
      std::string saved;
      saved.swap(s_);
      s_ += "CF_CALIB_SECTION const volatile struct " + rec + " " + obj + " = {\n    {\n";
      numbers(x.breakpoints, 0, x.breakpoints.size(), "        ");
      s_ += "    },\n";
      if (t.axes.size() == 2) {
        const auto& y = ecu::y_axis(t).breakpoints;
        s_ += "    {\n";
        numbers(y, 0, y.size(), "        ");
        s_ += "    },\n    {\n";
        const std::size_t nx = x.breakpoints.size();
        for (std::size_t i = 0; i < y.size(); ++i) {
          s_ += "        /* i = " + std::to_string(i) + ": " + t.axes[0].name + " = " + g9(static_cast<float>(y[i])) +
                " */\n";
          numbers(t.values, i * nx, (i + 1) * nx, "        ");
        }
      } else {
        s_ += "    {\n";
        numbers(t.values, 0, t.values.size(), "        ");
      }
      s_ += "    }\n};\n";
      saved.swap(s_);
      defs += saved;
    }
    s_ += "\n/* ---- definitions: in the one file that defines " + define_macro() + " ---- */\n";
    s_ += "#ifdef " + define_macro() + "\n" + defs + "#endif /* " + define_macro() + " */\n";
  }

  // Lookups over a record. The object is const volatile so that the compiler
  // never folds its values into code; cf_lut1/cf_lut2 read it through
  // pointers to const volatile float (no cast drops the qualifier: MISRA
  // C:2012 rule 11.8), so a value changed by the calibration tool is what
  // every call sees.
  void calib_lookup(const Table& t, const std::string& obj) {
    const std::string fn = claim(obj + "_lookup");
    const TableAxis& a0 = t.axes[0];
    if (t.axes.size() == 1) {
      s_ += "/* Linear interpolation over " + a0.name + ", clamped at the ends. */\n";
      s_ += "static inline float " + fn + "(float " + a0.name + ") {\n";
      s_ += "    return cf_lut1(" + obj + ".x, " + axis_macro(a0.name) + ", " + obj + ".v, " + a0.name + ");\n}\n";
      return;
    }
    const TableAxis& a1 = t.axes[1];
    s_ += "/* Bilinear interpolation over (" + a0.name + ", " + a1.name + "), clamped at the edges. */\n";
    s_ += "static inline float " + fn + "(float " + a0.name + ", float " + a1.name + ") {\n";
    s_ += "    return cf_lut2(" + obj + ".y, " + axis_macro(a0.name) + ", " + obj + ".x, " + axis_macro(a1.name) +
          ",\n                   " + obj + ".v, " + a0.name + ", " + a1.name + ");\n}\n";
  }

  void lookup(const Table& t, const std::string& array) {
    const std::string fn = claim(array + "_lookup");
    const TableAxis& a0 = t.axes[0];
    if (t.axes.size() == 1) {
      s_ += "/* Linear interpolation over " + a0.name + ", clamped at the ends. */\n";
      s_ += "static inline float " + fn + "(float " + a0.name + ") {\n";
      s_ += "    return cf_lut1(" + axis_array(a0.name) + ", " + axis_macro(a0.name) + ", " + array + ", " +
            a0.name + ");\n}\n";
      return;
    }
    const TableAxis& a1 = t.axes[1];
    if (t.axes.size() == 3) {
      const TableAxis& a2 = t.axes[2];
      s_ += "/* Trilinear interpolation over (" + a0.name + ", " + a1.name + ", " + a2.name +
            "), clamped at the edges. */\n";
      s_ += "static inline float " + fn + "(float " + a0.name + ", float " + a1.name + ", float " + a2.name + ") {\n";
      s_ += "    return cf_lut3(" + axis_array(a0.name) + ", " + axis_macro(a0.name) + ", " + axis_array(a1.name) +
            ", " + axis_macro(a1.name) + ",\n                   " + axis_array(a2.name) + ", " + axis_macro(a2.name) +
            ", " + array + ", " + a0.name + ", " + a1.name + ", " + a2.name + ");\n}\n";
      return;
    }
    s_ += "/* Bilinear interpolation over (" + a0.name + ", " + a1.name + "), clamped at the edges. */\n";
    s_ += "static inline float " + fn + "(float " + a0.name + ", float " + a1.name + ") {\n";
    s_ += "    return cf_lut2(" + axis_array(a0.name) + ", " + axis_macro(a0.name) + ", " + axis_array(a1.name) +
          ", " + axis_macro(a1.name) + ",\n                   " + array + ", " + a0.name + ", " + a1.name +
          ");\n}\n";
  }

  const TableSet& set_;
  const CHeaderOptions& opt_;
  std::string prefix_, macro_prefix_;
  std::string s_;
  std::set<std::string> ids_;
  Problems problems_;
};

}  // namespace

std::string c_float_literal(float v) {
  std::string s = g9(v);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";  // "255" -> "255.0"; "1e+09" stays
  return s + "f";
}

std::string c_header(const TableSet& set, const CHeaderOptions& options) {
  set.validate();
  return Writer(set, options).run();
}

}  // namespace cf
