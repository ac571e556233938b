/* fuzz_exr: the bytes as an OpenEXR file through icg_image_read_exr (the
 * reader of `icgrid diff`, `bfm` and the metrics), and through
 * icg_image_read, which tells the format from the first bytes. The
 * OpenEXR library itself is Debian's, not instrumented: the findings are
 * icgrid's use of it (sizes, channels, the copy into float RGB). */
#include "fuzz_image.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    return fuzz_image_input(data, size, "input.exr", icg_image_read_exr);
}
