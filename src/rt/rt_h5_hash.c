/* calforge-rt: the content hash check (rt_h5_hash.h): each table of the set
 * read from the file into a view and fed to SHA-256 in calforge's canonical
 * form (src/formats/table_hash_form.h, the form calforge hashed when it wrote
 * the file). Tables in link creation order, dimension scales skipped; the
 * "attr:<key>" attributes in name order; missing unit/description attributes
 * read as "" (as read_h5 does). */
#include "rt_h5_hash.h"

#include <hdf5_hl.h>
#include <openssl/evp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "table_hash_form.h"

#define RT_HASH_NAME_MAX 256
#define RT_HASH_TEXT_MAX 4096

typedef struct {
  EVP_MD_CTX *md;
  int failed; /* an HDF5 read failed */
} rt_hasher;

static void rt_feed(void *ctx, const char *s, size_t n) { (void)EVP_DigestUpdate(((rt_hasher *)ctx)->md, s, n); }

/* A string attribute (fixed or variable length) into buf; "" if absent.
 * Returns 0, or -1 if it exists but cannot be read as one string. */
static int rt_str_attr(hid_t obj, const char *name, char *buf, size_t len) {
  hid_t attr, ftype, mtype;
  int rc = -1;
  buf[0] = '\0';
  if (H5Aexists(obj, name) <= 0) return H5Aexists(obj, name) == 0 ? 0 : -1;
  attr = H5Aopen(obj, name, H5P_DEFAULT);
  if (attr < 0) return -1;
  ftype = H5Aget_type(attr);
  if (ftype >= 0 && H5Tget_class(ftype) == H5T_STRING) {
    if (H5Tis_variable_str(ftype) > 0) {
      char *p = NULL;
      mtype = H5Tcopy(H5T_C_S1);
      if (mtype >= 0 && H5Tset_size(mtype, H5T_VARIABLE) >= 0 && H5Tset_cset(mtype, H5Tget_cset(ftype)) >= 0 &&
          H5Aread(attr, mtype, &p) >= 0) {
        snprintf(buf, len, "%s", p ? p : "");
        H5free_memory(p);
        rc = 0;
      }
      if (mtype >= 0) H5Tclose(mtype);
    } else {
      size_t n = H5Tget_size(ftype);
      char *tmp = (char *)calloc(n + 1, 1);
      if (tmp != NULL && H5Aread(attr, ftype, tmp) >= 0) {
        snprintf(buf, len, "%s", tmp);
        rc = 0;
      }
      free(tmp);
    }
  }
  if (ftype >= 0) H5Tclose(ftype);
  H5Aclose(attr);
  return rc;
}

/* All values of a float64 dataset; *n their count. NULL on failure. */
static double *rt_values(hid_t ds, size_t *n) {
  hid_t space = H5Dget_space(ds);
  hssize_t count = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
  double *v;
  if (space >= 0) H5Sclose(space);
  if (count < 0) return NULL;
  v = (double *)malloc(((size_t)count + 1) * sizeof *v);
  if (v == NULL) return NULL;
  if (count > 0 && H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0) {
    free(v);
    return NULL;
  }
  *n = (size_t)count;
  return v;
}

/* The unit and description attributes of a table or an axis ("" if absent). */
static void rt_read_labels(rt_hasher *h, hid_t obj, char *unit, char *desc) {
  if (rt_str_attr(obj, "unit", unit, RT_HASH_TEXT_MAX) != 0 || rt_str_attr(obj, "description", desc, RT_HASH_TEXT_MAX) != 0)
    h->failed = 1;
}

static herr_t rt_scale_cb(hid_t did, unsigned dim, hid_t dsid, void *data) {
  (void)did;
  (void)dim;
  if (H5Iinc_ref(dsid) < 0) return -1;
  *(hid_t *)data = dsid;
  return 1;
}

