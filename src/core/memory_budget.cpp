#include "core/memory_budget.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/error.hpp"

namespace cf {

double available_memory_bytes() {
  double avail = 0;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) avail = static_cast<double>(pages) * static_cast<double>(page);
  auto take = [&avail](double limit) {
    if (limit > 0 && (avail <= 0 || limit < avail)) avail = limit;
  };
  struct rlimit rl {};
  if (::getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) take(static_cast<double>(rl.rlim_cur));
  std::ifstream cg("/sys/fs/cgroup/memory.max");
  std::string v;
  if (cg >> v && v != "max") {
    try {
      take(std::stod(v));
    } catch (...) {  // unreadable: ignored
    }
  }
  return avail;
}

double memory_bound_bytes(std::optional<double> max_memory_GB) {
  if (max_memory_GB) {
    if (!std::isfinite(*max_memory_GB) || !(*max_memory_GB > 0))
      throw UserError("--max-memory-GB", std::to_string(*max_memory_GB) + ": must be finite and > 0");
    return *max_memory_GB * 1e9;
  }
  return available_memory_bytes() / 2;
}

std::string format_bytes(double bytes) {
  char buf[48];
  if (bytes >= 1e9) std::snprintf(buf, sizeof buf, "%.3g GB", bytes / 1e9);
  else std::snprintf(buf, sizeof buf, "%.3g MB", bytes / 1e6);
  return buf;
}

void check_memory(const std::vector<MemoryItem>& items, std::optional<double> max_memory_GB,
                  const std::string& where, const std::string& run) {
  const double bound = memory_bound_bytes(max_memory_GB);
  double total = 0;
  for (const auto& i : items) total += i.bytes;
  if (bound <= 0 || total <= bound) return;
  std::vector<MemoryItem> sorted = items;
  std::sort(sorted.begin(), sorted.end(), [](const MemoryItem& a, const MemoryItem& b) { return a.bytes > b.bytes; });
  std::string parts;
  for (const auto& i : sorted) {
    if (i.bytes < 0.01 * total) break;
    parts += (parts.empty() ? "" : "; ") + i.what + ": " + format_bytes(i.bytes);
  }
  throw UserError(where, run + " needs about " + format_bytes(total) + " of memory (" + parts + "), over the bound of " +
                             format_bytes(bound) +
                             (max_memory_GB ? std::string(" (--max-memory-GB)")
                                            : std::string(" (half the available memory; --max-memory-GB sets it)")));
}

}  // namespace cf
