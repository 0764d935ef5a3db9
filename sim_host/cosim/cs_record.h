/* cs_record: what a log records of a run's input files, so the log alone
 * describes the run: each file's path (as cs_path_record names it), its
 * full text and its sha256. */
#ifndef CS_RECORD_H
#define CS_RECORD_H

#include <stddef.h>

#include "common/sh_err.h"

#define CS_SHA256_HEX 65 /* 64 hex digits and the NUL */
#define CS_RECORD_MAX_TEXT (4 << 20) /* bytes of a robot or experiment file */

typedef struct {
    char path[4096];            /* as a log names it */
    char sha256[CS_SHA256_HEX];
    char *text;                 /* the file's bytes and a NUL; owned */
    size_t len;
} cs_file_record;

/* Reads the text file at `path`; -1 with the file and the fix in err. */
int cs_record_file(const char *path, cs_file_record *r, sh_err *err);
void cs_record_free(cs_file_record *r);
/* The sha256 of a whole file (an FMU) or of bytes in memory, in hex. */
int cs_sha256_file(const char *path, char hex[CS_SHA256_HEX], sh_err *err);
void cs_sha256_bytes(const void *data, size_t n, char hex[CS_SHA256_HEX]);

#endif
