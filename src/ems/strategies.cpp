#include "ems/strategies.hpp"

#include "core/error.hpp"

namespace cf {

const std::vector<std::string>& strategy_names() {
  static const std::vector<std::string> n = {"electric", "thermostat", "follower", "fuzzy", "tuned", "fuzzy_state", "tuned_state", "ecms", "dp"};
  return n;
}

std::string strategy_name(StrategyKind k) { return strategy_names()[static_cast<std::size_t>(k)]; }

StrategyKind parse_strategy(const std::string& name) {
  const auto& n = strategy_names();
  for (std::size_t i = 0; i < n.size(); ++i)
    if (n[i] == name) return static_cast<StrategyKind>(i);
  std::string list;
  for (const auto& s : n) list += (list.empty() ? "" : ", ") + s;
  throw UserError("--strategy", "\"" + name + "\": unknown strategy (available: " + list + ")");
}

}  // namespace cf
