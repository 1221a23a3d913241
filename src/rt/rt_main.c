/* calforge-rt: the lightweight runtime simulator. Runs a drive cycle through
 * the ECU-side runtime (bound regen table, cf_regen_blend) and a minimal plant
 * whose parameters travel inside the table file:
 *
 *   calforge-rt --tables tables/ev_thesis.h5 --cycle calib/cycles/ftp75.csv
 *               --braking active|passive [--dt S] [--json]
 *
 * The embedded build (tables compiled in) takes no --tables. Bad input: one
 * line on stderr, exit 1; nothing is written to stdout then.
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
    fprintf(out, "usage: calforge-rt --tables FILE.h5 --cycle FILE.csv [--braking active|passive] [--dt S] [--json]\n");
  else
    fprintf(out, "usage: calforge-rt --cycle FILE.csv [--braking active|passive] [--dt S] [--json]\n"
                 "(tables compiled in)\n");
  return out == stdout ? 0 : 1;
}

static int rt_die(const char *msg) {
  fprintf(stderr, "calforge-rt: %s\n", msg);
  return 1;
}

int main(int argc, char **argv) {
  const char *tables = NULL, *cycle_path = NULL, *braking_s = "active";
  double dt = 0.0;
  int json = 0, have_dt = 0, i, rc;
  cf_braking_t braking;
  char err[1024];
  rt_loaded model;
  rt_cycle cycle;
  rt_stop *stops;
  size_t n_stops;
  rt_result res;

  for (i = 1; i < argc; ++i) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) return rt_usage(stdout);
    if (strcmp(a, "--json") == 0) {
      json = 1;
    } else if ((strcmp(a, "--tables") == 0 || strcmp(a, "--cycle") == 0 || strcmp(a, "--braking") == 0 ||
                strcmp(a, "--dt") == 0) && i + 1 < argc) {
      const char *v = argv[++i];
      if (strcmp(a, "--tables") == 0) tables = v;
      else if (strcmp(a, "--cycle") == 0) cycle_path = v;
      else if (strcmp(a, "--braking") == 0) braking_s = v;
      else {
        char *end = NULL;
        errno = 0;
        dt = strtod(v, &end);
        if (end == v || *end != '\0' || errno == ERANGE || !isfinite(dt) || !(dt >= 1e-4 && dt <= 1.0)) {
          snprintf(err, sizeof err, "--dt = %s: must be a number in 0.0001 .. 1 s", v);
          return rt_die(err);
        }
        have_dt = 1;
      }
    } else {
      snprintf(err, sizeof err, "%s: unknown option or missing value (see --help)", a);
      return rt_die(err);
    }
  }
  if (strcmp(braking_s, "active") == 0) braking = CF_BRAKING_ACTIVE;
  else if (strcmp(braking_s, "passive") == 0) braking = CF_BRAKING_PASSIVE;
  else {
    snprintf(err, sizeof err, "--braking = %s: must be active or passive", braking_s);
    return rt_die(err);
  }
  if (rt_load_reads_files() && tables == NULL) return rt_die("--tables FILE.h5 is required (see --help)");
  if (!rt_load_reads_files() && tables != NULL)
    return rt_die("--tables: this build has its tables compiled in and reads no table file");
  if (cycle_path == NULL) return rt_die("--cycle FILE.csv is required (see --help)");

  if (rt_load(tables, &model, err, sizeof err) != 0) return rt_die(err);
  if (rt_cycle_load(cycle_path, &cycle, err, sizeof err) != 0) {
    rt_loaded_free(&model);
    return rt_die(err);
  }
  {
    double vmax = 0.0;
    const double top = rt_top_speed_mps(&model.model.plant);
    size_t k;
    for (k = 0; k < cycle.n; ++k) vmax = cycle.speed_mps[k] > vmax ? cycle.speed_mps[k] : vmax;
    if (vmax > top * (1.0 + 1e-9)) {
      snprintf(err, sizeof err, "--cycle %s: cycle %s reaches %.5g km/h, above the %.5g km/h the motor's top speed allows",
               cycle_path, cycle.name, vmax * 3.6, top * 3.6);
      rt_cycle_free(&cycle);
      rt_loaded_free(&model);
      return rt_die(err);
    }
  }
  if (!have_dt) dt = model.model.plant.dt_s;
  if (!(dt <= cycle.time_s[cycle.n - 1] - cycle.time_s[0])) {
    snprintf(err, sizeof err, "--dt = %g s: longer than the cycle", dt);
    rt_cycle_free(&cycle);
    rt_loaded_free(&model);
    return rt_die(err);
  }
  n_stops = rt_find_stops(&cycle, NULL, 0);
  stops = (rt_stop *)malloc((n_stops > 0 ? n_stops : 1) * sizeof *stops);
  if (stops == NULL) {
    rt_cycle_free(&cycle);
    rt_loaded_free(&model);
    return rt_die("out of memory");
  }
  rc = rt_simulate(&model.model, &cycle, braking, dt, model.model.plant.initial_soc, stops, n_stops, &res);
  if (rc != CF_OK) {
    snprintf(err, sizeof err, "the simulation stopped: %s", cf_strerror(rc));
  } else if (json) {
    rt_write_json(stdout, cycle.name, &res);
  } else {
    rt_write_text(stdout, model.model.name, cycle.name, &res);
  }
  free(stops);
  rt_cycle_free(&cycle);
  rt_loaded_free(&model);
  if (rc != CF_OK) return rt_die(err);
  return fflush(stdout) == 0 ? 0 : rt_die("cannot write the result to stdout");
}
