#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <csignal>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/signal_cleanup.hpp"

namespace cf {
namespace fs = std::filesystem;

namespace {
std::atomic<unsigned> g_counter{0};

// fsync of a file or folder; returns 0 or the errno. Filesystems that cannot
// sync a folder (EINVAL) count as success.
int fsync_path(const fs::path& p, int flags) {
  const int fd = ::open(p.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return errno;
  int err = ::fsync(fd) == 0 ? 0 : errno;
  if (err == EINVAL || err == EROFS) err = 0;
  ::close(fd);
  return err;
}

[[noreturn]] void write_failed(const fs::path& target, int err) {
  throw UserError(target.generic_string(), std::string("cannot write file: ") + std::strerror(err));
}

// "<name>.tmp-<pid>-<n>": the pid, or 0 when `name` is not a temporary file's.
pid_t temp_owner(const std::string& name) {
  const auto at = name.rfind(".tmp-");
  if (at == std::string::npos || at == 0) return 0;
  const std::string rest = name.substr(at + 5);
  const auto dash = rest.find('-');
  if (dash == 0 || dash == std::string::npos || dash + 1 == rest.size()) return 0;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    if (i != dash && (rest[i] < '0' || rest[i] > '9')) return 0;
  }
  if (dash > 9) return 0;  // no pid has more than 9 digits (pid_max <= 2^22)
  return static_cast<pid_t>(std::stol(rest.substr(0, dash)));
}

std::mutex g_swept_mutex;
std::set<std::string> g_swept;  // folders already swept by this process
}  // namespace

std::size_t remove_stale_temps(const fs::path& dir) {
  std::error_code ec;
  const fs::path d = dir.empty() ? fs::path(".") : dir;
  const std::string key = fs::absolute(d, ec).lexically_normal().string();
  {
    std::lock_guard lock(g_swept_mutex);
    if (!g_swept.insert(key).second) return 0;
  }
  std::size_t removed = 0;
  std::string first;
  for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const pid_t pid = temp_owner(name);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to judge)
    std::error_code rec;
    if (!it->is_regular_file(rec) || !fs::remove(it->path(), rec)) continue;
    if (removed++ == 0) first = name;
  }
  if (removed > 0) {
    std::cerr << d.generic_string() << ": removed " << removed << " stale temporary file"
              << (removed == 1 ? "" : "s") << " of ended runs (" << first << (removed == 1 ? "" : ", ...")
              << ")" << std::endl;
  }
  return removed;
}

TempPath::TempPath(const fs::path& target) : target_(target) {
  remove_stale_temps(target.parent_path());
  temp_ = target;
  temp_ += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(g_counter++);
  slot_ = register_temp_file(temp_);
}

TempPath::~TempPath() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
  unregister_temp_file(slot_);
}

void TempPath::commit() {
  if (const int err = fsync_path(temp_, O_RDONLY); err != 0) write_failed(target_, err);
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) throw UserError(target_.generic_string(), "cannot write file: " + ec.message());
  committed_ = true;
  unregister_temp_file(slot_);
  slot_ = -1;
  fs::path dir = target_.parent_path();
  (void)fsync_path(dir.empty() ? fs::path(".") : dir, O_RDONLY | O_DIRECTORY);
}

void write_file_atomic(const fs::path& target, std::string_view content) {
  TempPath tmp(target);
  const int fd = ::open(tmp.path().c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) write_failed(target, errno);
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      write_failed(target, err);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) write_failed(target, errno);
  tmp.commit();
}

void ensure_writable_dir(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw UserError(dir.generic_string(), "output folder is not a folder (a file has that name)");
  }
  fs::create_directories(dir, ec);
  if (ec) throw UserError(dir.generic_string(), "cannot create output folder: " + ec.message());
  remove_stale_temps(dir);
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
    remove_stale_temps(dir);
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
