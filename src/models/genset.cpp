#include "models/genset.hpp"

#include <algorithm>
#include <cmath>

#include "core/format.hpp"

namespace cf {

const config::Schema<GensetParams>& genset_schema() {
  static const config::Schema<GensetParams> s = [] {
    config::Schema<GensetParams> d;
    d.path("engine_map", &GensetParams::engine_map, {.doc = "engine fuel map component file"})
        .real("torque_scale", &GensetParams::torque_scale,
              {.min = 0.0, .max = 100.0, .min_exclusive = true, .doc = "engine torque and fuel-rate scale"})
        .real("efficiency", &GensetParams::efficiency,
              {.min = 0.0, .max = 1.0, .min_exclusive = true, .doc = "generator + DC/DC efficiency"})
        .real("power_min_kW", &GensetParams::power_min_W,
              {.scale = config::kKwToW, .min = 0.0, .max = 1000.0, .min_exclusive = true,
               .doc = "electrical output when on, minimum, kW"})
        .real("power_max_kW", &GensetParams::power_max_W,
              {.scale = config::kKwToW, .min = 0.0, .max = 1000.0, .min_exclusive = true,
               .doc = "electrical output when on, maximum, kW"})
        .real("rate_limit_kW_per_s", &GensetParams::rate_limit_W_per_s,
              {.scale = config::kKwToW, .default_value = 1.0, .min = 0.0, .max = 1000.0,
               .doc = "output rate limit, kW/s (0: none)"})
        .real("time_constant_s", &GensetParams::time_constant_s,
              {.default_value = 1.0, .min = 0.0, .max = 1000.0, .doc = "first-order lag, s (0: none)"})
        .real("start_fuel_g", &GensetParams::start_fuel_g,
              {.default_value = 1.0, .min = 0.0, .max = 1000.0, .doc = "fuel per engine start, g"})
        .real("line_power_step_kW", &GensetParams::line_power_step_W,
              {.scale = config::kKwToW, .default_value = 0.05, .min = 0.001, .max = 10.0,
               .doc = "spacing of the optimal-line table, kW"})
        .real("line_speed_step_rpm", &GensetParams::line_speed_step_rpm,
              {.default_value = 2.0, .min = 0.1, .max = 500.0, .doc = "engine-speed search resolution, rpm"})
        .reals("fuel_curve_power_kW", &GensetParams::fuel_curve_power_W,
               {.scale = config::kKwToW, .default_value = std::vector<double>{}, .min_size = 2, .min = 0.0,
                .strictly_increasing = true, .doc = "measured curve: electrical power, kW (replaces the line)"})
        .reals("fuel_curve_g_per_s", &GensetParams::fuel_curve_g_per_s,
               {.default_value = std::vector<double>{}, .min_size = 2, .min = 0.0,
                .doc = "measured curve: fuel rate per fuel_curve_power_kW, g/s"});
    return d;
  }();
  return s;
}

namespace {

// The map scaled by torque_scale: torque axis, full-load curve and fuel rate
// x scale (BSFC = fuel / (tau w) unchanged).
struct ScaledEngine {
  Lut2 fuel;
  Lut1 full_load;
  double torque_min = 0, torque_top = 0;
  std::vector<double> speeds;  // the search grid

