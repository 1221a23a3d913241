#include "ems/run_memory.hpp"

#include <cmath>

#include "core/cycle.hpp"
#include "ems/simulator.hpp"

namespace cf {

std::vector<MemoryItem> ems_run_memory(const ScooterModel& m, const EmsRunSize& run) {
  const Cycle c = load_cycle(run.cycle);
  const double size = static_cast<double>(c.size());
  const double repeat = std::max(1, run.repeat);
  const double samples = size + (repeat - 1) * std::max(0.0, size - 1);
  const double duration = c.size() < 2 ? 0.0 : (c.time_s.back() - c.time_s.front()) * repeat;
  const double steps = run.dt_s > 0 ? std::floor(duration / run.dt_s) + 1 : 0.0;
  const double d = sizeof(double);
  const std::string n = std::to_string(static_cast<long long>(steps)) + " steps";
  std::vector<MemoryItem> items;
  items.push_back({"cycle copies (" + std::to_string(static_cast<long long>(samples)) + " samples)",
                   2 * 3 * d * samples + 3 * d * steps});
  items.push_back({"demand profile (" + n + ")", sizeof(EmsDemandStep) * steps});
  if (run.trace) items.push_back({"trace (15 series x " + n + ", 3 copies)", 3 * 15 * d * steps});
  if (run.dp) {
    const double window = m.config.ems.soc_high - m.config.ems.soc_low;
    const double states = std::floor(window / m.config.dp.soc_step + 1e-9) + 1;
    items.push_back({"DP cost-to-go tables (2 x " + std::to_string(static_cast<long long>(states)) +
                         " SOC points x " + n + " x 4 B)",
                     2 * 4 * states * steps});
    items.push_back({"DP schedule and bounds (" + n + ")", 3 * d * steps});
  }
  return items;
}

}  // namespace cf
