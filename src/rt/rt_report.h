/* calforge-rt: the run's result as JSON (the fields of
 * `calforge ev simulate --json`, plant/plant_ev_report.h; in scooter mode those of
 * `calforge ems simulate --json`, ems/report.cpp ems_run_json) or as text. */
#ifndef RT_REPORT_H
#define RT_REPORT_H

#include <stdio.h>

#include "rt_scooter.h"
#include "rt_sim.h"

#ifdef __cplusplus
extern "C" {
#endif

void rt_write_json(FILE *out, const char *cycle, const rt_result *r);
void rt_write_text(FILE *out, const char *set_name, const char *cycle, const rt_result *r);

/* Scooter mode: `repeat` copies of `cycle` on a grade of grade_pct %; the
 * strategy is named "tuned" (the file's tuned fuzzy system, as
 * `calforge ems simulate --strategy tuned --tables FILE`). */
/* `strategy`: the manager's name as calforge ems simulate prints it ("tuned", "fuzzy_state"). */
void rt_scooter_write_json(FILE *out, const char *strategy, const char *cycle, int repeat, double grade_pct,
                           const rt_scooter_result *r);
void rt_scooter_write_text(FILE *out, const char *set_name, const char *cycle, int repeat, double grade_pct,
                           const rt_scooter_result *r);

#ifdef __cplusplus
}
#endif

#endif /* RT_REPORT_H */
