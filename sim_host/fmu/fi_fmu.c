/* fi_fmu: checked FMU archive loading (libzip, expat, dlopen). */
#define _XOPEN_SOURCE 700 /* nftw */
#include "fmu/fi_elf.h"
#include "fmu/fi_fmu.h"

#include <ctype.h>
#include <stdbool.h>
#include <dlfcn.h>
#include <expat.h>
#include <ftw.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zip.h>

struct fi_fmu {
    char path[512];
    char guid[128];
    char identifier[128];
    char fmi_version[16];
    bool has_cs;
    char module_types[128]; /* what the FMU says it drives; "" if it says nothing */
    int actuators;          /* joints it commands per module; -1 if undeclared */
    bool once_per_process;  /* canBeInstantiatedOnlyOncePerProcess */
    bool needs_tool;        /* needsExecutionTool */
    bool python;            /* made by PythonFMU: runs Python in this process */
    char dir[512];          /* private folder holding resources/, "" if none */
    char resources[560];    /* its file: URI, "" if the FMU has no resources/ */
    fi_var *vars;
    size_t n_vars, cap_vars;
    void *so;
    fi_api api;
};

struct fi_inst {
    const fi_fmu *fmu;
    fmi2Component c;
    fmi2CallbackFunctions cb;
    char name[64];
    char last[512];
};

/* ---- archive checks ------------------------------------------------------ */

static bool safe_name(const char *n)
{
    if (!*n || n[0] == '/' || strchr(n, '\\') || strchr(n, ':'))
        return false;
    for (const char *p = n; *p;) {
        const char *end = strchr(p, '/');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        if ((len == 2 && p[0] == '.' && p[1] == '.') || (len == 0 && end))
            return false;
        p += len + (end ? 1 : 0);
    }
    return true;
}

/* Unix file-type bits as stored in zip external attributes (POSIX values). */
enum { MODE_TYPE = 0170000, MODE_FILE = 0100000, MODE_DIR = 0040000 };

/* NULL for a plain file or folder; else what the entry is (a link, a
 * device, a pipe: none may be in an FMU). */
static const char *special_entry(zip_t *z, zip_uint64_t i)
{
    zip_uint8_t opsys;
    zip_uint32_t attr;
    if (zip_file_get_external_attributes(z, i, 0, &opsys, &attr) != 0)
        return "unreadable";
    if (opsys != ZIP_OPSYS_UNIX)
        return NULL; /* DOS attributes carry no file type */
    switch ((attr >> 16) & MODE_TYPE) {
    case 0: case MODE_FILE: case MODE_DIR: return NULL;
    case 0120000: return "a symbolic link";
    case 0020000: return "a character device";
    case 0060000: return "a block device";
    case 0010000: return "a named pipe";
    case 0140000: return "a socket";
    default: return "of an unknown file type";
    }
}

/* The next path segment at *p, skipping empty and "." segments (which
 * unpackers drop): its start and length, or NULL at the end. */
static const char *next_segment(const char **p, size_t *len)
{
    for (;;) {
        const char *s = *p;
        while (*s == '/')
            s++;
        if (!*s) {
            *p = s;
            return NULL;
        }
        const char *e = strchr(s, '/');
        e = e ? e : s + strlen(s);
        *p = e;
        if (e - s == 1 && s[0] == '.')
            continue;
        *len = (size_t)(e - s);
        return s;
    }
}

/* Two entry names an unpacker writes to the same file
 * ("./modelDescription.xml" and "modelDescription.xml"). */
static bool same_file(const char *a, const char *b)
{
    for (;;) {
        size_t la = 0, lb = 0;
        const char *sa = next_segment(&a, &la), *sb = next_segment(&b, &lb);
        if (!sa || !sb)
            return !sa && !sb;
        if (la != lb || memcmp(sa, sb, la) != 0)
            return false;
    }
}

