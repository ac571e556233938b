/* format: which file format a frame is in. Reading goes by the first bytes,
 * since names say little (Radiance pictures are .hdr, .pic or anything);
 * writing goes by the extension, which is how the user chooses. */
#include "base/input.h"
#include "image_internal.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

icg_status icg_image_read_head(const char *path, unsigned char *head, size_t size, size_t *got, icg_error *err)
{
    FILE *fp;
    icg_status opened = icg_input_open(path, "rb", "image", &fp, NULL, err);
    if (opened)
        return opened;
    *got = fread(head, 1, size, fp);
    int e = errno, failed = ferror(fp);
    fclose(fp);
    if (failed)
        return icg_error_set(err, ICG_ERR_IO, "%s: cannot read: %s", path, strerror(e));
    return ICG_OK;
}

icg_status icg_image_read(icg_image *img, const char *path, icg_error *err)
{
    memset(img, 0, sizeof *img);
    unsigned char head[16];
    size_t n;
    icg_status st = icg_image_read_head(path, head, sizeof head, &n, err);
    if (st)
        return st;
    if (n >= sizeof icg_exr_magic && !memcmp(head, icg_exr_magic, sizeof icg_exr_magic)) {
        if ((st = icg_image_read_exr(img, path, err)))
            return st;
        /* OpenEXR can hold NaN and infinity; no frame of icgrid's does, and
         * every measure of one (diff, BFM) would come out NaN: refused */
        size_t bad = 0, n3 = (size_t)img->width * (size_t)img->height * 3;
        for (size_t i = 0; i < n3; i++)
            bad += !isfinite(img->rgb[i]);
        if (bad) {
            icg_image_free(img);
            return icg_error_set(err, ICG_ERR_INPUT, "%s: %zu of its %zu colour values are not finite numbers (NaN "
                                 "or infinity)", path, bad, n3);
        }
        return ICG_OK;
    }
    if ((n >= 11 && !memcmp(head, "#?RADIANCE\n", 11)) || (n >= 7 && !memcmp(head, "#?RGBE\n", 7)))
        return icg_image_read_rgbe(img, path, err);
    if (n == 0)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: empty file, not an image", path);
    return icg_error_set(err, ICG_ERR_INPUT,
                         "%s: neither an OpenEXR file nor a Radiance picture (it starts with neither the OpenEXR "
                         "magic number nor #?RADIANCE)", path);
}

typedef enum { FORMAT_EXR, FORMAT_RGBE } image_format;

static icg_status format_of(const char *path, image_format *f, icg_error *err)
{
    const char *slash = strrchr(path, '/'), *dot = strrchr(path, '.');
    if (dot && (!slash || dot > slash)) {
        if (!strcasecmp(dot, ".exr")) {
            *f = FORMAT_EXR;
            return ICG_OK;
        }
        if (!strcasecmp(dot, ".hdr") || !strcasecmp(dot, ".pic")) {
            *f = FORMAT_RGBE;
            return ICG_OK;
        }
    }
    /* /dev/null or a FIFO has a name that says nothing: the default format */
    struct stat sb;
    if (stat(path, &sb) == 0 && (S_ISCHR(sb.st_mode) || S_ISBLK(sb.st_mode) || S_ISFIFO(sb.st_mode))) {
        *f = FORMAT_EXR;
        return ICG_OK;
    }
    return icg_error_set(err, ICG_ERR_INPUT,
                         "%s: unknown image format: name it .exr (OpenEXR) or .hdr or .pic (Radiance picture)", path);
}

icg_status icg_image_check_output(const char *path, bool layers, icg_error *err)
{
    image_format f;
    icg_status st = path ? format_of(path, &f, err) : ICG_OK;
    if (!st && path && layers && f == FORMAT_RGBE)
        return icg_error_set(err, ICG_ERR_INPUT,
                             "%s: a Radiance picture holds RGB only, no extra layers: write OpenEXR (.exr) for "
                             "--aov", path);
    return st;
}

icg_status icg_image_write(const icg_image *img, const char *path, icg_error *err)
{
    image_format f;
    icg_status st = format_of(path, &f, err);
    if (st)
        return st;
    return f == FORMAT_EXR ? icg_image_write_exr(img, path, err) : icg_image_write_rgbe(img, path, err);
}

icg_status icg_image_write_to(const icg_image *img, icg_atomic_file *af, icg_error *err)
{
    image_format f;
    icg_status st = format_of(af->path, &f, err);
    if (st)
        return st;
    return f == FORMAT_EXR ? icg_image_write_exr_to(img, af, err) : icg_image_write_rgbe_to(img, af, err);
}
