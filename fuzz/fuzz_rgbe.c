/* fuzz_rgbe: the bytes as a Radiance picture (RGBE or XYZE, flat or run-
 * length encoded) through icg_image_read_rgbe (the reader of `icgrid diff`,
 * `bfm`, the metrics and colorpict patterns), and through icg_image_read,
 * which tells the format from the first bytes: icgrid's header reader
 * (EXPOSURE=, COLORCORR=, FORMAT=, the resolution line) and stb_image's
 * pixel decoder, compiled from its header in src/image/stb.c and so
 * instrumented like icgrid's own code. */
#include <stdlib.h>

#include "fuzz_common.h"
#include "image/image.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check(const icg_image *img)
{
    if (img->width < 1 || img->height < 1 || img->width > ICG_IMAGE_MAX_SIDE ||
        img->height > ICG_IMAGE_MAX_SIDE || !img->rgb)
        abort();
    volatile float sum = 0; /* every pixel readable (ASan checks the bounds) */
    for (size_t i = 0; i < (size_t)img->width * (size_t)img->height * 3; i++)
        sum += img->rgb[i];
    (void)sum;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_write_input("input.hdr", data, size);
    icg_image img = {0};
    icg_error err = {0};
    if (icg_image_read_rgbe(&img, path, &err) == ICG_OK)
        check(&img);
    icg_image_free(&img);
    icg_image img2 = {0};
    if (icg_image_read(&img2, path, &err) == ICG_OK)
        check(&img2);
    icg_image_free(&img2);
    return 0;
}
