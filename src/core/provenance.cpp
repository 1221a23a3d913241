#include "core/provenance.hpp"

#include "calforge/version.hpp"
#include "core/atomic_file.hpp"
#include "core/sha256.hpp"

namespace cf {
namespace fs = std::filesystem;

Provenance make_provenance(const fs::path& config_file,
                           const std::vector<std::pair<std::string, fs::path>>& named_files) {
  Provenance p;
  p.tool_version = kVersion;
  p.git_commit = kGitCommit;
  p.config_name = config_file.filename().generic_string();
  const fs::path dir = fs::absolute(config_file).parent_path();
  p.inputs[p.config_name] = sha256_hex(read_file(config_file));
  for (const auto& [key, file] : named_files) {
    fs::path rel = fs::absolute(file).lexically_normal().lexically_relative(dir.lexically_normal());
    if (rel.empty()) rel = file.filename();
    p.inputs[rel.generic_string()] = sha256_hex(read_file(file));
  }
  // Order: the config first, then the named files by name (std::map order).
  Sha256 h;
  h.update(p.config_name + '\0' + p.inputs[p.config_name] + '\n');
  for (const auto& [name, sha] : p.inputs)
    if (name != p.config_name) h.update(name + '\0' + sha + '\n');
  p.inputs_sha256 = h.hex_digest();
  return p;
}

void record_overrides(Provenance& p, const std::vector<config::Override>& overrides) {
  if (overrides.empty()) return;
  Sha256 h;
  h.update(p.inputs_sha256);
  for (const auto& o : overrides) {
    const std::string text = config::render_override(o.value);
    p.settings["override." + o.key] = text;
    h.update("\n" + o.key + " = " + text);
  }
  p.inputs_sha256 = h.hex_digest();
}

}  // namespace cf
