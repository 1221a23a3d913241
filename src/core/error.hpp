// Errors a user can fix (bad config, bad file, bad argument) versus internal
// failures. The CLI maps UserError to exit code 1 and prints one line per
// Problem on stderr; any other exception is an internal failure (exit 2).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace cf {

// One problem in the user's input. `where` names the place: "file:line:col",
// "file:line", "file", a command-line option ("--cycle"), or empty.
// `message` names the key, the value and the rule, e.g.
// "battery.cells_series = -96: must be > 0".
struct Problem {
  std::string where;
  std::string message;
  std::string str() const { return where.empty() ? message : where + ": " + message; }
};

// "file:line:col" (line and column are 1-based; 0 leaves that part out).
std::string location(const std::filesystem::path& file, long line = 0, long column = 0);

class UserError : public std::exception {
 public:
  explicit UserError(std::vector<Problem> problems);
  UserError(std::string where, std::string message);
  const std::vector<Problem>& problems() const noexcept { return problems_; }
  // All problems, one per line.
  const char* what() const noexcept override { return text_.c_str(); }

 private:
  std::vector<Problem> problems_;
  std::string text_;
};

// Collects every problem of one input before failing, so that a user sees all
// of a file's mistakes in one run (fuzzylite's Engine::isReady habit).
class Problems {
 public:
  void add(std::string where, std::string message) {
    list_.push_back({std::move(where), std::move(message)});
  }
  void add(const Problem& p) { list_.push_back(p); }
  void append(const Problems& other) {
    list_.insert(list_.end(), other.list_.begin(), other.list_.end());
  }
  bool empty() const noexcept { return list_.empty(); }
  std::size_t size() const noexcept { return list_.size(); }
  const std::vector<Problem>& list() const noexcept { return list_; }
  // Throws UserError carrying every collected problem, if there is any.
  void throw_if_any() const {
    if (!list_.empty()) throw UserError(list_);
  }

 private:
  std::vector<Problem> list_;
};

// The user stopped a long job (Ctrl-C) after it kept its finished work; the
// CLI prints the message and exits with 130 (128 + SIGINT).
class Interrupted : public std::exception {
 public:
  explicit Interrupted(std::string message) : message_(std::move(message)) {}
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  std::string message_;
};

}  // namespace cf
