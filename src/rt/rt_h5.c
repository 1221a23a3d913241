/* calforge-rt: the model from a calforge table file (layout: core/hdf5_io.hpp;
 * plant tables: ev/plant_tables.hpp, or ems/scooter_plant_tables.hpp for the
 * scooter). The file is read by calforge's own reader
 * (formats/h5/table_set_h5.h: the layout, the checksums, a damaged file named
 * in calforge's words), its one set loaded and checked by rt_load_set.c, and
 * its content hash checked as calforge checks it. */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "rt_load.h"
#include "rt_load_set.h"
#include "table_set_h5.h"

int rt_load_reads_files(void) { return 1; }

int rt_load(const char *path, const rt_load_options *opt, rt_loaded *out, char *err, size_t errlen) {
  char msg[2048];
  FILE *probe;
  cf_ts_file file;
  int rc;
  memset(out, 0, sizeof *out);
  probe = fopen(path, "rb");
  if (probe == NULL) {
    snprintf(err, errlen, "%s: cannot open the table file: %s", path, strerror(errno));
    return -1;
  }
  fclose(probe);
  if (cf_h5_read(path, &file, msg, sizeof msg) != 0) {
    snprintf(err, errlen, "%s: %s", path, msg);
    return -1;
  }
  if (file.nsets != 1) {
    snprintf(err, errlen, "%s: expected exactly one table set (group) in the file", path);
    cf_ts_file_free(&file);
    return -1;
  }
  rc = rt_load_set(path, &file.sets[0], out, err, errlen);
  if (rc == 0) { /* the content hash, as calforge checks it */
    const int hash = cf_h5_set_check_hash(&file.sets[0], opt != NULL && opt->allow_unhashed, msg, sizeof msg);
    if (hash < 0) {
      snprintf(err, errlen, "%s: %s", path, msg);
      rt_loaded_free(out);
      rc = -1;
    } else if (hash > 0) {
      fprintf(stderr, "calforge-rt: note: %s: %s\n", path, msg);
    }
  }
  cf_ts_file_free(&file);
  return rc;
}
