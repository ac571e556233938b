/* image: float RGB frames with optional extra channels, OpenEXR (half) and
 * Radiance picture (RGBE) I/O, tone-mapped PNG previews. Used by the renderer
 * (output) and by the metrics. */
#ifndef ICG_IMAGE_H
#define ICG_IMAGE_H

#include <stdbool.h>
#include <stddef.h>

#include "base/atomicfile.h"
#include "base/color.h"
#include "base/error.h"

/* A named group of float channels stored per pixel beside the RGB, e.g.
 * "depth" (1: Z), "normal" (3: N.X N.Y N.Z), "albedo" (3: albedo.R ...). */
typedef struct {
    char name[32];      /* layer name; channel names are name.X, name.R, ... or Z for depth */
    int channels;       /* 1 or 3 */
    float *data;        /* width*height*channels, row-major from the top-left */
} icg_image_layer;

#define ICG_IMAGE_MAX_LAYERS 8

/* A side longer than this is a typo or a corrupt file header, not a frame
 * anyone renders; refusing it early keeps w*h*channels far from overflow. */
#define ICG_IMAGE_MAX_SIDE 65536

typedef struct {
    int width, height;
    float *rgb;         /* width*height*3 linear radiance, row-major, top row first */
    int layer_count;
    icg_image_layer layers[ICG_IMAGE_MAX_LAYERS];
} icg_image;

/* Allocates a black RGB image. */
icg_status icg_image_init(icg_image *img, int width, int height, icg_error *err);

/* Adds a zeroed layer of 1 or 3 channels; returns its data pointer in *data. */
icg_status icg_image_add_layer(icg_image *img, const char *name, int channels,
                               float **data, icg_error *err);

void icg_image_free(icg_image *img);

/* Writes OpenEXR, half float, RGB plus every layer, ZIP compression, through a
 * temporary file renamed into place. */
icg_status icg_image_write_exr(const icg_image *img, const char *path, icg_error *err);
/* The same into an open output (icg_atomic_open or a group), which the
 * caller commits or aborts; af->path names it in messages. */
icg_status icg_image_write_exr_to(const icg_image *img, icg_atomic_file *af, icg_error *err);

/* Reads the R, G, B channels of an OpenEXR file (half or float) into img.
 * Layers are not read. Errors name the file and say why. */
icg_status icg_image_read_exr(icg_image *img, const char *path, icg_error *err);

/* Reads a Radiance picture (rpict's output, .hdr or .pic: RGBE or XYZE, run-
 * length encoded or flat) into img as radiance: the pixels over the header's
 * EXPOSURE= and COLORCORR= values, XYZ converted to Radiance's RGB. Only
 * rpict's pixel order (-Y H +X W, top row first) and Radiance's standard
 * primaries. Errors name the file and say why. */
icg_status icg_image_read_rgbe(icg_image *img, const char *path, icg_error *err);

/* Writes a Radiance RGBE picture (no layers: RGBE has no room for them), -Y
 * H +X W, through a temporary file renamed into place. Negative values and
 * NaN are written as 0, which RGBE cannot tell from them. */
icg_status icg_image_write_rgbe(const icg_image *img, const char *path, icg_error *err);
icg_status icg_image_write_rgbe_to(const icg_image *img, icg_atomic_file *af, icg_error *err);

/* Reads an OpenEXR file or a Radiance picture, told apart by their first
 * bytes (the OpenEXR magic number, or #?RADIANCE / #?RGBE), not the name. */
icg_status icg_image_read(icg_image *img, const char *path, icg_error *err);

/* Writes img in the format the name's extension says: .exr OpenEXR, .hdr or
 * .pic a Radiance picture; any other is an error naming those, except on a
 * device or FIFO (-o /dev/null), whose name says nothing: OpenEXR there. */
icg_status icg_image_write(const icg_image *img, const char *path, icg_error *err);
/* The same into an open output, which the caller commits or aborts. */
icg_status icg_image_write_to(const icg_image *img, icg_atomic_file *af, icg_error *err);

/* Checks before long work that icg_image_write will take path, for an image
 * with extra layers or not. NULL path: nothing to check. */
icg_status icg_image_check_output(const char *path, bool layers, icg_error *err);

/* Writes an 8-bit sRGB PNG preview: value * 2^exposure, clamped, sRGB curve. */
icg_status icg_image_write_png(const icg_image *img, double exposure, const char *path,
                               icg_error *err);
icg_status icg_image_write_png_to(const icg_image *img, double exposure, icg_atomic_file *af, icg_error *err);

#endif
