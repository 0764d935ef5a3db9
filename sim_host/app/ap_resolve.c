/* ap_resolve: `sim_host --resolve`'s options. */
#include "app/ap_resolve.h"

#include <stdio.h>

#include "app/ap_cli.h"
#include "cosim/cs_resolve.h"

static const ap_cli_opt resolve_opts[] = {
    {"resolve", 'e', "an experiment file", "tools/experiments/crawler-learning.yaml"},
    {"robot", 'r', "a robot file", "robots/atron-crawler.yaml"},
    {NULL, 0, NULL, NULL},
};

typedef struct {
    const char *experiment, *robot;
} resolve_args;

static int resolve_take(void *ctx, int id, const char *v)
{
    resolve_args *a = ctx;
    if (id == 'e')
        a->experiment = v;
    else
        a->robot = v;
    return 0;
}

int ap_resolve(int argc, char **argv)
{
    resolve_args a = {0};
    int rc = ap_cli_parse(argc, argv, resolve_opts, resolve_take, &a, 0);
    if (rc != AP_CLI_GO)
        return rc;
    sh_err err = {0};
    if (cs_resolve_print(a.experiment, a.robot, stdout, &err)) {
        fprintf(stderr, "sim_host: error: %s\n", err.msg);
        return 1;
    }
    return 0;
}
