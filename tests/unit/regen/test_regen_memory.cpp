// The regen build's memory estimate (regen/regen_memory.hpp): what it counts
// and how it scales, and the refusal it leads to.
#include "regen/regen_memory.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "unit/regen/thesis_fixture.hpp"

namespace cf {
namespace {

double total(const std::vector<MemoryItem>& items) {
  double t = 0;
  for (const auto& i : items) {
    EXPECT_GT(i.bytes, 0) << i.what;
    t += i.bytes;
  }
  return t;
}

TEST(RegenMemory, CountsTheMotorTableAndEveryCellRecord) {
  const RegenProblem& pb = test::thesis().problem;  // 21 SOC x 171 speeds, 511 torques
  const auto items = regen_build_memory(pb, RegenMethod::kGrid, false);
  ASSERT_FALSE(items.empty());
  // The motor table alone: 171 x 511 doubles.
  EXPECT_EQ(items.front().bytes, 8.0 * 171 * 511);
  EXPECT_NE(items.front().what.find("171 speeds x 511 torques"), std::string::npos) << items.front().what;
  // Every per-cell item is at least one RegenPoint per cell.
  const double cells = 21.0 * 171;
  EXPECT_GE(items[1].bytes, cells * sizeof(RegenPoint));
  // A few MB for the shipped grid: far under any bound.
  EXPECT_LT(total(items), 2e7);
  EXPECT_GT(total(items), 8.0 * 171 * 511 + 2 * cells * sizeof(RegenPoint));
}

TEST(RegenMemory, MethodsCostMoreInOrderAndSocCouplingAddsTheBand) {
  const RegenProblem& pb = test::thesis().problem;
  const double grid = total(regen_build_memory(pb, RegenMethod::kGrid, false));
  const double refined = total(regen_build_memory(pb, RegenMethod::kRefined, false));
  const double smooth = total(regen_build_memory(pb, RegenMethod::kSmooth, false));
  const double coupled = total(regen_build_memory(pb, RegenMethod::kSmooth, true));
  EXPECT_LT(grid, refined);
  EXPECT_LT(refined, smooth);
  // The banded factor: cells x n_speed doubles at least.
  EXPECT_GE(coupled - smooth, 8.0 * 21 * 171 * 171);
}

TEST(RegenMemory, ScalesWithTheGridAndIsRefusedOverTheBound) {
  RegenProblem pb = test::thesis().problem;
  const double base = total(regen_build_memory(pb, RegenMethod::kGrid, false));
  // 1701 speeds instead of 171: every item of the grid method is linear in
  // the speed count.
  pb.speed_rpm = Axis::range(0.0, 8500.0, 5.0, "speed");  // 1701 speeds
  const double fine = total(regen_build_memory(pb, RegenMethod::kGrid, false));
  EXPECT_NEAR(fine / base, 1701.0 / 171.0, 1e-9);
  // 0.001 GB is below the shipped grid's estimate: refused, naming the run.
  try {
    check_memory(regen_build_memory(test::thesis().problem, RegenMethod::kGrid, false), 0.001, "ev_thesis.toml",
                 "regen build (grid)");
    FAIL() << "not refused";
  } catch (const UserError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("regen build (grid) needs about"), std::string::npos) << m;
    EXPECT_NE(m.find("over the bound of 1 MB (--max-memory-GB)"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(check_memory(regen_build_memory(test::thesis().problem, RegenMethod::kSmooth, true), 1.0,
                               "ev_thesis.toml", "regen build (smooth)"));
}

}  // namespace
}  // namespace cf
