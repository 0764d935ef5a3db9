/* Loading FMU archives: the project's FMUs load, every unsafe or
 * inconsistent archive is refused with a message naming the entry, and
 * an FMU's resources/ are unpacked for it. */
#include <criterion/criterion.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <zip.h>

#include "fmu/fi_fmu.h"

#define FMU(id) BUILD_DIR "/fmus/" id ".fmu"

static char tmpdir[256];

static void make_tmpdir(void)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/fi-test-XXXXXX");
    cr_assert(mkdtemp(tmpdir));
}

TestSuite(fmu_import, .init = make_tmpdir);

/* Copies the real atron_basic.fmu into a new archive, letting `edit`
 * replace or add entries; returns its path. */
typedef void (*editor)(zip_t *out, const char *name, const char *data, size_t len, bool *keep);

static const char *tampered(const char *file, editor edit, void (*extra)(zip_t *))
{
    static char path[512];
    snprintf(path, sizeof path, "%s/%s", tmpdir, file);
    int e;
    zip_t *in = zip_open(FMU("atron_basic"), ZIP_RDONLY, &e);
    zip_t *out = zip_open(path, ZIP_CREATE | ZIP_TRUNCATE, &e);
    cr_assert(in && out);
    for (zip_int64_t i = 0; i < zip_get_num_entries(in, 0); i++) {
        zip_stat_t st;
        zip_stat_index(in, (zip_uint64_t)i, 0, &st);
        char *buf = malloc(st.size + 1);
        zip_file_t *zf = zip_fopen_index(in, (zip_uint64_t)i, 0);
        zip_fread(zf, buf, st.size);
        zip_fclose(zf);
        bool keep = true;
        if (edit)
            edit(out, st.name, buf, st.size, &keep);
        if (keep && st.size > 0) {
            zip_file_add(out, st.name, zip_source_buffer(out, buf, st.size, 1), 0);
        } else {
            if (keep) /* a folder: libzip does not take an empty buffer */
                zip_dir_add(out, st.name, 0);
            free(buf);
        }
    }
    if (extra)
        extra(out);
    cr_assert_eq(zip_close(out), 0);
    zip_discard(in);
    return path;
}

static void refused(const char *path, const char *expected)
{
    sh_err err = {0};
    fi_fmu *f = fi_fmu_open(path, &err);
    cr_assert_null(f, "%s should be refused", path);
    cr_assert(strstr(err.msg, expected), "message \"%s\" lacks \"%s\"", err.msg, expected);
    cr_assert(strstr(err.msg, path), "message names the FMU: %s", err.msg);
}

Test(fmu_import, project_fmus_load_with_their_variables)
{
    const char *ids[] = {"atron_basic", "atron_gait_table", "mtran_gait_table",
                         "atron_cpg_limited", "atron_cpg_continuous", "mtran_cpg"};
    for (int i = 0; i < 6; i++) {
        char path[256];
        snprintf(path, sizeof path, FMU("%s"), ids[i]);
        sh_err err = {0};
        fi_fmu *f = fi_fmu_open(path, &err);
        cr_assert(f, "%s", err.msg);
        cr_assert_str_eq(fi_fmu_identifier(f), ids[i]);
        cr_assert(fi_fmu_require(f, "reward", FI_REAL, "input", &err), "%s", err.msg);
        cr_assert(fi_fmu_require(f, "msg_out[8]", FI_INTEGER, "output", &err), "%s", err.msg);
        cr_assert_null(fi_fmu_require(f, "reward", FI_INTEGER, "input", &err));
        cr_assert(strstr(err.msg, "variable reward is a Real input; expected a Integer input"), "%s", err.msg);
        fi_inst *a = fi_inst_new(f, "m0", &err), *b = fi_inst_new(f, "m1", &err);
        cr_assert(a && b, "%s", err.msg);
        fi_inst_free(a);
        fi_inst_free(b);
        fi_fmu_close(f);
    }
}

Test(fmu_import, missing_or_not_a_zip)
{
    refused("/nonexistent/x.fmu", "cannot open the FMU archive");
    char path[300];
    snprintf(path, sizeof path, "%s/notzip.fmu", tmpdir);
    FILE *f = fopen(path, "w");
    fputs("hello", f);
    fclose(f);
    refused(path, "cannot open the FMU archive");
}

