#include "support/test_support.hpp"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>

namespace cf::test {
namespace fs = std::filesystem;

::testing::AssertionResult IsClose(double actual, double expected, double abs_tol, double rel_tol) {
  const double diff = std::fabs(actual - expected);
  const double tol = abs_tol + rel_tol * std::fabs(expected);
  if (std::isfinite(actual) && diff <= tol) return ::testing::AssertionSuccess();
  std::ostringstream s;
  s << std::setprecision(17) << "actual " << actual << " vs expected " << expected << ": |diff| "
    << diff << " > tolerance " << tol << " (abs " << abs_tol << ", rel " << rel_tol << ")";
  return ::testing::AssertionFailure() << s.str();
}

TempDir::TempDir() {
  static std::atomic<unsigned> n{0};
  std::random_device rd;
  path_ = fs::temp_directory_path() /
          ("calforge-test-" + std::to_string(::getpid()) + "-" + std::to_string(n++) + "-" +
           std::to_string(rd() % 100000));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void write_text(const fs::path& file, const std::string& text) {
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  out << text;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path source_dir() { return fs::path(CF_SOURCE_DIR); }
fs::path calib_dir() { return source_dir() / "calib"; }
fs::path test_data_dir() { return fs::path(CF_TEST_DATA_DIR); }

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

RunResult run_shell(const std::string& command) {
  TempDir tmp;
  const fs::path out = tmp / "stdout", err = tmp / "stderr";
  const std::string full = command + " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string());
  int status = std::system(full.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

}  // namespace cf::test
