#include "rt_report.h"

#include "plant_ev_report.h"

#define RT_KMH PLANT_KMH_PER_MPS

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

/* One field of a report (plant_report.h's kinds), after `sep` (what ends
 * the line before it and indents this one); %.17g reads back as the same
 * double. */
static void rt_NUM(FILE *out, const char *sep, const char *key, double v) {
  fprintf(out, "%s\"%s\": %.17g", sep, key, v);
}
static void rt_COUNT(FILE *out, const char *sep, const char *key, size_t v) {
  fprintf(out, "%s\"%s\": %lu", sep, key, (unsigned long)v);
}
static void rt_BOOL(FILE *out, const char *sep, const char *key, int v) {
  fprintf(out, "%s\"%s\": %s", sep, key, v ? "true" : "false");
}
static void rt_INT(FILE *out, const char *sep, const char *key, int v) { fprintf(out, "%s\"%s\": %d", sep, key, v); }
/* Each field after `sep`, then `next` for the ones after it. */
#define RT_FIELD(key, kind, value) \
  {                                \
    rt_##kind(out, sep, key, value); \
    sep = next;                    \
  }

void rt_write_json(FILE *out, const char *cycle, const rt_result *r) {
  const rt_ledger *L = &r->ledger;
  const char *sep = ",\n  ", *next = sep;
  fprintf(out, "{\n  \"cycle\": ");
  rt_json_string(out, cycle);
  fprintf(out, ",\n  \"braking\": \"%s\"", r->braking == CF_BRAKING_ACTIVE ? "active" : "passive");
  PLANT_EV_REPORT_FIELDS(RT_FIELD, *r, L, r->stops)
  if (r->thermal.enabled) { /* as ev simulate: only with the thermal model */
    fprintf(out, ",\n  \"battery_thermal\": {");
    sep = "\n    ";
    next = ",\n    ";
    PLANT_EV_THERMAL_REPORT_FIELDS(RT_FIELD, r->thermal)
    fprintf(out, "\n  }");
  }
  fprintf(out, "\n}\n");
}

void rt_write_text(FILE *out, const char *set_name, const char *cycle, const rt_result *r) {
  const rt_ledger *L = &r->ledger;
  fprintf(out, "calforge-rt: %s, cycle %s, %s braking, dt %.4f s (%lu steps)\n", set_name, cycle,
          r->braking == CF_BRAKING_ACTIVE ? "active" : "passive", r->dt_s, (unsigned long)r->steps);
  fprintf(out, "duration %.1f s, distance %.3f km, %lu stops\n", r->duration_s, r->distance_m / 1000.0,
          (unsigned long)r->stops);
  fprintf(out, "E_dis %.1f kJ, E_reg %.1f kJ, ERR %.2f %%\n", L->e_dis_J / 1000.0, L->e_reg_J / 1000.0,
          plant_ev_err_pct(L));
  fprintf(out, "at the wheels: traction %.1f kJ, friction brake %.1f kJ, regen brake %.1f kJ\n",
          L->e_traction_J / 1000.0, L->e_brake_friction_J / 1000.0, L->e_brake_regen_wheel_J / 1000.0);
  fprintf(out, "SOC %.3f -> %.3f %%; speed error RMS %.3f km/h, max %.3f km/h\n", r->soc_start * 100.0,
          r->soc_end * 100.0, r->speed_error_rms_mps * RT_KMH, r->speed_error_max_mps * RT_KMH);
  fprintf(out, "energy balance: wheel %.2e, powertrain %.2e of the largest term; flagged steps %lu\n",
          plant_ev_wheel_balance(L).rel_error, plant_ev_powertrain_balance(L).rel_error, (unsigned long)L->flagged_steps);
  if (r->thermal.enabled)
    fprintf(out, "battery temperature: %.3f -> %.3f C (max %.3f C), ambient %.1f C; heat I^2R %.1f kJ = stored %.1f kJ + to the air %.1f kJ\n",
            r->thermal.temperature_start_C, r->thermal.temperature_end_C, r->thermal.temperature_max_C,
            r->thermal.ambient_C, r->thermal.heat_joule_J / 1000.0, r->thermal.heat_stored_J / 1000.0,
            r->thermal.heat_out_J / 1000.0);
  if (r->speed_error_rms_mps * RT_KMH > PLANT_EV_TRACKING_RMS_LIMIT_KMH)
    fprintf(out, "WARNING: speed-tracking RMS error above %.1f km/h: these energies are not to be trusted\n",
            PLANT_EV_TRACKING_RMS_LIMIT_KMH);
}

void rt_scooter_write_json(FILE *out, const char *strategy, const char *cycle, const rt_scooter_result *r) {
  const char *sep = ",\n  ", *next = sep;
  fprintf(out, "{\n  \"strategy\": ");
  rt_json_string(out, strategy);
  fprintf(out, ",\n  \"cycle\": ");
  rt_json_string(out, cycle);
  PLANT_SCOOTER_REPORT_FIELDS(RT_FIELD, *r)
  fprintf(out, "\n}\n");
}

void rt_scooter_write_text(FILE *out, const char *set_name, const char *cycle, const rt_scooter_result *r) {
  const plant_scooter_energy *e = &r->energy;
  fprintf(out, "calforge-rt: %s, %d x %s, grade %g %%, SOC0 %g %%, dt %g s: %.3f km in %g s\n", set_name, r->repeat,
          cycle, r->grade_pct, 100 * r->soc_start, r->dt_s, r->distance_m / 1000.0, r->duration_s);
  fprintf(out, "fuel %.2f g (%d starts, %.2f g of them), SOC-corrected %.2f g; mean BSFC %.1f g/kWh\n", r->fuel_g,
          r->genset_starts, r->fuel_start_g, r->fuel_soc_corrected_g, r->bsfc_mean_g_per_kWh);
  fprintf(out, "SOC %.3f -> %.3f %% (mean %.3f, std %.3f, %.3f .. %.3f %%); %.0f s outside the window\n",
          100 * r->soc_start, 100 * r->soc_end, 100 * r->soc_mean, 100 * r->soc_std, 100 * r->soc_min,
          100 * r->soc_max, r->time_outside_window_s);
  fprintf(out, "genset %.3f kWh on the bus, on %.0f s; battery current %.1f .. %.1f A (RMS %.1f A), peak %.2f kW\n",
          e->genset_electrical_J / 3.6e6, r->genset_on_time_s, r->battery_current_min_A, r->battery_current_max_A,
          r->battery_current_rms_A, r->battery_power_max_W / 1000.0);
  fprintf(out, "traction %.3f kWh, regenerated %.3f kWh; unmet %.0f J in %d steps, regen cut %.0f J, curtailed %.0f J\n",
          e->motor_drive_J / 3.6e6, e->motor_regen_J / 3.6e6, e->unmet_J, r->unmet_steps, e->regen_cut_J,
          e->genset_curtailed_J);
}
