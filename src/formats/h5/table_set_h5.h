/* Reading a calforge table file (HDF5; its layout: core/hdf5_io.hpp), once,
 * for calforge (core/hdf5_io.cpp read_h5) and calforge-rt (rt/rt_h5.c).
 *
 * cf_h5_read opens the file and reads every table set into memory as the
 * file holds it: each set's string attributes, its tables (datasets that are
 * not dimension scales, in link creation order) with the axis attached to
 * each dimension, and its dimension scales by link name. It checks the
 * layout only (groups of float/integer datasets, one axis a dimension whose
 * length matches, string attributes); what the values must be (finite,
 * increasing axes, units) is each program's to check. A damaged file is
 * named as such: checksum mismatch, truncation, no HDF5 signature.
 *
 * cf_h5_set_check_hash compares a set's content_sha256 attribute with the
 * SHA-256 of its tables in the canonical form (../table_hash_form.h).
 *
 * Messages go to the caller's buffer without the file name (the caller adds
 * it in its own form: "<file>: <message>"). The serial HDF5 library is not
 * thread-safe: callers that read from threads serialise the calls.
 *
 * Plain C99 over the HDF5 C library (and its dimension scales) and
 * libcrypto's SHA-256.
 */
#ifndef CF_FORMATS_TABLE_SET_H5_H
#define CF_FORMATS_TABLE_SET_H5_H

#include <stddef.h>

#include "table_set.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reads `path` into *out (cf_ts_file_free frees it). 0; or -1 with one line
 * in msg (out left empty). A file without a table set is an error. */
int cf_h5_read(const char *path, cf_ts_file *out, char *msg, size_t msglen);

/* Right after a failed HDF5 call (any further call clears the library's error
 * stack): one line into msg saying why `what` failed, from that stack. With
 * `reading`, damage to the file is named first (a checksum on `object`, ""
 * if none; a truncation; no HDF5 signature); then a system call's error text
 * after `what`, else HDF5's innermost message in parentheses, else `what`.
 * The reader's messages, and core/hdf5_io.cpp's writer's (reading 0). */
void cf_h5_failure(const char *what, const char *object, int reading, char *msg, size_t msglen);

/* The content check of a read set:
 *    0  its content_sha256 matches its tables (msg "");
 *    1  it has none and allow_unhashed: msg is the note to print
 *       ("table set <set> has no content_sha256: read unchecked (--allow-unhashed)");
 *   -1  msg is the problem (no content_sha256, or one that does not match). */
int cf_h5_set_check_hash(const cf_ts_set *s, int allow_unhashed, char *msg, size_t msglen);

#ifdef __cplusplus
}
#endif

#endif /* CF_FORMATS_TABLE_SET_H5_H */