/* One axis or attribute as read, owning its text. */
typedef struct {
  char name[RT_HASH_NAME_MAX];
  char unit[RT_HASH_TEXT_MAX];
  char desc[RT_HASH_TEXT_MAX];
  double *v;
  size_t n;
} rt_axis_read;

typedef struct {
  char key[RT_HASH_NAME_MAX];
  char value[RT_HASH_TEXT_MAX];
} rt_attr_read;

/* The "attr:<key>" attributes of a table, read in one pass (name order). */
typedef struct {
  rt_hasher *h;
  hid_t ds;
  rt_attr_read *out;
  size_t n, cap;
} rt_attr_walk;

static herr_t rt_attr_cb(hid_t loc, const char *name, const H5A_info_t *info, void *data) {
  rt_attr_walk *w = (rt_attr_walk *)data;
  rt_attr_read *a;
  (void)loc;
  (void)info;
  if (strncmp(name, "attr:", 5) != 0) return 0;
  if (w->n == w->cap) {
    const size_t cap = w->cap ? 2 * w->cap : 8;
    rt_attr_read *grown = (rt_attr_read *)realloc(w->out, cap * sizeof *grown);
    if (grown == NULL) return -1;
    w->out = grown;
    w->cap = cap;
  }
  a = &w->out[w->n++];
  snprintf(a->key, sizeof a->key, "%s", name + 5);
  if (strlen(name + 5) >= sizeof a->key || rt_str_attr(w->ds, name, a->value, sizeof a->value) != 0) w->h->failed = 1;
  return 0;
}

static void rt_hash_table(rt_hasher *h, hid_t ds, const char *name) {
  hid_t space = H5Dget_space(ds);
  const int rank = space >= 0 ? H5Sget_simple_extent_ndims(space) : -1;
  char unit[RT_HASH_TEXT_MAX], desc[RT_HASH_TEXT_MAX];
  rt_axis_read *axes = NULL;
  cf_hash_axis *av = NULL;
  cf_hash_attribute *atv = NULL;
  cf_hash_table t;
  rt_attr_walk w;
  size_t d, k;
  if (space >= 0) H5Sclose(space);
  memset(&w, 0, sizeof w);
  w.h = h;
  w.ds = ds;
  if (rank < 0 || H5Aiterate2(ds, H5_INDEX_NAME, H5_ITER_INC, NULL, rt_attr_cb, &w) < 0) {
    free(w.out);
    h->failed = 1;
    return;
  }
  axes = (rt_axis_read *)calloc((size_t)rank + 1, sizeof *axes);
  av = (cf_hash_axis *)calloc((size_t)rank + 1, sizeof *av);
  atv = (cf_hash_attribute *)calloc(w.n + 1, sizeof *atv);
  if (axes == NULL || av == NULL || atv == NULL) h->failed = 1;
  rt_read_labels(h, ds, unit, desc);
  memset(&t, 0, sizeof t);
  if (!h->failed) {
    for (d = 0; d < (size_t)rank && !h->failed; ++d) {
      rt_axis_read *a = &axes[d];
      hid_t scale = -1;
      ssize_t len;
      if (H5DSiterate_scales(ds, (unsigned)d, NULL, rt_scale_cb, &scale) < 0 || scale < 0) {
        h->failed = 1;
        break;
      }
      len = H5DSget_scale_name(scale, a->name, sizeof a->name);
      if (len < 0 || (size_t)len >= sizeof a->name) a->name[0] = '\0', h->failed = 1;
      rt_read_labels(h, scale, a->unit, a->desc);
      if ((a->v = rt_values(scale, &a->n)) == NULL) h->failed = 1;
      H5Dclose(scale);
      av[d].name = a->name;
      av[d].unit = a->unit;
      av[d].description = a->desc;
      av[d].breakpoints = a->v;
      av[d].n = a->n;
    }
    for (k = 0; k < w.n; ++k) {
      atv[k].key = w.out[k].key;
      atv[k].value = w.out[k].value;
    }
    t.name = name;
    t.unit = unit;
    t.description = desc;
    t.axes = av;
    t.naxes = (size_t)rank;
    t.attributes = atv;
    t.nattributes = w.n;
    if ((t.values = rt_values(ds, &t.nvalues)) == NULL) h->failed = 1;
    if (!h->failed) cf_hash_form_table(rt_feed, h, &t);
  }
  free((void *)t.values);
  if (axes != NULL)
    for (d = 0; d < (size_t)rank; ++d) free(axes[d].v);
  free(axes);
  free(av);
  free(w.out);
  free(atv);
}