static int check_entries(zip_t *z, const char *path, sh_err *err)
{
    zip_int64_t n = zip_get_num_entries(z, 0);
    if (n < 0 || n > FI_MAX_ENTRIES)
        return sh_err_set(err, path, 0, "archive has %lld entries; at most %d are accepted",
                          (long long)n, FI_MAX_ENTRIES);
    zip_uint64_t total = 0;
    for (zip_int64_t i = 0; i < n; i++) {
        zip_stat_t st;
        if (zip_stat_index(z, (zip_uint64_t)i, 0, &st) != 0 || !(st.valid & ZIP_STAT_NAME))
            return sh_err_set(err, path, 0, "entry %lld cannot be read: %s", (long long)i,
                              zip_strerror(z));
        if (!safe_name(st.name))
            return sh_err_set(err, path, 0, "unsafe entry \"%s\": entries must be relative paths "
                              "without \"..\" (fix: rebuild the FMU)", st.name);
        const char *special = special_entry(z, (zip_uint64_t)i);
        if (special)
            return sh_err_set(err, path, 0, "entry \"%s\" is %s; only files and folders are "
                              "accepted (fix: rebuild the FMU)", st.name, special);
        for (zip_int64_t j = 0; j < i; j++) {
            const char *other = zip_get_name(z, (zip_uint64_t)j, 0);
            if (strcmp(other, st.name) == 0)
                return sh_err_set(err, path, 0, "duplicate entry \"%s\": which one would be used "
                                  "is ambiguous (fix: rebuild the FMU)", st.name);
            if (same_file(other, st.name))
                return sh_err_set(err, path, 0, "entries \"%s\" and \"%s\" are the same file "
                                  "once unpacked: importers may read either (fix: rebuild the "
                                  "FMU)", other, st.name);
        }
        if (!(st.valid & ZIP_STAT_SIZE))
            return sh_err_set(err, path, 0, "entry \"%s\" has no size", st.name);
        total += st.size;
        if (st.size > FI_MAX_UNPACKED || total > FI_MAX_UNPACKED)
            return sh_err_set(err, path, 0, "archive expands beyond %u MiB at entry \"%s\" "
                              "(fix: an FMU this large is not a controller of this project)",
                              FI_MAX_UNPACKED >> 20, st.name);
    }
    return 0;
}

/* Reads a whole entry into a fresh, NUL-terminated buffer. */
static char *read_entry(zip_t *z, const char *path, const char *name, zip_uint64_t max,
                        size_t *len, sh_err *err)
{
    zip_stat_t st;
    if (zip_stat(z, name, 0, &st) != 0) {
        sh_err_set(err, path, 0, "there is no entry \"%s\" in the archive (fix: rebuild the "
                   "FMU)", name);
        return NULL;
    }
    if (st.size > max) {
        sh_err_set(err, path, 0, "entry \"%s\" has %llu bytes, more than the %llu accepted",
                   name, (unsigned long long)st.size, (unsigned long long)max);
        return NULL;
    }
    zip_file_t *zf = zip_fopen(z, name, 0);
    char *buf = malloc(st.size + 1);
    zip_int64_t got = zf && buf ? zip_fread(zf, buf, st.size) : -1;
    if (zf)
        zip_fclose(zf);
    if (got < 0 || (zip_uint64_t)got != st.size) {
        free(buf);
        sh_err_set(err, path, 0, "entry \"%s\" cannot be read (corrupt archive?)", name);
        return NULL;
    }
    buf[st.size] = 0;
    *len = st.size;
    return buf;
}

/* ---- modelDescription.xml ------------------------------------------------ */

typedef struct {
    fi_fmu *f;
    XML_Parser p;
    sh_err *err;
    bool failed;
    bool in_var;
    bool in_tool; /* inside <Tool name="gait-learning"> of VendorAnnotations */
} xml_ctx;

static const char *attr(const XML_Char **a, const char *key)
{
    for (; a[0]; a += 2)
        if (strcmp(a[0], key) == 0)
            return a[1];
    return NULL;
}

