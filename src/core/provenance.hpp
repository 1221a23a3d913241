// Provenance of generated tables: the tool, its version and commit, and a
// SHA-256 over the config and every file it names. Files are identified by
// their path relative to the config's folder, so the same inputs give the
// same provenance on any machine and in any checkout folder.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/config_override.hpp"
#include "core/table_set.hpp"

namespace cf {

// named_files: (config key, resolved path) as collected by config::Context.
Provenance make_provenance(const std::filesystem::path& config_file,
                           const std::vector<std::pair<std::string, std::filesystem::path>>& named_files);

// Records config overrides (batch studies) in `p`: each as setting
// "override.<key>" = its TOML text, and folds them into inputs_sha256 so two
// cases of a study never share an inputs hash. No overrides: no change.
void record_overrides(Provenance& p, const std::vector<config::Override>& overrides);

}  // namespace cf
