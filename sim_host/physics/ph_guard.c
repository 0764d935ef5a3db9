/* ph_guard: ODE's error handlers jump back to the guarded call. */
#include "physics/ph_guard_internal.h"

#include <ode/ode.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

static __thread jmp_buf *ph_guard_jump;
static __thread char ph_guard_msg[300];
static __thread int ph_guard_n_warn;

typedef struct ph_guard_kept {
    void *impl;
    struct ph_guard_kept *next;
} ph_guard_kept;
static __thread ph_guard_kept *ph_guard_list;

static void ph_guard_fatal(int num, const char *msg, va_list ap)
{
    int n = snprintf(ph_guard_msg, sizeof ph_guard_msg, "ODE error %d: ", num);
    vsnprintf(ph_guard_msg + n, sizeof ph_guard_msg - (size_t)n, msg, ap);
    if (ph_guard_jump)
        longjmp(*ph_guard_jump, 1);
    /* Outside a guarded call there is no trial to end: ODE's own contract
     * (the handler must not return) leaves only aborting, with the reason. */
    fprintf(stderr, "sim_host: %s (outside a simulation step)\n", ph_guard_msg);
    abort();
}

static void ph_guard_note(int num, const char *msg, va_list ap)
{
    if (++ph_guard_n_warn > PH_GUARD_WARNINGS)
        return;
    fprintf(stderr, "sim_host: ODE warning %d: ", num);
    vfprintf(stderr, msg, ap);
    fprintf(stderr, "%s\n", ph_guard_n_warn == PH_GUARD_WARNINGS ? " (further ODE warnings "
            "are not shown)" : "");
}

void ph_guard_install(void)
{
    dSetErrorHandler(ph_guard_fatal);
    dSetDebugHandler(ph_guard_fatal);
    dSetMessageHandler(ph_guard_note);
}

void ph_guard_begin(jmp_buf *jb)
{
    ph_guard_jump = jb;
}

void ph_guard_end(void)
{
    ph_guard_jump = NULL;
}

const char *ph_guard_message(void)
{
    return ph_guard_msg;
}

void ph_guard_quarantine(void *threading_impl)
{
    ph_guard_kept *k = malloc(sizeof *k);
    if (!k)
        return; /* then it is simply never freed */
    *k = (ph_guard_kept){threading_impl, ph_guard_list};
    ph_guard_list = k;
}
