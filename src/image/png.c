/* png: 8-bit sRGB previews of linear images, for people to look at; the
 * metrics read the EXR, never this. */
#include "image.h"

#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>

#include "base/atomicfile.h"

/* libpng reports errors by calling us and expecting a longjmp; the message
 * is kept here for the caller. */
typedef struct {
    icg_status status;
    char message[256];
} png_failure;

static void on_png_error(png_structp png, png_const_charp msg)
{
    png_failure *f = png_get_error_ptr(png);
    snprintf(f->message, sizeof f->message, "%s", msg);
    png_longjmp(png, 1);
}

/* Warnings (none expected when writing) would otherwise go to stderr. */
static void on_png_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

/* Linear value to an 8-bit code through the IEC 61966-2-1 sRGB curve,
 * rounded to nearest. Negative values and NaN are black. */
static png_byte srgb8(double v)
{
    if (!(v > 0))
        return 0;
    if (v >= 1)
        return 255;
    double s = v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1 / 2.4) - 0.055;
    return (png_byte)(s * 255 + 0.5);
}

/* Runs libpng over the whole image. Kept apart from the caller so that no
 * variable modified after setjmp is used after the longjmp: on error this
 * frees only what existed before setjmp. */
static int encode(FILE *fp, const icg_image *img, double scale, png_bytep row, png_failure *f)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, f, on_png_error,
                                              on_png_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        f->status = ICG_ERR_NOMEM;
        snprintf(f->message, sizeof f->message, "out of memory");
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return -1;
    }
    png_init_io(png, fp);
    /* previews and video frames: zlib's level 3, its last fast one, for a
     * file about a fifth larger than at the default level in a third of
     * the time */
    png_set_compression_level(png, 3);
    png_set_IHDR(png, info, (png_uint_32)img->width, (png_uint_32)img->height, 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    /* Tells viewers the pixels are sRGB-encoded already (sRGB plus the
     * matching gAMA/cHRM for readers that only know those). */
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png, info);
    for (int y = 0; y < img->height; y++) {
        const float *p = img->rgb + (size_t)y * (size_t)img->width * 3;
        for (size_t i = 0; i < (size_t)img->width * 3; i++)
            row[i] = srgb8(p[i] * scale);
        png_write_row(png, row);
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return 0;
}

icg_status icg_image_write_png_to(const icg_image *img, double exposure, icg_atomic_file *af, icg_error *err)
{
    const char *path = af->path;
    if (!img->rgb || img->width < 1 || img->height < 1)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: image has no pixels", path);
    if (!isfinite(exposure))
        return icg_error_set(err, ICG_ERR_INPUT, "%s: exposure %g is not a finite number",
                             path, exposure);
    png_bytep row = malloc((size_t)img->width * 3);
    if (!row)
        return icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory for a PNG row", path);
    png_failure f = {ICG_ERR_IO, ""};
    int failed = encode(af->fp, img, exp2(exposure), row, &f);
    free(row);
    if (failed)
        return icg_error_set(err, f.status, "%s: cannot write PNG: %s", path, f.message);
    return ICG_OK;
}

icg_status icg_image_write_png(const icg_image *img, double exposure, const char *path,
                               icg_error *err)
{
    icg_atomic_file af;
    icg_status st = icg_atomic_open(&af, path, err);
    if (!st)
        st = icg_image_write_png_to(img, exposure, &af, err);
    if (st) {
        icg_atomic_abort(&af);
        return st;
    }
    return icg_atomic_commit(&af, err);
}
