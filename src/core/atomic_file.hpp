// Crash-safe output: everything calforge writes goes first to a temporary file
// in the destination's folder, is flushed to disk, and is renamed over the
// destination only when complete. A crash or an error never leaves a partial
// file where a good one was.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace cf {

// A temporary path beside `target` ("<target>.tmp-<pid>-<n>"); the file is not
// created. Removed by the destructor unless commit() succeeded, and by the
// SIGINT/SIGTERM handler of core/signal_cleanup while it exists. The first
// TempPath in a folder removes the stale temporary files of ended processes
// there (remove_stale_temps).
class TempPath {
 public:
  explicit TempPath(const std::filesystem::path& target);
  ~TempPath();
  TempPath(const TempPath&) = delete;
  TempPath& operator=(const TempPath&) = delete;

  const std::filesystem::path& path() const noexcept { return temp_; }
  const std::filesystem::path& target() const noexcept { return target_; }
  // fsync the temporary file, rename it onto the target, fsync the folder.
  // Throws UserError (naming the target) if that fails.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
  int slot_ = -1;  // core/signal_cleanup registration
};

// Removes the temporary files "<name>.tmp-<pid>-<n>" in `dir` whose process
// <pid> no longer exists (left by kill -9, a power cut, an old calforge), and
// says so in one line on stderr ("<dir>: removed N stale temporary files of
// ended runs (first: <file>)"). Files of living processes are kept. Runs once
// per folder and process (later calls return 0 at once); errors are ignored
// (the folder's checks report them). Returns how many files were removed.
std::size_t remove_stale_temps(const std::filesystem::path& dir);

// Writes `content` to `target` atomically (TempPath + commit). A failing
// write names the errno text ("cannot write file: No space left on device").
void write_file_atomic(const std::filesystem::path& target, std::string_view content);

// Creates `dir` (and parents) if needed and checks that a file can be created
// in it; throws UserError naming the folder and the reason otherwise.
void ensure_writable_dir(const std::filesystem::path& dir);

// The checks of ensure_writable_dir that need no change on disk: `dir` is a
// folder or can be made one (its nearest existing ancestor is a writable
// folder). Commands call it before long computations, so a bad --out fails
// at once; ensure_writable_dir still runs when the files are written. Both
// remove the folder's stale temporary files (remove_stale_temps).
void check_output_dir(const std::filesystem::path& dir);

// Reads a whole file; throws UserError naming the file if it cannot.
std::string read_file(const std::filesystem::path& file);

}  // namespace cf
