/* calforge's drive-cycle CSV; see cycle_csv.h. */
#include "cycle_csv.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plant_road.h"

#define KMH_PER_MPS 3.6
#define HEADER_RULE "expected time_s,speed_kmh[,grade_pct]"

static const char *const kColumns[3] = {"time_s", "speed_kmh", "grade_pct"};

/* A piece of the text: [b, e). */
typedef struct {
  const char *b;
  const char *e;
} span;

static size_t span_len(span s) { return (size_t)(s.e - s.b); }

static int span_is(span s, const char *word) {
  const size_t n = strlen(word);
  return span_len(s) == n && memcmp(s.b, word, n) == 0;
}

static int is_blank(char c) { return c == ' ' || c == '\t'; }

static span trim(span s) {
  while (s.b < s.e && is_blank(*s.b)) ++s.b;
  while (s.e > s.b && is_blank(s.e[-1])) --s.e;
  return s;
}

static int blank_line(span s) { return span_len(trim(s)) == 0; }

/* The parse's state shared by its helpers. */
typedef struct {
  const cf_cycle_csv_sink *sink;
  long problems;
  int failed; /* a message could not be allocated */
} parse;

/* Formats one problem and hands it to the sink. */
static void report(parse *p, long line, long column, const char *fmt, ...) {
  va_list ap, ap2;
  int n;
  char small[256];
  char *msg = small;
  va_start(ap, fmt);
  va_copy(ap2, ap);
  n = vsnprintf(small, sizeof small, fmt, ap);
  va_end(ap);
  if (n >= 0 && (size_t)n >= sizeof small) {
    msg = (char *)malloc((size_t)n + 1);
    if (msg != NULL) vsnprintf(msg, (size_t)n + 1, fmt, ap2);
  }
  va_end(ap2);
  ++p->problems;
  if (n < 0 || msg == NULL) {
    p->failed = 1;
    return;
  }
  p->sink->problem(p->sink->ctx, line, column, msg);
  if (msg != small) free(msg);
}

/* A cell of a row: its trimmed text and the 1-based column of that text
 * (of the cell's start when it is all blank). */
typedef struct {
  span text;
  long column;
} cell;

#define MAX_CELLS 4 /* the most a row is looked at: 3 columns and the first extra */

/* Splits a line at commas; stores the first MAX_CELLS cells and returns the
 * number of cells. */
static size_t split_cells(span line, cell *cells) {
  size_t n = 0;
  const char *start = line.b;
  for (;;) {
    const char *comma = (const char *)memchr(start, ',', (size_t)(line.e - start));
    const char *end = comma != NULL ? comma : line.e;
    if (n < MAX_CELLS) {
      span raw;
      const char *lead = start;
      raw.b = start;
      raw.e = end;
      while (lead < end && is_blank(*lead)) ++lead;
      if (lead == end) lead = start;
      cells[n].text = trim(raw);
      cells[n].column = (long)(lead - line.b) + 1;
    }
    ++n;
    if (comma == NULL) break;
    start = comma + 1;
  }
  return n;
}

static int ascii_lower(char c) { return (c >= 'A' && c <= 'Z') ? c - 'A' + 'a' : c; }

static int starts_with_nocase(const char *b, const char *e, const char *word) {
  const size_t n = strlen(word);
  size_t i;
  if ((size_t)(e - b) < n) return 0;
  for (i = 0; i < n; ++i)
    if (ascii_lower(b[i]) != word[i]) return 0;
  return 1;
}

static int is_digit(char c) { return c >= '0' && c <= '9'; }

/* The grammar of a double as C++ std::from_chars (general format) reads it,
 * over the whole of [b, e): an optional '-', then inf, infinity, nan or
 * nan(chars) in any case, or a decimal with an optional exponent. No '+'
 * (the caller takes one off), no hex, no blanks. */
