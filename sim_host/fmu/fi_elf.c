/* fi_elf: checked reading of an ELF64 dynamic symbol table. */
#include "fmu/fi_elf.h"

#include <elf.h>
#include <stdbool.h>
#include <string.h>

typedef struct {
    const uint8_t *syms; /* not necessarily aligned: read with memcpy */
    size_t n_syms;
    const char *str;
    size_t str_len;
} dynsym;

/* [off, off + size) lies inside the image. */
static bool inside(size_t len, uint64_t off, uint64_t size)
{
    return off <= len && size <= len - off;
}

static int find_dynsym(const uint8_t *img, size_t len, dynsym *d)
{
    Elf64_Ehdr eh;
    memcpy(&eh, img, sizeof eh);
    if (eh.e_shentsize != sizeof(Elf64_Shdr) || eh.e_shnum == 0 ||
        !inside(len, eh.e_shoff, (uint64_t)eh.e_shnum * sizeof(Elf64_Shdr)))
        return -1;
    for (unsigned i = 0; i < eh.e_shnum; i++) {
        Elf64_Shdr sh, st;
        memcpy(&sh, img + eh.e_shoff + i * sizeof sh, sizeof sh);
        if (sh.sh_type != SHT_DYNSYM)
            continue;
        if (sh.sh_link >= eh.e_shnum || sh.sh_entsize != sizeof(Elf64_Sym) ||
            !inside(len, sh.sh_offset, sh.sh_size))
            return -1;
        memcpy(&st, img + eh.e_shoff + sh.sh_link * sizeof st, sizeof st);
        if (st.sh_type != SHT_STRTAB || !inside(len, st.sh_offset, st.sh_size) || !st.sh_size ||
            img[st.sh_offset + st.sh_size - 1] != 0)
            return -1;
        *d = (dynsym){img + sh.sh_offset,
                      sh.sh_size / sizeof(Elf64_Sym), (const char *)img + st.sh_offset, st.sh_size};
        return 0;
    }
    return -1;
}

/* A defined, global or weak function named `name`. */
static bool exports(const dynsym *d, const char *name)
{
    for (size_t i = 0; i < d->n_syms; i++) {
        Elf64_Sym s;
        memcpy(&s, d->syms + i * sizeof s, sizeof s);
        unsigned bind = ELF64_ST_BIND(s.st_info), type = ELF64_ST_TYPE(s.st_info);
        if (s.st_name >= d->str_len || s.st_shndx == SHN_UNDEF || type != STT_FUNC ||
            (bind != STB_GLOBAL && bind != STB_WEAK))
            continue;
        if (strcmp(d->str + s.st_name, name) == 0)
            return true;
    }
    return false;
}

int fi_elf_check(const uint8_t *img, size_t len, const char *fmu, const char *entry,
                 const char *const *names, size_t n, sh_err *err)
{
    Elf64_Ehdr eh;
    if (len < sizeof eh || memcmp(img, ELFMAG, SELFMAG) != 0)
        return sh_err_set(err, fmu, 0, "%s is not an ELF file (fix: build the FMU for linux64)",
                          entry);
    memcpy(&eh, img, sizeof eh);
    if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB ||
        eh.e_machine != EM_X86_64)
        return sh_err_set(err, fmu, 0, "%s is not an x86-64 binary (machine %u) (fix: build the "
                          "FMU for linux64)", entry, (unsigned)eh.e_machine);
    if (eh.e_type != ET_DYN)
        return sh_err_set(err, fmu, 0, "%s is not a shared object (fix: link it with -shared)",
                          entry);
    dynsym d;
    if (find_dynsym(img, len, &d))
        return sh_err_set(err, fmu, 0, "%s has no readable dynamic symbol table: it is damaged "
                          "or stripped of section headers (fix: rebuild the FMU)", entry);
    for (size_t i = 0; i < n; i++)
        if (!exports(&d, names[i]))
            return sh_err_set(err, fmu, 0, "%s lacks the function %s (every FMI 2.0 CS function "
                              "must exist; fix: rebuild the FMU)", entry, names[i]);
    return 0;
}