static void xml_fail(xml_ctx *x, const char *fmt, ...)
{
    if (x->failed)
        return;
    char what[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    sh_err_set(x->err, x->f->path, 0, "modelDescription.xml line %lu: %s (fix: rebuild the FMU)",
               (unsigned long)XML_GetCurrentLineNumber(x->p), what);
    x->failed = true;
    XML_StopParser(x->p, XML_FALSE);
}

static void copy_attr(xml_ctx *x, char *dst, size_t n, const XML_Char **a, const char *key,
                      const char *element)
{
    const char *v = attr(a, key);
    if (!v)
        return xml_fail(x, "<%s> has no %s attribute", element, key);
    if (strlen(v) >= n)
        return xml_fail(x, "%s of <%s> is longer than %zu characters", key, element, n - 1);
    strcpy(dst, v);
}

static void add_variable(xml_ctx *x, const XML_Char **a)
{
    fi_fmu *f = x->f;
    const char *name = attr(a, "name"), *vr = attr(a, "valueReference");
    const char *causality = attr(a, "causality");
    if (!name || !vr)
        return xml_fail(x, "<ScalarVariable> needs name and valueReference");
    char *end;
    unsigned long v = strtoul(vr, &end, 10);
    if (*end || end == vr || v > UINT32_MAX)
        return xml_fail(x, "valueReference \"%s\" of %s is not an unsigned integer", vr, name);
    if (f->n_vars == f->cap_vars) {
        size_t cap = f->cap_vars ? 2 * f->cap_vars : 64;
        fi_var *nv = realloc(f->vars, cap * sizeof *nv);
        if (!nv)
            return xml_fail(x, "out of memory");
        f->vars = nv;
        f->cap_vars = cap;
    }
    fi_var *var = &f->vars[f->n_vars];
    *var = (fi_var){.name = strdup(name), .vr = (uint32_t)v, .type = 0};
    if (!var->name)
        return xml_fail(x, "out of memory");
    snprintf(var->causality, sizeof var->causality, "%s", causality ? causality : "local");
    f->n_vars++;
    x->in_var = true;
}

static void on_start(void *ud, const XML_Char *el, const XML_Char **a)
{
    xml_ctx *x = ud;
    fi_fmu *f = x->f;
    if (strcmp(el, "fmiModelDescription") == 0) {
        copy_attr(x, f->fmi_version, sizeof f->fmi_version, a, "fmiVersion", el);
        copy_attr(x, f->guid, sizeof f->guid, a, "guid", el);
        const char *tool = attr(a, "generationTool");
        f->python = tool && strncmp(tool, "PythonFMU", 9) == 0;
    } else if (strcmp(el, "CoSimulation") == 0) {
        copy_attr(x, f->identifier, sizeof f->identifier, a, "modelIdentifier", el);
        f->has_cs = true;
        const char *once = attr(a, "canBeInstantiatedOnlyOncePerProcess");
        const char *tool = attr(a, "needsExecutionTool");
        f->once_per_process = once && strcmp(once, "true") == 0;
        f->needs_tool = tool && strcmp(tool, "true") == 0;
    } else if (strcmp(el, "Tool") == 0) {
        const char *name = attr(a, "name");
        x->in_tool = name && strcmp(name, FI_TOOL_NAME) == 0;
    } else if (x->in_tool && strcmp(el, "Module") == 0) {
        const char *n = attr(a, "actuators");
        char *end = NULL;
        long k = n ? strtol(n, &end, 10) : -1;
        if (!n || *end || k < 0 || k > 64)
            return xml_fail(x, "<Module> of the %s annotation needs actuators=\"N\"", FI_TOOL_NAME);
        copy_attr(x, f->module_types, sizeof f->module_types, a, "types", el);
        f->actuators = (int)k;
    } else if (strcmp(el, "ScalarVariable") == 0) {
        add_variable(x, a);
    } else if (x->in_var && f->n_vars) {
        fi_var *v = &f->vars[f->n_vars - 1];
        if (strcmp(el, "Real") == 0)
            v->type = FI_REAL;
        else if (strcmp(el, "Integer") == 0 || strcmp(el, "Enumeration") == 0)
            v->type = FI_INTEGER;
        else if (strcmp(el, "Boolean") == 0)
            v->type = FI_BOOLEAN;
        else if (strcmp(el, "String") == 0)
            v->type = FI_STRING;
    }
}

static void on_end(void *ud, const XML_Char *el)
{
    xml_ctx *x = ud;
    if (strcmp(el, "Tool") == 0)
        x->in_tool = false;
    if (strcmp(el, "ScalarVariable") == 0) {
        if (x->f->n_vars && !x->f->vars[x->f->n_vars - 1].type)
            xml_fail(x, "variable %s has no type element", x->f->vars[x->f->n_vars - 1].name);
        x->in_var = false;
    }
}

static bool c_identifier(const char *s)
{
    if (!*s || !(isalpha((unsigned char)*s) || *s == '_'))
        return false;
    for (; *s; s++)
        if (!(isalnum((unsigned char)*s) || *s == '_'))
            return false;
    return true;
}

static int parse_description(fi_fmu *f, const char *xml, size_t len, sh_err *err)
{
    f->actuators = -1; /* until the FMU declares them */
    XML_Parser p = XML_ParserCreate(NULL);
    if (!p)
        return sh_err_set(err, f->path, 0, "out of memory");
    xml_ctx x = {.f = f, .p = p, .err = err};
    XML_SetUserData(p, &x);
    XML_SetElementHandler(p, on_start, on_end);
    if (XML_Parse(p, xml, (int)len, XML_TRUE) == XML_STATUS_ERROR && !x.failed) {
        sh_err_set(err, f->path, 0, "modelDescription.xml line %lu: %s (fix: rebuild the FMU)",
                   (unsigned long)XML_GetCurrentLineNumber(p), XML_ErrorString(XML_GetErrorCode(p)));
        x.failed = true;
    }
    XML_ParserFree(p);
    if (x.failed)
        return -1;
    if (strcmp(f->fmi_version, "2.0") != 0)
        return sh_err_set(err, f->path, 0, "fmiVersion is \"%s\"; this host loads FMI 2.0 FMUs (fix: export "
                          "the model as FMI 2.0)",
                          f->fmi_version);
    if (!f->has_cs)
        return sh_err_set(err, f->path, 0, "no <CoSimulation> element: this host needs a "
                          "co-simulation FMU (fix: export the model for co-simulation)");
    if (!c_identifier(f->identifier))
        return sh_err_set(err, f->path, 0, "modelIdentifier \"%s\" is not a C identifier (fix: "
                          "rebuild the FMU)",
                          f->identifier);
    /* What this host cannot run (controller_fmu/README.md, "What sim_host
     * needs of an FMU"): it makes one instance per module in one process. */
    if (f->once_per_process)
        return sh_err_set(err, f->path, 0, "canBeInstantiatedOnlyOncePerProcess is true, but "
                          "sim_host runs one instance per module, all in one process (fix: export "
                          "the FMU with canBeInstantiatedOnlyOncePerProcess=\"false\", its "
                          "instances sharing no global state)");
    if (f->needs_tool && !f->python)
        return sh_err_set(err, f->path, 0, "needsExecutionTool is true: the FMU only talks to a "
                          "tool that sim_host does not run (fix: export the model with its code "
                          "inside the FMU; of such FMUs sim_host runs those of PythonFMU, "
                          "providing libpython)");
    return 0;
}

/* ---- the binary -------------------------------------------------------- */

/* Every FMI 2.0 CS function, in fi_api's order. */
#define FI_FUNCTIONS(X)                                                                      \
    X(GetTypesPlatform) X(GetVersion) X(SetDebugLogging) X(Instantiate) X(FreeInstance)      \
    X(SetupExperiment) X(EnterInitializationMode) X(ExitInitializationMode) X(Terminate)     \
    X(Reset) X(GetReal) X(GetInteger) X(GetBoolean) X(GetString) X(SetReal) X(SetInteger)    \
    X(SetBoolean) X(SetString) X(GetFMUstate) X(SetFMUstate) X(FreeFMUstate)                 \
    X(SerializedFMUstateSize) X(SerializeFMUstate) X(DeSerializeFMUstate)                    \
    X(GetDirectionalDerivative) X(SetRealInputDerivatives) X(GetRealOutputDerivatives)       \
    X(DoStep) X(CancelStep) X(GetStatus) X(GetRealStatus) X(GetIntegerStatus)                \
    X(GetBooleanStatus) X(GetStringStatus)

static const char *const fi_function_names[] = {
#define FI_NAME(fn) "fmi2" #fn,
    FI_FUNCTIONS(FI_NAME)
#undef FI_NAME
};

#define BIN_DIR "binaries/linux64/"

/* Only BIN_DIR<modelIdentifier>.so is ever loaded: any other shared
 * object there means the binary and the description disagree. */
static int check_binaries(zip_t *z, const fi_fmu *f, sh_err *err)
{
    zip_int64_t n = zip_get_num_entries(z, 0);
    size_t pre = strlen(BIN_DIR), id = strlen(f->identifier);
    for (zip_int64_t i = 0; i < n; i++) {
        const char *name = zip_get_name(z, (zip_uint64_t)i, 0);
        size_t len = name ? strlen(name) : 0;
        if (len < pre + 4 || strncmp(name, BIN_DIR, pre) != 0 || strchr(name + pre, '/') ||
            strcmp(name + len - 3, ".so") != 0)
            continue;
        if (len - pre - 3 != id || strncmp(name + pre, f->identifier, id) != 0)
            return sh_err_set(err, f->path, 0, "binary \"%s\" does not match modelIdentifier "
                              "\"%s\" (fix: the binary must be " BIN_DIR "%s.so)", name,
                              f->identifier, f->identifier);
    }
    return 0;
}

/* The binary's bytes, its exports checked (fi_elf.h): nothing is written
 * or loaded yet. */
static uint8_t *read_binary(zip_t *z, const fi_fmu *f, char *entry, size_t n, size_t *len,
                            sh_err *err)
{
    snprintf(entry, n, BIN_DIR "%s.so", f->identifier);
    zip_stat_t st;
    if (zip_stat(z, entry, 0, &st) != 0) {
        sh_err_set(err, f->path, 0, "no binary \"%s\" for modelIdentifier \"%s\" (fix: build the "
                   "FMU for linux64)", entry, f->identifier);
        return NULL;
    }
    uint8_t *bytes = (uint8_t *)read_entry(z, f->path, entry, FI_MAX_UNPACKED, len, err);
    if (bytes && fi_elf_check(bytes, *len, f->path, entry, fi_function_names,
                              sizeof fi_function_names / sizeof *fi_function_names, err)) {
        free(bytes);
        return NULL;
    }
    return bytes;
}

/* A PythonFMU binary calls the Python C API without linking libpython: the
 * host must have it loaded, globally.  $SIM_HOST_LIBPYTHON names it (a path
 * or a soname); otherwise the dynamic linker looks for the usual sonames.
 * It stays loaded: an embedded interpreter cannot be unloaded. */
static int load_libpython(const fi_fmu *f, sh_err *err)
{
    static const char *const names[] = {"libpython3.so", "libpython3.13.so.1.0",
                                        "libpython3.12.so.1.0", "libpython3.11.so.1.0",
                                        "libpython3.10.so.1.0", "libpython3.9.so.1.0"};
    const char *env = getenv("SIM_HOST_LIBPYTHON");
    if (env && *env) {
        if (dlopen(env, RTLD_NOW | RTLD_GLOBAL))
            return 0;
        return sh_err_set(err, f->path, 0, "the FMU was made by PythonFMU and runs Python in "
                          "sim_host, but SIM_HOST_LIBPYTHON=%s cannot be loaded: %s (fix: name a "
                          "shared libpython3, e.g. libpython3.11.so.1.0)", env, dlerror());
    }
    for (size_t i = 0; i < sizeof names / sizeof *names; i++)
        if (dlopen(names[i], RTLD_NOW | RTLD_GLOBAL))
            return 0;
    return sh_err_set(err, f->path, 0, "the FMU was made by PythonFMU and runs Python in sim_host, "
                      "which needs a shared libpython3 and none was found (fix: install Debian's "
                      "libpython3.11, or set SIM_HOST_LIBPYTHON to the path of a "
                      "libpython3.x.so.1.0)");
}

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st, (void)flag, (void)ftw;
    return remove(path);
}

