/* cs_folder: the output folder of a run: created, locked against a second
 * sim_host, an earlier run's results kept unless replacing them was asked
 * for, stale ones removed. */
#include "cosim/cs_folder.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

/* mkdir -p: creates the folder and any missing parents. */
static int make_dirs(const char *path)
{
    char p[CS_PATH_MAX + 1];
    if (snprintf(p, sizeof p, "%s", path) >= (int)sizeof p)
        return -1;
    for (char *c = p + 1; *c; c++) {
        if (*c != '/')
            continue;
        *c = 0;
        if (mkdir(p, 0777) != 0 && access(p, F_OK) != 0)
            return -1;
        *c = '/';
    }
    if (mkdir(p, 0777) != 0 && access(p, W_OK) != 0)
        return -1;
    return 0;
}

/* One run at a time per folder: two runs into one --out would interleave
 * their files (one's summary beside the other's log).  The lock goes with
 * the process, however it ends. */
static int lock_folder(cs_folder *f, const char *dir, sh_err *err)
{
    f->lock_fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (f->lock_fd < 0)
        return sh_err_set(err, dir, 0, "cannot open the output folder: %s (fix: choose a "
                          "readable --out)", strerror(errno));
    f->locked = true;
    if (flock(f->lock_fd, LOCK_EX | LOCK_NB) != 0)
        return sh_err_set(err, dir, 0, "another sim_host is running into this folder (fix: wait "
                          "for it to end, or choose another --out)");
    return 0;
}

/* An earlier run's results in the output folder are kept unless the user
 * asked to replace them: a second run must not silently lose the first. */
static int earlier_results(const cs_folder *f, const char *dir, bool overwrite, sh_err *err)
{
    char part[CS_PATH_MAX + 64];
    snprintf(part, sizeof part, "%s.part", f->log_path);
    const char *found = access(f->summary_path, F_OK) == 0 ? "summary.json"
                        : access(f->log_path, F_OK) == 0 ? "run.lcmlog"
                        : access(part, F_OK) == 0        ? "run.lcmlog.part" : NULL;
    if (!found || overwrite)
        return 0;
    return sh_err_set(err, dir, 0, "holds %s of an earlier run (fix: choose another "
                      "--out, or pass --overwrite to replace it)", found);
}

int cs_folder_open(cs_folder *f, const char *dir, bool overwrite, sh_err *err)
{
    if (make_dirs(dir) != 0)
        return sh_err_set(err, dir, 0, "cannot create the output folder (fix: choose a "
                          "writable --out)");
    snprintf(f->log_path, sizeof f->log_path, "%s/run.lcmlog", dir);
    snprintf(f->summary_path, sizeof f->summary_path, "%s/summary.json", dir);
    if (lock_folder(f, dir, err) || earlier_results(f, dir, overwrite, err))
        return -1;
    /* Stale results of an earlier run must not pass for this one's. */
    unlink(f->log_path);
    unlink(f->summary_path);
    return 0;
}

void cs_folder_close(cs_folder *f)
{
    if (f->locked)
        close(f->lock_fd); /* releases the folder's lock */
    f->locked = false;
}
