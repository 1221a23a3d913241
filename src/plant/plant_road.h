/* calforge plant kernels: road load, the drivetrain's kinematics and the
 * longitudinal step of a car (SPEC A.2, thesis eqs 2.7-2.10, 3.12-3.15).
 *
 *   m_eq dV/dt = F_drv - F_brk,mech - F_brk,reg - F_roll - F_aero - F_grade
 *   m_eq    = m_v + m_rot                        (kg, m_rot a config value)
 *   F_drv   = tau_motor n eta / R_w              (N, driving, tau_motor > 0)
 *   F_roll  = c_rr m_v g cos(theta)              (N, only while V > 0)
 *   F_aero  = 1/2 rho C_d A_f V^2                (N)
 *   F_grade = m_v g sin(theta)                   (N, > 0 uphill)
 * The regen force per torque, n / (R_w eta), is the runtime's
 * (runtime/cf_regen_blend.h: cf_regen_force_per_torque), stated once there.
 *
 * Integration: explicit Euler on the speed with the forces of the start of
 * the step, V_end = V + dt F_net / m_eq. Each force's work over the step is
 * F V_mean dt with V_mean = (V + V_end) / 2, so the works sum to
 * 1/2 m_eq (V_end^2 - V^2) exactly (up to rounding): the energy ledger
 * closes by construction of the step. Never reverses: a step that would end
 * below 0 stops INSIDE the step at the fraction s where V reaches 0, every
 * force reported scaled by s (its time average) and V_end = 0.
 *
 * Plain C99 (static inline, also valid C++), no heap.
 */
#ifndef PLANT_ROAD_H
#define PLANT_ROAD_H

#include <math.h>

/* Wheel force per N*m of motor torque while driving: n eta / R_w (N per N*m). */
static inline double plant_drive_force_per_torque(double gear_ratio, double efficiency, double wheel_radius_m) {
  return gear_ratio * efficiency / wheel_radius_m;
}
/* Motor speed (rad/s) at vehicle speed V (m/s): no slip, V = R_w w_wheel. */
static inline double plant_motor_speed_rad_s(double speed_mps, double gear_ratio, double wheel_radius_m) {
  return speed_mps * gear_ratio / wheel_radius_m;
}
/* Vehicle speed (m/s) at motor speed w (rad/s): the inverse of the above. */
static inline double plant_vehicle_speed_mps(double w_rad_s, double gear_ratio, double wheel_radius_m) {
  return w_rad_s * wheel_radius_m / gear_ratio;
}
/* m_eq = m_v + m_rot (kg): the rotating parts' inertia as mass, given as it
 * is (SPEC A.2: no hidden 4 m_w). */
static inline double plant_equivalent_mass_kg(double mass_kg, double rotating_mass_kg) {
  return mass_kg + rotating_mass_kg;
}

/* The car's road-load coefficients, formed once per run. */
typedef struct {
  double roll_N;          /* c_rr m_v g, N */
  double aero_N_per_mps2; /* 1/2 rho C_d A_f, N/(m/s)^2 */
  double weight_N;        /* m_v g, N */
} plant_road_coeffs;

static inline plant_road_coeffs plant_road_coeffs_of(double mass_kg, double gravity_mps2, double rolling_resistance,
                                                     double air_density_kg_m3, double drag_coefficient,
                                                     double frontal_area_m2) {
  plant_road_coeffs k;
  k.roll_N = rolling_resistance * mass_kg * gravity_mps2;
  k.aero_N_per_mps2 = 0.5 * air_density_kg_m3 * drag_coefficient * frontal_area_m2;
  k.weight_N = mass_kg * gravity_mps2;
  return k;
}

/* The road angle (rad) of a grade in % (rise over run x 100): the one
 * conversion, for the cycle files' grade_pct column and a constant grade. */
static inline double plant_grade_rad(double grade_pct) { return atan(grade_pct / 100.0); }

