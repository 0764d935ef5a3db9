/* sh_yaml: located access to libyaml documents. */
#include "common/sh_yaml.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* A parser error: out of memory is said as such, not as a syntax error. */
static int parse_error(const yaml_parser_t *p, const char *file, sh_err *err)
{
    if (p->error == YAML_MEMORY_ERROR)
        return sh_err_set(err, file, 0, "out of memory while reading the YAML (fix: free "
                          "memory, or check that this is the right file)");
    return sh_err_set(err, file, (int)p->problem_mark.line + 1,
                      "YAML syntax error: %s (fix: correct the YAML syntax)",
                      p->problem ? p->problem : "unknown");
}

/* Opens a regular file of at most SH_YAML_MAX_BYTES.  O_NONBLOCK: opening
 * a FIFO must not wait for a writer; fstat then refuses it. */
static FILE *open_bounded(const char *file, sh_err *err)
{
    int fd = open(file, O_RDONLY | O_NONBLOCK);
    if (fd < 0) {
        sh_err_set(err, file, 0, "cannot open: %s (fix: check the path)", strerror(errno));
        return NULL;
    }
    struct stat st;
    const char *bad = fstat(fd, &st) != 0 ? "cannot be examined"
                    : S_ISDIR(st.st_mode) ? "is a directory"
                    : !S_ISREG(st.st_mode) ? "is not a regular file (a FIFO, device or socket)"
                                           : NULL;
    if (bad) {
        close(fd);
        sh_err_set(err, file, 0, "%s (fix: give a YAML file)", bad);
        return NULL;
    }
    if (st.st_size > SH_YAML_MAX_BYTES) {
        close(fd);
        sh_err_set(err, file, 0, "the file has %lld bytes, more than the %d a robot, experiment "
                   "or gait file may have (fix: check that this is the right file)",
                   (long long)st.st_size, SH_YAML_MAX_BYTES);
        return NULL;
    }
    FILE *f = fdopen(fd, "rb");
    if (!f) {
        close(fd);
        sh_err_set(err, file, 0, "cannot open: %s (fix: check the path)", strerror(errno));
    }
    return f;
}

/* The file's events, before libyaml builds its document: nesting and node
 * count are refused as soon as they pass their bounds, so a hostile file
 * costs neither time (libyaml's simple-key bookkeeping is quadratic in the
 * depth) nor memory (the document's nodes). */
static int check_bounds(FILE *f, const char *text, const char *file, sh_err *err)
{
    yaml_parser_t p;
    yaml_parser_initialize(&p);
    if (f)
        yaml_parser_set_input_file(&p, f);
    else
        yaml_parser_set_input_string(&p, (const unsigned char *)text, strlen(text));
    int depth = 0, rc = 0, documents = 0;
    bool ended = false; /* the first document is over */
    long nodes = 0;
    for (bool done = false; !done && rc == 0;) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&p, &ev)) {
            rc = ended && p.error != YAML_MEMORY_ERROR
                     ? sh_err_set(err, file, (int)p.problem_mark.line + 1, "text after the end of "
                                  "the YAML document (fix: one document per file; remove the "
                                  "'...' and what follows it)")
                     : parse_error(&p, file, err);
            break;
        }
        int line = (int)ev.start_mark.line + 1;
        bool opens = ev.type == YAML_SEQUENCE_START_EVENT || ev.type == YAML_MAPPING_START_EVENT;
        bool node = opens || ev.type == YAML_SCALAR_EVENT || ev.type == YAML_ALIAS_EVENT;
        if (opens && ++depth > SH_YAML_MAX_DEPTH)
            rc = sh_err_set(err, file, line, "YAML nested more than %d levels deep (fix: robot "
                            "and experiment files need a few levels; check the brackets)",
                            SH_YAML_MAX_DEPTH);
        else if (node && ++nodes > SH_YAML_MAX_NODES)
            rc = sh_err_set(err, file, line, "more than %d YAML nodes (values, lists, mappings) "
                            "(fix: the largest robot needs far fewer; check that this is the "
                            "right file)", SH_YAML_MAX_NODES);
        /* A "\0" escape makes a NUL inside a string: C would read a shorter one. */
        else if (ev.type == YAML_SCALAR_EVENT &&
                 strlen((const char *)ev.data.scalar.value) != ev.data.scalar.length)
            rc = sh_err_set(err, file, line, "a NUL character after \"%s\" in a string "
                            "(fix: remove the \\0 or the NUL byte)", ev.data.scalar.value);
        /* Only one document is read: a second one (after --- or ...) would
         * be silently ignored, so it is refused. */
        else if (ev.type == YAML_DOCUMENT_START_EVENT && ++documents > 1)
            rc = sh_err_set(err, file, line, "a second YAML document (fix: one document per "
                            "file; remove the '---' or '...' and what follows it)");
        switch (ev.type) {
        case YAML_SEQUENCE_END_EVENT:
        case YAML_MAPPING_END_EVENT:
            depth--;
            break;
        case YAML_DOCUMENT_END_EVENT:
            ended = true;
            break;
        case YAML_STREAM_END_EVENT:
            done = true;
            break;
        default:
            break;
        }
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&p);
    return rc;
}

