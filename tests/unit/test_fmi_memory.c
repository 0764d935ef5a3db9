/* What the controller FMUs allocate comes back: every block an FMI call
 * takes is freed by fmi2FreeInstance or fmi2FreeFMUstate, and a call that
 * runs out of memory returns its error (NULL from fmi2Instantiate, FMI 2.0
 * section 2.1.5) having freed what it had taken.
 *
 * The FMUs declare canNotUseMemoryManagementFunctions="true" and allocate
 * with malloc (as the Reference-FMUs do), so the environment's
 * allocateMemory/freeMemory callbacks see nothing.  This binary therefore
 * puts a counting allocator in front of glibc's (glibc lets a program
 * replace malloc, calloc, realloc and free; the dlopened FMU binds to these
 * definitions): while `counting` is on in the test's thread it keeps every
 * live block and can refuse the n-th allocation.  ASan replaces the same
 * functions, so under it this suite is disabled (LeakSanitizer checks the
 * build there). */
#include <criterion/criterion.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_harness.h"

#if defined(__SANITIZE_ADDRESS__)
#define COUNTING_ALLOCATOR 0
#else
#define COUNTING_ALLOCATOR 1

void *__libc_malloc(size_t n);
void *__libc_calloc(size_t n, size_t size);
void *__libc_realloc(void *p, size_t n);
void __libc_free(void *p);

enum { MAX_LIVE = 4096 };
static __thread int counting;  /* only the test's own calls are watched */
static void *live[MAX_LIVE];
static int n_live, n_allocs, fail_at, overflow;

static void *kept(void *p)
{
    if (!p)
        return p;
    if (n_live == MAX_LIVE)
        overflow = 1;
    else
        live[n_live++] = p;
    return p;
}

static void forget(void *p)
{
    for (int i = 0; i < n_live; i++)
        if (live[i] == p) {
            live[i] = live[--n_live];
            return;
        }
}

/* Whether this allocation is the one to refuse. */
static int refused(void)
{
    if (++n_allocs != fail_at)
        return 0;
    errno = ENOMEM;
    return 1;
}

void *malloc(size_t n)
{
    if (!counting)
        return __libc_malloc(n);
    return refused() ? NULL : kept(__libc_malloc(n));
}

void *calloc(size_t n, size_t size)
{
    if (!counting)
        return __libc_calloc(n, size);
    return refused() ? NULL : kept(__libc_calloc(n, size));
}

void *realloc(void *p, size_t n)
{
    if (!counting)
        return __libc_realloc(p, n);
    if (refused())
        return NULL;
    void *q = __libc_realloc(p, n);
    if (q && p)
        forget(p);
    return q ? kept(q) : q;
}

void free(void *p)
{
    if (counting && p)
        forget(p);
    __libc_free(p);
}
#endif

/* Counting from here on, the `fail`-th allocation refused (0: none). */
static void watch(int fail)
{
#if COUNTING_ALLOCATOR
    n_live = n_allocs = overflow = 0;
    fail_at = fail;
    counting = 1;
#else
    (void)fail;
#endif
}

/* Stops counting; the number of blocks taken since watch() and not freed. */
static int unwatched(void)
{
#if COUNTING_ALLOCATOR
    counting = 0;
    cr_assert_not(overflow, "more than %d live blocks", MAX_LIVE);
    return n_live;
#else
    return 0;
#endif
}

static int allocations(void)
{
#if COUNTING_ALLOCATOR
    return n_allocs;
#else
    return 0;
#endif
}

/* Under ASan the suite does not run (its allocator is ASan's). */
TestSuite(fmi_memory, .disabled = !COUNTING_ALLOCATOR);

static fmi2Component instantiate(const fh_fmu *f)
{
    return f->fmi2Instantiate("m0", fmi2CoSimulation, f->guid, "file:///tmp", &fh_callbacks, fmi2False,
                              fmi2False);
}

static const char *const ids[] = {"atron_basic", "atron_gait_table", "mtran_gait_table"};

Test(fmi_memory, free_instance_frees_what_instantiate_took)
{
    for (size_t i = 0; i < sizeof ids / sizeof ids[0]; i++) {
        fh_fmu f;
        fh_load(&f, ids[i]);
        watch(0);
        fmi2Component c = instantiate(&f);
        int taken = allocations();
        if (c)
            f.fmi2FreeInstance(c);
        int left = unwatched();
        cr_assert(c, "%s: instantiate: %s", ids[i], fh_last_log);
        cr_assert_gt(taken, 0, "%s: the counting allocator saw no allocation", ids[i]);
        cr_assert_eq(left, 0, "%s: %d of the %d blocks fmi2Instantiate took are not freed by "
                     "fmi2FreeInstance", ids[i], left, taken);
        fh_unload(&f);
    }
}

/* Each of fmi2Instantiate's allocations refused in turn: NULL, "out of
 * memory" logged, nothing kept. */
