/* fuzz_rgbe: the bytes as a Radiance picture (RGBE or XYZE, flat or run-
 * length encoded) through icg_image_read_rgbe (the reader of `icgrid diff`,
 * `bfm`, the metrics and colorpict patterns), and through icg_image_read,
 * which tells the format from the first bytes: icgrid's header reader
 * (EXPOSURE=, COLORCORR=, FORMAT=, the resolution line) and stb_image's
 * pixel decoder, compiled from its header in src/image/stb.c and so
 * instrumented like icgrid's own code. */
#include "fuzz_image.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    return fuzz_image_input(data, size, "input.hdr", icg_image_read_rgbe);
}
