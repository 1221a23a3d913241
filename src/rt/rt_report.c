#include "rt_report.h"

#define RT_KMH 3.6

/* JSON string of a plain name (cycle file stems): escapes " and \ and
 * control characters. */
static void rt_json_string(FILE *out, const char *s) {
  fputc('"', out);
  for (; *s != '\0'; ++s) {
    const unsigned char ch = (unsigned char)*s;
    if (ch == '"' || ch == '\\') fprintf(out, "\\%c", ch);
    else if (ch < 0x20) fprintf(out, "\\u%04x", ch);
    else fputc(ch, out);
  }
  fputc('"', out);
}

/* %.17g: reads back as the same double. */
static void rt_num(FILE *out, const char *key, double v, int last) {
  fprintf(out, "  \"%s\": %.17g%s\n", key, v, last ? "" : ",");
}
static void rt_int(FILE *out, const char *key, unsigned long v) { fprintf(out, "  \"%s\": %lu,\n", key, v); }

void rt_write_json(FILE *out, const char *cycle, const rt_result *r) {
  const rt_ledger *L = &r->ledger;
  fprintf(out, "{\n  \"cycle\": ");
  rt_json_string(out, cycle);
  fprintf(out, ",\n  \"braking\": \"%s\",\n", r->braking == CF_BRAKING_ACTIVE ? "active" : "passive");
  rt_num(out, "dt_s", r->dt_s, 0);
  rt_int(out, "steps", (unsigned long)r->steps);
  rt_num(out, "duration_s", r->duration_s, 0);
  rt_num(out, "distance_km", r->distance_m / 1000.0, 0);
  rt_num(out, "e_dis_J", L->e_dis_J, 0);
  rt_num(out, "e_reg_J", L->e_reg_J, 0);
  rt_num(out, "err_pct", rt_err_pct(L), 0);
  rt_num(out, "e_traction_J", L->e_traction_J, 0);
  rt_num(out, "e_kin_start_J", L->e_kin_start_J, 0);
  rt_num(out, "e_kin_end_J", L->e_kin_end_J, 0);
  rt_num(out, "e_kin_stops_J", r->e_kin_stops_J, 0);
  rt_int(out, "stops", (unsigned long)r->stops);
  rt_num(out, "e_aero_J", L->e_aero_J, 0);
  rt_num(out, "e_roll_J", L->e_roll_J, 0);
  rt_num(out, "e_grade_J", L->e_grade_J, 0);
  rt_num(out, "e_brake_friction_J", L->e_brake_friction_J, 0);
  rt_num(out, "e_brake_regen_wheel_J", L->e_brake_regen_wheel_J, 0);
  rt_num(out, "e_drivetrain_loss_J", L->e_drivetrain_loss_J, 0);
  rt_num(out, "e_motor_loss_J", L->e_motor_loss_J, 0);
  rt_num(out, "e_battery_out_J", L->e_battery_out_J, 0);
  rt_num(out, "e_battery_in_J", L->e_battery_in_J, 0);
  rt_num(out, "e_battery_i2r_loss_J", L->e_i2r_loss_J, 0);
  rt_num(out, "e_connection_loss_J", L->e_connection_loss_J, 0);
  rt_num(out, "e_battery_chemical_J", L->e_chemical_J, 0);
  rt_num(out, "e_coulombic_loss_J", L->e_coulombic_loss_J, 0);
  rt_num(out, "soc_start_pct", r->soc_start * 100.0, 0);
  rt_num(out, "soc_end_pct", r->soc_end * 100.0, 0);
  rt_num(out, "delta_soc_pct", (r->soc_end - r->soc_start) * 100.0, 0);
  rt_num(out, "speed_error_rms_kmh", r->speed_error_rms_mps * RT_KMH, 0);
  rt_num(out, "speed_error_max_kmh", r->speed_error_max_mps * RT_KMH, 0);
  fprintf(out, "  \"tracking_ok\": %s,\n",
          r->speed_error_rms_mps * RT_KMH <= RT_TRACKING_RMS_LIMIT_KMH ? "true" : "false");
  rt_num(out, "energy_balance_rel_error", rt_wheel_balance_rel_error(L), 0);
  rt_num(out, "powertrain_balance_rel_error", rt_powertrain_balance_rel_error(L), 0);
  fprintf(out, "  \"flagged_steps\": %lu\n}\n", (unsigned long)L->flagged_steps);
}

void rt_write_text(FILE *out, const char *set_name, const char *cycle, const rt_result *r) {
  const rt_ledger *L = &r->ledger;
  fprintf(out, "calforge-rt: %s, cycle %s, %s braking, dt %.4f s (%lu steps)\n", set_name, cycle,
          r->braking == CF_BRAKING_ACTIVE ? "active" : "passive", r->dt_s, (unsigned long)r->steps);
  fprintf(out, "duration %.1f s, distance %.3f km, %lu stops\n", r->duration_s, r->distance_m / 1000.0,
          (unsigned long)r->stops);
  fprintf(out, "E_dis %.1f kJ, E_reg %.1f kJ, ERR %.2f %%\n", L->e_dis_J / 1000.0, L->e_reg_J / 1000.0,
          rt_err_pct(L));
  fprintf(out, "at the wheels: traction %.1f kJ, friction brake %.1f kJ, regen brake %.1f kJ\n",
          L->e_traction_J / 1000.0, L->e_brake_friction_J / 1000.0, L->e_brake_regen_wheel_J / 1000.0);
  fprintf(out, "SOC %.3f -> %.3f %%; speed error RMS %.3f km/h, max %.3f km/h\n", r->soc_start * 100.0,
          r->soc_end * 100.0, r->speed_error_rms_mps * RT_KMH, r->speed_error_max_mps * RT_KMH);
  fprintf(out, "energy balance: wheel %.2e, powertrain %.2e of the largest term; flagged steps %lu\n",
          rt_wheel_balance_rel_error(L), rt_powertrain_balance_rel_error(L), (unsigned long)L->flagged_steps);
  if (r->speed_error_rms_mps * RT_KMH > RT_TRACKING_RMS_LIMIT_KMH)
    fprintf(out, "WARNING: speed-tracking RMS error above %.1f km/h: these energies are not to be trusted\n",
            RT_TRACKING_RMS_LIMIT_KMH);
}