static void add_text(zip_t *z, const char *name, const char *text)
{
    zip_file_add(z, name, zip_source_buffer(z, text, strlen(text), 0), 0);
}

static void extra_dotdot(zip_t *z) { add_text(z, "sources/../../evil.c", "x"); }
static void extra_absolute(zip_t *z) { add_text(z, "/etc/evil", "x"); }
static void extra_link(zip_t *z)
{
    zip_int64_t i = zip_file_add(z, "binaries/linux64/link.so", zip_source_buffer(z, "/etc/passwd", 11, 0), 0);
    zip_file_set_external_attributes(z, (zip_uint64_t)i, 0, ZIP_OPSYS_UNIX, (zip_uint32_t)(0120777) << 16 /* symlink */);
}

static void extra_fifo(zip_t *z)
{
    zip_int64_t i = zip_file_add(z, "resources/pipe", zip_source_buffer(z, "x", 1, 0), 0);
    zip_file_set_external_attributes(z, (zip_uint64_t)i, 0, ZIP_OPSYS_UNIX, (zip_uint32_t)(0010644) << 16 /* FIFO */);
}

Test(fmu_import, unsafe_entries_are_refused_before_extraction)
{
    refused(tampered("dotdot.fmu", NULL, extra_dotdot), "unsafe entry \"sources/../../evil.c\"");
    refused(tampered("absolute.fmu", NULL, extra_absolute), "unsafe entry \"/etc/evil\"");
    refused(tampered("link.fmu", NULL, extra_link), "entry \"binaries/linux64/link.so\" is a symbolic link");
    refused(tampered("fifo.fmu", NULL, extra_fifo), "entry \"resources/pipe\" is a named pipe");
}

static void drop_binary(zip_t *out, const char *name, const char *data, size_t len, bool *keep)
{
    (void)out, (void)data, (void)len;
    if (strstr(name, "binaries/"))
        *keep = false;
}

static void rename_binary(zip_t *out, const char *name, const char *data, size_t len, bool *keep)
{
    if (strcmp(name, "binaries/linux64/atron_basic.so") == 0) {
        char *copy = malloc(len);
        memcpy(copy, data, len);
        zip_file_add(out, "binaries/linux64/other.so", zip_source_buffer(out, copy, len, 1), 0);
        *keep = false;
    }
}

/* The real binary with its fmi2DoStep symbol renamed (same length). */
static void drop_function(zip_t *out, const char *name, const char *data, size_t len, bool *keep)
{
    if (strcmp(name, "binaries/linux64/atron_basic.so") != 0)
        return;
    char *copy = malloc(len);
    memcpy(copy, data, len);
    for (size_t i = 0; i + 11 <= len; i++)
        if (memcmp(copy + i, "fmi2DoStep", 11) == 0)
            memcpy(copy + i, "fmi2DoStXp", 11);
    zip_file_add(out, name, zip_source_buffer(out, copy, len, 1), 0);
    *keep = false;
}

static char *replace(const char *s, const char *from, const char *to, size_t *len)
{
    const char *p = strstr(s, from);
    cr_assert(p, "cannot find %s", from);
    size_t n = strlen(s) - strlen(from) + strlen(to);
    char *out = malloc(n + 1);
    size_t head = (size_t)(p - s);
    memcpy(out, s, head);
    strcpy(out + head, to);
    strcat(out, p + strlen(from));
    *len = n;
    return out;
}

/* A description cut off in its first element. */
static void bad_xml(zip_t *out, const char *name, const char *data, size_t len, bool *keep)
{
    (void)data, (void)len;
    if (strcmp(name, "modelDescription.xml") != 0)
        return;
    static const char cut[] = "<fmiModelDescription fmiVersion=\"2.0\"";
    zip_file_add(out, name, zip_source_buffer(out, cut, sizeof cut - 1, 0), 0);
    *keep = false;
}

static const char *xml_from;
static const char *xml_to;

static void edit_xml(zip_t *out, const char *name, const char *data, size_t len, bool *keep)
{
    if (strcmp(name, "modelDescription.xml") != 0)
        return;
    char *text = malloc(len + 1);
    memcpy(text, data, len);
    text[len] = 0;
    size_t n;
    char *edited = replace(text, xml_from, xml_to, &n);
    free(text);
    zip_file_add(out, name, zip_source_buffer(out, edited, n, 1), 0);
    *keep = false;
}

