/* calforge-rt: the content hash of a table file's set, checked as calforge's
 * read_h5 checks it (core/table_set.cpp, TableSet::content_sha256, canonical
 * form v1): a calforge table file must carry its content_sha256 attribute and
 * the tables read must match it. The Fletcher-32 checksums catch damage; this
 * catches an edited file (a unit or value changed, the checksums recomputed).
 * SHA-256 from OpenSSL's libcrypto. */
#ifndef RT_H5_HASH_H
#define RT_H5_HASH_H

#include <hdf5.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 0 if the set `set` (open as `group`) of `path` carries a content_sha256
 * that matches its tables; else -1 with one line in err ("<path>: table set
 * <set> has no content_sha256 attribute: ..." or "... does not match ...").
 * allow_unhashed = 1 (--allow-unhashed): a set without the attribute is
 * accepted, with one note on stderr ("<path>: table set <set> has no
 * content_sha256: read unchecked (--allow-unhashed)", as calforge says it);
 * a hash that does not match is still refused. */
int rt_h5_hash_check(const char *path, hid_t group, const char *set, int allow_unhashed, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif /* RT_H5_HASH_H */
