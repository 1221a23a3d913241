// How much memory a run may take, and the refusal when its estimate is over.
//
// The bound (bytes) is --max-memory-GB when given, else half the memory the
// process can actually get: the least of the machine's physical memory, the
// address-space limit (ulimit -v, RLIMIT_AS) and the cgroup v2 limit
// (/sys/fs/cgroup/memory.max), so that an estimate that is off by up to 2x
// still fits. Estimates are computed from the run's sizes before any large
// allocation; the run is refused (UserError, exit 1) rather than ending in
// std::bad_alloc after minutes.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace cf {

// Memory the process can get at most, bytes (see above); 0 if unknown.
double available_memory_bytes();

// The bound: max_memory_GB * 1e9 when given (must be finite and > 0, else
// UserError on --max-memory-GB), else available_memory_bytes() / 2.
double memory_bound_bytes(std::optional<double> max_memory_GB);

// One item of an estimate: what it is and its bytes.
struct MemoryItem {
  std::string what;  // e.g. "DP cost-to-go tables (2 x 301 SOC points x 19500000 steps x 4 B)"
  double bytes = 0;
};

// Throws UserError at `where` ("--repeat"), one line: "<run>: needs about
// X GB (<largest item>, ...), over the bound of Y GB (--max-memory-GB, default
// half the available memory)" when the sum is over the bound.
void check_memory(const std::vector<MemoryItem>& items, std::optional<double> max_memory_GB,
                  const std::string& where, const std::string& run);

// "12.3 GB" (three significant digits; MB below 1 GB).
std::string format_bytes(double bytes);

}  // namespace cf
