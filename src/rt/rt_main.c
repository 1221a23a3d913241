/* calforge-rt: the lightweight runtime simulator. Runs a drive cycle through
 * the ECU-side runtime and a minimal plant whose parameters travel inside the
 * table file. The file says which vehicle it is:
 *
 *   EV (regen table, cf_regen_blend):
 *   calforge-rt --tables tables/ev_thesis.h5 --cycle calib/cycles/ftp75.csv
 *               [--braking active|passive] [--dt S] [--json] [--allow-unhashed]
 *               [--thermal on|off] [--ambient-C T] [--battery-temperature-C T]
 *   scooter (tuned fuzzy energy manager, cf_fuzzy_map):
 *   calforge-rt --tables tables/scooter_rex_fuzzy.h5 --cycle calib/cycles/ece15.csv
 *               [--repeat N] [--grade-pct G] [--soc0-pct S] [--dt S] [--json]
 *
 * The embedded build (EV tables compiled in) takes no --tables. Bad input:
 * one line on stderr, exit 1; nothing is written to stdout then.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rt_cycle.h"
#include "rt_load.h"
#include "rt_report.h"
#include "rt_sim.h"

static int rt_usage(FILE *out) {
  if (rt_load_reads_files())
    fprintf(out, "usage: calforge-rt --tables FILE.h5 --cycle FILE.csv [--dt S] [--json] [--allow-unhashed]\n"
                 "  EV table file:      [--braking active|passive] [--thermal on|off] [--ambient-C T]\n"
                 "                      [--battery-temperature-C T]\n"
                 "  scooter table file: [--repeat N] [--grade-pct G] [--soc0-pct S] [--manager fuzzy|fuzzy_state]\n");
  else
    fprintf(out, "usage: calforge-rt --cycle FILE.csv [--dt S] [--json]   (tables compiled in)\n"
                 "  an EV's set:       [--braking active|passive]\n"
                 "  a scooter's set:   [--repeat N] [--grade-pct G] [--soc0-pct S] [--manager fuzzy|fuzzy_state]\n");
  return out == stdout ? 0 : 1;
}

/* One line per problem: a message of several lines gets the prefix on each. */
static int rt_die(const char *msg) {
  const char *nl;
  while ((nl = strchr(msg, '\n')) != NULL) {
    fprintf(stderr, "calforge-rt: %.*s\n", (int)(nl - msg), msg);
    msg = nl + 1;
  }
  fprintf(stderr, "calforge-rt: %s\n", msg);
  return 1;
}

/* A number option's value: the whole text a finite number in [lo, hi]. */
static int rt_number(const char *opt, const char *v, double lo, double hi, const char *unit, double *out, char *err,
                     size_t errlen) {
  char *end = NULL;
  double x;
  errno = 0;
  x = strtod(v, &end);
  if (end == v || *end != '\0' || errno == ERANGE || !isfinite(x) || !(x >= lo && x <= hi)) {
    snprintf(err, errlen, "%s = %s: must be a number in %g .. %g%s%s", opt, v, lo, hi, unit[0] ? " " : "", unit);
    return -1;
  }
  *out = x;
  return 0;
}

/* The EV's pack temperature options (ev simulate's): --thermal on|off,
 * --ambient-C (soaks the pack there), --battery-temperature-C (its start). */
typedef struct {
  int have_thermal, thermal_on, have_ambient, have_start;
  double ambient_C, start_C;
} rt_ev_thermal_opts;

