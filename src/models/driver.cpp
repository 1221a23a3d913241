#include "models/driver.hpp"

namespace cf {

namespace {
// %/(km/h) -> fraction per m/s: 0.01 * 3.6.
constexpr double kPctPerKmhToPerMps = 0.036;
}  // namespace

const config::Schema<DriverParams>& driver_schema() {
  static const config::Schema<DriverParams> s = [] {
    config::Schema<DriverParams> d;
    d.real("kp_pct_per_kmh", &DriverParams::kp_per_mps,
           {.scale = kPctPerKmhToPerMps, .default_value = 30.0, .min = 0.0, .max = 1000.0,
            .doc = "proportional gain, pedal % per km/h of speed error"})
        .real("ki_pct_per_kmh_s", &DriverParams::ki_per_m,
              {.scale = kPctPerKmhToPerMps, .default_value = 3.0, .min = 0.0, .max = 1000.0,
               .doc = "integral gain, pedal % per km/h*s of integrated speed error"})
        .boolean("feed_forward", &DriverParams::feed_forward,
                 {.default_value = true, .doc = "add the force the reference needs (false: the thesis's pure PI)"})
        .real("brake_gain_N", &DriverParams::brake_gain_N,
              {.default_value = 4000.0, .min = 0.0, .max = 1e6, .min_exclusive = true,
               .doc = "G_brk: braking-force demand of a full brake pedal, N"});
    return d;
  }();
  return s;
}

}  // namespace cf
