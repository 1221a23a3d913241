/* calforge's drive-cycle CSV (SPEC Part D), read once for both programs:
 * calforge (core/cycle.cpp) and calforge-rt (rt/rt_cycle.c) parse a cycle
 * file with this code, so a file one accepts the other accepts, and both
 * name the same problems in the same words.
 *
 * The format: a header `time_s,speed_kmh` or `time_s,speed_kmh,grade_pct`,
 * then one row per sample: strictly increasing finite time (s), finite speed
 * >= 0 (km/h), finite grade (%). Tolerated: a UTF-8 BOM, CRLF line ends,
 * spaces and tabs around a cell, a leading '+', blank lines at the end. Not a
 * number: hex, trailing text, an empty cell. inf and nan are numbers that
 * are not finite (said so).
 *
 * Every problem of the file is reported (a bad header stops the reading:
 * without it the rows mean nothing), each once, with its 1-based line and
 * column, in file order and, within a row, in column order.
 *
 * Plain C99; no globals; allocates only for the text of a message.
 */
#ifndef CF_FORMATS_CYCLE_CSV_H
#define CF_FORMATS_CYCLE_CSV_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* How the two programs list a file's problems: all of them up to one more
 * than this, else the first CF_CYCLE_CSV_LISTED_PROBLEMS and a line
 * "... and N more problems". */
#define CF_CYCLE_CSV_LISTED_PROBLEMS 20

/* Where the parser's results go. */
typedef struct {
  void *ctx;
  /* One problem: line and column are 1-based; message is one line, no
   * location, valid only during the call. */
  void (*problem)(void *ctx, long line, long column, const char *message);
  /* One good sample in SI (s, m/s, rad), called while the file has no problem
   * so far (the rows up to the first problem). Nonzero refuses it: the parse
   * stops at once and returns -1 (e.g. out of memory). */
  int (*sample)(void *ctx, double time_s, double speed_mps, double grade_rad);
} cf_cycle_csv_sink;

/* Parses the file's text [text, text + len). Returns the number of problems
 * reported (0: every sample was delivered and there are at least 2), or -1
 * when sample() refused one or a message could not be allocated. */
long cf_cycle_csv_parse(const char *text, size_t len, const cf_cycle_csv_sink *sink);

#ifdef __cplusplus
}
#endif

#endif /* CF_FORMATS_CYCLE_CSV_H */
