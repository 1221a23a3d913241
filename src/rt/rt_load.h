/* calforge-rt: loading a model (rt_model.h). Two loaders implement this:
 *   rt_h5.c        from a table file written by calforge (<name>.h5: the regen
 *                  tables and the plant_* tables, ev/plant_tables.hpp), with
 *                  the HDF5 C library;
 *   rt_embedded.c  from the emitted headers compiled in (<name>.h and
 *                  <name>_plant.h), no HDF5 and no file at all.
 * Loading is the only place that allocates; the run itself does not.
 */
#ifndef RT_LOAD_H
#define RT_LOAD_H

#include <stddef.h>

#include "rt_model.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RT_LOAD_MAX_OWNED 64

typedef struct {
  rt_model model;
  void *owned[RT_LOAD_MAX_OWNED]; /* heap arrays the model points into */
  size_t n_owned;
} rt_loaded;

/* 1 if this build reads table files (HDF5), 0 if the tables are compiled in. */
int rt_load_reads_files(void);

/* Loads and checks the model (`path` is the table file; ignored by the
 * embedded build). 0 on success; -1 with one line in err otherwise, naming
 * the file, the dataset and the rule broken. */
int rt_load(const char *path, rt_loaded *out, char *err, size_t errlen);
void rt_loaded_free(rt_loaded *l);

#ifdef __cplusplus
}
#endif

#endif /* RT_LOAD_H */
