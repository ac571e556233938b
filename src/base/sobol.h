/* sobol: base-2 quasi-random sequences after Kollig and Keller (2002): the van
 * der Corput radical inverse and the second Sobol' dimension, each with
 * random digit scrambling (an XOR of the 32-bit digits). Together they are a
 * (0,2)-sequence in base 2, so the first 2^(mx+my) points put exactly one
 * point into each cell of a 2^mx x 2^my grid, scrambled or not. That is what
 * orders the pixels of pass 1 (thesis Section 4.3). */
#ifndef ICG_SOBOL_H
#define ICG_SOBOL_H

#include <stdint.h>

#include "error.h"

/* The digits of i reversed, XOR scramble: 32-bit fixed point in [0, 1). */
static inline uint32_t icg_van_der_corput(uint32_t i, uint32_t scramble)
{
    i = (i << 16) | (i >> 16);
    i = ((i & 0x00ff00ffu) << 8) | ((i & 0xff00ff00u) >> 8);
    i = ((i & 0x0f0f0f0fu) << 4) | ((i & 0xf0f0f0f0u) >> 4);
    i = ((i & 0x33333333u) << 2) | ((i & 0xccccccccu) >> 2);
    i = ((i & 0x55555555u) << 1) | ((i & 0xaaaaaaaau) >> 1);
    return i ^ scramble;
}

/* The second dimension of Sobol's sequence, XOR scramble. */
static inline uint32_t icg_sobol2(uint32_t i, uint32_t scramble)
{
    uint32_t r = scramble;
    for (uint32_t v = 1u << 31; i; i >>= 1, v ^= v >> 1)
        if (i & 1)
            r ^= v;
    return r;
}

/* Every pixel of a width x height image once, in the order of the scrambled
 * 2D sequence scaled to the next powers of two and quantised; points that
 * fall outside the image are skipped. `order` (width*height pixel indices,
 * y*width+x, y = 0 the top row) is the caller's to free. Seed 0: no
 * scrambling. */
icg_status icg_sobol_pixel_order(int width, int height, uint64_t seed, uint32_t **order, icg_error *err);

#endif
