#include "export/c_runtime_files.hpp"

#include "core/atomic_file.hpp"

namespace cf {

const std::vector<std::pair<std::string, std::string>>& c_runtime_files() {
  static const std::vector<std::pair<std::string, std::string>> files = {
#include "export/c_runtime_files.inc"
  };
  return files;
}

std::vector<std::filesystem::path> write_c_runtime_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> written;
  for (const auto& [name, text] : c_runtime_files()) {
    write_file_atomic(dir / name, text);
    written.push_back(dir / name);
  }
  return written;
}

}  // namespace cf
