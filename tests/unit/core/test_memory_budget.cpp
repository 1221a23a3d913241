// core/memory_budget: the bound and the one-line refusal.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/memory_budget.hpp"

namespace cf {
namespace {

TEST(MemoryBudget, BoundIsTheOptionOrHalfTheAvailableMemory) {
  EXPECT_DOUBLE_EQ(memory_bound_bytes(2.5), 2.5e9);
  EXPECT_GT(available_memory_bytes(), 0.0);
  EXPECT_DOUBLE_EQ(memory_bound_bytes(std::nullopt), available_memory_bytes() / 2);
  EXPECT_THROW(memory_bound_bytes(0.0), UserError);
  EXPECT_THROW(memory_bound_bytes(-1.0), UserError);
}

TEST(MemoryBudget, RefusalNamesTheTotalTheLargestItemsAndTheBound) {
  const std::vector<MemoryItem> items = {{"small", 1e6}, {"tables", 3e9}, {"trace", 2e9}};
  EXPECT_NO_THROW(check_memory(items, 6.0, "--repeat", "the run"));
  try {
    check_memory(items, 4.0, "--repeat", "the run");
    FAIL() << "not refused";
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--repeat: the run needs about 5 GB of memory (tables: 3 GB; trace: 2 GB), over the bound of 4 GB "
              "(--max-memory-GB)");
  }
  EXPECT_EQ(format_bytes(1.234e6), "1.23 MB");
}

}  // namespace
}  // namespace cf