/* Unpacks every entry under resources/ (checked by check_entries) into
 * dir/resources, for an FMU that reads its resources at fmi2Instantiate
 * (a PythonFMU one finds its Python code there). */
static int unpack_resources(zip_t *z, fi_fmu *f, const char *dir, sh_err *err)
{
    zip_int64_t n = zip_get_num_entries(z, 0);
    for (zip_int64_t i = 0; i < n; i++) {
        const char *name = zip_get_name(z, (zip_uint64_t)i, 0);
        if (strncmp(name, "resources/", 10) != 0)
            continue;
        char out[1200];
        snprintf(out, sizeof out, "%s/%s", dir, name);
        for (char *p = out + strlen(dir) + 1; (p = strchr(p, '/')); p++) {
            *p = 0;
            mkdir(out, 0700); /* exists already, or fails at fopen below */
            *p = '/';
        }
        if (name[strlen(name) - 1] == '/')
            continue;
        size_t len = 0;
        char *bytes = read_entry(z, f->path, name, FI_MAX_UNPACKED, &len, err);
        if (!bytes)
            return -1;
        FILE *o = fopen(out, "wb");
        bool ok = o && fwrite(bytes, 1, len, o) == len;
        ok = (o && fclose(o) == 0) && ok;
        free(bytes);
        if (!ok)
            return sh_err_set(err, f->path, 0, "cannot unpack %s into %s", name, dir);
    }
    snprintf(f->dir, sizeof f->dir, "%s", dir);
    snprintf(f->resources, sizeof f->resources, "file://%s/resources", dir);
    return 0;
}

