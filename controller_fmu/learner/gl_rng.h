/* A small seeded pseudo-random generator owned by each learning process.
 *
 * xoshiro128** (Blackman and Vigna): 32-bit operations only, 16 bytes of
 * state, fast on a Cortex-M4.  Seeding mixes (seed, stream) so that every
 * module and every gait-table entry gets an independent sequence from one
 * user seed. */
#ifndef GL_RNG_H
#define GL_RNG_H

#include "gl_config.h"

typedef struct {
    uint32_t s[4];
} gl_rng;

void     gl_rng_seed(gl_rng *rng, uint32_t seed, uint32_t stream);
uint32_t gl_rng_next(gl_rng *rng);
/* Uniform integer in [0, n), n > 0, without modulo bias. */
uint32_t gl_rng_below(gl_rng *rng, uint32_t n);
/* Uniform in [0, 1) with 24 random bits (exact in float and double). */
gl_real  gl_rng_unit(gl_rng *rng);
/* A stateless 32-bit hash, for decisions that every module must agree on
 * without talking to each other (same inputs give the same bits). */
uint32_t gl_hash32(uint32_t a, uint32_t b);

#endif
