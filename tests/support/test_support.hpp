// Shared helpers for the test suite: one closeness rule, temp folders, running
// the calforge binary.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace cf::test {

// |actual - expected| <= abs_tol + rel_tol * |expected|. Prints both values
// with 17 digits and the difference on failure.
::testing::AssertionResult IsClose(double actual, double expected, double abs_tol,
                                   double rel_tol = 0.0);
#define CF_EXPECT_CLOSE(actual, expected, abs_tol) \
  EXPECT_TRUE(::cf::test::IsClose((actual), (expected), (abs_tol)))
#define CF_EXPECT_CLOSE_REL(actual, expected, rel_tol) \
  EXPECT_TRUE(::cf::test::IsClose((actual), (expected), 0.0, (rel_tol)))

// A fresh empty folder under the system temp dir, removed on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Writes text to a file (creating folders).
void write_text(const std::filesystem::path& file, const std::string& text);
std::string read_text(const std::filesystem::path& file);

// Source tree paths.
std::filesystem::path source_dir();
std::filesystem::path calib_dir();
std::filesystem::path test_data_dir();

struct RunResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};
// Runs `command` through /bin/sh, capturing stdout and stderr.
RunResult run_shell(const std::string& command);
#ifdef CF_CALFORGE_EXE
// Runs the calforge binary with `args` (already shell-quoted where needed).
inline RunResult run_calforge(const std::string& args) {
  return run_shell(std::string("'") + CF_CALFORGE_EXE + "' " + args);
}
#endif
// Single-quotes a string for /bin/sh.
std::string shell_quote(const std::string& s);

}  // namespace cf::test
