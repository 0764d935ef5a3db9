/* The output folder of a run (cosim/cs_folder.c): created with its
 * parents, one sim_host at a time, an earlier run's results kept unless
 * --overwrite, stale ones removed when replacing. */
#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cosim/cs_folder.h"

static char root[64];

static void make_root(void)
{
    snprintf(root, sizeof root, "/tmp/test_folder.XXXXXX");
    cr_assert_not_null(mkdtemp(root));
}

static void touch(const char *path)
{
    FILE *f = fopen(path, "w");
    cr_assert_not_null(f, "%s", path);
    fputs("x\n", f);
    fclose(f);
}

static void remove_root(void)
{
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", root);
    cr_assert_eq(system(cmd), 0);
}

TestSuite(folder, .init = make_root, .fini = remove_root);

Test(folder, is_created_with_its_parents_and_names_its_files)
{
    char dir[128];
    snprintf(dir, sizeof dir, "%s/a/b/c", root);
    cs_folder f = {0};
    sh_err err = {0};
    cr_assert_eq(cs_folder_open(&f, dir, false, &err), 0, "%s", err.msg);
    cr_assert(f.locked);
    cr_assert_eq(access(dir, W_OK), 0);
    char want[160];
    snprintf(want, sizeof want, "%s/run.lcmlog", dir);
    cr_assert_str_eq(f.log_path, want);
    snprintf(want, sizeof want, "%s/summary.json", dir);
    cr_assert_str_eq(f.summary_path, want);
    cs_folder_close(&f);
    cr_assert(!f.locked);
}

Test(folder, a_second_run_into_it_is_refused_while_the_first_holds_it)
{
    cs_folder a = {0}, b = {0};
    sh_err err = {0};
    cr_assert_eq(cs_folder_open(&a, root, false, &err), 0, "%s", err.msg);
    cr_assert_eq(cs_folder_open(&b, root, true, &err), -1);
    cr_assert(strstr(err.msg, "another sim_host is running into this folder"), "%s", err.msg);
    cs_folder_close(&b);
    cs_folder_close(&a);
    /* released with the first: the next run may go in */
    cr_assert_eq(cs_folder_open(&b, root, true, &err), 0, "%s", err.msg);
    cs_folder_close(&b);
}

Test(folder, an_earlier_runs_results_are_kept_unless_overwrite)
{
    static const char *const names[] = {"summary.json", "run.lcmlog", "run.lcmlog.part"};
    for (int i = 0; i < 3; i++) {
        char path[160];
        snprintf(path, sizeof path, "%s/%s", root, names[i]);
        touch(path);
        cs_folder f = {0};
        sh_err err = {0};
        cr_assert_eq(cs_folder_open(&f, root, false, &err), -1, "%s", names[i]);
        cr_assert(strstr(err.msg, names[i]) && strstr(err.msg, "--overwrite"), "%s", err.msg);
        cr_assert_eq(access(path, F_OK), 0, "%s must be kept", names[i]);
        cs_folder_close(&f);
        unlink(path);
    }
}

Test(folder, overwrite_removes_the_stale_results)
{
    char log[160], summary[160];
    snprintf(log, sizeof log, "%s/run.lcmlog", root);
    snprintf(summary, sizeof summary, "%s/summary.json", root);
    touch(log);
    touch(summary);
    cs_folder f = {0};
    sh_err err = {0};
    cr_assert_eq(cs_folder_open(&f, root, true, &err), 0, "%s", err.msg);
    cr_assert_neq(access(log, F_OK), 0);
    cr_assert_neq(access(summary, F_OK), 0);
    cs_folder_close(&f);
}

Test(folder, a_folder_that_cannot_be_made_is_refused)
{
    char file[128], dir[160];
    snprintf(file, sizeof file, "%s/plain-file", root);
    touch(file);
    snprintf(dir, sizeof dir, "%s/sub", file); /* under a file: no folder possible */
    cs_folder f = {0};
    sh_err err = {0};
    cr_assert_eq(cs_folder_open(&f, dir, false, &err), -1);
    cr_assert(strstr(err.msg, "cannot create the output folder"), "%s", err.msg);
    cr_assert(!f.locked);
}
