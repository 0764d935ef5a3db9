/* cs_path: where a run's files are, and how logs and summaries name them.
 *
 * A path inside an experiment file is relative to that file's folder
 * (cs_path_resolve).  Logs and summaries must not depend on the checkout's
 * place or the working directory, so a path is recorded relative to the
 * top of the checkout that holds the file: the nearest folder, up from the
 * file itself, that holds the marker CS_PATH_MARKER.  A file in no checkout
 * is recorded as given when that is relative, and by its name alone when
 * absolute: a log never holds an absolute path of the machine. */
#ifndef CS_PATH_H
#define CS_PATH_H

#include <stddef.h>

#define CS_PATH_MARKER ".gaitlearn-root"

/* `path` as seen from the folder of `base` (a file): unchanged when it is
 * absolute or base has no folder; "a/../" steps are folded away.  -1 if it
 * does not fit in n bytes. */
int cs_path_resolve(const char *base, const char *path, char *out, size_t n);
/* How a log names the file at `path` (above).  Always fills out. */
void cs_path_record(const char *path, char *out, size_t n);
/* The top of the checkout holding `path` (a file or folder that exists),
 * as an absolute path; -1 if there is none. */
int cs_path_root(const char *path, char *out, size_t n);

#endif
