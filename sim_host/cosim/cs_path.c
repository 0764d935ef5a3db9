/* cs_path: experiment-relative paths and checkout-relative records. */
/* realpath() is an XSI function. */
#define _XOPEN_SOURCE 700
#include "cosim/cs_path.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Folds "x/.." and "./" steps (lexically: the project has no symlinked
 * folders inside a checkout that this would misread). */
static void fold(char *p)
{
    char *seg[PATH_MAX / 2];
    int n = 0, abs = p[0] == '/';
    for (char *s = strtok(p, "/"); s; s = strtok(NULL, "/")) {
        if (strcmp(s, ".") == 0)
            continue;
        if (strcmp(s, "..") == 0 && n > 0 && strcmp(seg[n - 1], "..") != 0)
            n--;
        else if (!(strcmp(s, "..") == 0 && abs && n == 0))
            seg[n++] = s;
    }
    char buf[PATH_MAX];
    size_t at = 0;
    buf[0] = 0;
    for (int i = 0; i < n; i++)
        at += (size_t)snprintf(buf + at, sizeof buf - at, "%s%s", i || abs ? "/" : "", seg[i]);
    if (!n)
        snprintf(buf, sizeof buf, "%s", abs ? "/" : ".");
    strcpy(p, buf);
}

int cs_path_resolve(const char *base, const char *path, char *out, size_t n)
{
    const char *slash = base ? strrchr(base, '/') : NULL;
    char buf[PATH_MAX];
    int len = path[0] == '/' || !slash
                  ? snprintf(buf, sizeof buf, "%s", path)
                  : snprintf(buf, sizeof buf, "%.*s/%s", (int)(slash - base + (slash == base)),
                             base, path);
    if (len < 0 || (size_t)len >= sizeof buf)
        return -1;
    fold(buf);
    if (strlen(buf) >= n)
        return -1;
    strcpy(out, buf);
    return 0;
}

static int is_marked(const char *dir)
{
    char m[PATH_MAX + 32];
    snprintf(m, sizeof m, "%s/%s", dir, CS_PATH_MARKER);
    return access(m, F_OK) == 0;
}

int cs_path_root(const char *path, char *out, size_t n)
{
    char real[PATH_MAX];
    struct stat st;
    if (!realpath(path, real) || stat(real, &st) != 0)
        return -1;
    if (!S_ISDIR(st.st_mode))
        *strrchr(real, '/') = 0; /* realpath of a file always has a '/' */
    for (;;) {
        if (is_marked(real[0] ? real : "/")) {
            if (strlen(real) >= n)
                return -1;
            strcpy(out, real);
            return 0;
        }
        char *up = strrchr(real, '/');
        if (!up || !real[0])
            return -1;
        *up = 0;
    }
}

void cs_path_record(const char *path, char *out, size_t n)
{
    char root[PATH_MAX], real[PATH_MAX];
    if (cs_path_root(path, root, sizeof root) == 0 && realpath(path, real)) {
        size_t k = strlen(root);
        snprintf(out, n, "%s", real + k + (real[k] == '/'));
        return;
    }
    const char *name = strrchr(path, '/');
    snprintf(out, n, "%s", path[0] == '/' && name ? name + 1 : path);
}
