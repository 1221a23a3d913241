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

/* Scooter mode: the run of rt_scooter_simulate (its repeat and grade in r);
 * `strategy` the manager's name as `calforge ems simulate --tables FILE`
 * prints it ("tuned", "tuned_state"). */
void rt_scooter_write_json(FILE *out, const char *strategy, const char *cycle, const rt_scooter_result *r);
void rt_scooter_write_text(FILE *out, const char *set_name, const char *cycle, const rt_scooter_result *r);

#ifdef __cplusplus
}
#endif

#endif /* RT_REPORT_H */
