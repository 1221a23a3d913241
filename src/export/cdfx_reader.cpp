#include "export/cdfx_reader.hpp"

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <system_error>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "export/ecu_naming.hpp"

namespace cf {

namespace {

bool is(const xmlNode* n, const char* name) {
  return n->type == XML_ELEMENT_NODE && std::strcmp(reinterpret_cast<const char*>(n->name), name) == 0;
}

const xmlNode* child(const xmlNode* n, const char* name) {
  for (const xmlNode* c = n->children; c; c = c->next) {
    if (is(c, name)) return c;
  }
  return nullptr;
}

std::string text(const xmlNode* n) {
  if (!n) return "";
  xmlChar* t = xmlNodeGetContent(n);
  std::string s = t ? reinterpret_cast<const char*>(t) : "";
  xmlFree(t);
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  CdfxFile run(const xmlNode* root) {
    if (!root || !is(root, "MSRSW")) fail(root, "the root element must be MSRSW (an ASAM CDF 2.0 file)");
    CdfxFile f;
    f.name = text(child(root, "SHORT-NAME"));
    walk(root, f);
    return f;
  }

 private:
  [[noreturn]] void fail(const xmlNode* n, const std::string& message) const {
    throw UserError(location(source_, n ? static_cast<long>(xmlGetLineNo(n)) : 0), message);
  }

  void walk(const xmlNode* n, CdfxFile& f) {
    for (const xmlNode* c = n->children; c; c = c->next) {
      if (is(c, "SW-INSTANCE")) {
        f.instances.push_back(instance(c));
      } else if (c->type == XML_ELEMENT_NODE) {
        walk(c, f);
      }
    }
  }

  double number(const xmlNode* v, const char* what = "V") const {
    const std::string s = text(v);
    const char* b = s.data();
    const char* e = b + s.size();
    if (b != e && *b == '+') ++b;
    double x = 0;
    const auto r = std::from_chars(b, e, x);
    if (r.ec != std::errc() || r.ptr != e || !std::isfinite(x)) fail(v, std::string(what) + " = " + s + ": not a finite number");
    return x;
  }

  std::vector<double> vs(const xmlNode* n) const {
    std::vector<double> out;
    for (const xmlNode* c = n->children; c; c = c->next) {
      if (is(c, "V")) out.push_back(number(c));
      else if (is(c, "VT")) fail(c, "VT: text values are not supported");
    }
    return out;
  }

  // A MAP's VGs in the CDF 2.0 order: one per Y breakpoint (SW-AXIS-CONT 2),
  // each with the values over X (SW-AXIS-CONT 1), its LABEL that Y value. A
  // file with the VGs over X instead is refused, not read transposed.
  void check_map_groups(const std::string& where, const CdfxInstance& in, const std::vector<std::vector<double>>& groups,
                        const std::vector<std::optional<double>>& labels,
                        const std::vector<const xmlNode*>& nodes) const {
    const std::size_t nx = in.axes[0].values.size(), ny = in.axes[1].values.size();
    if (groups.size() != ny || groups.front().size() != nx) {
      fail(nodes.front(), where + ": " + std::to_string(groups.size()) + " VGs of " +
                              std::to_string(groups.front().size()) + " values, CDF 2.0 wants one VG per Y breakpoint (" +
                              std::to_string(ny) + ") holding the values over X (" + std::to_string(nx) + ")");
    }
    for (std::size_t i = 0; i < ny; ++i) {
      if (labels[i] && *labels[i] != in.axes[1].values[i]) {
        fail(nodes[i], where + ": VG #" + std::to_string(i + 1) + " LABEL = " + text(child(nodes[i], "LABEL")) +
                           ", the Y breakpoint #" + std::to_string(i + 1) + " is " + ecu::number(in.axes[1].values[i]));
      }
    }
  }

  CdfxInstance instance(const xmlNode* n) {
    CdfxInstance in;
    in.line = static_cast<long>(xmlGetLineNo(n));
    in.name = text(child(n, "SHORT-NAME"));
    if (in.name.empty()) fail(n, "SW-INSTANCE without a SHORT-NAME");
    in.long_name = text(child(n, "LONG-NAME"));
    in.category = text(child(n, "CATEGORY"));
    const std::string where = "SW-INSTANCE " + in.name;
    const xmlNode* cont = child(n, "SW-VALUE-CONT");
    std::vector<std::vector<double>> groups;   // the VGs of SW-VALUES-PHYS
    std::vector<std::optional<double>> labels;  // their LABELs
    std::vector<const xmlNode*> label_nodes;
    if (cont) {
      in.unit = text(child(cont, "UNIT-DISPLAY-NAME"));
      const xmlNode* phys = child(cont, "SW-VALUES-PHYS");
      if (!phys) fail(cont, where + ": SW-VALUE-CONT has no SW-VALUES-PHYS");
      for (const xmlNode* c = phys->children; c; c = c->next) {
        if (is(c, "VG")) {
          groups.push_back(vs(c));
          const xmlNode* label = child(c, "LABEL");
          labels.push_back(label ? std::optional<double>(number(label, "LABEL")) : std::nullopt);
          label_nodes.push_back(c);
          if (groups.back().size() != groups.front().size()) {
            fail(c, where + ": VG #" + std::to_string(groups.size()) + " has " + std::to_string(groups.back().size()) +
                        " values, VG #1 has " + std::to_string(groups.front().size()));
          }
        }
      }
      if (groups.empty()) {
        in.values = vs(phys);
      } else {
        // One VG per Y breakpoint with the values over X: Y outer, X fastest.
        for (const auto& g : groups) in.values.insert(in.values.end(), g.begin(), g.end());
      }
      if (const xmlNode* size = child(cont, "SW-ARRAYSIZE")) {
        std::size_t product = 1;
        for (double d : vs(size)) product *= static_cast<std::size_t>(d >= 0 && d < 1e9 ? d : 0);
        if (product != in.values.size()) {
          fail(size, where + ": SW-ARRAYSIZE says " + std::to_string(product) + " values, SW-VALUES-PHYS has " +
                         std::to_string(in.values.size()));
        }
      }
    }
    if (const xmlNode* axes = child(n, "SW-AXIS-CONTS")) {
      for (const xmlNode* c = axes->children; c; c = c->next) {
        if (!is(c, "SW-AXIS-CONT")) continue;
        CdfxAxis a;
        a.category = text(child(c, "CATEGORY"));
        a.unit = text(child(c, "UNIT-DISPLAY-NAME"));
        if (const xmlNode* phys = child(c, "SW-VALUES-PHYS")) a.values = vs(phys);
        in.axes.push_back(std::move(a));
      }
      std::size_t product = 1;
      for (const CdfxAxis& a : in.axes) product *= a.values.size();
      if (!in.axes.empty() && product != in.values.size()) {
        fail(axes, where + ": the axes have " + std::to_string(product) + " points, the values " +
                       std::to_string(in.values.size()));
      }
      if (in.axes.size() == 2 && !groups.empty()) check_map_groups(where, in, groups, labels, label_nodes);
    }
    return in;
  }

  std::string source_;
};

struct DocFree {
  void operator()(xmlDoc* d) const { xmlFreeDoc(d); }
};
struct CtxtFree {
  void operator()(xmlParserCtxt* c) const { xmlFreeParserCtxt(c); }
};

}  // namespace

const CdfxInstance* CdfxFile::find(std::string_view short_name) const {
  for (const CdfxInstance& i : instances) {
    if (i.name == short_name) return &i;
  }
  return nullptr;
}

CdfxFile parse_cdfx(std::string_view text, const std::string& source) {
  std::unique_ptr<xmlParserCtxt, CtxtFree> ctxt(xmlNewParserCtxt());
  if (!ctxt) throw UserError(source, "cannot create an XML parser");
  if (text.size() > static_cast<std::size_t>(INT32_MAX)) throw UserError(source, "file too large for the XML parser");
  // No network, no external DTD, no entity substitution; libxml2's own printing off.
  const int options = XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING;
  std::unique_ptr<xmlDoc, DocFree> doc(
      xmlCtxtReadMemory(ctxt.get(), text.data(), static_cast<int>(text.size()), nullptr, nullptr, options));
  if (!doc || !ctxt->wellFormed) {
    const xmlError* e = xmlCtxtGetLastError(ctxt.get());
    std::string msg = e && e->message ? e->message : "not well-formed XML";
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    throw UserError(location(source, e ? e->line : 0), "not a well-formed XML file: " + msg);
  }
  return Reader(source).run(xmlDocGetRootElement(doc.get()));
}

CdfxFile read_cdfx(const std::filesystem::path& file) { return parse_cdfx(read_file(file), file.generic_string()); }

}  // namespace cf
