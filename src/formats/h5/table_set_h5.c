/* Reading a calforge table file: table_set_h5.h. The messages are the ones
 * calforge has always given for a damaged or foreign file; every HDF5 failure
 * is diagnosed right after the failing call (closing a handle clears the
 * library's error stack), from that stack: a checksum, a truncation, a
 * missing signature, a system call's error text, or else HDF5's innermost
 * message. */
#include "table_set_h5.h"

#include <hdf5.h>
#include <hdf5_hl.h>
#include <openssl/evp.h>

#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "table_hash_form.h"

#define H5R_TEXT 1024 /* message fragments (object names in messages are cut there) */

typedef struct {
  char *msg;
  size_t len;
} h5r;

/* msg = the formatted problem; returns -1. */
static int h5r_bad(h5r *r, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(r->msg, r->len, fmt, ap);
  va_end(ap);
  return -1;
}

/* What the library's error stack says, walked from the API call inwards. */
typedef struct {
  int checksum, truncated, signature;
  int have_errno;
  char errno_text[256]; /* the first "error message = '...'" (a system call's strerror) */
  char innermost[512];  /* the innermost non-empty description */
} h5r_stack;

static int h5r_contains_lower(const char *s, const char *word) {
  const size_t n = strlen(word), len = strlen(s);
  size_t i, k;
  for (i = 0; i + n <= len; ++i) {
    for (k = 0; k < n && tolower((unsigned char)s[i + k]) == word[k]; ++k) {
    }
    if (k == n) return 1;
  }
  return 0;
}

static herr_t h5r_walk(unsigned n, const H5E_error2_t *e, void *data) {
  h5r_stack *s = (h5r_stack *)data;
  const char *d = e->desc != NULL ? e->desc : "";
  static const char key[] = "error message = '";
  const char *p;
  (void)n;
  s->checksum |= h5r_contains_lower(d, "checksum");
  s->truncated |= h5r_contains_lower(d, "truncated");
  s->signature |= h5r_contains_lower(d, "signature");
  if (!s->have_errno && (p = strstr(d, key)) != NULL) {
    const char *start = p + sizeof key - 1, *end = strchr(start, '\'');
    const size_t len = end != NULL ? (size_t)(end - start) : strlen(start);
    snprintf(s->errno_text, sizeof s->errno_text, "%.*s", (int)len, start);
    s->have_errno = 1;
  }
  if (d[0] != '\0') snprintf(s->innermost, sizeof s->innermost, "%s", d);
  return 0;
}

void cf_h5_failure(const char *what, const char *object, int reading, char *msg, size_t msglen) {
  h5r_stack s;
  memset(&s, 0, sizeof s);
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, h5r_walk, &s);
  if (reading && s.checksum)
    snprintf(msg, msglen, "checksum mismatch%s%s (file corrupted)", object[0] != '\0' ? " in " : "", object);
  else if (reading && s.truncated)
    snprintf(msg, msglen, "not an HDF5 file or truncated (file ends before its stored size)");
  else if (reading && s.signature)
    snprintf(msg, msglen, "not an HDF5 file or truncated (no HDF5 signature found)");
  else if (s.have_errno)
    snprintf(msg, msglen, "%s: %s", what, s.errno_text);
  else if (s.innermost[0] != '\0')
    snprintf(msg, msglen, "%s (HDF5: %s)", what, s.innermost);
  else
    snprintf(msg, msglen, "%s", what);
}

/* Right after a failed HDF5 call: `what` failed (on `object`, "" if none). */
static int h5r_fail(h5r *r, const char *what, const char *object) {
  cf_h5_failure(what, object, 1, r->msg, r->len);
  return -1;
}

/* h5r_fail, then `id` closed with `close` (in that order: closing clears the
 * error stack the diagnosis reads). */
static int h5r_fail_close(h5r *r, const char *what, const char *object, hid_t id, herr_t (*close)(hid_t)) {
  h5r_fail(r, what, object);
  close(id);
  return -1;
}

/* ---- attributes ------------------------------------------------------------ */

