#include "models/powertrain.hpp"

#include <algorithm>

namespace cf {

namespace {
// Largest P_e = V_oc I - I^2 (R_b + R_conn) with I <= I_dis,max and
// V_b = V_oc - I R_b >= V_min. P_e rises with I up to V_oc / 2(R_b + R_conn).
double power_limit(const BatteryPack& pack, double voc, double r) {
  const double i_v = r > 0.0 ? (voc - pack.voltage_min_V) / r : pack.discharge_current_max_A;
  const double i = std::max(0.0, std::min(pack.discharge_current_max_A, i_v));
  const double r_tot = r + pack.connection_resistance_ohm;
  const double ii = r_tot > 0.0 ? std::min(i, voc / (2.0 * r_tot)) : i;
  return voc * ii - ii * ii * r_tot;
}
}  // namespace

double discharge_power_limit_W(const BatteryPack& pack, double soc) {
  return power_limit(pack, pack.voc_V.clamped(soc), pack.r_dis_ohm.clamped(soc));
}

double discharge_power_floor_W(const BatteryPack& pack) {
  // Interpolated values stay within the breakpoint values, and the limit
  // falls with lower V_oc and higher R: the worst pair bounds it from below.
  const auto& voc = pack.voc_V.values();
  const auto& r = pack.r_dis_ohm.values();
  return power_limit(pack, *std::min_element(voc.begin(), voc.end()), *std::max_element(r.begin(), r.end()));
}

}  // namespace cf