/* cos and sin of a road angle (rad); exactly 1 and 0 on the flat without libm. */
typedef struct {
  double cos_g, sin_g;
} plant_slope;

static inline plant_slope plant_slope_of(double grade_rad) {
  plant_slope s;
  s.cos_g = grade_rad == 0.0 ? 1.0 : cos(grade_rad);
  s.sin_g = grade_rad == 0.0 ? 0.0 : sin(grade_rad);
  return s;
}

/* Resistive forces of the road, N. */
typedef struct {
  double roll_N;  /* >= 0, 0 at standstill */
  double aero_N;  /* >= 0 */
  double grade_N; /* signed, > 0 uphill */
} plant_road_load;

static inline plant_road_load plant_road_load_at(const plant_road_coeffs *k, double speed_mps, plant_slope s) {
  plant_road_load r;
  r.roll_N = speed_mps > 0.0 ? k->roll_N * s.cos_g : 0.0;
  r.aero_N = k->aero_N_per_mps2 * speed_mps * speed_mps;
  r.grade_N = k->weight_N * s.sin_g;
  return r;
}

/* What happened over one step; forces are their averages over the step
 * (scaled by moving_fraction when the car stopped inside it). */
typedef struct {
  double speed_end_mps;
  double speed_mean_mps;  /* (V + V_end) / 2: work of force F is F speed_mean dt */
  double distance_m;      /* speed_mean dt */
  double moving_fraction; /* s in [0, 1]: share of the step before standstill */
  double drive_N, friction_N, regen_N;
  plant_road_load road;
} plant_longitudinal;

/* One step of dt_s (s, > 0) from speed V (m/s) with the road load `road` at V
 * and the forces drive_N, friction_N, regen_N (N, >= 0). m_eq (kg) and
 * inv_m_eq = 1 / m_eq are passed in so that a loop neither recomputes them
 * nor divides on its critical path. */
static inline plant_longitudinal plant_longitudinal_step(double m_eq, double inv_m_eq, double speed_mps,
                                                         plant_road_load road, double drive_N, double friction_N,
                                                         double regen_N, double dt_s) {
  plant_longitudinal st;
  double v_end;
  const double net = drive_N - friction_N - regen_N - road.roll_N - road.aero_N - road.grade_N;
  st.road = road;
  st.drive_N = drive_N;
  st.friction_N = friction_N;
  st.regen_N = regen_N;
  st.moving_fraction = 1.0;
  v_end = speed_mps + dt_s * net * inv_m_eq;
  if (v_end < 0.0) {
    /* Propulsive and resisting sums (a downhill grade propels); res > prop +
     * m V / dt >= prop here, so s is in [0, 1). */
    const double prop = drive_N + (road.grade_N < 0.0 ? -road.grade_N : 0.0);
    const double res = friction_N + regen_N + road.roll_N + road.aero_N + (road.grade_N > 0.0 ? road.grade_N : 0.0);
    const double s = m_eq * speed_mps / (dt_s * (res - prop));
    st.moving_fraction = s;
    st.drive_N *= s;
    st.friction_N *= s;
    st.regen_N *= s;
    st.road.roll_N *= s;
    st.road.aero_N *= s;
    st.road.grade_N *= s;
    v_end = 0.0;
  }
  st.speed_end_mps = v_end;
  st.speed_mean_mps = 0.5 * (speed_mps + v_end);
  st.distance_m = st.speed_mean_mps * dt_s;
  return st;
}

/* The feed-forward force (N) the reference needs over a step: m_eq dV_ref/dt
 * (m_eq_over_dt = m_eq / dt) plus the road load at V_ref. */
static inline double plant_feed_forward_N(double m_eq_over_dt, double v_ref, double v_ref_next, plant_road_load r) {
  return m_eq_over_dt * (v_ref_next - v_ref) + r.roll_N + r.aero_N + r.grade_N;
}

#endif /* PLANT_ROAD_H */