/* Attribute `name` of `obj` (called `object` in messages) as one string. */
static int h5r_string_attr(h5r *r, hid_t obj, const char *object, const char *name, char **out) {
  char self[H5R_TEXT], what[H5R_TEXT + 16];
  hid_t attr, ftype, space;
  int rc = -1;
  snprintf(self, sizeof self, "attribute %s of %s", name, object);
  snprintf(what, sizeof what, "cannot read %s", self);
  attr = H5Aopen(obj, name, H5P_DEFAULT);
  if (attr < 0) return h5r_fail(r, what, self);
  ftype = H5Aget_type(attr);
  if (ftype < 0) return h5r_fail_close(r, what, self, attr, H5Aclose);
  space = H5Aget_space(attr);
  if (space < 0) {
    h5r_fail(r, what, self);
  } else if (H5Tget_class(ftype) != H5T_STRING || H5Sget_simple_extent_npoints(space) != 1) {
    h5r_bad(r, "%s is not a single string", self);
  } else {
    const htri_t variable = H5Tis_variable_str(ftype);
    if (variable < 0) {
      h5r_fail(r, what, "");
    } else if (variable > 0) { /* e.g. written by h5py */
      hid_t mtype = H5Tcopy(H5T_C_S1);
      char *p = NULL;
      if (mtype < 0 || H5Tset_size(mtype, H5T_VARIABLE) < 0 || H5Tset_cset(mtype, H5Tget_cset(ftype)) < 0) {
        h5r_fail(r, what, "");
      } else if (H5Aread(attr, mtype, &p) < 0) {
        h5r_fail(r, what, self);
      } else {
        *out = cf_ts_strdup(p != NULL ? p : "");
        H5free_memory(p);
        rc = *out != NULL ? 0 : h5r_bad(r, "out of memory");
      }
      if (mtype >= 0) H5Tclose(mtype);
    } else {
      const size_t n = H5Tget_size(ftype);
      char *buf = (char *)calloc(n + 1, 1);
      if (buf == NULL) {
        h5r_bad(r, "out of memory");
      } else if (H5Aread(attr, ftype, buf) < 0) {
        h5r_fail(r, what, self);
        free(buf);
      } else {
        *out = buf; /* NUL-terminated at the first NUL of a padded string */
        rc = 0;
      }
    }
  }
  if (space >= 0) H5Sclose(space);
  H5Tclose(ftype);
  H5Aclose(attr);
  return rc;
}

/* The attribute if present, else "" (*out always set on success). */
static int h5r_optional_attr(h5r *r, hid_t obj, const char *object, const char *name, char **out) {
  char what[H5R_TEXT + 32];
  const htri_t has = H5Aexists(obj, name);
  if (has < 0) {
    snprintf(what, sizeof what, "cannot read attributes of %s", object);
    return h5r_fail(r, what, object);
  }
  if (has > 0) return h5r_string_attr(r, obj, object, name, out);
  *out = cf_ts_strdup("");
  return *out != NULL ? 0 : h5r_bad(r, "out of memory");
}

/* A growable list of names. */
typedef struct {
  char **v;
  size_t n, cap;
  int oom;
} h5r_names;

/* Appends `owned` (a heap string, the list's from now on; freed on failure). */
static int h5r_names_take(h5r_names *l, char *owned) {
  if (owned != NULL && l->n == l->cap) {
    const size_t cap = l->cap != 0 ? 2 * l->cap : 16;
    char **grown = (char **)realloc(l->v, cap * sizeof *grown);
    if (grown == NULL) {
      free(owned);
      owned = NULL;
    } else {
      l->v = grown;
      l->cap = cap;
    }
  }
  if (owned == NULL) return l->oom = 1, -1;
  l->v[l->n++] = owned;
  return 0;
}

static void h5r_names_free(h5r_names *l) {
  size_t i;
  for (i = 0; i < l->n; ++i) free(l->v[i]);
  free(l->v);
  memset(l, 0, sizeof *l);
}

