/* cs_conflicts: events of an experiment that cannot all be carried out,
 * found when it loads rather than hours into the run.  A sequence runs
 * from its iteration's boundary for at least rc_sequence_min_s; while it
 * certainly still runs, no second sequence, reconfigure or fault on a
 * module it drives may start, and a module it drives must not be faulted
 * when it starts; it must have time to finish before the run ends. */
#ifndef CS_CONFLICTS_H
#define CS_CONFLICTS_H

#include "common/sh_err.h"
#include "cosim/cs_experiment.h"
#include "reconf/rc_sequence.h"
#include "robot/rb_model.h"

/* seqs[k]: the loaded sequence of event k (NULL for other kinds). */
int cs_conflicts_check(const cs_experiment *e, const rb_model *m, rc_sequence *const *seqs,
                       sh_err *err);

#endif
