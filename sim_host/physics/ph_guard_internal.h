/* ph_guard: ODE's error, debug and message handlers.
 *
 * ODE reports a broken simulation (an internal assertion such as
 * dxNormalize4's when a body state turns NaN, or a bad argument) through
 * dError/dDebug, whose default handlers abort the process; ODE requires
 * that these handlers do not return.  Here they jump back to the guarded
 * call that entered ODE (ph_world_step), which marks its world broken and
 * returns: the trial ends as a physics failure, the process goes on.
 * Nothing of the broken world is touched again except ph_world_destroy.
 * Each world steps with a threading implementation of its own, because the
 * jump leaves the interrupted step's jobs (and its memory arena) queued in
 * it: freeing it would trip ODE's "m_job_list == NULL" assertion, and a
 * shared one (ODE's default) would break every later world.  The broken
 * world's implementation is therefore kept, never used or freed again, on
 * a per-thread list (ph_guard_quarantine): about 66 KB per failed trial
 * for the snake (measured with LeakSanitizer), bounded by the number of
 * physics failures; the interrupted step's 80 bytes of job records are
 * unreachable (lost with its stack frame).
 * The jump target is per thread, as ODE's handlers run in the thread that
 * raised the error.  dMessage (ODE's warnings, e.g. an LCP solver that
 * did not converge; they return) goes to stderr, at most PH_GUARD_WARNINGS
 * times per thread so that a long sweep's output stays readable. */
#ifndef PH_GUARD_INTERNAL_H
#define PH_GUARD_INTERNAL_H

#include <setjmp.h>

/* Installs the handlers (idempotent). */
void ph_guard_install(void);
/* Between begin and end, an ODE error or debug trap longjmps to *jb with
 * value 1; the message is then in ph_guard_message(). */
void ph_guard_begin(jmp_buf *jb);
void ph_guard_end(void);
const char *ph_guard_message(void);
/* Keeps a threading implementation that a jump left busy (see above). */
void ph_guard_quarantine(void *threading_impl);

#define PH_GUARD_WARNINGS 10

#endif
