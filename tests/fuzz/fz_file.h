/* fz_file: the fuzz input as a file, for parsers that read a path. */
#ifndef FZ_FILE_H
#define FZ_FILE_H

#include <stddef.h>
#include <stdint.h>

/* Writes data to this process's scratch file (in /dev/shm when it exists,
 * so the disk is not worn) and returns its path; aborts if it cannot. */
const char *fz_file(const uint8_t *data, size_t size, const char *suffix);

#endif
