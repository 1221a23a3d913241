#include "regen/regen_memory.hpp"

#include <algorithm>
#include <cstdint>
#include <string>

namespace cf {

namespace {
std::string count(double n) { return std::to_string(static_cast<long long>(n)); }
}  // namespace

std::vector<MemoryItem> regen_build_memory(const RegenProblem& pb, RegenMethod method, bool soc_coupling) {
  const double n_soc = static_cast<double>(pb.soc_pct.size());
  const double n_speed = static_cast<double>(pb.speed_rpm.size());
  const double n_torque = static_cast<double>(pb.torque_Nm.size());
  const double cells = n_soc * n_speed;
  const double d = sizeof(double);
  const std::string grid = count(n_soc) + " x " + count(n_speed) + " cells";
  std::vector<MemoryItem> items;
  items.push_back({"motor P_e table (" + count(n_speed) + " speeds x " + count(n_torque) + " torques x 8 B)",
                   d * n_speed * n_torque});
  items.push_back({"sweep records (" + grid + ")",
                   cells * (sizeof(std::uint32_t) + d + sizeof(RegenPoint) + sizeof(RegenBinding))});
  items.push_back({"final table (" + grid + ")", cells * (d + sizeof(RegenPoint) + sizeof(RegenBinding))});
  if (method != RegenMethod::kGrid) items.push_back({"refined cells (" + grid + ")", cells * 2 * sizeof(RefinedCell)});
  if (method == RegenMethod::kSmooth) {
    // The NLP of smooth.cpp: one variable per cell, speed-neighbour step
    // constraints, the Hessian's diagonal and neighbour terms.
    const double m = 2 * n_soc * std::max(0.0, n_speed - 1);
    const double nnz = cells + 2 * m + cells + n_soc * std::max(0.0, n_speed - 1) +
                       (soc_coupling ? std::max(0.0, n_soc - 1) * n_speed : 0.0);
    double bytes = 40 * d * (cells + m) + 10 * (d + 2 * sizeof(int)) * nnz;
    if (soc_coupling) bytes += d * cells * n_speed;
    items.push_back({"smooth NLP in Ipopt (" + count(cells) + " variables, " + count(m) + " constraints)", bytes});
  }
  items.push_back({"output tables (11 datasets x " + grid + ", 3 copies)", 11 * 36 * cells});
  return items;
}

}  // namespace cf
