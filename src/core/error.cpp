#include "core/error.hpp"

namespace cf {

std::string location(const std::filesystem::path& file, long line, long column) {
  std::string s = file.generic_string();
  if (line > 0) {
    s.append(":").append(std::to_string(line));
    if (column > 0) s.append(":").append(std::to_string(column));
  }
  return s;
}

static std::string join(const std::vector<Problem>& ps) {
  std::string t;
  for (const auto& p : ps) {
    if (!t.empty()) t += '\n';
    t += p.str();
  }
  return t;
}

UserError::UserError(std::vector<Problem> problems)
    : problems_(std::move(problems)), text_(join(problems_)) {}

UserError::UserError(std::string where, std::string message)
    : UserError(std::vector<Problem>{{std::move(where), std::move(message)}}) {}

}  // namespace cf