/* Loads the document of an initialised parser (from a file or a text). */
static int sh_yaml_parse(sh_yaml *y, yaml_parser_t *p, const char *file, sh_err *err)
{
    int ok = yaml_parser_load(p, &y->doc);
    if (!ok)
        parse_error(p, file, err);
    yaml_parser_delete(p);
    if (!ok)
        return -1;
    y->loaded = 1;
    yaml_node_t *root = yaml_document_get_root_node(&y->doc);
    if (!root || root->type != YAML_MAPPING_NODE) {
        sh_yaml_free(y);
        return sh_err_set(err, file, 1,
                          "the file is empty or not a mapping (fix: start with "
                          "'name: ...' and the other top-level keys)");
    }
    return 0;
}

int sh_yaml_load(sh_yaml *y, const char *file, sh_err *err)
{
    memset(y, 0, sizeof *y);
    y->file = file;
    FILE *f = open_bounded(file, err);
    if (!f)
        return -1;
    if (check_bounds(f, NULL, file, err)) {
        fclose(f);
        return -1;
    }
    rewind(f);
    yaml_parser_t p;
    yaml_parser_initialize(&p);
    yaml_parser_set_input_file(&p, f);
    int rc = sh_yaml_parse(y, &p, file, err);
    fclose(f);
    return rc;
}

int sh_yaml_load_text(sh_yaml *y, const char *name, const char *text, sh_err *err)
{
    memset(y, 0, sizeof *y);
    y->file = name;
    size_t n = strlen(text);
    if (n > SH_YAML_MAX_BYTES)
        return sh_err_set(err, name, 0, "the text has %zu bytes, more than the %d a robot, "
                          "experiment or gait file may have (fix: check that this is the "
                          "right file)", n, SH_YAML_MAX_BYTES);
    if (check_bounds(NULL, text, name, err))
        return -1;
    yaml_parser_t p;
    yaml_parser_initialize(&p);
    yaml_parser_set_input_string(&p, (const unsigned char *)text, n);
    return sh_yaml_parse(y, &p, name, err);
}

void sh_yaml_free(sh_yaml *y)
{
    if (y->loaded)
        yaml_document_delete(&y->doc);
    y->loaded = 0;
}

yaml_node_t *sh_yaml_root(sh_yaml *y)
{
    return yaml_document_get_root_node(&y->doc);
}

int sh_yaml_line(const yaml_node_t *n)
{
    return (int)n->start_mark.line + 1;
}

static const char *sh_yaml_scalar(const yaml_node_t *n)
{
    return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value
                                            : NULL;
}

yaml_node_t *sh_yaml_get(sh_yaml *y, yaml_node_t *map, const char *key)
{
    if (!map || map->type != YAML_MAPPING_NODE)
        return NULL;
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start;
         p < map->data.mapping.pairs.top; p++) {
        const char *k = sh_yaml_scalar(yaml_document_get_node(&y->doc, p->key));
        if (k && strcmp(k, key) == 0)
            return yaml_document_get_node(&y->doc, p->value);
    }
    return NULL;
}

/* libyaml keeps every duplicate of a key; only the first would be read,
 * so a second one is an error rather than silently ignored. */
static int sh_yaml_unique(sh_yaml *y, yaml_node_t *map, yaml_node_pair_t *p,
                          const char *what, sh_err *err)
{
    yaml_node_t *kn = yaml_document_get_node(&y->doc, p->key);
    const char *k = sh_yaml_scalar(kn);
    for (yaml_node_pair_t *q = map->data.mapping.pairs.start; k && q < p; q++) {
        yaml_node_t *qn = yaml_document_get_node(&y->doc, q->key);
        const char *qk = sh_yaml_scalar(qn);
        if (qk && strcmp(qk, k) == 0)
            return sh_err_set(err, y->file, sh_yaml_line(kn),
                              "duplicate key '%s' in %s, first on line %d "
                              "(fix: keep one of them)", k, what,
                              sh_yaml_line(qn));
    }
    return 0;
}