static herr_t h5r_attr_name_cb(hid_t loc, const char *name, const H5A_info_t *info, void *data) {
  (void)loc;
  (void)info;
  return h5r_names_take((h5r_names *)data, cf_ts_strdup(name)) == 0 ? 0 : -1;
}

/* The attribute names of an object, in name order. */
static int h5r_attr_names(h5r *r, hid_t obj, const char *object, h5r_names *out) {
  char what[H5R_TEXT + 32];
  if (H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, NULL, h5r_attr_name_cb, out) < 0) {
    if (out->oom) return h5r_bad(r, "out of memory");
    snprintf(what, sizeof what, "cannot list attributes of %s", object);
    return h5r_fail(r, what, object);
  }
  return 0;
}

static int h5r_push_attr(h5r *r, cf_ts_attr **list, size_t *n, char *key, char *value) {
  cf_ts_attr *grown = (cf_ts_attr *)realloc(*list, (*n + 1) * sizeof *grown);
  if (key == NULL || grown == NULL) {
    free(key);
    free(value);
    if (grown != NULL) *list = grown;
    return h5r_bad(r, "out of memory");
  }
  *list = grown;
  grown[*n].key = key;
  grown[*n].value = value;
  ++*n;
  return 0;
}

/* Every attribute of obj whose name starts with `prefix`, in name order,
 * into the list (key with the prefix when keep_prefix, else without). */
static int h5r_prefixed_attrs(h5r *r, hid_t obj, const char *object, const char *const *prefixes, int keep_prefix,
                              cf_ts_attr **list, size_t *n) {
  h5r_names names;
  size_t i, p;
  int rc = 0;
  memset(&names, 0, sizeof names);
  if (h5r_attr_names(r, obj, object, &names) != 0) {
    h5r_names_free(&names);
    return -1;
  }
  for (i = 0; i < names.n && rc == 0; ++i) {
    for (p = 0; prefixes[p] != NULL; ++p) {
      const size_t plen = strlen(prefixes[p]);
      char *value = NULL;
      if (strncmp(names.v[i], prefixes[p], plen) != 0) continue;
      rc = h5r_string_attr(r, obj, object, names.v[i], &value);
      if (rc == 0) rc = h5r_push_attr(r, list, n, cf_ts_strdup(names.v[i] + (keep_prefix ? 0 : plen)), value);
      break;
    }
  }
  h5r_names_free(&names);
  return rc;
}

/* ---- datasets --------------------------------------------------------------- */

/* Link names of a group: creation order where tracked (calforge's files),
 * name order otherwise. */
static int h5r_link_names(h5r *r, hid_t group, const char *object, h5r_names *out) {
  char what[H5R_TEXT + 32];
  hid_t gcpl;
  unsigned flags = 0;
  H5_index_t index;
  H5G_info_t info;
  hsize_t i;
  snprintf(what, sizeof what, "cannot list the contents of %s", object);
  gcpl = H5Gget_create_plist(group);
  if (gcpl < 0) return h5r_fail(r, what, object);
  if (H5Pget_link_creation_order(gcpl, &flags) < 0) return h5r_fail_close(r, what, object, gcpl, H5Pclose);
  H5Pclose(gcpl);
  index = (flags & H5P_CRT_ORDER_INDEXED) ? H5_INDEX_CRT_ORDER : H5_INDEX_NAME;
  if (H5Gget_info(group, &info) < 0) return h5r_fail(r, what, object);
  for (i = 0; i < info.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(group, ".", index, H5_ITER_INC, i, NULL, 0, H5P_DEFAULT);
    char *name;
    if (len < 0) return h5r_fail(r, what, object);
    name = (char *)calloc((size_t)len + 1, 1);
    if (name == NULL) return h5r_bad(r, "out of memory");
    if (H5Lget_name_by_idx(group, ".", index, H5_ITER_INC, i, name, (size_t)len + 1, H5P_DEFAULT) < 0) {
      free(name);
      return h5r_fail(r, what, object);
    }
    if (h5r_names_take(out, name) != 0) return h5r_bad(r, "out of memory");
  }
  return 0;
}

