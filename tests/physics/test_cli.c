/* ap_cli, the command-line parser of every sim_host mode: getopt_long
 * starts afresh in a second parse of the same process, takes both value
 * forms, leaves the operands, and stops at the first mistake with one
 * message. */
#include <criterion/criterion.h>
#include <criterion/redirect.h>
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "app/ap_cli.h"

static const ap_cli_opt opts[] = {
    {"seed", 's', "an integer in [0, 9]", "7"},
    {"quiet", 'q', NULL, NULL},
    {NULL, 0, NULL, NULL},
};

typedef struct {
    long seed;
    int quiet;
} args;

static int take(void *ctx, int id, const char *v)
{
    args *a = ctx;
    if (id == 'q') {
        a->quiet = 1;
        return 0;
    }
    return ap_cli_long(v, 0, 9, &a->seed);
}

Test(cli, a_second_parse_starts_afresh)
{
    char *first[] = {"sim_host", "--seed=3", "--quiet", NULL};
    char *second[] = {"sim_host", "file", "--seed", "5", NULL};
    args a = {0}, b = {0};
    cr_assert_eq(ap_cli_parse(3, first, opts, take, &a, 0), AP_CLI_GO);
    cr_assert_eq(ap_cli_parse(4, second, opts, take, &b, 1), AP_CLI_GO);
    cr_expect(a.seed == 3 && a.quiet);
    cr_expect(b.seed == 5 && !b.quiet);
    cr_assert_eq(optind, 3, "the operand is moved behind the options");
    cr_expect_str_eq(second[optind], "file");
}

Test(cli, the_first_mistake_ends_the_parse_with_one_message, .init = cr_redirect_stderr)
{
    char *argv[] = {"sim_host", "--seed", "12", "--bogus", NULL};
    args a = {0};
    cr_assert_eq(ap_cli_parse(4, argv, opts, take, &a, 0), 2);
    fflush(stderr);
    char line[256] = "";
    cr_assert_not_null(fgets(line, sizeof line, cr_get_redirected_stderr()));
    cr_expect_str_eq(line, "sim_host: --seed 12: expected an integer in [0, 9] (fix: e.g. --seed 7)\n");
    cr_assert_not_null(fgets(line, sizeof line, cr_get_redirected_stderr()));
    cr_expect(strncmp(line, "usage: sim_host ", 16) == 0, "then the usage, not: %s", line);
}
