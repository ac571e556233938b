/* rng: PCG32 random streams, seeded from what they decide about (a pixel
 * sample, a surface point), so images depend neither on thread count or
 * order nor on the frame number. */
#ifndef ICG_RNG_H
#define ICG_RNG_H

#include <stdint.h>

#include "hash.h"

typedef struct {
    uint64_t state;
    uint64_t inc;   /* stream selector, always odd */
} icg_rng;

static inline uint32_t icg_rng_u32(icg_rng *r)
{
    uint64_t old = r->state;
    r->state = old * 6364136223846793005ULL + r->inc;
    uint32_t xorshifted = (uint32_t)(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = (uint32_t)(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((-rot) & 31));
}

static inline void icg_rng_seed(icg_rng *r, uint64_t seed, uint64_t stream)
{
    r->state = 0;
    r->inc = (stream << 1u) | 1u;
    icg_rng_u32(r);
    r->state += seed;
    icg_rng_u32(r);
}

/* Seeds the stream of one pixel sample (its position in the pixel). The
 * frame is not part of it: the same pixel samples the same way in every frame. */
static inline void icg_rng_seed_sample(icg_rng *r, uint64_t seed, uint64_t pixel, uint64_t sample)
{
    uint64_t h = icg_hash_mix(seed * 0x9e3779b97f4a7c15ULL ^ icg_hash_mix(pixel));
    icg_rng_seed(r, h, icg_hash_mix(sample + 0x632be59bd9b4e019ULL));
}

/* Seeds a stream from a surface point and a salt (which decision, the
 * sample, --seed): the same point makes the same random decisions in every
 * frame and every job. The point is quantised by dropping the low 8 of the
 * 23 mantissa bits (relative 3e-5), so rounding in how it was reached does
 * not matter, whatever the scene's units. */
static inline void icg_rng_seed_point(icg_rng *r, const float pos[3], uint64_t salt)
{
    uint64_t h = icg_hash_mix(salt ^ 0x2545f4914f6cdd1dULL);
    for (int k = 0; k < 3; k++) {
        union {
            float f;
            uint32_t u;
        } bits = {pos[k] == 0 ? 0.0f : pos[k]}; /* -0 and 0 alike */
        h = icg_hash_mix(h ^ (bits.u & ~0xffu));
    }
    icg_rng_seed(r, h, salt);
}

/* Uniform in [0, 1). */
static inline float icg_rng_float(icg_rng *r)
{
    return (float)(icg_rng_u32(r) >> 8) * (1.0f / 16777216.0f);
}

#endif
