// core/atomic_file: the errno of a failing write, the stale temporary files of
// ended processes (removed) and of living ones (kept).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "support/test_support.hpp"

namespace cf {
namespace {
namespace fs = std::filesystem;

TEST(AtomicFile, WriteFailureNamesTheErrno) {
  test::TempDir d;
  test::write_text(d / "plain", "x");
  try {
    write_file_atomic(d / "plain" / "out.txt", "text");  // a file as the folder
    FAIL() << "no error";
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), (d / "plain" / "out.txt").generic_string() + ": cannot write file: Not a directory");
  }
}

TEST(AtomicFile, WritesAndLeavesNoTemporary) {
  test::TempDir d;
  write_file_atomic(d / "a.txt", "hello\n");
  EXPECT_EQ(test::read_text(d / "a.txt"), "hello\n");
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(d.path())) n += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(n, 1u);
}

pid_t dead_pid() {
  const pid_t p = ::fork();
  if (p == 0) ::_exit(0);
  ::waitpid(p, nullptr, 0);
  return p;
}

TEST(AtomicFile, RemovesStaleTempsOfEndedProcessesOnly) {
  test::TempDir d;
  const std::string dead = std::to_string(dead_pid());
  const std::vector<std::string> removed = {"a.h5.tmp-" + dead + "-0", "b.txt.tmp-" + dead + "-12"};
  const std::vector<std::string> kept = {
      "c.h5.tmp-" + std::to_string(::getpid()) + "-0",  // this process: alive
      "d.h5.tmp-1-0",                                   // init: alive
      "e.tmp-" + dead,                                  // no counter: not ours
      "f.tmp-" + dead + "-x",                           // not a number
      ".tmp-" + dead + "-0",                            // no name
      "g.h5"};
  for (const auto& n : removed) test::write_text(d / n, "partial");
  for (const auto& n : kept) test::write_text(d / n, "keep");
  EXPECT_EQ(remove_stale_temps(d.path()), 2u);
  for (const auto& n : removed) EXPECT_FALSE(fs::exists(d / n)) << n;
  for (const auto& n : kept) EXPECT_TRUE(fs::exists(d / n)) << n;
  test::write_text(d / removed[0], "again");
  EXPECT_EQ(remove_stale_temps(d.path()), 0u);  // once per folder and process
}

}  // namespace
}  // namespace cf
