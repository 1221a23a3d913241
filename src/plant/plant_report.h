/* The kinds of the report fields (plant_ev_report.h, plant_scooter_report.h):
 * X(key, kind, value) with kind NUM (a double), COUNT (a size_t), INT (an
 * int >= 0) or BOOL (an int, 0 or 1). C writers print each kind their way;
 * C++ writers take plant_report_<kind>(value), the value in the type a JSON
 * library writes as that kind (a bool for BOOL).
 *
 * Plain C99, also valid C++. */
#ifndef PLANT_REPORT_H
#define PLANT_REPORT_H

#include <stddef.h>

#ifdef __cplusplus
inline double plant_report_NUM(double v) { return v; }
inline size_t plant_report_COUNT(size_t v) { return v; }
inline int plant_report_INT(int v) { return v; }
inline bool plant_report_BOOL(int v) { return v != 0; }
#endif

#endif /* PLANT_REPORT_H */