Test(fmi_memory, instantiate_out_of_memory_at_each_allocation_leaks_nothing)
{
    fh_fmu f;
    fh_load(&f, "atron_basic");
    watch(0);
    fmi2Component c = instantiate(&f);
    int taken = allocations();
    if (c)
        f.fmi2FreeInstance(c);
    unwatched();
    cr_assert(c, "instantiate: %s", fh_last_log);
    cr_assert_geq(taken, 2, "fmi2Instantiate took %d blocks", taken);
    for (int k = 1; k <= taken; k++) {
        fh_last_log[0] = 0;
        watch(k);
        c = instantiate(&f);
        int left = unwatched();
        cr_assert_null(c, "allocation %d of %d refused, yet fmi2Instantiate returned an instance", k, taken);
        cr_assert(strstr(fh_last_log, "out of memory"), "allocation %d refused: logged \"%s\"", k,
                  fh_last_log);
        cr_assert_eq(left, 0, "allocation %d of %d refused: fmi2Instantiate keeps %d blocks", k, taken,
                     left);
    }
    fh_unload(&f);
}

static fmi2Component initialized(const fh_fmu *f)
{
    fmi2Component c = instantiate(f);
    cr_assert(c, "instantiate: %s", fh_last_log);
    cr_assert_eq(f->fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
    cr_assert_eq(f->fmi2EnterInitializationMode(c), fmi2OK);
    cr_assert_eq(f->fmi2ExitInitializationMode(c), fmi2OK, "%s", fh_last_log);
    return c;
}

/* A state taken, one deserialized from its bytes (replacing another, as
 * the spec allows), both freed: nothing left. */
Test(fmi_memory, free_fmu_state_frees_every_state)
{
    for (size_t i = 0; i < sizeof ids / sizeof ids[0]; i++) {
        fh_fmu f;
        fh_load(&f, ids[i]);
        fmi2Component c = initialized(&f);
        size_t size = 0;
        fmi2FMUstate s = NULL, t = NULL;
        cr_assert_eq(f.fmi2GetFMUstate(c, &t), fmi2OK, "%s", fh_last_log);
        cr_assert_eq(f.fmi2SerializedFMUstateSize(c, t, &size), fmi2OK);
        fmi2Byte *bytes = malloc(size);
        cr_assert(bytes);
        cr_assert_eq(f.fmi2SerializeFMUstate(c, t, bytes, size), fmi2OK);
        watch(0);
        fmi2Status got = f.fmi2GetFMUstate(c, &s);
        fmi2Status deser = f.fmi2DeSerializeFMUstate(c, bytes, size, &t);
        int taken = allocations();
        fmi2Status freed_s = f.fmi2FreeFMUstate(c, &s);
        fmi2Status freed_t = f.fmi2FreeFMUstate(c, &t);
        int left = unwatched();
        cr_assert_eq(got, fmi2OK, "%s", fh_last_log);
        cr_assert_eq(deser, fmi2OK, "%s", fh_last_log);
        cr_assert_eq(freed_s, fmi2OK);
        cr_assert_eq(freed_t, fmi2OK);
        cr_assert_null(s, "fmi2FreeFMUstate sets the state to NULL");
        cr_assert_null(t);
        cr_assert_gt(taken, 0, "%s: the counting allocator saw no allocation", ids[i]);
        cr_assert_eq(left, 0, "%s: %d of the %d blocks the states took are not freed by fmi2FreeFMUstate",
                     ids[i], left, taken);
        free(bytes);
        f.fmi2FreeInstance(c);
        fh_unload(&f);
    }
}

/* Out of memory while taking or deserializing a state: fmi2Error, the
 * caller's state pointer untouched, nothing kept. */
Test(fmi_memory, state_out_of_memory_is_an_error_that_keeps_nothing)
{
    fh_fmu f;
    fh_load(&f, "atron_basic");
    fmi2Component c = initialized(&f);
    fmi2FMUstate s = NULL;
    size_t size = 0;
    cr_assert_eq(f.fmi2GetFMUstate(c, &s), fmi2OK, "%s", fh_last_log);
    cr_assert_eq(f.fmi2SerializedFMUstateSize(c, s, &size), fmi2OK);
    fmi2Byte *bytes = malloc(size);
    cr_assert(bytes);
    cr_assert_eq(f.fmi2SerializeFMUstate(c, s, bytes, size), fmi2OK);
    fmi2FMUstate kept_s = s, fresh = NULL;
    watch(1);
    fmi2Status got = f.fmi2GetFMUstate(c, &fresh);
    int left_get = unwatched();
    watch(1);
    fmi2Status deser = f.fmi2DeSerializeFMUstate(c, bytes, size, &s);
    int left_deser = unwatched();
    cr_assert_eq(got, fmi2Error);
    cr_assert_null(fresh);
    cr_assert_eq(left_get, 0);
    cr_assert_eq(deser, fmi2Error);
    cr_assert_eq(s, kept_s, "a failed fmi2DeSerializeFMUstate keeps the caller's state");
    cr_assert_eq(left_deser, 0);
    cr_assert(strstr(fh_last_log, "out of memory"), "logged \"%s\"", fh_last_log);
    cr_assert_eq(f.fmi2FreeFMUstate(c, &s), fmi2OK);
    free(bytes);
    f.fmi2FreeInstance(c);
    fh_unload(&f);
}
