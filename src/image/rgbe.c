/* rgbe: Radiance pictures (RGBE or XYZE, run-length encoded) through the stb
 * libraries: stb_image decodes, stb_image_write encodes.
 *
 * Reading: rgbe_header.c reads the header; stb then decodes the scanlines
 * behind a header written here that says RGBE and the size, so XYZE and
 * headers stb would refuse (no FORMAT= line, which Radiance allows) decode
 * the same way. The header's meaning is applied here: exposure and colour
 * correction divided out, XYZ converted to RGB.
 * Writing: stb's encoder, top row first ("-Y H +X W", rpict's order), into
 * a temporary file renamed into place. */
#include "rgbe_internal.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <stb_image.h>
#include <stb_image_write.h>

#include "base/input.h"
#include "base/atomicfile.h"

/* ---- the file's bytes --------------------------------------------------- */

static icg_status read_file(const char *path, unsigned char **buf, size_t *size, icg_error *err)
{
    *buf = NULL;
    *size = 0;
    FILE *fp;
    icg_status opened = icg_input_open(path, "rb", "image", &fp, NULL, err);
    if (opened)
        return opened;
    size_t cap = 1 << 16, n = 0;
    unsigned char *b = malloc(cap);
    icg_status st = b ? ICG_OK : icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory", path);
    while (!st) {
        if (n == cap) {
            unsigned char *bigger = cap <= SIZE_MAX / 2 ? realloc(b, cap * 2) : NULL;
            if (!bigger) {
                st = icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory for the file", path);
                break;
            }
            b = bigger;
            cap *= 2;
        }
        size_t got = fread(b + n, 1, cap - n, fp);
        n += got;
        if (got == 0 && ferror(fp))
            st = icg_error_set(err, ICG_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
        else if (got == 0)
            break;
    }
    fclose(fp);
    if (st) {
        free(b);
        return st;
    }
    *buf = b;
    *size = n;
    return ICG_OK;
}

/* ---- decoding through stb ----------------------------------------------- */

/* What stb reads: our header, then the file's pixel bytes. stb does not
 * notice the end of its input: it reads zeros past it, and on a cut
 * run-length scanline (a run of length 0) it loops forever (stb_image
 * 2.27). So a read past the end marks the file truncated and returns 0xFF
 * bytes, a run of 127 that soon ends any scanline (too long: stb stops
 * with an error; or stb takes the rest as flat pixels and stops at the
 * image's end). Flat pictures are checked by their size before (stb would
 * not tell a cut inside the last pixel). */
typedef struct {
    char head[96];
    size_t head_len;
    const unsigned char *pixels;
    size_t pixel_len;
    size_t pos;      /* in head, then in pixels */
    bool overrun;    /* stb asked for bytes past the end */
} rgbe_stream;

static int stream_read(void *user, char *data, int size)
{
    rgbe_stream *s = user;
    size_t total = s->head_len + s->pixel_len, want = size > 0 ? (size_t)size : 0, n = 0;
    while (n < want && s->pos < total) {
        const unsigned char *from = s->pos < s->head_len ? (const unsigned char *)s->head + s->pos
                                                         : s->pixels + (s->pos - s->head_len);
        size_t left = s->pos < s->head_len ? s->head_len - s->pos : total - s->pos;
        size_t k = left < want - n ? left : want - n;
        memcpy(data + n, from, k);
        n += k;
        s->pos += k;
    }
    if (n == 0 && want > 0) {
        s->overrun = true;
        memset(data, 0xFF, want);
        n = want;
    }
    return (int)n;
}

static void stream_skip(void *user, int n)
{
    rgbe_stream *s = user;
    size_t total = s->head_len + s->pixel_len;
    if (n < 0)
        s->pos = (size_t)-(long)n > s->pos ? 0 : s->pos - (size_t)-(long)n;
    else
        s->pos = (size_t)n > total - s->pos ? total : s->pos + (size_t)n;
}

static int stream_eof(void *user)
{
    const rgbe_stream *s = user;
    return s->pos >= s->head_len + s->pixel_len;
}

static icg_status decode(const unsigned char *buf, size_t size, const icg_rgbe_header *h, const char *path,
                         float **rgb, icg_error *err)
{
    rgbe_stream s = {.pixels = buf + h->pixels, .pixel_len = size - h->pixels};
    s.head_len = (size_t)snprintf(s.head, sizeof s.head, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n",
                                  h->height, h->width);
    /* stb decodes a picture flat (4 bytes a pixel, no run-length encoding)
     * when it is narrower than 8 or wider than 32767 pixels, or when its
     * first scanline does not start with the run-length marker 2, 2, then
     * the length below 32768; Radiance writes scanlines under 17 or over
     * 32767 pixels flat. A flat picture's size is known. */
    const unsigned char *p = s.pixels;
    bool marker = s.pixel_len >= 4 && p[0] == 2 && p[1] == 2 && !(p[2] & 0x80);
    bool flat = h->width < 8 || h->width > 32767 || !marker;
    if (flat && s.pixel_len / 4 / (size_t)h->width < (size_t)h->height)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: truncated Radiance picture: %zu pixel bytes, %dx%d needs %zu",
                             path, s.pixel_len, h->width, h->height, (size_t)h->width * (size_t)h->height * 4);
    stbi_io_callbacks io = {stream_read, stream_skip, stream_eof};
    int got_w = 0, got_h = 0, comp = 0;
    float *px = stbi_loadf_from_callbacks(&io, &s, &got_w, &got_h, &comp, 3);
    if (s.overrun || !px || got_w != h->width || got_h != h->height) {
        stbi_image_free(px);
        if (s.overrun)
            return icg_error_set(err, ICG_ERR_INPUT, "%s: truncated Radiance picture: the pixels end early", path);
        const char *why = stbi_failure_reason();
        return icg_error_set(err, why && !strcmp(why, "Out of memory") ? ICG_ERR_NOMEM : ICG_ERR_INPUT,
                             "%s: corrupt Radiance picture: %s", path, why ? why : "the decoder failed");
    }
    *rgb = px;
    return ICG_OK;
}

