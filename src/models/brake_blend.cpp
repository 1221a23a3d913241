#include "models/brake_blend.hpp"

#include "core/format.hpp"
#include "models/longitudinal.hpp"

namespace cf {

const config::Schema<FrictionBrakeParams>& friction_brake_schema() {
  static const config::Schema<FrictionBrakeParams> s = [] {
    using P = FrictionBrakeParams;
    config::Schema<P> d;
    d.reals("pedal_pct", &P::pedal_pct,
            {.default_value = std::vector<double>{0.0, 25.0, 50.0, 75.0, 100.0}, .min_size = 2, .min = 0.0,
             .max = 100.0, .strictly_increasing = true, .doc = "brake pedal breakpoints, % (0 .. 100)"})
        .reals("force_N", &P::force_N,
               {.default_value = std::vector<double>{0.0, 540.17, 1104.2, 1544.0, 2011.7}, .min_size = 2,
                .min = 0.0, .max = 1e6, .doc = "friction force on the whole car at each pedal breakpoint, N"})
        .real("friction_scale", &P::friction_scale,
              {.default_value = 1.0, .min = 0.0, .max = 10.0, .min_exclusive = true,
               .doc = "multiplies the friction curve (the passive curve model's friction force)"})
        .real("capacity_N", &P::capacity_N,
              {.default_value = 10000.0, .min = 0.0, .max = 1e6, .min_exclusive = true,
               .doc = "most force the friction brake gives, N"});
    return d;
  }();
  return s;
}

const config::Schema<BlendParams>& blend_schema() {
  static const config::Schema<BlendParams> s = [] {
    config::Schema<BlendParams> d;
    d.text("passive_model", &BlendParams::passive_model,
           {.default_value = "share", .choices = {"share", "curve"},
            .doc = "passive braking: share (fixed brake power ratio) or curve (pedal -> friction map)"})
        .real("passive_regen_share", &BlendParams::passive_regen_share,
              {.default_value = 0.0575, .min = 0.0, .max = 1.0,
               .doc = "passive share model: regen share BPR_p of the braking demand"})
        .real("sample_time_s", &BlendParams::sample_time_s,
           {.default_value = 0.2, .min = 0.0, .max = 10.0, .min_exclusive = true,
            .doc = "regen torque command sample period (zero-order hold), s"})
        .real("torque_rate_limit_Nm", &BlendParams::torque_rate_limit_Nm,
              {.default_value = 100.0, .min = 0.0, .max = 10000.0, .min_exclusive = true,
               .doc = "most change of the regen torque command per sample, N*m"});
    return d;
  }();
  return s;
}

const char* braking_name(Braking b) { return b == Braking::kActive ? "active" : "passive"; }

cf_blend_params make_blend_params(const FrictionBrakeParams& b, const BlendParams& bl, const VehicleParams& v,
                                  const DrivetrainParams& d, Braking braking, const std::string& where) {
  Problems pr;
  const std::size_t n = b.pedal_pct.size();
  if (b.force_N.size() != n)
    pr.add(where, "brake.force_N: has " + std::to_string(b.force_N.size()) + " values, brake.pedal_pct has " +
                      std::to_string(n) + ": must be the same length");
  if (n > CF_BLEND_CURVE_MAX)
    pr.add(where, "brake.pedal_pct: has " + std::to_string(n) + " values: at most " +
                      std::to_string(CF_BLEND_CURVE_MAX));
  if (n > 0 && (b.pedal_pct.front() != 0.0 || b.pedal_pct.back() != 100.0))
    pr.add(where, "brake.pedal_pct = [" + num(b.pedal_pct.front()) + " .. " + num(b.pedal_pct.back()) +
                      "]: must run from 0 to 100 %");
  if (!b.force_N.empty() && b.force_N.front() != 0.0)
    pr.add(where, "brake.force_N[0] = " + num(b.force_N.front()) + ": must be 0 (no pedal, no friction)");
  if (!b.force_N.empty() && !(b.force_N.back() > 0.0))
    pr.add(where, "brake.force_N: the full-pedal force must be > 0");
  pr.throw_if_any();
  cf_blend_params p{};
  p.strategy = braking == Braking::kActive ? CF_BRAKING_ACTIVE : CF_BRAKING_PASSIVE;
  p.passive_model = bl.passive_model == "curve" ? CF_PASSIVE_CURVE : CF_PASSIVE_SHARE;
  p.passive_regen_share = bl.passive_regen_share;
  p.curve_n = n;
  for (std::size_t i = 0; i < n; ++i) {
    p.curve_pedal[i] = b.pedal_pct[i] * config::kPctToFraction;
    p.curve_force_N[i] = b.force_N[i] * b.friction_scale;
  }
  p.friction_capacity_N = b.capacity_N;
  p.sample_time_s = bl.sample_time_s;
  p.torque_rate_limit_Nm = bl.torque_rate_limit_Nm;
  p.force_per_torque = regen_force_per_torque(v, d);
  if (cf_blend_check_params(&p) != CF_BLEND_OK)
    throw UserError(where, "[brake]/[blending]: parameters rejected by the runtime's cf_blend_check_params");
  return p;
}

}  // namespace cf
