// Faults of issue 22 on the disk: a full disk (a 300 kB tmpfs) is exit 1 with
// one line naming the errno, never a crash in HDF5's shutdown; kill -9 at each
// temporary file of `regen build` leaves every finished file complete and the
// next run removes the stale temporary files; SIGTERM/SIGINT while a file is
// written remove its temporary file.
#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/hdf5_io.hpp"
#include "integration/faults_support.hpp"

namespace cf {
namespace {
namespace fs = std::filesystem;
using test::shell_quote;

std::string ev_config() { return (test::calib_dir() / "ev_thesis.toml").string(); }

TEST(FaultsDisk, FullDiskDuringHdf5WriteIsExitOneWithOneLine) {
  test::SmallDisk disk("300k");
  if (!disk.ok()) GTEST_SKIP() << disk.why();
  const fs::path out = disk.path() / "o";
  const auto r = test::run_calforge("regen build --config " + shell_quote(ev_config()) + " --out " +
                                    shell_quote(out.string()));
  EXPECT_EQ(r.exit_code, 1) << r.err;  // was 139: SIGSEGV in H5_term_library at exit
  EXPECT_EQ(test::count_lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("ev_thesis.h5: cannot write file: No space left on device"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "ev_thesis.h5"));
  EXPECT_TRUE(test::temp_files(out).empty());
}

TEST(FaultsDisk, FullDiskDuringTextWriteNamesTheErrno) {
  test::SmallDisk disk("64k");
  if (!disk.ok()) GTEST_SKIP() << disk.why();
  {  // fill the disk
    std::ofstream fill(disk.path() / "fill", std::ios::binary);
    const std::string block(4096, 'x');
    for (int i = 0; i < 64 && fill; ++i) fill.write(block.data(), static_cast<std::streamsize>(block.size()));
  }
  try {
    write_file_atomic(disk.path() / "summary.txt", std::string(100000, 'y'));
    FAIL() << "no error on a full disk";
  } catch (const UserError& e) {
    EXPECT_STREQ(e.what(), (disk.path() / "summary.txt").generic_string().append(
                               ": cannot write file: No space left on device").c_str());
  }
  EXPECT_FALSE(fs::exists(disk.path() / "summary.txt"));
  EXPECT_TRUE(test::temp_files(disk.path()).empty());
}

// Waits for the n-th (0-based) creation of a temporary file in `dir` by a
// running child, then sends it `sig`. Returns false if the child ended first.
bool signal_at_temp_file(test::Child& c, const fs::path& dir, int n, int sig) {
  const int fd = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (fd < 0 || ::inotify_add_watch(fd, dir.c_str(), IN_CREATE) < 0) return false;
  int seen = 0;
  alignas(inotify_event) char buf[8192];
  while (true) {
    const ssize_t len = ::read(fd, buf, sizeof buf);
    if (len > 0) {
      for (char* p = buf; p < buf + len;) {
        const auto* ev = reinterpret_cast<const inotify_event*>(p);
        if (ev->len > 0 && std::string(ev->name).find(".tmp-") != std::string::npos && seen++ == n) {
          ::kill(c.pid, sig);
          ::close(fd);
          return true;
        }
        p += sizeof(inotify_event) + ev->len;
      }
      continue;
    }
    int status = 0;
    if (::waitpid(c.pid, &status, WNOHANG) == c.pid) {  // ended before: nothing to signal
      c.pid = -1;
      ::close(fd);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

TEST(FaultsDisk, KillNineAtEachTempFileOfRegenBuildLeavesFinishedFilesComplete) {
  test::TempDir ref;
  const auto r = test::run_calforge("regen build --config " + shell_quote(ev_config()) + " --out " +
                                    shell_quote(ref.path().string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> finals;
  for (const auto& e : fs::directory_iterator(ref.path())) finals.push_back(e.path().filename().string());
  ASSERT_EQ(finals.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE("kill -9 at temporary file #" + std::to_string(k));
    test::TempDir logs, out;
    test::Child c = test::start_calforge({"regen", "build", "--config", ev_config(), "--out", out.path().string()},
                                         logs.path());
    const bool killed = signal_at_temp_file(c, out.path(), k, SIGKILL);
    if (killed) {
      const int st = c.wait();
      EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL);
    }
    // Every file under its real name is complete: byte for byte the reference's.
    for (const auto& f : finals) {
      if (fs::exists(out / f)) EXPECT_EQ(test::read_text(out / f), test::read_text(ref / f)) << f;
    }
    const auto stale = test::temp_files(out.path());
    // The next run into the folder removes the stale temporary files and says so.
    const auto again = test::run_calforge("regen build --config " + shell_quote(ev_config()) + " --out " +
                                          shell_quote(out.path().string()));
    ASSERT_EQ(again.exit_code, 0) << again.err;
    if (!stale.empty()) {
      EXPECT_NE(again.err.find(out.path().generic_string() + ": removed " + std::to_string(stale.size()) +
                               " stale temporary file"),
                std::string::npos)
          << again.err;
    }
    EXPECT_TRUE(test::temp_files(out.path()).empty());
    for (const auto& f : finals) EXPECT_EQ(test::read_text(out / f), test::read_text(ref / f)) << f;
  }
}

TEST(FaultsDisk, StaleTempFilesOfEndedProcessesOnlyAreRemoved) {
  test::TempDir out;
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);  // its pid names no process now
  const std::string stale = "ev_thesis.h5.tmp-" + std::to_string(dead) + "-0";
  const std::string live = "ev_thesis.h5.tmp-" + std::to_string(::getpid()) + "-3";  // this test: alive
  for (const auto& n : {stale, live, std::string("notes.tmp-x-1")}) test::write_text(out / n, "partial");
  const auto r = test::run_calforge("regen build --config " + shell_quote(ev_config()) + " --out " +
                                    shell_quote(out.path().string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::count_lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find(out.path().generic_string() + ": removed 1 stale temporary file of ended runs (" + stale + ")"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out / stale));
  EXPECT_TRUE(fs::exists(out / live));
  EXPECT_TRUE(fs::exists(out / "notes.tmp-x-1"));
}

// SIGTERM and SIGINT while the trace (tens of MB) is written: the process ends
// by the signal and its temporary file is gone.
void expect_signal_removes_temp(int sig) {
  for (int attempt = 0; attempt < 3; ++attempt) {
    test::TempDir logs, out;
    const fs::path trace = out / "trace.h5";
    test::Child c = test::start_calforge({"ems", "simulate", "--config", (test::calib_dir() / "scooter_rex.toml").string(),
                                          "--strategy", "thermostat", "--cycle", "ece15", "--repeat",
                                          std::to_string(2000 * (attempt + 1)), "--trace", trace.string()},
                                         logs.path());
    if (!signal_at_temp_file(c, out.path(), 0, sig)) continue;  // finished first: try a longer trace
    const int st = c.wait();
    if (WIFEXITED(st) && WEXITSTATUS(st) == 0) continue;  // the signal came after the rename
    EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == sig) << st << " " << test::read_text(c.err);
    EXPECT_TRUE(test::temp_files(out.path()).empty());
    EXPECT_FALSE(fs::exists(trace));
    return;
  }
  FAIL() << "the signal never arrived while the temporary file was written";
}

TEST(FaultsDisk, SigtermWhileWritingRemovesTheTempFile) { expect_signal_removes_temp(SIGTERM); }
TEST(FaultsDisk, SigintWhileWritingRemovesTheTempFile) { expect_signal_removes_temp(SIGINT); }

}  // namespace
}  // namespace cf
