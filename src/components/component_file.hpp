// Typed, located access to a component data file (a TOML file of published
// maps in calib/components/). Component files carry free-form [meta] tables,
// so they are not read with a strict Schema; instead each loader asks for the
// keys it needs and every problem (missing key, wrong type, NaN, wrong
// dimensions) is collected with file:line:col.
#pragma once

#include <toml++/toml.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace cf {

class ComponentFile {
 public:
  // Parses the file; a missing file or TOML syntax error throws UserError.
  explicit ComponentFile(std::filesystem::path file);

  const std::filesystem::path& file() const { return file_; }
  Problems& problems() { return problems_; }

  // "grid.speed_rpm" style dotted keys. Absent optional values return nullopt
  // silently; required ones record a problem and return nullopt.
  std::optional<double> real(const std::string& key, bool required = true);
  std::optional<std::string> text(const std::string& key, bool required = true);
  std::optional<std::vector<double>> reals(const std::string& key, bool required = true);
  // A rows x cols matrix (array of arrays); dimensions are checked.
  std::optional<std::vector<double>> matrix(const std::string& key, std::size_t rows,
                                            std::size_t cols, bool required = true);
  // Whether the file has the key (a value or a table).
  bool has(const std::string& key) const { return find(key) != nullptr; }
  // "file:line:col" of a key's value (or of the file).
  std::string where(const std::string& key) const;

 private:
  const toml::node* find(const std::string& key) const;
  std::filesystem::path file_;
  toml::table root_;
  Problems problems_;
};

}  // namespace cf
