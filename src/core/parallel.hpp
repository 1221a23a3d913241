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
//
// parallel_phases_blocks: two such loops in a row on ONE set of threads, the
// second starting only when every block of the first is done (a barrier):
// for a short job whose second loop reads what the first wrote, one thread
// start instead of two. An exception in the first phase skips the second.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace cf {

namespace detail {

// One loop's share of blocks, handed out through `next`; the first exception
// is kept in `error` and stops the handing out.
struct BlockLoop {
  std::size_t n, block, n_blocks;
  std::atomic<std::size_t> next{0};
  BlockLoop(std::size_t n_, std::size_t block_)
      : n(n_), block(std::max<std::size_t>(1, block_)), n_blocks((n_ + block - 1) / block) {}
};
struct PoolError {
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mutex;
  void set() {
    std::lock_guard<std::mutex> lock(mutex);
    if (!error) error = std::current_exception();
    failed = true;
  }
};
template <class Fn>
void run_blocks(BlockLoop& loop, PoolError& err, Fn& fn) {
  for (std::size_t b; !err.failed.load(std::memory_order_relaxed) && (b = loop.next.fetch_add(1)) < loop.n_blocks;) {
    try {
      fn(b * loop.block, std::min(loop.n, (b + 1) * loop.block));
    } catch (...) {
      err.set();
    }
  }
}
// Runs worker() on `count` threads, the caller included.
template <class Worker>
void run_pool(unsigned count, Worker& worker) {
  std::vector<std::thread> pool;
  pool.reserve(count - 1);
  for (unsigned t = 1; t < count; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}
inline unsigned pool_size(unsigned threads, std::size_t most_blocks) {
  return static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(threads, most_blocks)));
}

}  // namespace detail

template <class Fn>
void parallel_for_blocks(std::size_t n, std::size_t block, unsigned threads, Fn&& fn) {
  detail::BlockLoop loop(n, block);
  detail::PoolError err;
  auto worker = [&] { detail::run_blocks(loop, err, fn); };
  detail::run_pool(detail::pool_size(threads, loop.n_blocks), worker);
  if (err.error) std::rethrow_exception(err.error);
}

template <class Fn1, class Fn2>
void parallel_phases_blocks(std::size_t n1, std::size_t block1, Fn1&& fn1, std::size_t n2, std::size_t block2,
                            Fn2&& fn2, unsigned threads) {
  detail::BlockLoop first(n1, block1), second(n2, block2);
  detail::PoolError err;
  const unsigned count = detail::pool_size(threads, std::max(first.n_blocks, second.n_blocks));
  // A counting barrier: every thread arrives after its share of phase 1,
  // also after an exception, so no thread can wait forever.
  std::mutex m;
  std::condition_variable cv;
  unsigned arrived = 0;
  auto worker = [&] {
    detail::run_blocks(first, err, fn1);
    {
      std::unique_lock<std::mutex> lock(m);
      if (++arrived == count) cv.notify_all();
      else cv.wait(lock, [&] { return arrived == count; });
    }
    detail::run_blocks(second, err, fn2);
  };
  detail::run_pool(count, worker);
  if (err.error) std::rethrow_exception(err.error);
}

template <class Fn>
void parallel_for(std::size_t n, unsigned threads, Fn&& fn) {
  parallel_for_blocks(n, 1, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) fn(i);
  });
}

}  // namespace cf