/* The values of dataset `ds` (called `object`), rank and dims into t. */
static int h5r_values(h5r *r, hid_t ds, const char *object, cf_ts_table *t) {
  char self[H5R_TEXT], what[H5R_TEXT + 16];
  hsize_t dims[CF_TS_MAX_RANK];
  hid_t type, space;
  H5T_class_t cls;
  hssize_t n;
  int rank, d;
  snprintf(self, sizeof self, "dataset %s", object);
  snprintf(what, sizeof what, "cannot read %s", self);
  type = H5Dget_type(ds);
  if (type < 0) return h5r_fail(r, what, self);
  cls = H5Tget_class(type);
  H5Tclose(type);
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) return h5r_bad(r, "%s is not numeric", self);
  space = H5Dget_space(ds);
  if (space < 0) return h5r_fail(r, what, self);
  rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) return h5r_fail_close(r, what, self, space, H5Sclose);
  if (rank > CF_TS_MAX_RANK) {
    H5Sclose(space);
    return h5r_bad(r, "%s has rank %d (at most %d)", self, rank, CF_TS_MAX_RANK);
  }
  if (rank > 0 && H5Sget_simple_extent_dims(space, dims, NULL) < 0)
    return h5r_fail_close(r, what, self, space, H5Sclose);
  n = H5Sget_simple_extent_npoints(space);
  if (n < 0) return h5r_fail_close(r, what, self, space, H5Sclose);
  H5Sclose(space);
  t->rank = rank;
  for (d = 0; d < rank; ++d) t->dims[d] = (size_t)dims[d];
  t->nvalues = (size_t)n;
  t->values = (double *)malloc(((size_t)n + 1) * sizeof *t->values);
  if (t->values == NULL) return h5r_bad(r, "out of memory");
  if (n > 0 && H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t->values) < 0)
    return h5r_fail(r, what, self);
  return 0;
}

static herr_t h5r_scale_cb(hid_t did, unsigned dim, hid_t dsid, void *data) {
  (void)did;
  (void)dim;
  if (H5Iinc_ref(dsid) < 0) return -1; /* keep it open past the iteration */
  *(hid_t *)data = dsid;
  return 1;
}

/* The axis attached to dimension `dim` of table `object` (exactly one). */
static int h5r_axis(h5r *r, hid_t ds, const char *set, const char *object, unsigned dim, size_t expected,
                    cf_ts_axis *a) {
  char what[H5R_TEXT + 64], axis_object[H5R_TEXT];
  cf_ts_table v;
  hid_t scale = -1;
  ssize_t len;
  int n, rc;
  snprintf(what, sizeof what, "cannot read the axis of dimension %u of %s", dim, object);
  n = H5DSget_num_scales(ds, dim);
  if (n < 0) return h5r_fail(r, what, object);
  if (n != 1)
    return h5r_bad(r, "dimension %u of dataset %s has %d dimension scales attached (expected exactly one axis)", dim,
                   object, n);
  if (H5DSiterate_scales(ds, dim, NULL, h5r_scale_cb, &scale) < 0) return h5r_fail(r, what, object);
  if (scale < 0) return h5r_bad(r, "%s", what);
  len = H5DSget_scale_name(scale, NULL, 0);
  if (len < 0) return h5r_fail_close(r, what, object, scale, H5Dclose);
  a->name = (char *)calloc((size_t)len + 1, 1);
  if (a->name == NULL) {
    H5Dclose(scale);
    return h5r_bad(r, "out of memory");
  }
  if (len > 0 && H5DSget_scale_name(scale, a->name, (size_t)len + 1) < 0)
    return h5r_fail_close(r, what, object, scale, H5Dclose);
  if (a->name[0] == '\0') {
    H5Dclose(scale);
    return h5r_bad(r, "the axis of dimension %u of %s has no name", dim, object);
  }
  snprintf(axis_object, sizeof axis_object, "%s/%s", set, a->name);
  memset(&v, 0, sizeof v);
  rc = h5r_values(r, scale, axis_object, &v);
  a->values = v.values;
  a->n = v.nvalues;
  if (rc == 0 && (v.rank != 1 || v.dims[0] != expected))
    rc = h5r_bad(r, "axis %s has %zu breakpoints but dimension %u of %s has %zu points", axis_object, v.nvalues, dim,
                 object, expected);
  if (rc == 0) rc = h5r_optional_attr(r, scale, axis_object, "unit", &a->unit);
  if (rc == 0) rc = h5r_optional_attr(r, scale, axis_object, "description", &a->description);
  H5Dclose(scale);
  return rc;
}

