#include "core/child_process.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "core/signal_cleanup.hpp"

namespace cf {

ChildResult run_child(const std::vector<std::string>& argv, bool quiet) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = ::getpid();
  std::fflush(nullptr);  // nothing buffered twice
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("cannot start ") + argv.front() + ": " + std::strerror(errno));
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    (void)::setpgid(0, 0);
    (void)::prctl(PR_SET_PDEATHSIG, SIGINT);
    if (::getppid() != parent) ::_exit(126);  // calforge died before prctl took effect
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    (void)::sigaction(SIGINT, &dfl, nullptr);  // calforge's cleanup handler is not the child's
    (void)::sigaction(SIGTERM, &dfl, nullptr);
    if (quiet) {
      const int null = ::open("/dev/null", O_WRONLY);
      if (null >= 0) {
        (void)::dup2(null, 1);
        (void)::dup2(null, 2);
      }
    }
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  (void)::setpgid(pid, pid);  // also here: no race with a signal forwarded to the group
  set_waited_child(pid);
  int status = 0;
  pid_t r;
  do {
    r = ::waitpid(pid, &status, 0);
  } while (r < 0 && errno == EINTR);
  set_waited_child(0);
  ChildResult out;
  out.interrupted = take_forwarded_signal();
  if (r == pid && WIFEXITED(status)) out.exit_code = WEXITSTATUS(status);
  if (r == pid && WIFSIGNALED(status)) out.term_signal = WTERMSIG(status);
  return out;
}

}  // namespace cf