/* ---- from stored values to radiance ------------------------------------- */

/* 3x3 inverse by cofactors; false if singular. */
static bool invert3(const double m[3][3], double inv[3][3])
{
    double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                 m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                 m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if (fabs(det) < 1e-12)
        return false;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
            inv[r][c] = (m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]) / det;
        }
    return true;
}

/* XYZ to RGB in Radiance's standard primaries: the inverse of the RGB-to-XYZ
 * matrix whose columns are the primaries' XYZ, scaled so that RGB (1,1,1)
 * is the white (equal energy: XYZ (1,1,1)). This is Radiance's xyz2rgbmat
 * (spec_rgb.c), the matrix rpict's XYZ output is made with: no white
 * balance, as the white is the same on both sides. */
static void xyz_to_rgb_matrix(double m[3][3])
{
    const double(*p)[2] = icg_rgbe_std_primaries;
    double prim[3][3], inv[3][3], white[3], scale[3];
    for (int i = 0; i < 3; i++) { /* column i: primary i with Y = 1 */
        prim[0][i] = p[i][0] / p[i][1];
        prim[1][i] = 1;
        prim[2][i] = (1 - p[i][0] - p[i][1]) / p[i][1];
    }
    white[0] = p[3][0] / p[3][1];
    white[1] = 1;
    white[2] = (1 - p[3][0] - p[3][1]) / p[3][1];
    invert3(prim, inv); /* the standard primaries are not collinear */
    for (int i = 0; i < 3; i++)
        scale[i] = inv[i][0] * white[0] + inv[i][1] * white[1] + inv[i][2] * white[2];
    /* RGB-to-XYZ is prim * diag(scale), so its inverse is diag(1/scale) * inv */
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            m[r][c] = inv[r][c] / scale[r];
}

/* Radiance's luminous efficacy of its white (WHTEFFICACY, color.h): XYZE
 * pictures hold Y in cd/m^2, 179 times the radiance that RGB holds (rpict
 * -pXYZ multiplies by it; ra_xyze notes it as EXPOSURE=1/179). */
#define WHITE_EFFICACY 179.0

/* stb decodes mantissa m as m; Radiance as m + 1/2, the middle of the step
 * its truncating encoder (and stb's) maps to m. The step follows from the
 * largest channel, whose mantissa is in [128, 256) in a normalised pixel. */
static void add_half_step(double v[3])
{
    double top = fmax(v[0], fmax(v[1], v[2]));
    if (!(top > 0))
        return;
    int e;
    frexp(top, &e);
    for (int c = 0; c < 3; c++)
        v[c] += ldexp(1.0, e - 9);
}