static const char *const h5r_table_prefixes[] = {"attr:", NULL};

static int h5r_table(h5r *r, hid_t ds, const char *set, const char *name, int is_scale, cf_ts_table *t) {
  char object[H5R_TEXT];
  int d;
  snprintf(object, sizeof object, "%s/%s", set, name);
  if ((t->name = cf_ts_strdup(name)) == NULL) return h5r_bad(r, "out of memory");
  if (h5r_values(r, ds, object, t) != 0) return -1;
  for (d = 0; d < t->rank && !is_scale; ++d)
    if (h5r_axis(r, ds, set, object, (unsigned)d, t->dims[d], &t->axes[d]) != 0) return -1;
  if (h5r_optional_attr(r, ds, object, "unit", &t->unit) != 0 ||
      h5r_optional_attr(r, ds, object, "description", &t->description) != 0)
    return -1;
  return is_scale ? 0 : h5r_prefixed_attrs(r, ds, object, h5r_table_prefixes, 0, &t->attrs, &t->nattrs);
}

/* ---- sets ------------------------------------------------------------------ */

static const char *const h5r_set_named[] = {"description", "tool",          "tool_version",  "git_commit",
                                            "config_name", "inputs_sha256", "content_sha256", NULL};
static const char *const h5r_set_prefixes[] = {"input_sha256:", "setting:", NULL};

static cf_ts_table *h5r_grow(h5r *r, cf_ts_table **list, size_t *n) {
  cf_ts_table *t = cf_ts_append(list, n);
  if (t == NULL) h5r_bad(r, "out of memory");
  return t;
}

static int h5r_set(h5r *r, hid_t file, const char *name, cf_ts_set *s) {
  char what[H5R_TEXT + 32], self[H5R_TEXT + 16];
  h5r_names links;
  hid_t g;
  size_t i;
  int rc = 0;
  if ((s->name = cf_ts_strdup(name)) == NULL) return h5r_bad(r, "out of memory");
  snprintf(what, sizeof what, "cannot open group %s", name);
  snprintf(self, sizeof self, "group %s", name);
  g = H5Gopen2(file, name, H5P_DEFAULT);
  if (g < 0) return h5r_fail(r, what, self);
  for (i = 0; h5r_set_named[i] != NULL && rc == 0; ++i) {
    const htri_t has = H5Aexists(g, h5r_set_named[i]);
    char *value = NULL;
    if (has < 0) {
      snprintf(what, sizeof what, "cannot read attributes of %s", name);
      rc = h5r_fail(r, what, name);
    } else if (has > 0 && (rc = h5r_string_attr(r, g, name, h5r_set_named[i], &value)) == 0) {
      rc = h5r_push_attr(r, &s->attrs, &s->nattrs, cf_ts_strdup(h5r_set_named[i]), value);
    }
  }
  if (rc == 0) rc = h5r_prefixed_attrs(r, g, name, h5r_set_prefixes, 1, &s->attrs, &s->nattrs);
  memset(&links, 0, sizeof links);
  if (rc == 0) rc = h5r_link_names(r, g, name, &links);
  for (i = 0; i < links.n && rc == 0; ++i) {
    char object[H5R_TEXT], open_what[H5R_TEXT + 16];
    cf_ts_table *t;
    hid_t obj;
    htri_t scale;
    snprintf(object, sizeof object, "%s/%s", name, links.v[i]);
    snprintf(open_what, sizeof open_what, "cannot open %s", object);
    obj = H5Oopen(g, links.v[i], H5P_DEFAULT);
    if (obj < 0) {
      rc = h5r_fail(r, open_what, object);
      break;
    }
    if (H5Iget_type(obj) != H5I_DATASET) {
      rc = h5r_bad(r, "%s is not a dataset (expected tables and axes only)", object);
    } else if ((scale = H5DSis_scale(obj)) < 0) {
      snprintf(open_what, sizeof open_what, "cannot read %s", object);
      rc = h5r_fail(r, open_what, object);
    } else {
      t = scale > 0 ? h5r_grow(r, &s->scales, &s->nscales) : h5r_grow(r, &s->tables, &s->ntables);
      rc = t == NULL ? -1 : h5r_table(r, obj, name, links.v[i], scale > 0, t);
    }
    H5Oclose(obj);
  }
  h5r_names_free(&links);
  H5Gclose(g);
  return rc;
}