int sh_yaml_keys(sh_yaml *y, yaml_node_t *map, const char *const *allowed,
                 const char *what, sh_err *err)
{
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start;
         p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *kn = yaml_document_get_node(&y->doc, p->key);
        const char *k = sh_yaml_scalar(kn);
        if (sh_yaml_unique(y, map, p, what, err))
            return -1;
        int found = 0;
        for (int i = 0; k && allowed[i]; i++)
            found |= strcmp(k, allowed[i]) == 0;
        if (!found) {
            char list[256] = "";
            for (int i = 0; allowed[i]; i++) {
                strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
                strncat(list, allowed[i], sizeof list - strlen(list) - 1);
            }
            return sh_err_set(err, y->file, sh_yaml_line(kn),
                              "unknown key '%s' in %s (fix: use one of %s)",
                              k ? k : "?", what, list);
        }
    }
    return 0;
}

int sh_yaml_len(const yaml_node_t *seq)
{
    return (int)(seq->data.sequence.items.top - seq->data.sequence.items.start);
}

yaml_node_t *sh_yaml_at(sh_yaml *y, yaml_node_t *seq, int i)
{
    return yaml_document_get_node(&y->doc, seq->data.sequence.items.start[i]);
}

int sh_yaml_expect(sh_yaml *y, yaml_node_t *n, yaml_node_type_t type,
                   const char *what, sh_err *err)
{
    static const char *names[] = {"nothing", "a single value", "a list",
                                  "a mapping"};
    static const char *forms[] = {"", "one value, e.g. 1.5 or x1",
                                  "a list, e.g. [1, 2] or lines starting with '- '",
                                  "a mapping, e.g. {key: value}"};
    if (n->type == type)
        return 0;
    return sh_err_set(err, y->file, sh_yaml_line(n),
                      "%s must be %s, not %s (fix: write it as %s)", what,
                      names[type], names[n->type], forms[type]);
}

int sh_yaml_str(sh_yaml *y, yaml_node_t *n, const char *what, const char **out,
                sh_err *err)
{
    if (sh_yaml_expect(y, n, YAML_SCALAR_NODE, what, err))
        return -1;
    *out = sh_yaml_scalar(n);
    return 0;
}

int sh_yaml_num(sh_yaml *y, yaml_node_t *n, const char *what, double *out,
                sh_err *err)
{
    const char *s;
    if (sh_yaml_str(y, n, what, &s, err))
        return -1;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno || !isfinite(v))
        return sh_err_set(err, y->file, sh_yaml_line(n),
                          "%s: '%s' is not a finite number (fix: write a "
                          "decimal number such as 0.5)", what, s);
    *out = v;
    return 0;
}

int sh_yaml_int(sh_yaml *y, yaml_node_t *n, const char *what, int *out,
                sh_err *err)
{
    double v;
    if (sh_yaml_num(y, n, what, &v, err))
        return -1;
    if (fabs(v) > 1e9)
        return sh_err_set(err, y->file, sh_yaml_line(n),
                          "%s %g is out of range (fix: a whole number within "
                          "+-1e9)", what, v);
    if (v != floor(v))
        return sh_err_set(err, y->file, sh_yaml_line(n),
                          "%s must be a whole number, got %g (fix: drop the "
                          "fraction)", what, v);
    *out = (int)v;
    return 0;
}

int sh_yaml_nums(sh_yaml *y, yaml_node_t *n, const char *what, int min, int max,
                 double *out, int *count, sh_err *err)
{
    if (sh_yaml_expect(y, n, YAML_SEQUENCE_NODE, what, err))
        return -1;
    int len = sh_yaml_len(n);
    if (len < min || len > max) {
        if (min == max)
            return sh_err_set(err, y->file, sh_yaml_line(n),
                              "%s needs exactly %d number%s, got %d (fix: write "
                              "%s)", what, min, min == 1 ? "" : "s", len,
                              min == 3 ? "[x, y, z]" : "one number per item");
        return sh_err_set(err, y->file, sh_yaml_line(n),
                          "%s needs %d to %d numbers, got %d (fix: give one "
                          "value per joint)", what, min, max, len);
    }
    for (int i = 0; i < len; i++)
        if (sh_yaml_num(y, sh_yaml_at(y, n, i), what, &out[i], err))
            return -1;
    if (count)
        *count = len;
    return 0;
}
