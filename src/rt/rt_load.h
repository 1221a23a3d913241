/* calforge-rt: loading a model (rt_model.h). Two loaders implement rt_load,
 * both over one loader of a table set in memory (rt_load_set.h, which checks
 * and binds what the runtime takes):
 *   rt_h5.c        from a table file written by calforge, read by calforge's
 *                  own reader (formats/h5/table_set_h5.h): <name>.h5 of an EV
 *                  (the regen tables and the plant_* tables,
 *                  ev/plant_tables.hpp) or <name>_fuzzy.h5 of the scooter
 *                  (the tuned fuzzy system and its plant_* tables,
 *                  ems/scooter_plant_tables.hpp);
 *   rt_embedded.c  from the emitted headers compiled in (<name>.h and
 *                  <name>_plant.h), made into the same set; no HDF5, no file.
 * Loading is the only place that allocates; the run itself does not.
 */
#ifndef RT_LOAD_H
#define RT_LOAD_H

#include <stddef.h>

#include "rt_load_set.h"

#ifdef __cplusplus
extern "C" {
#endif

/* 1 if this build reads table files (HDF5), 0 if the tables are compiled in. */
int rt_load_reads_files(void);

/* How a table file is read (NULL: the defaults, all 0). */
typedef struct {
  /* 1: a set without its content_sha256 attribute (a foreign file) is read
   * without the content check, saying so in one line on stderr
   * (--allow-unhashed); a hash that does not match is refused all the same. */
  int allow_unhashed;
} rt_load_options;

/* Loads and checks the model (`path` is the table file; `path` and `opt` are
 * ignored by the embedded build). 0 on success; -1 with one line in err
 * otherwise, naming the file, the dataset and the rule broken. */
int rt_load(const char *path, const rt_load_options *opt, rt_loaded *out, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif /* RT_LOAD_H */