static void to_radiance(const float *stored, const icg_rgbe_header *h, float *out, size_t pixels)
{
    double xyz2rgb[3][3];
    if (h->xyz)
        xyz_to_rgb_matrix(xyz2rgb);
    for (size_t i = 0; i < pixels; i++) {
        double v[3] = {stored[3 * i], stored[3 * i + 1], stored[3 * i + 2]};
        add_half_step(v);
        for (int c = 0; c < 3; c++)
            v[c] /= h->exposure * h->colorcorr[c];
        if (h->xyz) {
            double x = v[0], y = v[1], z = v[2];
            for (int c = 0; c < 3; c++)
                v[c] = (xyz2rgb[c][0] * x + xyz2rgb[c][1] * y + xyz2rgb[c][2] * z) / WHITE_EFFICACY;
        }
        for (int c = 0; c < 3; c++)
            out[3 * i + c] = (float)v[c];
    }
}

icg_status icg_image_read_rgbe(icg_image *img, const char *path, icg_error *err)
{
    memset(img, 0, sizeof *img);
    unsigned char *buf;
    size_t size;
    icg_status st = read_file(path, &buf, &size, err);
    if (st)
        return st;
    icg_rgbe_header h;
    float *stored = NULL;
    if (size == 0)
        st = icg_error_set(err, ICG_ERR_INPUT, "%s: empty file, not a Radiance picture", path);
    else
        st = icg_rgbe_header_parse(buf, size, path, &h, err);
    if (!st && h.other_primaries && !h.xyz)
        st = icg_error_set(err, ICG_ERR_INPUT,
                           "%s: PRIMARIES= are not Radiance's standard RGB primaries; convert with ra_xyze -r", path);
    if (!st)
        st = decode(buf, size, &h, path, &stored, err);
    free(buf);
    if (!st && (st = icg_image_init(img, h.width, h.height, err)))
        icg_error_prefix(err, "%s: ", path);
    if (!st)
        to_radiance(stored, &h, img->rgb, (size_t)h.width * (size_t)h.height);
    stbi_image_free(stored);
    return st;
}

/* ---- writing -------------------------------------------------------------- */

static void write_bytes(void *context, void *data, int size)
{
    fwrite(data, 1, (size_t)size, context); /* errors show in ferror at the commit */
}

/* What RGBE can hold: no negative numbers or NaN (black), nothing at or above
 * 2^127 (the exponent byte's top), and stb would convert those to bytes
 * with undefined results. */
static float storable(float v)
{
    return v > 0 ? (v < 1e38f ? v : 1e38f) : 0;
}

icg_status icg_image_write_rgbe_to(const icg_image *img, icg_atomic_file *af, icg_error *err)
{
    const char *path = af->path;
    if (!img->rgb || img->width < 1 || img->height < 1)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: image has no pixels", path);
    if (img->layer_count > 0)
        return icg_error_set(err, ICG_ERR_INPUT,
                             "%s: a Radiance picture holds RGB only, not the %s layer: write OpenEXR (.exr) for "
                             "layers", path, img->layers[0].name);
    size_t n = (size_t)img->width * (size_t)img->height * 3;
    if (n > INT_MAX) /* stb indexes the image with an int */
        return icg_error_set(err, ICG_ERR_INPUT, "%s: %dx%d is too large for the Radiance picture writer", path,
                             img->width, img->height);
    float *copy = malloc(n * sizeof *copy);
    if (!copy)
        return icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory", path);
    for (size_t i = 0; i < n; i++)
        copy[i] = storable(img->rgb[i]);
    icg_status st = ICG_OK;
    if (!stbi_write_hdr_to_func(write_bytes, af->fp, img->width, img->height, 3, copy))
        st = icg_error_set(err, ICG_ERR_LIB, "%s: the Radiance picture writer failed", path);
    free(copy);
    return st;
}

icg_status icg_image_write_rgbe(const icg_image *img, const char *path, icg_error *err)
{
    icg_atomic_file af;
    icg_status st = icg_atomic_open(&af, path, err);
    if (!st)
        st = icg_image_write_rgbe_to(img, &af, err);
    if (st) {
        icg_atomic_abort(&af);
        return st;
    }
    return icg_atomic_commit(&af, err);
}
