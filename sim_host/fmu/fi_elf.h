/* fi_elf: what an FMU's binary exports, read from its bytes before it is
 * ever loaded.  dlopen runs a library's constructors, so a binary that
 * lacks FMI functions or is built for another machine must be refused
 * from its ELF headers alone.  Every offset and size in the file is
 * bounds-checked: the bytes are untrusted. */
#ifndef FI_ELF_H
#define FI_ELF_H

#include <stddef.h>
#include <stdint.h>

#include "common/sh_err.h"

/* 0 if `img` is an x86-64 ELF shared object whose dynamic symbol table
 * defines every function in names[0..n-1]; otherwise -1 with a message
 * "<fmu>: <entry> ..." naming the first problem or missing function. */
int fi_elf_check(const uint8_t *img, size_t len, const char *fmu, const char *entry,
                 const char *const *names, size_t n, sh_err *err);

#endif
