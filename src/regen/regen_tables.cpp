#include "regen/regen_tables.hpp"

#include <algorithm>
#include <array>
#include <sstream>

#include "core/config.hpp"
#include "core/format.hpp"

namespace cf {

namespace {
const char* kBindingCodes =
    "0 interior optimum, 1 motor torque limit, 2 charge-current limit, 3 terminal-voltage limit, "
    "4 SOC above regen limit, 5 end of torque grid, 6 zero speed";
}

TableSet regen_table_set(const std::string& name, const RegenProblem& pb, const RegenSweep& s,
                         const Provenance& provenance) {
  TableSet set;
  set.name = name;
  set.description = "Optimal regenerative-braking torque (grid sweep of J = P_reg + alpha, SPEC A.10)";
  set.provenance = provenance;
  const TableAxis soc{"soc_pct", "%", "battery state of charge", pb.soc_pct.values()};
  const TableAxis speed{"motor_speed_rpm", "rpm", "motor speed", pb.speed_rpm.values()};
  auto map = [&](std::string tname, std::string unit, std::string desc, auto&& value_of) {
    Table t;
    t.name = std::move(tname);
    t.unit = std::move(unit);
    t.description = std::move(desc);
    t.axes = {soc, speed};
    t.values.resize(s.n_soc * s.n_speed);
    for (std::size_t c = 0; c < t.values.size(); ++c) t.values[c] = value_of(c);
    t.attributes["method"] = "grid";
    set.tables.push_back(std::move(t));
    return &set.tables.back();
  };
  Table* tau = map("regen_torque_opt_Nm", "N*m", "optimal regen torque tau*(SOC, motor speed)",
                   [&](std::size_t c) { return s.torque_Nm[c]; });
  tau->attributes["sign_convention"] = "magnitude of the braking (generating) torque, >= 0";
  tau->attributes["ecu"] = "yes";
  tau->attributes["torque_step_Nm"] = num(pb.torque_Nm.size() > 1 ? pb.torque_Nm[1] - pb.torque_Nm[0] : 0, 17);
  map("regen_objective_W", "W", "J* = P_reg + alpha at tau* (alpha = -1e9 if inadmissible)",
      [&](std::size_t c) { return s.optimum[c].objective_W; });
  map("regen_charge_current_A", "A", "battery charge current at tau* (> 0 charging)",
      [&](std::size_t c) { return s.optimum[c].current_A; });
  map("regen_terminal_voltage_V", "V", "battery terminal voltage at tau*",
      [&](std::size_t c) { return s.optimum[c].terminal_V; });
  map("regen_power_terminal_W", "W", "power into the battery terminals V_b*I at tau*",
      [&](std::size_t c) { return s.optimum[c].p_terminal_W; });
  map("regen_power_stored_W", "W", "power stored V_oc*I*eta_b at tau*",
      [&](std::size_t c) { return s.optimum[c].p_stored_W; });
  Table* bind = map("regen_binding_limit", "-", "what stops tau* from rising (code)",
                    [&](std::size_t c) { return static_cast<double>(s.binding[c]); });
  bind->attributes["codes"] = kBindingCodes;

  Table g;
  g.name = "motor_gen_torque_max_Nm";
  g.unit = "N*m";
  g.description = "motor generating-torque limit (magnitude)";
  g.axes = {speed};
  for (double rpm : pb.speed_rpm.values()) g.values.push_back(gen_torque_max(pb.motor, rpm * config::kRpmToRadPerS));
  g.attributes["ecu"] = "yes";
  set.tables.push_back(std::move(g));
  return set;
}

TableSet ecu_subset(const TableSet& set) {
  TableSet out = set;
  out.tables.clear();
  for (const auto& t : set.tables) {
    auto it = t.attributes.find("ecu");
    if (it != t.attributes.end() && it->second == "yes") out.tables.push_back(t);
  }
  return out;
}

std::string regen_summary(const RegenProblem& pb, const RegenSweep& s) {
  std::ostringstream o;
  o << "regen grid: " << s.n_soc << " SOC x " << s.n_speed << " speed x " << s.n_torque
    << " torque = " << s.n_soc * s.n_speed * s.n_torque << " points; SOC " << num(pb.soc_pct.front()) << ".."
    << num(pb.soc_pct.back()) << " %, speed " << num(pb.speed_rpm.front()) << ".." << num(pb.speed_rpm.back())
    << " rpm, torque 0.." << num(pb.torque_Nm.back()) << " N*m\n";
  const auto [mn, mx] = std::minmax_element(s.torque_Nm.begin(), s.torque_Nm.end());
  double sum = 0;
  for (double t : s.torque_Nm) sum += t;
  o << "tau* range: " << num(*mn) << " .. " << num(*mx) << " N*m, mean " << num(sum / static_cast<double>(s.torque_Nm.size()), 4)
    << " N*m\n";
  std::array<std::size_t, 7> count{};
  for (auto b : s.binding) ++count[static_cast<std::size_t>(b)];
  o << "binding limit (cells of " << s.binding.size() << "):";
  for (std::size_t b = 0; b < count.size(); ++b)
    if (count[b]) o << " " << binding_name(static_cast<RegenBinding>(b)) << " " << count[b] << ";";
  o << "\n";
  // Where each limit binds: per SOC row, the speed span of each binding.
  o << "where the limits bind (speed spans in rpm, per SOC):\n";
  for (std::size_t k = 0; k < s.n_soc; ++k) {
    o << "  SOC " << num(pb.soc_pct[k]) << " %:";
    std::size_t j = 0;
    while (j < s.n_speed) {
      const RegenBinding b = s.binding[k * s.n_speed + j];
      std::size_t e = j;
      while (e + 1 < s.n_speed && s.binding[k * s.n_speed + e + 1] == b) ++e;
      if (b != RegenBinding::kZeroSpeed) {
        o << " " << binding_name(b) << " " << num(pb.speed_rpm[j]);
        if (e > j) o << "-" << num(pb.speed_rpm[e]);
        o << ";";
      }
      j = e + 1;
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace cf
