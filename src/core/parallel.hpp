// parallel_for: runs fn(i) for i in [0, n) on `threads` threads (the caller
// included), handing out indices through a shared counter. fn must write
// only to its own i's slots; then the result does not depend on the thread
// count. An exception in any fn is rethrown in the caller after all threads
// finished (the first one wins; remaining indices are skipped).
//
// parallel_for_blocks: the same over contiguous blocks [begin, end) of at
// most `block` indices, fn(begin, end). For loops whose items are small and
// write neighbouring array slots: a thread owns a whole block, so two threads
// do not write the same cache lines (false sharing) and the counter is
// touched once per block instead of once per item.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace cf {

template <class Fn>
void parallel_for_blocks(std::size_t n, std::size_t block, unsigned threads, Fn&& fn) {
  block = std::max<std::size_t>(1, block);
  const std::size_t n_blocks = (n + block - 1) / block;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (std::size_t b; !failed.load(std::memory_order_relaxed) && (b = next.fetch_add(1)) < n_blocks;) {
      try {
        fn(b * block, std::min(n, (b + 1) * block));
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  const unsigned count = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(threads, n_blocks)));
  std::vector<std::thread> pool;
  pool.reserve(count - 1);
  for (unsigned t = 1; t < count; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

template <class Fn>
void parallel_for(std::size_t n, unsigned threads, Fn&& fn) {
  parallel_for_blocks(n, 1, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) fn(i);
  });
}

}  // namespace cf