/* EV mode: the cycle through the regen table and the brake blending. */
static int rt_run_ev(const rt_loaded *model, const rt_cycle *cycle, const char *cycle_path, cf_braking_t braking,
                     double dt, const rt_ev_thermal_opts *to, int json) {
  const plant_ev *p = &model->model.plant;
  const int thermal = to->have_thermal ? to->thermal_on : p->thermal_enabled != 0.0;
  rt_thermal_run th;
  char err[1024];
  rt_stop *stops;
  size_t n_stops, k;
  rt_result res;
  int rc;
  double vmax = 0.0;
  const double top = rt_top_speed_mps(&model->model.plant);
  for (k = 0; k < cycle->n; ++k) vmax = cycle->speed_mps[k] > vmax ? cycle->speed_mps[k] : vmax;
  if (vmax > top * (1.0 + 1e-9)) {
    snprintf(err, sizeof err, "--cycle %s: cycle %s reaches %.5g km/h, above the %.5g km/h the motor's top speed allows",
             cycle_path, cycle->name, vmax * 3.6, top * 3.6);
    return rt_die(err);
  }
  if (thermal) {
    const plant_axis *tc = &p->battery_voc_by_temperature_V.x;
    if (!(p->thermal_heat_capacity_J_per_K > 0.0)) /* the tables over temperature: rt_load_set.c requires them */
      return rt_die("--thermal on: the table file's plant has no thermal model (cell data without [thermal])");
    th.ambient_C = to->have_ambient ? to->ambient_C : p->thermal_ambient_C;
    th.temperature_start_C = to->have_start ? to->start_C : (to->have_ambient ? to->ambient_C : p->battery_temperature_C);
    if (!(th.temperature_start_C >= tc->x[0] && th.temperature_start_C <= tc->x[tc->n - 1])) {
      snprintf(err, sizeof err, "%s: battery temperature %g C: outside the cell data's %g .. %g C; not extrapolated",
               to->have_start ? "--battery-temperature-C" : "--ambient-C", th.temperature_start_C, tc->x[0],
               tc->x[tc->n - 1]);
      return rt_die(err);
    }
  } else if ((to->have_start && to->start_C != p->battery_temperature_C) ||
             (!to->have_start && to->have_ambient && to->ambient_C != p->battery_temperature_C)) {
    snprintf(err, sizeof err, "%s = %g C: without the thermal model the pack stays at the plant's %g C (ev simulate "
             "rebuilds it; here rebuild the tables with battery.temperature_C = %g, or pass --thermal on)",
             to->have_start ? "--battery-temperature-C" : "--ambient-C", to->have_start ? to->start_C : to->ambient_C,
             p->battery_temperature_C, to->have_start ? to->start_C : to->ambient_C);
    return rt_die(err);
  }
  n_stops = rt_find_stops(cycle, NULL, 0);
  stops = (rt_stop *)malloc((n_stops > 0 ? n_stops : 1) * sizeof *stops);
  if (stops == NULL) return rt_die("out of memory");
  rc = rt_simulate_thermal(&model->model, cycle, braking, dt, p->initial_soc, thermal ? &th : NULL, stops, n_stops,
                           &res);
  free(stops);
  if (rc != CF_OK) {
    snprintf(err, sizeof err, "the simulation stopped: %s", cf_strerror(rc));
    return rt_die(err);
  }
  if (json) rt_write_json(stdout, cycle->name, &res);
  else rt_write_text(stdout, model->model.name, cycle->name, &res);
  return 0;
}

/* Scooter mode: the cycle repeated on a grade, through the fuzzy manager. */
static int rt_run_scooter(const rt_loaded *model, const rt_cycle *cycle, int repeat, double grade_pct,
                          double soc0_pct, int have_soc0, double dt, rt_manager mgr, int json) {
  const rt_scooter_model *m = &model->scooter;
  const rt_scooter_plant *p = &m->plant;
  char err[1024];
  rt_scooter_profile prof;
  rt_scooter_result res;
  const double soc0 = have_soc0 ? soc0_pct / 100.0 : p->initial_soc;
  int rc;
  if (!(soc0 >= p->battery_soc_min && soc0 <= p->battery_soc_max)) {
    snprintf(err, sizeof err, "--soc0-pct = %g: outside the battery's SOC range %g .. %g %%", soc0_pct,
             100 * p->battery_soc_min, 100 * p->battery_soc_max);
    return rt_die(err);
  }
  if (mgr == RT_MANAGER_FUZZY_STATE && !m->has_state) {
    snprintf(err, sizeof err, "--manager fuzzy_state: %s has no stateful manager (fuzzy_state_* tables)", m->name);
    return rt_die(err);
  }
  if (rt_scooter_profile_build(m, cycle, repeat, grade_pct, dt, &prof, err, sizeof err) != 0) return rt_die(err);
  rc = rt_scooter_simulate(m, &prof, soc0, mgr, &res);
  rt_scooter_profile_free(&prof);
  if (rc != CF_OK) {
    snprintf(err, sizeof err, "the simulation stopped: %s", cf_strerror(rc));
    return rt_die(err);
  }
  if (json)
    rt_scooter_write_json(stdout, mgr == RT_MANAGER_FUZZY_STATE ? "tuned_state" : "tuned", cycle->name, &res);
  else rt_scooter_write_text(stdout, m->name, cycle->name, &res);
  return 0;
}

