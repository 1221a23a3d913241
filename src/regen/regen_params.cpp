#include "regen/regen_params.hpp"

namespace cf {

const config::Schema<RegenGridParams>& regen_grid_schema() {
  static const config::Schema<RegenGridParams> s = [] {
    using P = RegenGridParams;
    config::Schema<P> d;
    d.real("soc_min_pct", &P::soc_min_pct, {.default_value = 0.0, .min = 0.0, .max = 100.0, .doc = "first SOC breakpoint, %"})
        .real("soc_max_pct", &P::soc_max_pct, {.default_value = 100.0, .min = 0.0, .max = 100.0, .doc = "last SOC breakpoint, %"})
        .real("soc_step_pct", &P::soc_step_pct,
              {.default_value = 5.0, .min = 0.0, .max = 100.0, .min_exclusive = true, .doc = "SOC step, %"})
        .real("speed_min_rpm", &P::speed_min_rpm, {.default_value = 0.0, .min = 0.0, .max = 100000.0, .doc = "first motor-speed breakpoint, rpm"})
        .real("speed_max_rpm", &P::speed_max_rpm, {.default_value = 8500.0, .min = 0.0, .max = 100000.0, .doc = "last motor-speed breakpoint, rpm"})
        .real("speed_step_rpm", &P::speed_step_rpm,
              {.default_value = 50.0, .min = 0.0, .max = 100000.0, .min_exclusive = true, .doc = "motor-speed step, rpm"})
        .real("torque_step_Nm", &P::torque_step_Nm,
              {.default_value = 0.5, .min = 0.0, .max = 1000.0, .min_exclusive = true, .doc = "regen torque step, N*m"})
        .optional_real("torque_max_Nm", &P::torque_max_Nm,
                       {.min = 0.0, .max = 10000.0, .min_exclusive = true,
                        .doc = "largest regen torque swept, N*m (default: the motor's peak generating torque)"})
        .real("soc_max_regen_pct", &P::soc_max_regen_pct,
              {.default_value = 95.0, .min = 0.0, .max = 100.0, .doc = "no regen charging above this SOC, %"})
        .real("soc_nominal_pct", &P::soc_nominal_pct,
              {.default_value = 70.0, .min = 0.0, .max = 100.0, .doc = "SOC of the 1-D current-limit curve, %"})
        .text("method", &P::method,
              {.default_value = "smooth", .choices = {"grid", "refined", "smooth"}, .doc = "regen table method"})
        .real("smooth_lambda_W_per_Nm2", &P::smooth_lambda_W_per_Nm2,
              {.default_value = 10.0, .min = 0.0, .max = 1e9, .doc = "smooth: weight of speed-neighbour differences"})
        .real("smooth_lambda_soc_W_per_Nm2", &P::smooth_lambda_soc_W_per_Nm2,
              {.default_value = 0.0, .min = 0.0, .max = 1e9, .doc = "smooth: weight of SOC-neighbour differences"})
        .real("smooth_max_step_Nm", &P::smooth_max_step_Nm,
              {.default_value = 20.0, .min = 0.0, .max = 1e4, .min_exclusive = true,
               .doc = "smooth: largest step between speed neighbours, N*m"})
        .reals("temperature_C", &P::temperature_C,
               {.default_value = std::vector<double>{}, .min = -40.0, .max = 80.0, .strictly_increasing = true,
                .doc = "battery temperatures of the regen tables, C (default: the cell data's temperatures)"});
    return d;
  }();
  return s;
}

}  // namespace cf
