#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace cf {
namespace fs = std::filesystem;

namespace {
std::atomic<unsigned> g_counter{0};

void fsync_path(const fs::path& p, int flags) {
  int fd = ::open(p.c_str(), flags);
  if (fd >= 0) {
    (void)::fsync(fd);
    ::close(fd);
  }
}
}  // namespace

TempPath::TempPath(const fs::path& target) : target_(target) {
  temp_ = target;
  temp_ += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(g_counter++);
}

TempPath::~TempPath() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void TempPath::commit() {
  fsync_path(temp_, O_RDONLY);
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) throw UserError(target_.generic_string(), "cannot write file: " + ec.message());
  committed_ = true;
  fs::path dir = target_.parent_path();
  fsync_path(dir.empty() ? fs::path(".") : dir, O_RDONLY | O_DIRECTORY);
}

void write_file_atomic(const fs::path& target, std::string_view content) {
  TempPath tmp(target);
  {
    std::ofstream out(tmp.path(), std::ios::binary | std::ios::trunc);
    if (!out) {
      throw UserError(target.generic_string(),
                      std::string("cannot write file: ") + std::strerror(errno));
    }
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) throw UserError(target.generic_string(), "cannot write file: write failed");
  }
  tmp.commit();
}

void ensure_writable_dir(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw UserError(dir.generic_string(), "output folder is not a folder (a file has that name)");
  }
  fs::create_directories(dir, ec);
  if (ec) throw UserError(dir.generic_string(), "cannot create output folder: " + ec.message());
  fs::path probe = dir / (".calforge-write-probe-" + std::to_string(::getpid()));
  int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) {
    throw UserError(dir.generic_string(),
                    std::string("output folder cannot be written: ") + std::strerror(errno));
  }
  ::close(fd);
  fs::remove(probe, ec);
}

void check_output_dir(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw UserError(dir.generic_string(), "output folder is not a folder (a file has that name)");
    if (::access(dir.c_str(), W_OK) != 0)
      throw UserError(dir.generic_string(), std::string("output folder cannot be written: ") + std::strerror(errno));
    return;
  }
  fs::path p = fs::absolute(dir, ec).parent_path();
  while (!p.empty() && !fs::exists(p, ec) && p != p.parent_path()) p = p.parent_path();
  if (!fs::is_directory(p, ec))
    throw UserError(dir.generic_string(), "cannot create output folder: " + p.generic_string() + " is not a folder");
  if (::access(p.c_str(), W_OK) != 0)
    throw UserError(dir.generic_string(), "cannot create output folder: " + p.generic_string() + " cannot be written: " +
                                              std::strerror(errno));
}

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw UserError(file.generic_string(), "cannot open file: " + std::string(std::strerror(errno)));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace cf