static int double_syntax(const char *b, const char *e) {
  const char *s = b;
  int digits = 0;
  if (s < e && *s == '-') ++s;
  if (starts_with_nocase(s, e, "infinity")) return s + 8 == e;
  if (starts_with_nocase(s, e, "inf")) return s + 3 == e;
  if (starts_with_nocase(s, e, "nan")) {
    s += 3;
    if (s == e) return 1;
    if (*s != '(') return 0;
    for (++s; s < e && (is_digit(*s) || *s == '_' || (ascii_lower(*s) >= 'a' && ascii_lower(*s) <= 'z')); ++s) {
    }
    return s + 1 == e && *s == ')';
  }
  while (s < e && is_digit(*s)) ++s, ++digits;
  if (s < e && *s == '.') {
    ++s;
    while (s < e && is_digit(*s)) ++s, ++digits;
  }
  if (digits == 0) return 0;
  if (s < e && (*s == 'e' || *s == 'E')) {
    const char *x = s + 1;
    int exp_digits = 0;
    if (x < e && (*x == '+' || *x == '-')) ++x;
    while (x < e && is_digit(*x)) ++x, ++exp_digits;
    if (exp_digits == 0) return 0; /* from_chars stops before the 'e': trailing text */
    s = x;
  }
  return s == e;
}

enum { NUM_OK, NUM_EMPTY, NUM_NOT_A_NUMBER, NUM_RANGE, NUM_NOT_FINITE, NUM_NO_MEMORY };

/* Full-consumption parse of a cell's text; a leading '+' is accepted. */
static int parse_number(span text, double *out) {
  span d = text;
  char small[64];
  char *buf = small;
  char *end = NULL;
  size_t n;
  double v;
  int rc = NUM_OK;
  if (span_len(text) == 0) return NUM_EMPTY;
  if (span_len(d) > 1 && d.b[0] == '+' && d.b[1] != '-' && d.b[1] != '+') ++d.b;
  if (!double_syntax(d.b, d.e)) return NUM_NOT_A_NUMBER;
  n = span_len(d);
  if (n >= sizeof small) {
    buf = (char *)malloc(n + 1);
    if (buf == NULL) return NUM_NO_MEMORY;
  }
  memcpy(buf, d.b, n);
  buf[n] = '\0';
  errno = 0;
  v = strtod(buf, &end); /* the C locale: calforge never sets another */
  if (end != buf + n) {
    rc = NUM_NOT_A_NUMBER;
  } else if (errno == ERANGE && (isinf(v) || v == 0.0)) {
    rc = NUM_RANGE; /* beyond a double, or below its least subnormal */
  } else if (!isfinite(v)) {
    rc = NUM_NOT_FINITE;
  } else {
    *out = v + 0.0; /* -0 -> +0 */
  }
  if (buf != small) free(buf);
  return rc;
}

/* The message of a number that did not parse (NUM_OK: none). */
static void report_number(parse *p, long line, long column, int rc, const char *col, span text) {
  const int w = (int)span_len(text);
  switch (rc) {
    case NUM_EMPTY:
      report(p, line, column, "%s is empty: expected a number", col);
      break;
    case NUM_NOT_A_NUMBER:
      report(p, line, column, "%s: \"%.*s\" is not a number", col, w, text.b);
      break;
    case NUM_RANGE:
      report(p, line, column, "%s = %.*s: out of the range of a double", col, w, text.b);
      break;
    case NUM_NOT_FINITE:
      report(p, line, column, "%s = %.*s: must be finite", col, w, text.b);
      break;
    case NUM_NO_MEMORY:
      p->failed = 1;
      break;
    default:
      break;
  }
}

static const char *column_list(size_t ncols) {
  return ncols == 3 ? "time_s,speed_kmh,grade_pct" : "time_s,speed_kmh";
}

/* Checks line 1; returns the column count (2 or 3), or 0 after reporting. */
static size_t check_header(parse *p, span line) {
  cell cells[MAX_CELLS];
  const size_t n = split_cells(line, cells);
  size_t matching = 0;
  double ignored;
  while (matching < n && matching < 3 && span_is(cells[matching].text, kColumns[matching])) ++matching;
  if ((n == 2 || n == 3) && matching == n) return n;
  if (parse_number(cells[0].text, &ignored) == NUM_OK || blank_line(line)) {
    report(p, 1, 1, "missing header: " HEADER_RULE);
  } else if (matching >= 2 && n > 3) {
    report(p, 1, cells[3].column, "header has %lu columns: " HEADER_RULE, (unsigned long)n);
  } else if (n == 2 || n == 3) {
    size_t i;
    for (i = matching; i < n; ++i) {
      if (span_is(cells[i].text, kColumns[i])) continue;
      report(p, 1, cells[i].column, "header column %lu is \"%.*s\": expected \"%s\" (" HEADER_RULE ")",
             (unsigned long)(i + 1), (int)span_len(cells[i].text), cells[i].text.b, kColumns[i]);
    }
  } else {
    const span t = trim(line);
    report(p, 1, 1, "header \"%.*s\" is not a cycle header: " HEADER_RULE, (int)span_len(t), t.b);
  }
  return 0;
}