  ScaledEngine(const EngineMapData& m, double scale, double speed_step) {
    std::vector<double> tq, fl, fr;
    for (double t : m.torque_Nm) tq.push_back(t * scale);
    for (double t : m.max_torque_Nm) fl.push_back(t * scale);
    for (double f : m.fuel_g_per_s) fr.push_back(f * scale);
    const std::string w = m.file.generic_string();
    Axis sa(m.speed_rad_s, w + ": speed axis");
    fuel = Lut2(sa, Axis(tq, w + ": torque axis"), fr, w + ": fuel rate");
    full_load = Lut1(sa, fl, w + ": full-load torque");
    torque_min = tq.front();
    torque_top = tq.back();
    const double lo = m.speed_rad_s.front(), hi = m.speed_rad_s.back();
    const auto n = static_cast<std::size_t>(std::floor((hi - lo) / speed_step + 1e-9));
    for (std::size_t k = 0; k <= n; ++k) speeds.push_back(lo + static_cast<double>(k) * speed_step);
    if (hi - speeds.back() > 1e-9 * speed_step) speeds.push_back(hi);
  }
  // Torque available at speed w: under the full-load curve and the map's top.
  double torque_limit(double w) const { return std::min(full_load.clamped(w), torque_top); }

  bool best(double p_shaft, EnginePoint& out) const {
    bool found = false;
    for (double w : speeds) {
      const double tau = p_shaft / w;
      if (tau < torque_min || tau > torque_limit(w) * (1.0 + 1e-12)) continue;
      const double f = fuel.clamped(w, tau);
      if (!found || f < out.fuel_g_per_s) {
        out = {w, tau, f};
        found = true;
      }
    }
    return found;
  }
  double power_max() const {
    double p = 0;
    for (double w : speeds) p = std::max(p, torque_limit(w) * w);
    return p;
  }
};

}  // namespace

bool least_fuel_point(const EngineMapData& map, double torque_scale, double p_shaft, double speed_step,
                      EnginePoint& out) {
  ScaledEngine e(map, torque_scale, speed_step);
  return e.best(p_shaft, out);
}

Genset make_genset(const EngineMapData& map, const GensetParams& p, const std::string& where) {
  const double step = p.line_speed_step_rpm * config::kRpmToRadPerS;
  ScaledEngine e(map, p.torque_scale, step);
  Genset g;
  g.efficiency = p.efficiency;
  g.power_min_W = p.power_min_W;
  g.rate_limit_W_per_s = p.rate_limit_W_per_s;
  g.time_constant_s = p.time_constant_s;
  g.start_fuel_g = p.start_fuel_g;
  g.fuel_lhv_J_per_g = map.fuel_lhv_J_per_g;
  OptimalLine& L = g.line;
  L.engine_power_max_W = e.power_max();
  const double elec_max = p.efficiency * L.engine_power_max_W;
  g.power_max_W = std::min(p.power_max_W, elec_max);

  Problems pr;
  if (!(p.power_max_W > p.power_min_W))
    pr.add(where, "genset.power_max_kW = " + num(p.power_max_W / 1000) + ": must be greater than genset.power_min_kW = " +
                      num(p.power_min_W / 1000));
  else if (!(g.power_max_W > p.power_min_W))
    pr.add(where, "genset.power_min_kW = " + num(p.power_min_W / 1000) + ": above what the engine can make (" +
                      num(elec_max / 1000, 4) + " kW electrical = " + num(p.efficiency) + " x " +
                      num(L.engine_power_max_W / 1000, 4) + " kW shaft of " + map.file.filename().string() + " x " +
                      num(p.torque_scale) + ")");
  if (p.fuel_curve_power_W.size() != p.fuel_curve_g_per_s.size())
    pr.add(where, "genset.fuel_curve_g_per_s: has " + std::to_string(p.fuel_curve_g_per_s.size()) +
                      " values, must have one per genset.fuel_curve_power_kW (" +
                      std::to_string(p.fuel_curve_power_W.size()) + ")");
  else if (!p.fuel_curve_power_W.empty() &&
           (p.fuel_curve_power_W.front() > p.power_min_W || p.fuel_curve_power_W.back() < g.power_max_W))
    pr.add(where, "genset.fuel_curve_power_kW: must cover the generator's range " + num(p.power_min_W / 1000) +
                      " .. " + num(g.power_max_W / 1000, 4) + " kW");
  pr.throw_if_any();

  // The table: power_min .. power_max_effective in equal steps no wider than
  // line_power_step (a uniform axis: the simulator's lookup is arithmetic).
  const double span = g.power_max_W - p.power_min_W;
  const auto n_int = static_cast<std::size_t>(std::max(1.0, std::ceil(span / p.line_power_step_W - 1e-9)));
  for (std::size_t k = 0; k < n_int; ++k)
    L.power_elec_W.push_back(p.power_min_W + span * static_cast<double>(k) / static_cast<double>(n_int));
  L.power_elec_W.push_back(g.power_max_W);
  for (double pe : L.power_elec_W) {
    const double ps = pe / p.efficiency;
    EnginePoint pt;
    if (!e.best(ps, pt)) {
      throw UserError(where, "genset: no operating point of " + map.file.filename().string() + " makes " +
                                 num(ps / 1000, 4) + " kW at the shaft (map torque axis starts at " +
                                 num(e.torque_min) + " N*m)");
    }
    L.power_shaft_W.push_back(ps);
    L.speed_rad_s.push_back(pt.speed_rad_s);
    L.torque_Nm.push_back(pt.torque_Nm);
    L.fuel_g_per_s.push_back(pt.fuel_g_per_s);
    L.bsfc_g_per_kWh.push_back(pt.fuel_g_per_s / ps * 3.6e6);
  }
  // Best BSFC: the best table level, then a 1 W search around it.
  std::size_t kb = 0;
  for (std::size_t k = 1; k < L.bsfc_g_per_kWh.size(); ++k)
    if (L.bsfc_g_per_kWh[k] < L.bsfc_g_per_kWh[kb]) kb = k;
  const double lo = std::max(L.power_shaft_W.front(), L.power_shaft_W[kb] - p.line_power_step_W / p.efficiency);
  const double hi = std::min(L.power_shaft_W.back(), L.power_shaft_W[kb] + p.line_power_step_W / p.efficiency);
  L.best_power_shaft_W = L.power_shaft_W[kb];
  L.best_speed_rad_s = L.speed_rad_s[kb];
  L.best_torque_Nm = L.torque_Nm[kb];
  L.best_bsfc_g_per_kWh = L.bsfc_g_per_kWh[kb];
  for (double ps = lo; ps <= hi; ps += 1.0) {
    EnginePoint pt;
    if (!e.best(ps, pt)) continue;
    const double b = pt.fuel_g_per_s / ps * 3.6e6;
    if (b < L.best_bsfc_g_per_kWh) {
      L.best_bsfc_g_per_kWh = b;
      L.best_power_shaft_W = ps;
      L.best_speed_rad_s = pt.speed_rad_s;
      L.best_torque_Nm = pt.torque_Nm;
    }
  }

  const std::string w = map.file.generic_string();
  if (!p.fuel_curve_power_W.empty()) {
    g.fuel_rate_g_per_s = Lut1(Axis(p.fuel_curve_power_W, where + ": genset.fuel_curve_power_kW"),
                               p.fuel_curve_g_per_s, where + ": genset.fuel_curve_g_per_s");
    g.measured_curve = true;
    // The best point of the measured curve: least fuel per electrical energy at its nodes.
    double best = 0;
    for (std::size_t k = 0; k < p.fuel_curve_power_W.size(); ++k) {
      const double pe = p.fuel_curve_power_W[k];
      if (pe <= 0) continue;
      const double s = p.fuel_curve_g_per_s[k] / pe;
      if (best == 0 || s < best) best = s;
    }
    g.best_fuel_per_elec_g_per_J = best;
  } else {
    g.fuel_rate_g_per_s = Lut1(Axis(L.power_elec_W, w + ": optimal line power"), L.fuel_g_per_s,
                               w + ": optimal line fuel rate");
    g.best_fuel_per_elec_g_per_J = L.best_bsfc_g_per_kWh / 3.6e6 / p.efficiency;
  }
  return g;
}

}  // namespace cf
