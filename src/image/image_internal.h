/* image_internal: what the image module's files share. Private to src/image/. */
#ifndef ICG_IMAGE_INTERNAL_H
#define ICG_IMAGE_INTERNAL_H

#include <stddef.h>

#include "image.h"

/* OpenEXR's magic number, the first four bytes of every OpenEXR file. */
static const unsigned char icg_exr_magic[4] = {0x76, 0x2f, 0x31, 0x01};

/* Reads up to `size` bytes from the start of a file into head (*got: how
 * many). A missing or forbidden file is bad input, anything else an I/O error. */
icg_status icg_image_read_head(const char *path, unsigned char *head, size_t size, size_t *got, icg_error *err);

#endif
