/* rgbe_header: the text header of a Radiance picture, read here rather than
 * by stb, which skips every line but FORMAT= and so would drop what the
 * lines say about the pixels. The header is lines up to a blank one, then
 * the resolution line; the pixels follow it. Radiance's meaning of the lines
 * (src/common/color.h, header.c, resolu.h in Radiance's sources):
 *
 *   FORMAT=32-bit_rle_rgbe   RGB in Radiance's standard primaries (the default)
 *   FORMAT=32-bit_rle_xyze   CIE XYZ
 *   EXPOSURE=e               the pixels were multiplied by e; there may be
 *                            several (pfilt adds one), and they multiply
 *   COLORCORR=r g b          the same, per channel
 *   PRIMARIES=rx ry gx gy bx by wx wy   the RGB primaries and white
 *   -Y H +X W                H scanlines of W pixels, top row first, left to
 *                            right (other orders are other signs and axes) */
#include "rgbe_internal.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A header line: bytes [start, start + len) of the file, without the '\n'. */
typedef struct {
    const char *start;
    size_t len;
} line_span;

/* The line at *pos; false when no '\n' ends it before the end of the file. */
static bool next_line(const unsigned char *buf, size_t size, size_t *pos, line_span *line)
{
    const unsigned char *nl = *pos < size ? memchr(buf + *pos, '\n', size - *pos) : NULL;
    if (!nl)
        return false;
    line->start = (const char *)buf + *pos;
    line->len = (size_t)(nl - (buf + *pos));
    *pos += line->len + 1;
    return true;
}

/* The value after "KEY=" when the line is that key's, else NULL. Copied,
 * NUL-terminated, into value (a longer value is cut, and then fails to
 * parse as numbers, which is what such a line deserves). */
static const char *value_of(const line_span *line, const char *key, char *value, size_t size)
{
    size_t k = strlen(key);
    if (line->len < k || memcmp(line->start, key, k) != 0)
        return NULL;
    size_t n = line->len - k < size - 1 ? line->len - k : size - 1;
    memcpy(value, line->start + k, n);
    value[n] = '\0';
    return value;
}

/* Exactly count numbers separated by white space, nothing else. */
static bool parse_numbers(const char *s, double *out, int count)
{
    for (int i = 0; i < count; i++) {
        char *end;
        out[i] = strtod(s, &end);
        if (end == s || !isfinite(out[i]))
            return false;
        s = end;
    }
    while (isspace((unsigned char)*s))
        s++;
    return *s == '\0';
}

/* A line quoted in a message: at most 40 characters, the unprintable as '?'. */
static void quote(const line_span *line, char *out, size_t size)
{
    size_t n = line->len < 40 ? line->len : 40;
    if (n > size - 4)
        n = size - 4;
    for (size_t i = 0; i < n; i++)
        out[i] = isprint((unsigned char)line->start[i]) ? line->start[i] : '?';
    strcpy(out + n, line->len > n ? "..." : "");
}

/* Radiance's standard primaries ("nominal CRT primaries" in color.h) with
 * rpict's tolerance for calling primaries standard. */
const double icg_rgbe_std_primaries[4][2] = {{0.640, 0.330}, {0.290, 0.600}, {0.150, 0.060}, {1.0 / 3, 1.0 / 3}};
#define PRIMARIES_TOLERANCE 0.001

