/* cs_folder: a run's output folder (--out): run.lcmlog and summary.json go
 * there, one run at a time. */
#ifndef CS_FOLDER_H
#define CS_FOLDER_H

#include <stdbool.h>

#include "common/sh_err.h"

/* Longest --out folder: its files' paths are built in buffers of this
 * plus a file name, so a longer one is refused rather than cut short. */
#define CS_PATH_MAX 3900

typedef struct {
    char log_path[CS_PATH_MAX + 32], summary_path[CS_PATH_MAX + 32]; /* the folder + a file name */
    int lock_fd;                /* the folder, flock()ed; valid when locked */
    bool locked;
} cs_folder;

/* Creates dir and any missing parents and locks it (the lock goes with the
 * process, however it ends); refuses a folder another sim_host runs into,
 * or one holding an earlier run's results unless overwrite; removes stale
 * results.  -1 with the message in err. */
int cs_folder_open(cs_folder *f, const char *dir, bool overwrite, sh_err *err);
void cs_folder_close(cs_folder *f);

#endif