static bool has_resources(zip_t *z)
{
    zip_int64_t n = zip_get_num_entries(z, 0);
    for (zip_int64_t i = 0; i < n; i++)
        if (strncmp(zip_get_name(z, (zip_uint64_t)i, 0), "resources/", 10) == 0)
            return true;
    return false;
}

/* Writes the binary to a private folder, loads it, and removes the file at
 * once: the mapping stays valid.  The folder stays only if it holds the
 * FMU's resources/ (removed at fi_fmu_close). */
static int load_binary(zip_t *z, fi_fmu *f, const uint8_t *bytes, size_t len, const char *entry,
                       sh_err *err)
{
    if (f->python && load_libpython(f, err))
        return -1;
    const char *tmp = getenv("TMPDIR");
    char dir[512], so[700];
    snprintf(dir, sizeof dir, "%s/gaitlearn-fmu-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir))
        return sh_err_set(err, f->path, 0, "cannot create a temporary folder in %s", dir);
    snprintf(so, sizeof so, "%s/%s.so", dir, f->identifier);
    FILE *out = fopen(so, "wb");
    bool ok = out && fwrite(bytes, 1, len, out) == len;
    ok = (out && fclose(out) == 0) && ok;
    f->so = ok ? dlopen(so, RTLD_NOW | RTLD_LOCAL) : NULL;
    const char *why = f->so ? NULL : (ok ? dlerror() : "cannot write the temporary copy");
    unlink(so);
    if (f->so && has_resources(z)) {
        if (unpack_resources(z, f, dir, err)) {
            nftw(dir, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
            return -1;
        }
        return 0;
    }
    rmdir(dir);
    if (!f->so)
        return sh_err_set(err, f->path, 0, "cannot load %s: %s", entry, why);
    return 0;
}

static int resolve(fi_fmu *f, sh_err *err)
{
    /* fi_elf_check saw every name; dlsym failing now means a damaged binary. */
#define RESOLVE(fn)                                                                       \
    *(void **)&f->api.fn = dlsym(f->so, "fmi2" #fn);                                      \
    if (!f->api.fn)                                                                       \
        return sh_err_set(err, f->path, 0, "binary lacks the function fmi2" #fn            \
                          " (every FMI 2.0 CS function must exist)");
    FI_FUNCTIONS(RESOLVE)
#undef RESOLVE
    if (strcmp(f->api.GetVersion(), "2.0") != 0)
        return sh_err_set(err, f->path, 0, "binary reports FMI version \"%s\", expected \"2.0\"",
                          f->api.GetVersion());
    return 0;
}

/* Every check, then (if `load`) the binary is extracted and loaded. */
static fi_fmu *from_zip(zip_t *z, const char *path, bool load, sh_err *err)
{
    fi_fmu *f = calloc(1, sizeof *f);
    if (!f) {
        zip_discard(z);
        sh_err_set(err, path, 0, "out of memory");
        return NULL;
    }
    snprintf(f->path, sizeof f->path, "%s", path);
    size_t len = 0, bin_len = 0;
    char *xml = NULL, entry[200];
    uint8_t *bin = NULL;
    int rc = check_entries(z, path, err);
    if (rc == 0)
        rc = (xml = read_entry(z, path, "modelDescription.xml", FI_MAX_DESCRIPTION, &len, err))
                 ? 0 : -1;
    if (rc == 0)
        rc = parse_description(f, xml, len, err);
    if (rc == 0)
        rc = check_binaries(z, f, err);
    if (rc == 0)
        rc = (bin = read_binary(z, f, entry, sizeof entry, &bin_len, err)) ? 0 : -1;
    if (rc == 0 && load)
        rc = load_binary(z, f, bin, bin_len, entry, err);
    if (rc == 0 && load)
        rc = resolve(f, err);
    free(xml);
    free(bin);
    zip_discard(z);
    if (rc != 0) {
        fi_fmu_close(f);
        return NULL;
    }
    return f;
}

fi_fmu *fi_fmu_open(const char *path, sh_err *err)
{
    if (strlen(path) >= sizeof(((fi_fmu *)0)->path)) {
        sh_err_set(err, path, 0, "the path has %zu characters, more than %zu (fix: give a shorter "
                   "path)", strlen(path), sizeof(((fi_fmu *)0)->path) - 1);
        return NULL;
    }
    int zerr = 0;
    zip_t *z = zip_open(path, ZIP_RDONLY, &zerr);
    if (!z) {
        zip_error_t ze;
        zip_error_init_with_code(&ze, zerr);
        /* the hint must not be the path that just failed */
        sh_err_set(err, path, 0, "cannot open the FMU archive: %s (fix: %s)", zip_error_strerror(&ze),
                   zerr == ZIP_ER_NOENT ? "`make fmus` builds the project's FMUs into build/fmus/; or "
                                          "give the path of another .fmu file"
                                        : "give the path of a .fmu file (a zip archive); `make fmus` "
                                          "rebuilds the project's in build/fmus/");
        zip_error_fini(&ze);
        return NULL;
    }
    return from_zip(z, path, true, err);
}

fi_fmu *fi_fmu_from_description(const char *xml, size_t len, const char *label, sh_err *err)
{
    fi_fmu *f = calloc(1, sizeof *f);
    if (!f) {
        sh_err_set(err, label, 0, "out of memory");
        return NULL;
    }
    snprintf(f->path, sizeof f->path, "%s", label);
    if (len > FI_MAX_DESCRIPTION || parse_description(f, xml, len, err) != 0) {
        if (len > FI_MAX_DESCRIPTION)
            sh_err_set(err, label, 0, "modelDescription.xml has %zu bytes, more than the %u "
                       "accepted", len, FI_MAX_DESCRIPTION);
        fi_fmu_close(f);
        return NULL;
    }
    return f;
}

fi_fmu *fi_fmu_inspect_buffer(const void *data, size_t len, const char *label, sh_err *err)
{
    zip_error_t ze;
    zip_error_init(&ze);
    zip_source_t *src = zip_source_buffer_create(data, len, 0, &ze);
    zip_t *z = src ? zip_open_from_source(src, ZIP_RDONLY, &ze) : NULL;
    if (!z) {
        sh_err_set(err, label, 0, "cannot open the FMU archive: %s", zip_error_strerror(&ze));
        zip_source_free(src);
        zip_error_fini(&ze);
        return NULL;
    }
    zip_error_fini(&ze);
    return from_zip(z, label, false, err);
}

void fi_fmu_close(fi_fmu *f)
{
    if (!f)
        return;
    for (size_t i = 0; i < f->n_vars; i++)
        free(f->vars[i].name);
    free(f->vars);
    if (f->so)
        dlclose(f->so);
    if (f->dir[0])
        nftw(f->dir, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
    free(f);
}

const char *fi_fmu_path(const fi_fmu *f) { return f->path; }
const char *fi_fmu_guid(const fi_fmu *f) { return f->guid; }
const char *fi_fmu_identifier(const fi_fmu *f) { return f->identifier; }
const char *fi_fmu_module_types(const fi_fmu *f) { return f->module_types; }
int fi_fmu_actuators(const fi_fmu *f) { return f->actuators; }
size_t fi_fmu_var_count(const fi_fmu *f) { return f->n_vars; }
const fi_var *fi_fmu_var_at(const fi_fmu *f, size_t i) { return i < f->n_vars ? &f->vars[i] : NULL; }
const fi_api *fi_fmu_api(const fi_fmu *f) { return &f->api; }

static const char *type_name(fi_type t)
{
    switch (t) {
    case FI_REAL: return "Real";
    case FI_INTEGER: return "Integer";
    case FI_BOOLEAN: return "Boolean";
    default: return "String";
    }
}

const fi_var *fi_fmu_require(const fi_fmu *f, const char *name, fi_type type,
                             const char *causality, sh_err *err)
{
    for (size_t i = 0; i < f->n_vars; i++) {
        const fi_var *v = &f->vars[i];
        if (strcmp(v->name, name) != 0)
            continue;
        if (v->type != type || strcmp(v->causality, causality) != 0) {
            sh_err_set(err, f->path, 0, "variable %s is a %s %s; expected a %s %s", name,
                       type_name(v->type), v->causality, type_name(type), causality);
            return NULL;
        }
        return v;
    }
    sh_err_set(err, f->path, 0, "no variable %s (expected a %s %s; is this a controller FMU of "
               "this project?)", name, type_name(type), causality);
    return NULL;
}

/* ---- instances ----------------------------------------------------------- */

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    (void)name, (void)status, (void)category;
    fi_inst *in = env;
    va_list ap;
    va_start(ap, message);
    vsnprintf(in->last, sizeof in->last, message, ap);
    va_end(ap);
}

fi_inst *fi_inst_new(const fi_fmu *f, const char *name, sh_err *err)
{
    if (!f->so) {
        sh_err_set(err, f->path, 0, "the FMU was only inspected, not loaded (fix: use fi_fmu_open)");
        return NULL;
    }
    fi_inst *in = calloc(1, sizeof *in);
    if (!in) {
        sh_err_set(err, f->path, 0, "out of memory");
        return NULL;
    }
    in->fmu = f;
    snprintf(in->name, sizeof in->name, "%s", name);
    in->cb = (fmi2CallbackFunctions){logger, calloc, free, NULL, in};
    in->c = f->api.Instantiate(in->name, fmi2CoSimulation, f->guid, f->resources, &in->cb, fmi2False,
                               fmi2False);
    if (!in->c) {
        sh_err_set(err, f->path, 0, "fmi2Instantiate of %s failed: %s", name,
                   in->last[0] ? in->last : "(no message)");
        free(in);
        return NULL;
    }
    return in;
}

void fi_inst_free(fi_inst *in)
{
    if (!in)
        return;
    in->fmu->api.FreeInstance(in->c);
    free(in);
}

const char *fi_inst_last_message(const fi_inst *in) { return in->last; }
fmi2Component fi_inst_component(const fi_inst *in) { return in->c; }