/* Walks the set's tables (datasets that are not dimension scales) in link
 * creation order; with h NULL only counts them. */
static long rt_walk_tables(hid_t group, rt_hasher *h) {
  H5G_info_t info;
  hsize_t i;
  long tables = 0;
  if (H5Gget_info(group, &info) < 0) return -1;
  for (i = 0; i < info.nlinks; ++i) {
    char name[RT_HASH_NAME_MAX];
    ssize_t len = H5Lget_name_by_idx(group, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT);
    hid_t obj;
    if (len < 0 || (size_t)len >= sizeof name) return -1;
    obj = H5Oopen(group, name, H5P_DEFAULT);
    if (obj < 0) return -1;
    if (H5Iget_type(obj) == H5I_DATASET && H5DSis_scale(obj) == 0) {
      ++tables;
      if (h != NULL) rt_hash_table(h, obj, name);
    }
    H5Oclose(obj);
  }
  return tables;
}

int rt_h5_hash_check(const char *path, hid_t group, const char *set, int allow_unhashed, char *err, size_t errlen) {
  char stored[128], desc[RT_HASH_TEXT_MAX], hex[2 * EVP_MAX_MD_SIZE + 1];
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int dlen = 0, k;
  long tables;
  rt_hasher h;
  htri_t has = H5Aexists(group, "content_sha256");
  if (has == 0 && allow_unhashed) {
    fprintf(stderr, "calforge-rt: note: %s: table set %s has no content_sha256: read unchecked (--allow-unhashed)\n",
            path, set);
    return 0;
  }
  if (has == 0) {
    snprintf(err, errlen, "%s: table set %s has no content_sha256 attribute: not a calforge table file, or its hash "
             "was removed", path, set);
    return -1;
  }
  if (has < 0 || rt_str_attr(group, "content_sha256", stored, sizeof stored) != 0 ||
      rt_str_attr(group, "description", desc, sizeof desc) != 0) {
    snprintf(err, errlen, "%s: cannot read the attributes of table set %s", path, set);
    return -1;
  }
  tables = rt_walk_tables(group, NULL);
  if (tables < 0) {
    snprintf(err, errlen, "%s: cannot list the tables of table set %s", path, set);
    return -1;
  }
  memset(&h, 0, sizeof h);
  h.md = EVP_MD_CTX_new();
  if (h.md == NULL || EVP_DigestInit_ex(h.md, EVP_sha256(), NULL) != 1) {
    EVP_MD_CTX_free(h.md);
    snprintf(err, errlen, "%s: cannot compute SHA-256 (libcrypto)", path);
    return -1;
  }
  cf_hash_form_set(rt_feed, &h, set, desc, (size_t)tables);
  if (rt_walk_tables(group, &h) < 0) h.failed = 1;
  (void)EVP_DigestFinal_ex(h.md, digest, &dlen);
  EVP_MD_CTX_free(h.md);
  if (h.failed) {
    snprintf(err, errlen, "%s: cannot read the tables of table set %s to check its content hash", path, set);
    return -1;
  }
  for (k = 0; k < dlen; ++k) snprintf(hex + 2 * k, 3, "%02x", digest[k]);
  if (strcmp(hex, stored) != 0) {
    snprintf(err, errlen, "%s: table set %s: content_sha256 %s does not match the tables read (file edited or "
             "corrupted)", path, set, stored);
    return -1;
  }
  return 0;
}
