#include "models/powertrain.hpp"

#include <algorithm>

namespace cf {

namespace {
// Largest P_e with I <= I_dis,max and V_b >= V_min (plant_rint.h).
double power_limit(const BatteryPack& pack, double voc, double r) {
  return plant_rint_discharge_power_limit(voc, r, pack.connection_resistance_ohm, pack.voltage_min_V,
                                          pack.discharge_current_max_A);
}
}  // namespace

double discharge_power_limit_W(const BatteryPack& pack, double soc) {
  return power_limit(pack, pack.voc_V.clamped(soc), pack.r_dis_ohm.clamped(soc));
}

double discharge_power_limit_W(const BatteryPack& pack, double voc_V, double r_dis_ohm) {
  return power_limit(pack, voc_V, r_dis_ohm);
}

double discharge_power_floor_W(const BatteryPack& pack) {
  // Interpolated values stay within the breakpoint values, and the limit
  // falls with lower V_oc and higher R: the worst pair bounds it from below.
  const auto& voc = pack.voc_V.values();
  const auto& r = pack.r_dis_ohm.values();
  return power_limit(pack, *std::min_element(voc.begin(), voc.end()), *std::max_element(r.begin(), r.end()));
}

}  // namespace cf
