#include "regen/grid_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "core/config.hpp"
#include "core/parallel.hpp"
#include "core/format.hpp"
#include "regen/regen_memory.hpp"

namespace cf {

const char* binding_name(RegenBinding b) {
  switch (b) {
    case RegenBinding::kInterior: return "interior optimum";
    case RegenBinding::kTorqueLimit: return "motor torque limit";
    case RegenBinding::kCurrentLimit: return "charge-current limit";
    case RegenBinding::kVoltageLimit: return "terminal-voltage limit";
    case RegenBinding::kSocLimit: return "SOC above regen limit";
    case RegenBinding::kGridEnd: return "end of torque grid";
    case RegenBinding::kZeroSpeed: return "zero speed";
  }
  return "?";
}

namespace {
constexpr double kMaxSpeedTorquePoints = 5e7;
constexpr double kMaxCells = 1e7;
}  // namespace

RegenProblem make_regen_problem(const Motor& motor, const BatteryPack& pack, const RegenGridParams& p,
                                const std::string& where) {
  // The sweep starts at tau = 0 (always admissible, J = 0): the production
  // path's shortcuts rely on it.
  Problems pr;
  auto axis = [&](double a, double b, double step, const char* what) {
    if (!(b >= a)) {
      pr.add(where, std::string("regen.") + what + " = " + num(b) + ": below the first breakpoint " + num(a));
      return Axis();
    }
    return Axis::range(a, b, step, std::string("regen.") + what);
  };
  RegenProblem rp{motor, pack, {}, {}, {}, p.soc_max_regen_pct * config::kPctToFraction,
                  p.soc_nominal_pct * config::kPctToFraction};
  rp.soc_pct = axis(p.soc_min_pct, p.soc_max_pct, p.soc_step_pct, "soc_max_pct");
  rp.speed_rpm = axis(p.speed_min_rpm, p.speed_max_rpm, p.speed_step_rpm, "speed_max_rpm");
  const double tmax = p.torque_max_Nm.value_or(motor.gen_torque_max_Nm.values().empty()
                                                   ? 0.0
                                                   : *std::max_element(motor.gen_torque_max_Nm.values().begin(),
                                                                       motor.gen_torque_max_Nm.values().end()));
  if (!(tmax >= p.torque_step_Nm))
    pr.add(where, "regen.torque_step_Nm = " + num(p.torque_step_Nm) + ": larger than the torque range 0.." + num(tmax) +
                                       " N*m (regen.torque_max_Nm or the motor's peak generating torque)");
  // Memory bound: the production sweep keeps P_e for every (speed, torque)
  // pair (8 bytes each) and one record per (SOC, speed) cell (~100 bytes).
  const double n_soc = std::floor((p.soc_max_pct - p.soc_min_pct) / p.soc_step_pct + 1e-9) + 1;
  const double n_speed = std::floor((p.speed_max_rpm - p.speed_min_rpm) / p.speed_step_rpm + 1e-9) + 1;
  const double n_torque = std::floor(tmax / p.torque_step_Nm + 1e-9) + 1;
  if (n_speed * n_torque > kMaxSpeedTorquePoints)
    pr.add(where, "regen: speed x torque grid of " + num(n_speed) + " x " + num(n_torque) + " points exceeds the bound of " +
                        num(kMaxSpeedTorquePoints) + " (400 MB); use coarser steps");
  if (n_soc * n_speed > kMaxCells)
    pr.add(where, "regen: SOC x speed table of " + num(n_soc) + " x " + num(n_speed) + " cells exceeds the bound of " +
                        num(kMaxCells) + "; use coarser steps");
  pr.throw_if_any();
  rp.torque_Nm = Axis::range(0.0, tmax, p.torque_step_Nm, "regen.torque");
  // The terminal-voltage limit must leave room to charge at the low end of
  // the SOC grid, or the whole table is zero: a config mistake, not a table.
  const double soc_lo = p.soc_min_pct * config::kPctToFraction;
  const double voc_lo = pack.voc_V.clamped(soc_lo);
  if (!(pack.voltage_max_V > voc_lo))
    pr.add(where, "battery.cell_voltage_max_V = " + num(pack.voltage_max_V / pack.cells_series) + ": pack voltage limit " + num(pack.voltage_max_V) + " V (" +
                                             std::to_string(pack.cells_series) + " cells) is not above the open-circuit voltage " +
                                             num(voc_lo) + " V at SOC " + num(p.soc_min_pct) + " %: no regen is possible");
  if (!(pack.charge_current_max_A > 0))
    pr.add(where, "battery.charge_current_max_A = " + num(pack.charge_current_max_A) + ": must be > 0");
  pr.throw_if_any();
  return rp;
}

namespace {

// Classifies what stops the optimum at torque index i from moving up.
RegenBinding classify(double w, double tau, double tau_max, const RegenPoint& next, bool has_next) {
  if (w == 0.0) return RegenBinding::kZeroSpeed;
  // The grid usually ends at the motor's peak torque: then the motor limits.
  if (!has_next) return tau + kRegenTorqueTolerance_Nm >= tau_max ? RegenBinding::kTorqueLimit : RegenBinding::kGridEnd;
  const std::uint8_t v = next.violations;
  if (v & kViolSoc) return RegenBinding::kSocLimit;
  if (v & kViolTorque) return RegenBinding::kTorqueLimit;
  if (v & kViolCurrent) return RegenBinding::kCurrentLimit;
  if (v & (kViolVoltage | kViolPower)) return RegenBinding::kVoltageLimit;
  return RegenBinding::kInterior;
}

RegenSweep allocate(const RegenProblem& pb) {
  RegenSweep s;
  s.n_soc = pb.soc_pct.size();
  s.n_speed = pb.speed_rpm.size();
  s.n_torque = pb.torque_Nm.size();
  const std::size_t n = s.n_soc * s.n_speed;
  s.torque_index.assign(n, 0);
  s.torque_Nm.assign(n, 0.0);
  s.optimum.assign(n, RegenPoint{});
  s.binding.assign(n, RegenBinding::kInterior);
  return s;
}

inline double speed_rad_s(const RegenProblem& pb, std::size_t j) {
  return pb.speed_rpm[j] * config::kRpmToRadPerS;
}

}  // namespace

RegenSweep sweep_regen_grid(const RegenProblem& pb, unsigned threads, ProgressMode progress_mode) {
  RegenSweep s = allocate(pb);
  const std::size_t ns = s.n_speed, nt = s.n_torque;
  // Motor side, independent of SOC: P_e(speed, torque) and the torque limit.
  // p_e is left uninitialised (every slot is written below): zero-filling
  // 0.7 MB on one thread first would serialise the page faults too.
  const std::unique_ptr<double[]> p_e(new double[ns * nt]);
  std::vector<double> tau_max(ns), w(ns);
  auto motor_rows = [&](std::size_t j0, std::size_t j1) {
    for (std::size_t j = j0; j < j1; ++j) {
      w[j] = speed_rad_s(pb, j);
      tau_max[j] = gen_torque_max(pb.motor, w[j]);
      for (std::size_t i = 0; i < nt; ++i) p_e[j * nt + i] = gen_electrical_power(pb.motor, pb.torque_Nm[i], w[j]);
    }
  };
  std::vector<RegenBatteryState> battery(s.n_soc);
  for (std::size_t k = 0; k < s.n_soc; ++k)
    battery[k] = regen_battery_state(pb.pack, pb.soc_pct[k] * config::kPctToFraction, pb.soc_max_regen);
  // Work items are blocks of kCellsPerBlock neighbouring (SOC, speed)
  // cells: fine enough that two threads share the work evenly (whole SOC
  // rows would split 11/10 and idle a core), coarse enough that threads do
  // not write the same cache lines of the result arrays.
  auto cell = [&](std::size_t c) {
    const std::size_t k = c / ns, j = c % ns;
    const RegenBatteryState& b = battery[k];
    const double* pe = &p_e[j * nt];
    // Exact shortcuts (the reference evaluates everything; a test checks
    // the tables are identical): tau = 0 is always admissible with J = 0,
    // and an inadmissible point has J = P_reg - 1e9 < 0, so it can never
    // be the maximum and need not be evaluated. Torques above the motor
    // limit are inadmissible and the axis rises, so the loop stops there;
    // powers clearly above the closed-form current/voltage limit are
    // skipped (the 1e-9 margin leaves the boundary to the exact test).
    const double p_skip = b.p_elec_limit_W * (1.0 + 1e-9) + 1e-9;
    double best = evaluate_regen_point(b, pb.torque_Nm[0], tau_max[j], pe[0]).objective_W;
    std::size_t best_i = 0;
    const std::size_t i_end = b.soc_allows_regen ? nt : 1;
    for (std::size_t i = 1; i < i_end; ++i) {
      if (pb.torque_Nm[i] > tau_max[j] + kRegenTorqueTolerance_Nm) break;
      if (pe[i] > p_skip) continue;
      const double J = evaluate_regen_point(b, pb.torque_Nm[i], tau_max[j], pe[i]).objective_W;
      if (J > best) {
        best = J;
        best_i = i;
      }
    }
    s.torque_index[c] = static_cast<std::uint32_t>(best_i);
    s.torque_Nm[c] = pb.torque_Nm[best_i];
    s.optimum[c] = evaluate_regen_point(b, pb.torque_Nm[best_i], tau_max[j], pe[best_i]);
    const bool has_next = best_i + 1 < nt;
    const RegenPoint next =
        has_next ? evaluate_regen_point(b, pb.torque_Nm[best_i + 1], tau_max[j], pe[best_i + 1]) : RegenPoint{};
    s.binding[c] = classify(w[j], s.torque_Nm[c], tau_max[j], next, has_next);
  };
  // Cells are independent and each writes only its own slots. One set of
  // threads does both loops: the motor rows (2 speeds a block), then, once
  // all are written, the cells (a thread start costs ~2 % of the sweep).
  constexpr std::size_t kCellsPerBlock = 32;
  const std::size_t n_cells = s.n_soc * ns;
  const double points = static_cast<double>(n_cells) * static_cast<double>(nt);
  // One tick per block of cells (a mutex each: ~1e-4 of a block's work).
  std::unique_ptr<Progress> progress;
  if (progress_mode != ProgressMode::kOff && points >= kRegenProgressPoints)
    progress = std::make_unique<Progress>("regen sweep (blocks of " + std::to_string(kCellsPerBlock) + " cells)",
                                          (n_cells + kCellsPerBlock - 1) / kCellsPerBlock, progress_mode);
  parallel_phases_blocks(
      ns, 2, motor_rows, n_cells, kCellsPerBlock,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t c = begin; c < end; ++c) cell(c);
        if (progress) progress->tick();
      },
      threads);
  return s;
}

