#include "ev/sim_memory.hpp"

#include <cmath>
#include <string>

#include "ev/ev_sim.hpp"

namespace cf {

std::vector<MemoryItem> ev_sim_memory(const Cycle& cycle, double dt_s, bool trace) {
  const double span = cycle.size() < 2 ? 0.0 : cycle.time_s.back() - cycle.time_s.front();
  const double steps = dt_s > 0 ? std::floor(span / dt_s + 1e-9) + 1 : 0.0;
  const double d = sizeof(double);
  const std::string n = std::to_string(static_cast<long long>(steps)) + " steps";
  std::vector<MemoryItem> items;
  items.push_back({"resampled cycle (" + n + ")", 3 * d * steps});
  if (trace) {
    // SimTrace holds only std::vector<double> series.
    constexpr std::size_t kSeries = sizeof(SimTrace) / sizeof(std::vector<double>);
    static_assert(sizeof(SimTrace) % sizeof(std::vector<double>) == 0, "SimTrace holds only vector<double> series");
    items.push_back({"trace (" + std::to_string(kSeries) + " series x " + n + ", 3 copies)",
                     3.0 * static_cast<double>(kSeries) * d * steps});
  }
  return items;
}

}  // namespace cf
