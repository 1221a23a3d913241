// The EV simulator's loop for a pack that warms up (issue 21): the
// kThermal = true instantiation of ev_loop::run_ev, in a file of its own
// (ev/ev_sim_loop.hpp says why).
#include "ev/ev_sim_loop.hpp"

namespace cf::ev_loop {

SimResult run_ev_thermal(const EvModel& model, const RegenLimit& limit, const Cycle& cycle, const SimOptions& opt,
                         const RunPack& rp, const BatteryPack& pack) {
  return run_ev<true>(model, limit, cycle, opt, rp, pack);
}

}  // namespace cf::ev_loop