RegenSweep sweep_regen_grid_reference(const RegenProblem& pb) {
  RegenSweep s = allocate(pb);
  const std::size_t ns = s.n_speed, nt = s.n_torque;
  std::vector<double> best(ns);
  for (std::size_t k = 0; k < s.n_soc; ++k) {  // SOC outermost (thesis order)
    const double soc = pb.soc_pct[k] * config::kPctToFraction;
    std::fill(best.begin(), best.end(), -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < nt; ++i) {      // torque in the middle
      for (std::size_t j = 0; j < ns; ++j) {    // speed innermost
        const RegenPoint p =
            evaluate_regen_point(pb.motor, pb.pack, soc, pb.soc_max_regen, speed_rad_s(pb, j), pb.torque_Nm[i]);
        if (p.objective_W > best[j]) {
          best[j] = p.objective_W;
          s.torque_index[k * ns + j] = static_cast<std::uint32_t>(i);
        }
      }
    }
    for (std::size_t j = 0; j < ns; ++j) {
      const std::size_t c = k * ns + j, i = s.torque_index[c];
      const double w = speed_rad_s(pb, j);
      s.torque_Nm[c] = pb.torque_Nm[i];
      s.optimum[c] = evaluate_regen_point(pb.motor, pb.pack, soc, pb.soc_max_regen, w, pb.torque_Nm[i]);
      const bool has_next = i + 1 < nt;
      const RegenPoint next = has_next ? evaluate_regen_point(pb.motor, pb.pack, soc, pb.soc_max_regen, w,
                                                              pb.torque_Nm[i + 1])
                                       : RegenPoint{};
      s.binding[c] = classify(w, s.torque_Nm[c], gen_torque_max(pb.motor, w), next, has_next);
    }
  }
  return s;
}

}  // namespace cf
