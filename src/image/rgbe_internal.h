/* rgbe_internal: what the two halves of the Radiance picture reader share:
 * rgbe_header.c reads the text header, rgbe.c the pixels (through stb). */
#ifndef ICG_RGBE_INTERNAL_H
#define ICG_RGBE_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>

#include "image.h"

/* What the header says about the pixels that follow it. */
typedef struct {
    bool xyz;              /* FORMAT=32-bit_rle_xyze: CIE XYZ, not RGB */
    bool other_primaries;  /* PRIMARIES= names primaries other than the standard ones */
    double exposure;       /* product of every EXPOSURE= (1 without one) */
    double colorcorr[3];   /* per-channel product of every COLORCORR= */
    int width, height;     /* from the resolution line, which is -Y height +X width */
    size_t pixels;         /* offset in the file of the first pixel byte */
} icg_rgbe_header;

/* Radiance's standard RGB primaries and white: (x, y) of R, G, B, white. */
extern const double icg_rgbe_std_primaries[4][2];

/* Parses the header of the file's bytes buf[0, size); errors name path. */
icg_status icg_rgbe_header_parse(const unsigned char *buf, size_t size, const char *path, icg_rgbe_header *h,
                                 icg_error *err);

#endif