Test(fmu_import, inconsistent_archives_are_refused)
{
    refused(tampered("nobin.fmu", drop_binary, NULL), "no binary \"binaries/linux64/atron_basic.so\"");
    refused(tampered("renamed.fmu", rename_binary, NULL),
            "binary \"binaries/linux64/other.so\" does not match modelIdentifier \"atron_basic\"");
    refused(tampered("nofn.fmu", drop_function, NULL),
            "binaries/linux64/atron_basic.so lacks the function fmi2DoStep");
    refused(tampered("badxml.fmu", bad_xml, NULL), "modelDescription.xml line 1:");
    xml_from = "fmiVersion=\"2.0\"";
    xml_to = "fmiVersion=\"3.0\"";
    refused(tampered("fmi3.fmu", edit_xml, NULL), "fmiVersion is \"3.0\"");
    xml_from = "modelIdentifier=\"atron_basic\"";
    xml_to = "modelIdentifier=\"../x\"";
    refused(tampered("ident.fmu", edit_xml, NULL), "modelIdentifier \"../x\" is not a C identifier");
}

Test(fmu_import, guid_mismatch_is_reported_at_instantiation)
{
    xml_from = "guid=\"{";
    xml_to = "guid=\"{0";
    sh_err err = {0};
    fi_fmu *f = fi_fmu_open(tampered("guid.fmu", edit_xml, NULL), &err);
    cr_assert(f, "%s", err.msg);
    cr_assert_null(fi_inst_new(f, "m0", &err));
    cr_assert(strstr(err.msg, "GUID mismatch"), "%s", err.msg);
    fi_fmu_close(f);
}

/* fi_fmu.h: the FMU's resources/ are unpacked beside its binary, in a
 * private folder under $TMPDIR, folders as folders and files with their
 * bytes, and the folder goes at fi_fmu_close. */
static void add_resources(zip_t *out)
{
    static const char top[] = "top", deep[] = "deep bytes\n";
    cr_assert_geq(zip_dir_add(out, "resources/", 0), 0);
    cr_assert_geq(zip_dir_add(out, "resources/sub/", 0), 0);
    zip_file_add(out, "resources/top.txt", zip_source_buffer(out, top, 3, 0), 0);
    zip_file_add(out, "resources/sub/data.txt", zip_source_buffer(out, deep, 11, 0), 0);
}

static void expect_file(const char *path, const char *bytes)
{
    char got[64] = {0};
    FILE *f = fopen(path, "rb");
    cr_assert_not_null(f, "%s was not unpacked", path);
    size_t n = fread(got, 1, sizeof got - 1, f);
    fclose(f);
    cr_expect(n == strlen(bytes) && memcmp(got, bytes, n) == 0, "%s holds \"%s\"", path, got);
}

Test(fmu_import, resources_are_unpacked_as_in_the_archive_and_removed_at_close)
{
    const char *fmu = tampered("res.fmu", NULL, add_resources);
    char tmp[300], found[700], path[800];
    snprintf(tmp, sizeof tmp, "%s/tmp", tmpdir);
    cr_assert_eq(mkdir(tmp, 0700), 0);
    const char *old = getenv("TMPDIR");
    char saved[512] = "";
    if (old)
        snprintf(saved, sizeof saved, "%s", old);
    setenv("TMPDIR", tmp, 1);
    sh_err err = {0};
    fi_fmu *f = fi_fmu_open(fmu, &err);
    old ? setenv("TMPDIR", saved, 1) : unsetenv("TMPDIR");
    cr_assert(f, "%s", err.msg);
    DIR *d = opendir(tmp);
    struct dirent *e;
    found[0] = 0;
    while ((e = readdir(d)))
        if (strncmp(e->d_name, "gaitlearn-fmu-", 14) == 0)
            snprintf(found, sizeof found, "%s/%s", tmp, e->d_name);
    closedir(d);
    cr_assert(found[0], "no private folder in %s", tmp);
    struct stat st;
    snprintf(path, sizeof path, "%s/resources/sub", found);
    cr_expect(stat(path, &st) == 0 && S_ISDIR(st.st_mode), "%s is no folder", path);
    snprintf(path, sizeof path, "%s/resources/sub/data.txt", found);
    expect_file(path, "deep bytes\n");
    snprintf(path, sizeof path, "%s/resources/top.txt", found);
    expect_file(path, "top");
    fi_fmu_close(f);
    cr_expect_neq(stat(found, &st), 0, "%s is left after fi_fmu_close", found);
}

