// Helpers of the fault tests (test_faults_*.cpp): the real calforge started
// directly (fork + exec, no shell, so SIGINT is not ignored as it is for a
// background job of sh), real signals, a small tmpfs for a full disk.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "support/test_support.hpp"

namespace cf::test {

// A started calforge; stdout and stderr go to files in `logs`.
struct Child {
  pid_t pid = -1;
  std::filesystem::path out, err;
  Child() = default;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  Child(Child&& o) noexcept : pid(o.pid), out(std::move(o.out)), err(std::move(o.err)) { o.pid = -1; }
  Child& operator=(Child&& o) noexcept {
    std::swap(pid, o.pid);
    out = std::move(o.out);
    err = std::move(o.err);
    return *this;
  }
  // Waits; returns the wait status.
  int wait() {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    pid = -1;
    return status;
  }
  ~Child() {
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      wait();
    }
  }
};

inline Child start_calforge(const std::vector<std::string>& args, const std::filesystem::path& logs,
                            const std::vector<std::string>& env = {}) {
  Child c;
  c.out = logs / "stdout";
  c.err = logs / "stderr";
  std::vector<std::string> argv = {CF_CALFORGE_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> a;
  for (auto& s : argv) a.push_back(s.data());
  a.push_back(nullptr);
  std::vector<std::string> envs = env;
  std::vector<char*> e;
  for (auto& s : envs) e.push_back(s.data());
  c.pid = ::fork();
  if (c.pid == 0) {
    const int o = ::open(c.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int r = ::open(c.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(o, 1);
    ::dup2(r, 2);
    for (char* s : e) ::putenv(s);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  return c;
}

// A tmpfs of `size` ("300k") mounted on a fresh folder; unmounted at the end.
// ok() is false (and why() says why) where mounting is refused (not root).
class SmallDisk {
 public:
  explicit SmallDisk(const std::string& size) {
    if (::mount("tmpfs", dir_.path().c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0) mounted_ = true;
    else why_ = std::string("mount -t tmpfs refused: ") + std::strerror(errno) + " (the test needs root)";
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(dir_.path().c_str(), MNT_DETACH);
  }
  bool ok() const { return mounted_; }
  const std::string& why() const { return why_; }
  const std::filesystem::path& path() const { return dir_.path(); }

 private:
  TempDir dir_;
  bool mounted_ = false;
  std::string why_;
};

// Names in `dir` that are temporary files ("<name>.tmp-<pid>-<n>").
inline std::vector<std::string> temp_files(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.find(".tmp-") != std::string::npos) names.push_back(n);
  }
  return names;
}

inline std::size_t count_lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace cf::test