int main(int argc, char **argv) {
  const char *tables = NULL, *cycle_path = NULL, *braking_s = NULL, *manager_s = NULL;
  const char *scooter_opt = NULL; /* the first scooter-only option given */
  double dt = 0.0, grade_pct = 0.0, soc0_pct = 0.0, repeat_d = 1.0;
  int json = 0, have_soc0 = 0, i, rc;
  rt_load_options load_opt = {0};
  rt_ev_thermal_opts thermal_opt = {0, 0, 0, 0, 0.0, 0.0};
  const char *ev_opt = NULL; /* the first EV-only temperature option given */
  cf_braking_t braking = CF_BRAKING_ACTIVE;
  char err[1024];
  rt_loaded model;
  rt_cycle cycle;

  for (i = 1; i < argc; ++i) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) return rt_usage(stdout);
    if (strcmp(a, "--json") == 0) {
      json = 1;
    } else if (strcmp(a, "--allow-unhashed") == 0) {
      /* A foreign file without content_sha256, read unchecked (rt_load.h). */
      if (!rt_load_reads_files()) return rt_die("--allow-unhashed: this build has its tables compiled in and reads no table file");
      load_opt.allow_unhashed = 1;
    } else if ((strcmp(a, "--tables") == 0 || strcmp(a, "--cycle") == 0 || strcmp(a, "--braking") == 0 ||
                strcmp(a, "--dt") == 0 || strcmp(a, "--repeat") == 0 || strcmp(a, "--grade-pct") == 0 ||
                strcmp(a, "--soc0-pct") == 0 || strcmp(a, "--manager") == 0 || strcmp(a, "--thermal") == 0 ||
                strcmp(a, "--ambient-C") == 0 || strcmp(a, "--battery-temperature-C") == 0) &&
               i + 1 < argc) {
      const char *v = argv[++i];
      if (strcmp(a, "--tables") == 0) tables = v;
      else if (strcmp(a, "--thermal") == 0 || strcmp(a, "--ambient-C") == 0 || strcmp(a, "--battery-temperature-C") == 0) {
        if (ev_opt == NULL) ev_opt = a;
        if (strcmp(a, "--thermal") == 0) {
          if (strcmp(v, "on") != 0 && strcmp(v, "off") != 0) {
            snprintf(err, sizeof err, "--thermal = %s: must be on or off", v);
            return rt_die(err);
          }
          thermal_opt.have_thermal = 1;
          thermal_opt.thermal_on = strcmp(v, "on") == 0;
        } else if (strcmp(a, "--ambient-C") == 0) {
          if (rt_number(a, v, -40.0, 60.0, "C", &thermal_opt.ambient_C, err, sizeof err)) return rt_die(err);
          thermal_opt.have_ambient = 1;
        } else {
          if (rt_number(a, v, -40.0, 80.0, "C", &thermal_opt.start_C, err, sizeof err)) return rt_die(err);
          thermal_opt.have_start = 1;
        }
      }
      else if (strcmp(a, "--cycle") == 0) cycle_path = v;
      else if (strcmp(a, "--braking") == 0) braking_s = v;
      else if (strcmp(a, "--dt") == 0) {
        if (rt_number(a, v, 1e-4, 1.0, "s", &dt, err, sizeof err)) return rt_die(err);
      } else {
        if (scooter_opt == NULL) scooter_opt = a;
        if (strcmp(a, "--manager") == 0) {
          manager_s = v;
        } else if (strcmp(a, "--repeat") == 0) {
          if (rt_number(a, v, 1, 100000, "", &repeat_d, err, sizeof err)) return rt_die(err);
          if (repeat_d != floor(repeat_d)) {
            snprintf(err, sizeof err, "--repeat = %s: must be a whole number of cycles", v);
            return rt_die(err);
          }
        } else if (strcmp(a, "--grade-pct") == 0) {
          if (rt_number(a, v, -100, 100, "%", &grade_pct, err, sizeof err)) return rt_die(err);
        } else {
          if (rt_number(a, v, 0, 100, "%", &soc0_pct, err, sizeof err)) return rt_die(err);
          have_soc0 = 1;
        }
      }
    } else {
      snprintf(err, sizeof err, "%s: unknown option or missing value (see --help)", a);
      return rt_die(err);
    }
  }
  if (braking_s == NULL || strcmp(braking_s, "active") == 0) braking = CF_BRAKING_ACTIVE;
  else if (strcmp(braking_s, "passive") == 0) braking = CF_BRAKING_PASSIVE;
  else {
    snprintf(err, sizeof err, "--braking = %s: must be active or passive", braking_s);
    return rt_die(err);
  }
  if (manager_s != NULL && strcmp(manager_s, "fuzzy") != 0 && strcmp(manager_s, "fuzzy_state") != 0) {
    snprintf(err, sizeof err, "--manager = %s: must be fuzzy or fuzzy_state", manager_s);
    return rt_die(err);
  }
  if (rt_load_reads_files() && tables == NULL) return rt_die("--tables FILE.h5 is required (see --help)");
  if (!rt_load_reads_files() && tables != NULL)
    return rt_die("--tables: this build has its tables compiled in and reads no table file");
  if (cycle_path == NULL) return rt_die("--cycle FILE.csv is required (see --help)");

  if (rt_load(tables, &load_opt, &model, err, sizeof err) != 0) return rt_die(err);
  if (model.kind == RT_KIND_EV && scooter_opt != NULL) {
    snprintf(err, sizeof err, "%s: only for a scooter table file; %s is an EV's (regen table)", scooter_opt,
             tables ? tables : "the compiled-in set");
    rt_loaded_free(&model);
    return rt_die(err);
  }
  if (model.kind == RT_KIND_SCOOTER && ev_opt != NULL) {
    snprintf(err, sizeof err, "%s: only for an EV table file; %s is a scooter's (fuzzy energy manager)", ev_opt,
             tables ? tables : "the compiled-in set");
    rt_loaded_free(&model);
    return rt_die(err);
  }
  if (model.kind == RT_KIND_SCOOTER && braking_s != NULL) {
    snprintf(err, sizeof err, "--braking: only for an EV table file; %s is a scooter's (fuzzy energy manager)",
             tables ? tables : "the compiled-in set");
    rt_loaded_free(&model);
    return rt_die(err);
  }
  {
    static char cycle_err[32768]; /* up to 21 problem lines, each naming the file */
    if (rt_cycle_load(cycle_path, &cycle, cycle_err, sizeof cycle_err) != 0) {
      rt_loaded_free(&model);
      return rt_die(cycle_err);
    }
  }
  /* The step: --dt, or the one the table file's plant was made for. */
  if (dt == 0.0) dt = model.kind == RT_KIND_SCOOTER ? model.scooter.plant.dt_s : model.model.plant.dt_s;
  if (!(dt <= cycle.time_s[cycle.n - 1] - cycle.time_s[0])) {
    snprintf(err, sizeof err, "--dt = %g s: longer than the cycle", dt);
    rt_cycle_free(&cycle);
    rt_loaded_free(&model);
    return rt_die(err);
  }
  rc = model.kind == RT_KIND_SCOOTER
           ? rt_run_scooter(&model, &cycle, (int)repeat_d, grade_pct, soc0_pct, have_soc0, dt,
                            manager_s != NULL && strcmp(manager_s, "fuzzy_state") == 0 ? RT_MANAGER_FUZZY_STATE
                                                                                         : RT_MANAGER_FUZZY,
                            json)
           : rt_run_ev(&model, &cycle, cycle_path, braking, dt, &thermal_opt, json);
  rt_cycle_free(&cycle);
  rt_loaded_free(&model);
  if (rc != 0) return rc;
  return fflush(stdout) == 0 ? 0 : rt_die("cannot write the result to stdout");
}