int cf_h5_read(const char *path, cf_ts_file *out, char *msg, size_t msglen) {
  h5r r;
  h5r_names names;
  hid_t fapl, file, root;
  size_t i;
  int rc = 0;
  r.msg = msg;
  r.len = msglen;
  if (msglen > 0) msg[0] = '\0';
  memset(out, 0, sizeof *out);
  /* The library's own printing of its error stack is off, for good: we report
   * (restoring it lets HDF5 1.10 print a spurious "infinite loop closing
   * library" at exit after a failed read of a corrupted object header). */
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0) return h5r_fail(&r, "cannot open file", "");
#if H5_VERSION_GE(1, 10, 7)
  if (H5Pset_file_locking(fapl, 0, 1) < 0) return h5r_fail_close(&r, "cannot open file", "", fapl, H5Pclose);
#endif
  file = H5Fopen(path, H5F_ACC_RDONLY, fapl);
  if (file < 0) return h5r_fail_close(&r, "cannot open file", "", fapl, H5Pclose);
  H5Pclose(fapl);
  root = H5Gopen2(file, "/", H5P_DEFAULT);
  if (root < 0) return h5r_fail_close(&r, "cannot open the root group", "/", file, H5Fclose);
  memset(&names, 0, sizeof names);
  rc = h5r_link_names(&r, root, "/", &names);
  for (i = 0; i < names.n && rc == 0; ++i) {
    char what[H5R_TEXT + 16];
    const hid_t obj = H5Oopen(root, names.v[i], H5P_DEFAULT);
    H5I_type_t type;
    if (obj < 0) {
      snprintf(what, sizeof what, "cannot open %s", names.v[i]);
      rc = h5r_fail(&r, what, names.v[i]);
      break;
    }
    type = H5Iget_type(obj);
    H5Oclose(obj);
    if (type != H5I_GROUP) continue; /* not a table set: tolerated */
    {
      cf_ts_set *grown = (cf_ts_set *)realloc(out->sets, (out->nsets + 1) * sizeof *grown);
      if (grown == NULL) {
        rc = h5r_bad(&r, "out of memory");
        break;
      }
      out->sets = grown;
      memset(&grown[out->nsets], 0, sizeof grown[out->nsets]);
      rc = h5r_set(&r, file, names.v[i], &grown[out->nsets++]);
    }
  }
  h5r_names_free(&names);
  H5Gclose(root);
  H5Fclose(file);
  if (rc == 0 && out->nsets == 0) rc = h5r_bad(&r, "no table sets in file (expected one group per table set)");
  if (rc != 0) cf_ts_file_free(out);
  return rc;
}

/* ---- the content hash --------------------------------------------------------- */

/* The form's many small pieces, gathered and fed to the digest in blocks. */
typedef struct {
  EVP_MD_CTX *md;
  size_t used;
  int failed;
  char buf[65536];
} h5r_digest;

static void h5r_flush(h5r_digest *d) {
  if (d->used > 0 && EVP_DigestUpdate(d->md, d->buf, d->used) != 1) d->failed = 1;
  d->used = 0;
}

