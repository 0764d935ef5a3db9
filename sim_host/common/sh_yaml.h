/* sh_yaml: a thin, located view of a libyaml document for the robot and
 * gait file readers: look up keys, read numbers and strings, and report the
 * line of any node so errors can name it. */
#ifndef SH_YAML_H
#define SH_YAML_H

#include <yaml.h>

#include "common/sh_err.h"

typedef struct {
    yaml_document_t doc;
    const char *file;
    int loaded;
} sh_yaml;

/* Bounds of every file read through here (robots, experiments, gaits),
 * checked while parsing: the largest robot file of the project (512
 * modules at most) has about 10 KB and 2 000 nodes, and 5 levels. */
#define SH_YAML_MAX_BYTES (4 * 1024 * 1024)
#define SH_YAML_MAX_DEPTH 64
#define SH_YAML_MAX_NODES 200000

/* Loads the first document of a regular file within the bounds; the root
 * must be a mapping. */
int sh_yaml_load(sh_yaml *y, const char *file, sh_err *err);
/* The same from a text in memory (a robot file recorded in a run log);
 * `name` stands for the file in messages.  Both strings must outlive y. */
int sh_yaml_load_text(sh_yaml *y, const char *name, const char *text, sh_err *err);
void sh_yaml_free(sh_yaml *y);

yaml_node_t *sh_yaml_root(sh_yaml *y);
int sh_yaml_line(const yaml_node_t *n); /* 1-based */
/* Value node for key in a mapping, or NULL. */
yaml_node_t *sh_yaml_get(sh_yaml *y, yaml_node_t *map, const char *key);
/* Checks every key of a mapping is in the NULL-terminated allowed list. */
int sh_yaml_keys(sh_yaml *y, yaml_node_t *map, const char *const *allowed,
                 const char *what, sh_err *err);
int sh_yaml_len(const yaml_node_t *seq);
yaml_node_t *sh_yaml_at(sh_yaml *y, yaml_node_t *seq, int i);
/* Scalar conversions; they fail with a located message naming `what`. */
int sh_yaml_str(sh_yaml *y, yaml_node_t *n, const char *what, const char **out,
                sh_err *err);
int sh_yaml_num(sh_yaml *y, yaml_node_t *n, const char *what, double *out,
                sh_err *err);
int sh_yaml_int(sh_yaml *y, yaml_node_t *n, const char *what, int *out,
                sh_err *err);
/* A sequence of exactly (or, with max > min, between) n numbers. */
int sh_yaml_nums(sh_yaml *y, yaml_node_t *n, const char *what, int min, int max,
                 double *out, int *count, sh_err *err);
int sh_yaml_expect(sh_yaml *y, yaml_node_t *n, yaml_node_type_t type,
                   const char *what, sh_err *err);

#endif
