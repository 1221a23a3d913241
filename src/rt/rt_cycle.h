/* calforge-rt: drive cycles (SPEC Part D) in the CSV format of calforge,
 * read by calforge's own parser (src/formats/cycle_csv.h: the format, and
 * every problem it names). SI inside: m/s and rad.
 */
#ifndef RT_CYCLE_H
#define RT_CYCLE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  char name[64];     /* file stem ("ftp75") */
  double *time_s;    /* n, strictly increasing */
  double *speed_mps; /* n, >= 0 */
  double *grade_rad; /* n, atan(grade_pct / 100) */
  size_t n;
} rt_cycle;

/* Reads `path`. 0 on success; on failure -1 and `err` (size errlen) holds
 * the problems, one line each ("file:line:col: what: rule"; the first 20 and
 * how many more, as much as fits). The cycle owns heap arrays: rt_cycle_free. */
int rt_cycle_load(const char *path, rt_cycle *c, char *err, size_t errlen);
void rt_cycle_free(rt_cycle *c);

#ifdef __cplusplus
}
#endif

#endif /* RT_CYCLE_H */