static void h5r_feed(void *ctx, const char *bytes, size_t n) {
  h5r_digest *d = (h5r_digest *)ctx;
  if (d->used + n > sizeof d->buf) h5r_flush(d);
  if (n > sizeof d->buf) {
    if (EVP_DigestUpdate(d->md, bytes, n) != 1) d->failed = 1;
    return;
  }
  memcpy(d->buf + d->used, bytes, n);
  d->used += n;
}

/* The SHA-256 (lower-case hex) of the set's canonical form; -1 on failure. */
static int h5r_content_sha256(const cf_ts_set *s, char hex[2 * EVP_MAX_MD_SIZE + 1]) {
  const char *desc = cf_ts_attr_get(s->attrs, s->nattrs, "description");
  h5r_digest *dg = (h5r_digest *)malloc(sizeof *dg);
  EVP_MD_CTX *md = EVP_MD_CTX_new();
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int dlen = 0, k;
  size_t i, j;
  int ok = dg != NULL && md != NULL && EVP_DigestInit_ex(md, EVP_sha256(), NULL) == 1;
  if (ok) {
    dg->md = md;
    dg->used = 0;
    dg->failed = 0;
    cf_hash_form_set(h5r_feed, dg, s->name, desc != NULL ? desc : "", s->ntables);
  }
  for (i = 0; i < s->ntables && ok; ++i) {
    const cf_ts_table *t = &s->tables[i];
    cf_hash_axis axes[CF_TS_MAX_RANK];
    cf_hash_attribute *attrs = (cf_hash_attribute *)malloc((t->nattrs + 1) * sizeof *attrs);
    cf_hash_table view;
    int d;
    if (attrs == NULL) {
      ok = 0;
      break;
    }
    for (d = 0; d < t->rank; ++d) {
      axes[d].name = t->axes[d].name;
      axes[d].unit = t->axes[d].unit;
      axes[d].description = t->axes[d].description;
      axes[d].breakpoints = t->axes[d].values;
      axes[d].n = t->axes[d].n;
    }
    for (j = 0; j < t->nattrs; ++j) {
      attrs[j].key = t->attrs[j].key;
      attrs[j].value = t->attrs[j].value;
    }
    view.name = t->name;
    view.unit = t->unit;
    view.description = t->description;
    view.axes = axes;
    view.naxes = (size_t)t->rank;
    view.values = t->values;
    view.nvalues = t->nvalues;
    view.attributes = attrs;
    view.nattributes = t->nattrs;
    cf_hash_form_table(h5r_feed, dg, &view);
    free(attrs);
  }
  if (ok) h5r_flush(dg);
  ok = ok && !dg->failed && EVP_DigestFinal_ex(md, digest, &dlen) == 1;
  EVP_MD_CTX_free(md);
  free(dg);
  for (k = 0; k < dlen && ok; ++k) snprintf(hex + 2 * k, 3, "%02x", digest[k]);
  if (ok) hex[2 * dlen] = '\0';
  return ok ? 0 : -1;
}

int cf_h5_set_check_hash(const cf_ts_set *s, int allow_unhashed, char *msg, size_t msglen) {
  const char *stored = cf_ts_attr_get(s->attrs, s->nattrs, "content_sha256");
  char hex[2 * EVP_MAX_MD_SIZE + 1];
  if (msglen > 0) msg[0] = '\0';
  if (stored == NULL && allow_unhashed) {
    snprintf(msg, msglen, "table set %s has no content_sha256: read unchecked (--allow-unhashed)", s->name);
    return 1;
  }
  if (stored == NULL) {
    snprintf(msg, msglen, "table set %s has no content_sha256 attribute: not a calforge table file, or its hash was "
             "removed (--allow-unhashed reads a foreign file unchecked)", s->name);
    return -1;
  }
  if (h5r_content_sha256(s, hex) != 0) {
    snprintf(msg, msglen, "table set %s: cannot compute SHA-256 (libcrypto)", s->name);
    return -1;
  }
  if (strcmp(hex, stored) != 0) {
    snprintf(msg, msglen, "table set %s: content_sha256 %s does not match the tables read (file edited or corrupted)",
             s->name, stored);
    return -1;
  }
  return 0;
}