/* The next line of [*at, end): its text without the '\n' and one trailing
 * '\r'; *at moves past it. */
static span next_line(const char **at, const char *end) {
  span s;
  const char *nl = (const char *)memchr(*at, '\n', (size_t)(end - *at));
  s.b = *at;
  s.e = nl != NULL ? nl : end;
  *at = nl != NULL ? nl + 1 : end;
  if (s.e > s.b && s.e[-1] == '\r') --s.e;
  return s;
}

long cf_cycle_csv_parse(const char *text, size_t len, const cf_cycle_csv_sink *sink) {
  parse p;
  const char *begin = text;
  const char *end = text + len;
  const char *at;
  long nlines = 0; /* lines up to the last that is not blank: the rest is ignored */
  long line_no;
  size_t ncols;
  int have_prev = 0;
  double prev_time = 0.0;
  span prev_text = {NULL, NULL};
  long rows = 0;
  long blank_run = 0; /* blank lines since the last row, reported when a row follows */
  p.sink = sink;
  p.problems = 0;
  p.failed = 0;
  if (len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0) begin += 3; /* UTF-8 BOM */
  for (at = begin, line_no = 1; at < end; ++line_no)
    if (!blank_line(next_line(&at, end))) nlines = line_no;
  if (nlines == 0) {
    report(&p, 1, 1, "empty file: " HEADER_RULE " and at least 2 rows");
    return p.failed ? -1 : p.problems;
  }
  at = begin;
  ncols = check_header(&p, next_line(&at, end));
  if (ncols == 0) return p.failed ? -1 : p.problems;
  for (line_no = 2; line_no <= nlines; ++line_no) {
    const span line = next_line(&at, end);
    cell cells[MAX_CELLS];
    size_t n, k;
    double v[3] = {0.0, 0.0, 0.0};
    int ok[3] = {0, 0, 0};
    if (blank_line(line)) {
      ++blank_run;
      continue;
    }
    for (; blank_run > 0; --blank_run) {
      report(&p, line_no - blank_run, 1,
             "blank line: expected a row %s (blank lines are allowed only at the end of the file)",
             column_list(ncols));
    }
    ++rows;
    n = split_cells(line, cells);
    if (n != ncols) {
      const long col = n > ncols ? cells[ncols].column : (long)span_len(line) + 1;
      report(&p, line_no, col, "%lu %s: expected %lu (%s)", (unsigned long)n, n == 1 ? "value" : "values",
             (unsigned long)ncols, column_list(ncols));
      have_prev = 0;
      continue;
    }
    /* Cell by cell, so that a row's problems come in column order. */
    for (k = 0; k < ncols; ++k) {
      const cell *c = &cells[k];
      const int rc = parse_number(c->text, &v[k]);
      ok[k] = rc == NUM_OK;
      if (!ok[k]) {
        report_number(&p, line_no, c->column, rc, kColumns[k], c->text);
      } else if (k == 0 && have_prev && !(v[0] > prev_time)) {
        report(&p, line_no, c->column,
               "time_s = %.*s is not greater than the previous time %.*s: time must be strictly increasing",
               (int)span_len(c->text), c->text.b, (int)span_len(prev_text), prev_text.b);
      } else if (k == 1 && v[1] < 0.0) {
        report(&p, line_no, c->column, "speed_kmh = %.*s: must be >= 0", (int)span_len(c->text), c->text.b);
      }
    }
    if (p.failed) return -1;
    have_prev = ok[0];
    prev_time = v[0];
    prev_text = cells[0].text;
    if (p.problems == 0 &&
        sink->sample(sink->ctx, v[0], v[1] / KMH_PER_MPS, ncols == 3 ? plant_grade_rad(v[2]) : 0.0) != 0) {
      return -1;
    }
  }
  if (rows < 2) {
    report(&p, nlines + 1, 1, "end of file after %ld %s: a cycle needs at least 2 rows", rows,
           rows == 1 ? "row" : "rows");
  }
  return p.failed ? -1 : p.problems;
}
