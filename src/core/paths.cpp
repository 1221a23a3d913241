#include "core/paths.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "calforge/version.hpp"
#include "core/error.hpp"

namespace cf {

std::filesystem::path calib_dir() {
  if (const char* env = std::getenv("CALFORGE_CALIB_DIR"); env != nullptr && *env != '\0') {
    return std::filesystem::path(env);
  }
  return std::filesystem::path(kDefaultCalibDir);
}

}  // namespace cf

namespace cf {

void check_input_file(const std::filesystem::path& file, const std::string& what) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) {
    const int err = errno;
    if (err == ENOENT || err == ENOTDIR) {
      struct stat lst {};
      // A dangling symbolic link: lstat finds the link, stat not its target.
      if (::lstat(file.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode))
        throw UserError(file.generic_string(), "symbolic link to a file that does not exist");
      throw UserError(file.generic_string(), "file not found");
    }
    if (err == ELOOP) throw UserError(file.generic_string(), "symbolic link loop (too many levels of symbolic links)");
    throw UserError(file.generic_string(), std::string("cannot open file: ") + std::strerror(err));
  }
  if (S_ISDIR(st.st_mode)) throw UserError(file.generic_string(), "is a folder, not " + what);
  if (::access(file.c_str(), R_OK) != 0)
    throw UserError(file.generic_string(), std::string("cannot open file: ") + std::strerror(errno));
}

}  // namespace cf