/* fi_fmu.h: an archive inspected in memory can be read but makes no
 * instances; asking for one says so, naming the label. */
Test(fmu_import, an_inspected_fmu_makes_no_instance_and_says_why)
{
    FILE *f = fopen(FMU("atron_basic"), "rb");
    cr_assert_not_null(f);
    static char bytes[8 << 20];
    size_t n = fread(bytes, 1, sizeof bytes, f);
    fclose(f);
    sh_err err = {0};
    fi_fmu *fmu = fi_fmu_inspect_buffer(bytes, n, "in-memory.fmu", &err);
    cr_assert(fmu, "%s", err.msg);
    cr_expect_str_eq(fi_fmu_identifier(fmu), "atron_basic");
    size_t n_vars = fi_fmu_var_count(fmu);
    cr_expect(n_vars > 0 && fi_fmu_var_at(fmu, n_vars - 1) && !fi_fmu_var_at(fmu, n_vars),
              "the last variable, then NULL past the end");
    cr_expect_null(fi_inst_new(fmu, "m0", &err));
    cr_expect_str_eq(err.msg, "in-memory.fmu: the FMU was only inspected, not loaded (fix: use fi_fmu_open)");
    fi_fmu_close(fmu);
}

/* A modelDescription.xml with `attrs` on fmiModelDescription and `cs` on
 * CoSimulation, one variable (`var`) on line 5. */
static fi_fmu *described(const char *attrs, const char *cs, const char *var, sh_err *err)
{
    char xml[1024];
    snprintf(xml, sizeof xml,
             "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
             "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"m\" guid=\"{1}\" %s>\n"
             "  <CoSimulation modelIdentifier=\"m\" %s/>\n"
             "  <ModelVariables>\n"
             "    %s\n"
             "  </ModelVariables>\n"
             "  <ModelStructure/>\n"
             "</fmiModelDescription>\n", attrs, cs, var);
    return fi_fmu_from_description(xml, strlen(xml), "m.fmu", err);
}

#define GOOD_VAR "<ScalarVariable name=\"x\" valueReference=\"0\"><Real/></ScalarVariable>"

/* The importer's errors name the file, the line and what is wrong
 * (DEVELOPERS.md: a clear message naming the file, the place and the fix). */
Test(fmu_import, a_bad_description_is_refused_naming_its_line_and_fault)
{
    sh_err err = {0};
    fi_fmu *good = described("", "", GOOD_VAR, &err);
    cr_assert_not_null(good, "%s", err.msg);
    fi_fmu_close(good);
    struct { const char *var, *msg; } bad[] = {
        {"<ScalarVariable name=\"x\"><Real/></ScalarVariable>",
         "m.fmu: modelDescription.xml line 5: <ScalarVariable> needs name and valueReference (fix: "
         "rebuild the FMU)"},
        {"<ScalarVariable name=\"x\" valueReference=\"-1\"><Real/></ScalarVariable>",
         "m.fmu: modelDescription.xml line 5: valueReference \"-1\" of x is not an unsigned integer "
         "(fix: rebuild the FMU)"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        memset(&err, 0, sizeof err);
        cr_assert_null(described("", "", bad[i].var, &err), "%s", bad[i].var);
        cr_assert_str_eq(err.msg, bad[i].msg);
    }
}

/* needsExecutionTool="true": sim_host runs only PythonFMU's such FMUs
 * (their tool is libpython, which it loads); its generationTool is
 * "PythonFMU <version>". */
Test(fmu_import, only_pythonfmu_may_need_an_execution_tool)
{
    sh_err err = {0};
    const char *needs = "needsExecutionTool=\"true\"";
    fi_fmu *f = described("generationTool=\"PythonFMU 0.6.5\"", needs, GOOD_VAR, &err);
    cr_assert_not_null(f, "a PythonFMU FMU is refused: %s", err.msg);
    fi_fmu_close(f);
    memset(&err, 0, sizeof err);
    cr_assert_null(described("generationTool=\"Dymola\"", needs, GOOD_VAR, &err));
    cr_assert(strstr(err.msg, "m.fmu: needsExecutionTool is true"), "%s", err.msg);
    memset(&err, 0, sizeof err);
    cr_assert_null(described("", needs, GOOD_VAR, &err), "no generationTool is not PythonFMU");
}
