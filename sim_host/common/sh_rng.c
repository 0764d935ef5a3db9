/* sh_rng: splitmix64 (Steele, Lea, Flood 2014), public-domain constants. */
#include "common/sh_rng.h"

void sh_rng_seed(sh_rng *r, uint64_t seed)
{
    r->state = seed;
}

uint64_t sh_rng_next(sh_rng *r)
{
    uint64_t z = (r->state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

int sh_rng_below(sh_rng *r, int n)
{
    /* The modulo bias for n < 100 is below 1e-17: irrelevant here. */
    return (int)(sh_rng_next(r) % (uint64_t)n);
}
