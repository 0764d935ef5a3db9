#include "gl_rng.h"

static uint32_t rotl(uint32_t x, int k)
{
    return (x << k) | (x >> (32 - k));
}

/* "lowbias32" integer mixer (C. Wellons): full avalanche on 32 bits. */
static uint32_t mix32(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

uint32_t gl_hash32(uint32_t a, uint32_t b)
{
    return mix32(mix32(a) ^ (b + 0x9e3779b9U));
}

void gl_rng_seed(gl_rng *rng, uint32_t seed, uint32_t stream)
{
    uint32_t x = gl_hash32(seed, stream);
    for (int i = 0; i < 4; i++) {
        x += 0x9e3779b9U;
        rng->s[i] = mix32(x);
    }
    /* xoshiro must not start from the all-zero state. */
    if ((rng->s[0] | rng->s[1] | rng->s[2] | rng->s[3]) == 0)
        rng->s[0] = 1;
}

uint32_t gl_rng_next(gl_rng *rng)
{
    uint32_t *s = rng->s;
    uint32_t result = rotl(s[1] * 5U, 7) * 9U;
    uint32_t t = s[1] << 9;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 11);
    return result;
}

uint32_t gl_rng_below(gl_rng *rng, uint32_t n)
{
    /* Reject the top partial block so every residue is equally likely. */
    uint32_t limit = (uint32_t)(-n) % n; /* 2^32 mod n */
    uint32_t x;
    do {
        x = gl_rng_next(rng);
    } while (x < limit);
    return x % n;
}

gl_real gl_rng_unit(gl_rng *rng)
{
    return (gl_real)(gl_rng_next(rng) >> 8) * (gl_real)(1.0 / 16777216.0);
}
