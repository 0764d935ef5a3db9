/* cs_resolve: the experiment exactly as the host would run it, as JSON
 * (jansson; `sim_host --resolve`, app/ap_resolve.h).
 *
 * {"experiment": every field of the experiment with its default filled in
 * (paths as the host opens them), "physics": the profile the run uses (the
 * experiment's, or the robot's module type's default), every field resolved
 * through its `from` chain, named as in physics/profiles.yaml}.
 * tools/sweep can read this instead of re-reading the files, so a trial's
 * spec is the binary's. */
#ifndef CS_RESOLVE_H
#define CS_RESOLVE_H

#include <stdio.h>

#include "common/sh_err.h"

/* Loads `experiment` (robot: NULL, or the robot file that replaces the
 * experiment's, as --robot does for a run) and writes the JSON to out.
 * 0, or -1 with *err naming the file at fault. */
int cs_resolve_print(const char *experiment, const char *robot, FILE *out, sh_err *err);

#endif
