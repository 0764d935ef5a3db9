/* Which knowns each initial unknown depends on, found by running the
 * model's own check and setup with one known perturbed at a time.
 *
 * The rule (tests/python/fmu/test_fmu_interface.py repeats it against the
 * binary): base points are the start values and FMU_DEPS_BASES more, each
 * known drawn from its candidates by a fixed LCG; at each base point every
 * known (parameter or input) takes each of its candidates (its min, max,
 * midpoint, start + 1, start - 1, start + 2 and, for a Real, start + 0.5,
 * those in range and different from the start) in turn; an output that
 * changes depends on that known.  Settings the model's check refuses are
 * skipped. */
#ifndef FMU_DEPS_H
#define FMU_DEPS_H

#include "fmu_model.h"

#include <stdbool.h>

#define FMU_DEPS_BASES 8
#define FMU_DEPS_SEED 1u

typedef struct fmu_deps fmu_deps;

fmu_deps *fmu_deps_initial(const fmu_model *m);
bool fmu_deps_get(const fmu_deps *d, uint32_t unknown_vr, uint32_t known_vr);
void fmu_deps_free(fmu_deps *d);

#endif
