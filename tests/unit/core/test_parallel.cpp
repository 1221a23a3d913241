// core/parallel.hpp: every index is visited once whatever the thread count,
// the second phase sees all of the first, and exceptions reach the caller
// without a thread left waiting.
#include "core/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace {

TEST(Parallel, BlocksVisitEveryIndexOnceForAnyThreadCount) {
  for (unsigned threads : {1u, 2u, 7u}) {
    for (std::size_t block : {1u, 3u, 64u}) {
      std::vector<int> hits(101, 0);
      cf::parallel_for_blocks(hits.size(), block, threads, [&](std::size_t b, std::size_t e) {
        ASSERT_LE(e - b, block);
        for (std::size_t i = b; i < e; ++i) ++hits[i];
      });
      for (int h : hits) EXPECT_EQ(h, 1) << "threads " << threads << " block " << block;
    }
  }
}

TEST(Parallel, SecondPhaseSeesEveryWriteOfTheFirst) {
  for (unsigned threads : {1u, 2u, 5u}) {
    std::vector<double> a(1000, 0.0), b(250, 0.0);
    cf::parallel_phases_blocks(
        a.size(), 7,
        [&](std::size_t i0, std::size_t i1) {
          for (std::size_t i = i0; i < i1; ++i) a[i] = static_cast<double>(i);
        },
        b.size(), 3,
        [&](std::size_t j0, std::size_t j1) {
          // Each b[j] reads four slots of a that other threads may have written.
          for (std::size_t j = j0; j < j1; ++j) b[j] = a[4 * j] + a[4 * j + 1] + a[4 * j + 2] + a[4 * j + 3];
        },
        threads);
    for (std::size_t j = 0; j < b.size(); ++j) EXPECT_EQ(b[j], static_cast<double>(16 * j + 6)) << "threads " << threads;
  }
}

TEST(Parallel, ExceptionInTheFirstPhaseSkipsTheSecondAndReachesTheCaller) {
  for (unsigned threads : {1u, 2u, 4u}) {
    std::atomic<int> second{0};
    EXPECT_THROW(cf::parallel_phases_blocks(
                     50, 1,
                     [&](std::size_t i, std::size_t) {
                       if (i == 17) throw std::runtime_error("phase one");
                     },
                     50, 1, [&](std::size_t, std::size_t) { ++second; }, threads),
                 std::runtime_error);
    EXPECT_EQ(second.load(), 0) << "threads " << threads;
  }
}

TEST(Parallel, ExceptionInTheSecondPhaseReachesTheCaller) {
  EXPECT_THROW(cf::parallel_phases_blocks(
                   10, 1, [](std::size_t, std::size_t) {}, 10, 2,
                   [](std::size_t b, std::size_t) {
                     if (b == 4) throw std::runtime_error("phase two");
                   },
                   2),
               std::runtime_error);
}

}  // namespace
