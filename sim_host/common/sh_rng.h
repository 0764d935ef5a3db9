/* sh_rng: a small seeded generator (splitmix64) owned by its caller, so
 * every random choice is reproducible from the seed and no global state
 * exists. */
#ifndef SH_RNG_H
#define SH_RNG_H

#include <stdint.h>

typedef struct {
    uint64_t state;
} sh_rng;

void sh_rng_seed(sh_rng *r, uint64_t seed);
uint64_t sh_rng_next(sh_rng *r);
/* Uniform integer in [0, n). */
int sh_rng_below(sh_rng *r, int n);

#endif
