/* cs_record: input files as a log records them (GLib's sha256: liblcm
 * already brings GLib). */
#include "cosim/cs_record.h"

#include <errno.h>
#include <glib.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cosim/cs_path.h"

void cs_sha256_bytes(const void *data, size_t n, char hex[CS_SHA256_HEX])
{
    gchar *h = g_compute_checksum_for_data(G_CHECKSUM_SHA256, data, n);
    snprintf(hex, CS_SHA256_HEX, "%s", h);
    g_free(h);
}

/* The whole file into a NUL-terminated buffer of at most `max` bytes. */
static char *slurp(const char *path, size_t max, size_t *len, sh_err *err)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        sh_err_set(err, path, 0, "cannot open: %s (fix: check the path)", strerror(errno));
        return NULL;
    }
    char *buf = malloc(max + 1);
    size_t n = buf ? fread(buf, 1, max + 1, f) : 0;
    bool bad = !buf || ferror(f) || n > max;
    fclose(f);
    if (bad) {
        free(buf);
        sh_err_set(err, path, 0, "%s (fix: give a file of at most %zu bytes)",
                   buf ? "cannot read it whole" : "out of memory", max);
        return NULL;
    }
    buf[n] = 0;
    *len = n;
    return buf;
}

int cs_record_file(const char *path, cs_file_record *r, sh_err *err)
{
    *r = (cs_file_record){0};
    if (!(r->text = slurp(path, CS_RECORD_MAX_TEXT, &r->len, err)))
        return -1;
    if (memchr(r->text, 0, r->len)) {
        cs_record_free(r);
        return sh_err_set(err, path, 0, "holds a NUL byte: not a text file (fix: give the YAML "
                          "file)");
    }
    cs_sha256_bytes(r->text, r->len, r->sha256);
    cs_path_record(path, r->path, sizeof r->path);
    return 0;
}

void cs_record_free(cs_file_record *r)
{
    free(r->text);
    r->text = NULL;
}

int cs_sha256_file(const char *path, char hex[CS_SHA256_HEX], sh_err *err)
{
    size_t len;
    char *buf = slurp(path, 256u << 20, &len, err);
    if (!buf)
        return -1;
    cs_sha256_bytes(buf, len, hex);
    free(buf);
    return 0;
}
