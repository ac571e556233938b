/* fuzz_image.h: what the two picture harnesses share: the bytes written as
 * a file, read by one format's reader and by icg_image_read (which tells
 * the format from the first bytes), and a picture read checked for sane
 * sizes and every pixel readable (ASan checks the bounds). */
#ifndef ICG_FUZZ_IMAGE_H
#define ICG_FUZZ_IMAGE_H

#include <stdlib.h>

#include "fuzz_common.h"
#include "image/image.h"

static void fuzz_image_check(const icg_image *img)
{
    if (img->width < 1 || img->height < 1 || img->width > ICG_IMAGE_MAX_SIDE ||
        img->height > ICG_IMAGE_MAX_SIDE || !img->rgb)
        abort();
    volatile float sum = 0;
    for (size_t i = 0; i < (size_t)img->width * (size_t)img->height * 3; i++)
        sum += img->rgb[i];
    (void)sum;
}

static int fuzz_image_input(const uint8_t *data, size_t size, const char *name,
                            icg_status (*reader)(icg_image *, const char *, icg_error *))
{
    const char *path = fuzz_write_input(name, data, size);
    icg_image img = {0};
    icg_error err = {0};
    if (reader(&img, path, &err) == ICG_OK)
        fuzz_image_check(&img);
    icg_image_free(&img);
    icg_image img2 = {0};
    if (icg_image_read(&img2, path, &err) == ICG_OK)
        fuzz_image_check(&img2);
    icg_image_free(&img2);
    return 0;
}

#endif
