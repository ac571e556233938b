#include "sobol.h"

#include <stdlib.h>

#include "hash.h"

static int log2_ceil(int n)
{
    int m = 0;
    while ((1L << m) < n)
        m++;
    return m;
}

icg_status icg_sobol_pixel_order(int width, int height, uint64_t seed, uint32_t **order, icg_error *err)
{
    *order = NULL;
    if (width < 1 || height < 1 || (uint64_t)width * (uint64_t)height > (1u << 30))
        return icg_error_set(err, ICG_ERR_INPUT, "a pixel order for %dx%d pixels: sizes from 1 to 2^30 pixels",
                             width, height);
    int mx = log2_ceil(width), my = log2_ceil(height);
    uint32_t *out = malloc((size_t)width * (size_t)height * sizeof *out);
    if (!out)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the order of %dx%d pixels", width, height);
    uint32_t sx = 0, sy = 0;
    if (seed) {
        uint64_t s = icg_hash_mix(seed);
        sx = (uint32_t)s, sy = (uint32_t)(s >> 32);
    }
    size_t n = 0;
    uint64_t total = 1ull << (mx + my);
    for (uint64_t i = 0; i < total; i++) {
        /* the top mx (my) digits pick the column (row) */
        uint32_t x = mx ? icg_van_der_corput((uint32_t)i, sx) >> (32 - mx) : 0;
        uint32_t y = my ? icg_sobol2((uint32_t)i, sy) >> (32 - my) : 0;
        if (x < (uint32_t)width && y < (uint32_t)height)
            out[n++] = y * (uint32_t)width + x;
    }
    *order = out;
    return ICG_OK;
}
