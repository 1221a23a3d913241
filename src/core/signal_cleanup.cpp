#include "core/signal_cleanup.hpp"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstring>
#include <mutex>

namespace cf {

namespace {

// 64 slots: calforge writes at most a few files at once (one per thread).
constexpr std::size_t kSlots = 64;
constexpr std::size_t kPathMax = 4096;

enum SlotState : int { kFree = 0, kFilling = 1, kLive = 2 };

struct Slot {
  std::atomic<int> state{kFree};
  char path[kPathMax];
};

std::array<Slot, kSlots> g_slots;
std::atomic<pid_t> g_child{0};
volatile sig_atomic_t g_forwarded = 0;
std::once_flag g_installed;

extern "C" void on_fatal_signal(int sig) {
  const int saved = errno;
  for (Slot& s : g_slots) {
    if (s.state.load(std::memory_order_acquire) == kLive) (void)::unlink(s.path);
  }
  const pid_t child = g_child.load();
  if (child > 0) {
    (void)::kill(-child, SIGINT);  // the child's process group: its own clean stop (Python: KeyboardInterrupt)
    g_forwarded = sig;
    errno = saved;
    return;
  }
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  (void)::sigaction(sig, &dfl, nullptr);
  (void)::raise(sig);  // delivered on return: the handler blocks it until then
  errno = saved;
}

void install() {
  for (int sig : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0) continue;
    // Leave an ignored signal ignored (nohup, a parent that ignores SIGINT) and
    // a handler some command installed itself.
    if (old.sa_handler != SIG_DFL) continue;
    struct sigaction sa {};
    sa.sa_handler = on_fatal_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    (void)::sigaction(sig, &sa, nullptr);
  }
}

}  // namespace

int register_temp_file(const std::filesystem::path& temp) {
  std::call_once(g_installed, install);
  const std::string& p = temp.native();
  if (p.size() >= kPathMax) return -1;
  for (std::size_t i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_slots[i].state.compare_exchange_strong(expected, kFilling)) {
      std::memcpy(g_slots[i].path, p.c_str(), p.size() + 1);
      g_slots[i].state.store(kLive, std::memory_order_release);
      return static_cast<int>(i);
    }
  }
  return -1;
}

void unregister_temp_file(int slot) {
  if (slot >= 0 && static_cast<std::size_t>(slot) < kSlots) g_slots[slot].state.store(kFree);
}

void set_waited_child(pid_t pid) {
  std::call_once(g_installed, install);
  g_child.store(pid);
}

int take_forwarded_signal() {
  const int s = g_forwarded;
  g_forwarded = 0;
  return s;
}

}  // namespace cf
