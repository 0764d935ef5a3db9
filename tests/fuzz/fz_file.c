/* fz_file: one scratch file per fuzzing process, rewritten per input. */
#include "fz_file.h"

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

const char *fz_file(const uint8_t *data, size_t size, const char *suffix)
{
    static char path[256];
    const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    snprintf(path, sizeof path, "%s/gaitlearn-fuzz-%ld%s", dir, (long)getpid(), suffix);
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(data, 1, size, f) != size || fclose(f) != 0)
        abort(); /* the harness, not the code under test, failed */
    return path;
}
