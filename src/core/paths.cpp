#include "core/paths.hpp"

#include <cstdlib>

#include "calforge/version.hpp"

namespace cf {

std::filesystem::path calib_dir() {
  if (const char* env = std::getenv("CALFORGE_CALIB_DIR"); env != nullptr && *env != '\0') {
    return std::filesystem::path(env);
  }
  return std::filesystem::path(kDefaultCalibDir);
}

}  // namespace cf