static icg_status header_line(const line_span *line, const char *path, icg_rgbe_header *h, icg_error *err)
{
    char value[256], shown[48];
    double v[8];
    if (value_of(line, "FORMAT=", value, sizeof value)) {
        char format[64] = "";
        sscanf(value, " %63s", format);
        if (!strcmp(format, "32-bit_rle_rgbe") || !strcmp(format, "32-bit_rle_xyze"))
            h->xyz = format[11] == 'x';
        else
            return icg_error_set(err, ICG_ERR_INPUT,
                                 "%s: pixel format '%s' is not supported (32-bit_rle_rgbe or 32-bit_rle_xyze)",
                                 path, format);
    } else if (value_of(line, "EXPOSURE=", value, sizeof value)) {
        if (!parse_numbers(value, v, 1) || !(v[0] > 0))
            goto bad;
        h->exposure *= v[0];
    } else if (value_of(line, "COLORCORR=", value, sizeof value)) {
        if (!parse_numbers(value, v, 3) || !(v[0] > 0 && v[1] > 0 && v[2] > 0))
            goto bad;
        for (int c = 0; c < 3; c++)
            h->colorcorr[c] *= v[c];
    } else if (value_of(line, "PRIMARIES=", value, sizeof value)) {
        if (!parse_numbers(value, v, 8))
            goto bad;
        for (int i = 0; i < 8; i++)
            if (fabs(v[i] - icg_rgbe_std_primaries[i / 2][i % 2]) > PRIMARIES_TOLERANCE)
                h->other_primaries = true;
    }
    return ICG_OK;
bad:
    quote(line, shown, sizeof shown);
    return icg_error_set(err, ICG_ERR_INPUT, "%s: bad header line '%s' (positive numbers expected)", path, shown);
}

/* "-Y 480 +X 640": sign and axis of the scanlines, their count, sign and axis
 * of the pixels in one, their count. rpict pads the counts with spaces. */
static icg_status resolution(const line_span *line, const char *path, icg_rgbe_header *h, icg_error *err)
{
    char text[64], shown[48], s1, a1, s2, a2;
    long n1, n2;
    int used = -1;
    quote(line, shown, sizeof shown);
    size_t n = line->len < sizeof text - 1 ? line->len : sizeof text - 1;
    memcpy(text, line->start, n);
    text[n] = '\0';
    if (line->len >= sizeof text || sscanf(text, "%c%c %ld %c%c %ld %n", &s1, &a1, &n1, &s2, &a2, &n2, &used) != 6 ||
        used != (int)n || !strchr("+-", s1) || !strchr("+-", s2) || !strchr("XY", a1) || !strchr("XY", a2) ||
        a1 == a2)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: bad resolution line '%s' (expected one like -Y 480 +X 640)",
                             path, shown);
    if (s1 != '-' || a1 != 'Y' || s2 != '+')
        return icg_error_set(err, ICG_ERR_INPUT,
                             "%s: pixel order '%s' is not supported: only -Y H +X W (top row first, as rpict "
                             "writes)",
                             path, shown);
    if (n1 < 1 || n2 < 1 || n1 > ICG_IMAGE_MAX_SIDE || n2 > ICG_IMAGE_MAX_SIDE)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: picture size %ldx%ld is out of range (1 to %d a side)", path,
                             n2, n1, ICG_IMAGE_MAX_SIDE);
    h->height = (int)n1;
    h->width = (int)n2;
    return ICG_OK;
}

icg_status icg_rgbe_header_parse(const unsigned char *buf, size_t size, const char *path, icg_rgbe_header *h,
                                 icg_error *err)
{
    memset(h, 0, sizeof *h);
    h->exposure = 1;
    h->colorcorr[0] = h->colorcorr[1] = h->colorcorr[2] = 1;
    size_t pos = 0;
    line_span line;
    bool radiance = next_line(buf, size, &pos, &line) &&
                    ((line.len == 10 && !memcmp(line.start, "#?RADIANCE", 10)) ||
                     (line.len == 6 && !memcmp(line.start, "#?RGBE", 6)));
    if (!radiance)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: not a Radiance picture (the first line is not #?RADIANCE)", path);
    for (;;) {
        if (!next_line(buf, size, &pos, &line))
            return icg_error_set(err, ICG_ERR_INPUT, "%s: truncated Radiance picture: the header does not end", path);
        if (line.len == 0)
            break;
        icg_status st = header_line(&line, path, h, err);
        if (st)
            return st;
    }
    if (!next_line(buf, size, &pos, &line))
        return icg_error_set(err, ICG_ERR_INPUT, "%s: truncated Radiance picture: no resolution line", path);
    h->pixels = pos;
    return resolution(&line, path, h, err);
}
