/*
 * The robust engine's PRNG: xoshiro256** seeded by splitmix64 (Blackman & Vigna), no
 * global state, the same sequence on every platform (the seeds' promise of robust.h).
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "internal.h"
#include "robust_internal.h"
#include "porient/robust.h"

/* ---- PRNG: xoshiro256** seeded by splitmix64 (Blackman & Vigna), no global state ---- */

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

void poi_rng_seed(poi_rng *r, unsigned long seed)
{
    uint64_t x = (uint64_t)seed;
    int i;
    for (i = 0; i < 4; i++)
        r->s[i] = splitmix64(&x);
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

static uint64_t rng_next(poi_rng *r)
{
    uint64_t *s = r->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

/* uniform integer in [0, n), n ≥ 1 (53-bit fraction times n: bias below 2^-40 for n < 2^13) */
size_t poi_rng_below(poi_rng *r, size_t n)
{
    double u = (double)(rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
    size_t k = (size_t)(u * (double)n);
    return k < n ? k : n - 1;
}
