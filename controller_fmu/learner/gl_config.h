/* Compile-time limits and the number type of the learner core.
 *
 * The core is portable C99 with no heap, no globals and no libc beyond
 * <stdint.h>/<stddef.h>/<stdbool.h>, so the same files build for the host and,
 * freestanding, for a module's microcontroller.  The limits below size every
 * array statically; they cover the paper's robots with room for new ones. */
#ifndef GL_CONFIG_H
#define GL_CONFIG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* gl_real is double by default; -DGL_REAL=float suits an FPU-less budget.
 * Random decisions use 24-bit uniforms, so they do not depend on the choice. */
#ifndef GL_REAL
#define GL_REAL double
#endif
typedef GL_REAL gl_real;

#define GL_MAX_ACTIONS   8  /* actions, or set-points of one gait-table entry */
#define GL_MAX_ACTUATORS 4  /* gait-table columns owned by one module */
#define GL_MAX_ROWS      8  /* gait-table rows (time slots per iteration) */
#define GL_MAX_ENTRIES   (GL_MAX_ACTUATORS * GL_MAX_ROWS)
#define GL_MAX_CONNECTORS 8 /* ATRON has 8, M-TRAN III 6 */

/* Finite (neither NaN nor infinite), without libm: x - x is NaN otherwise. */
static inline bool gl_finite(gl_real x) { return x - x == 0; }

#define GL_PI     ((gl_real)3.14159265358979323846)
#define GL_TWO_PI ((gl_real)6.28318530717958647692)

#endif
