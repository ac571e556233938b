/* flicker.c: the Brightness Flickering Metric (BFM, thesis Section 5.3.1)
 * and the tile flicker index. B_t is the mean luminance of frame t over the
 * region; BFM_t = |B_t - B_{t-1}|. A whole-frame mean hides flicker that is
 * local (the thesis says so), hence tiles; and a camera that moves changes
 * every tile's brightness smoothly, which the second temporal difference
 * |B_{t+1} - 2 B_t + B_{t-1}| cancels while flicker, which jumps, stays. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/number.h"
#include "eval.h"

icg_status icg_region_parse(char *const *words, int count, icg_region *r, icg_error *err)
{
    long v[4];
    for (int k = 0; k < 4; k++)
        if (k >= count || !icg_parse_long(words[k], -(1L << 30), 1L << 30, &v[k]))
            return icg_error_set(err, ICG_ERR_INPUT, "--region needs four whole numbers: X0 Y0 X1 Y1");
    *r = (icg_region){(int)v[0], (int)v[1], (int)v[2], (int)v[3]};
    return ICG_OK;
}

icg_status icg_region_check(const icg_region *r, int width, int height, icg_error *err)
{
    if (r->x0 < 0 || r->y0 < 0 || r->x1 > width || r->y1 > height || r->x0 >= r->x1 || r->y0 >= r->y1)
        return icg_error_set(err, ICG_ERR_INPUT,
                             "region %d %d %d %d is not inside the %dx%d image (x0 y0 x1 y1, 0 <= x0 < x1 <= %d, "
                             "0 <= y0 < y1 <= %d)",
                             r->x0, r->y0, r->x1, r->y1, width, height, width, height);
    return ICG_OK;
}

void icg_flicker_series_free(icg_flicker_series *s)
{
    free(s->brightness);
    free(s->tile_mean);
    free(s->tile_pixels);
    memset(s, 0, sizeof *s);
}

/* Which pixels count: the region, the mask, or all. */
static icg_status selection(const icg_flicker_options *opt, int w, int h, unsigned char **counted, icg_error *err)
{
    unsigned char *c = malloc((size_t)w * (size_t)h);
    if (!c)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for a %dx%d selection", w, h);
    icg_region r = {0, 0, w, h};
    if (opt->has_region)
        r = opt->region;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            c[(size_t)y * w + x] = x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1;
    if (opt->mask) {
        icg_image m;
        memset(&m, 0, sizeof m);
        icg_status st = icg_image_read(&m, opt->mask, err);
        if (!st && (m.width != w || m.height != h))
            st = icg_error_set(err, ICG_ERR_INPUT, "mask %s is %dx%d, the frames are %dx%d", opt->mask, m.width,
                               m.height, w, h);
        if (st) {
            if (m.rgb)
                icg_image_free(&m);
            free(c);
            return st;
        }
        size_t kept = 0;
        for (size_t i = 0; i < (size_t)w * h; i++)
            kept += c[i] = c[i] && icg_luminance(m.rgb + 3 * i) > 0.5;
        icg_image_free(&m);
        if (!kept) {
            free(c);
            return icg_error_set(err, ICG_ERR_INPUT, "mask %s selects no pixel%s", opt->mask,
                                 opt->has_region ? " inside the region" : "");
        }
    }
    *counted = c;
    return ICG_OK;
}

icg_status icg_flicker_measure(const char *const *files, int count, const icg_flicker_options *opt,
                               icg_flicker_series *s, icg_error *err)
{
    memset(s, 0, sizeof *s);
    if (count < 2)
        return icg_error_set(err, ICG_ERR_INPUT, "flicker needs at least 2 frames, got %d", count);
    int k = opt->tile > 0 ? opt->tile : 16;
    unsigned char *counted = NULL;
    icg_status st = ICG_OK;
    for (int t = 0; t < count && !st; t++) {
        icg_image img;
        if ((st = icg_image_read(&img, files[t], err)))
            break;
        if (t == 0) {
            s->frames = count, s->width = img.width, s->height = img.height;
            s->tiles_x = (img.width + k - 1) / k, s->tiles_y = (img.height + k - 1) / k;
            size_t tiles = (size_t)s->tiles_x * s->tiles_y;
            s->brightness = calloc((size_t)count, sizeof *s->brightness);
            s->tile_mean = calloc(tiles * (size_t)count, sizeof *s->tile_mean);
            s->tile_pixels = calloc(tiles, sizeof *s->tile_pixels);
            if (!s->brightness || !s->tile_mean || !s->tile_pixels)
                st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %d frames of %zu tiles", count, tiles);
            if (!st && opt->has_region)
                st = icg_region_check(&opt->region, img.width, img.height, err);
            if (!st)
                st = selection(opt, img.width, img.height, &counted, err);
            for (int y = 0; !st && y < img.height; y++)
                for (int x = 0; x < img.width; x++)
                    s->tile_pixels[(y / k) * s->tiles_x + x / k] += counted[(size_t)y * img.width + x];
        } else if (img.width != s->width || img.height != s->height) {
            st = icg_error_set(err, ICG_ERR_INPUT, "%s is %dx%d, but %s is %dx%d: frames must have one size",
                               files[t], img.width, img.height, files[0], s->width, s->height);
        }
        if (!st) {
            double *tiles = s->tile_mean + (size_t)t * s->tiles_x * s->tiles_y;
            double sum = 0;
            size_t n = 0;
            for (int y = 0; y < img.height; y++)
                for (int x = 0; x < img.width; x++) {
                    size_t i = (size_t)y * img.width + x;
                    if (!counted[i])
                        continue;
                    double l = icg_luminance(img.rgb + 3 * i);
                    sum += l, n++;
                    tiles[(y / k) * s->tiles_x + x / k] += l;
                }
            s->brightness[t] = sum / (double)n;
            for (int j = 0; j < s->tiles_x * s->tiles_y; j++)
                if (s->tile_pixels[j])
                    tiles[j] /= s->tile_pixels[j];
        }
        icg_image_free(&img);
    }
    free(counted);
    if (st)
        icg_flicker_series_free(s);
    return st;
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

icg_summary icg_summarize(const double *values, size_t count)
{
    icg_summary r = {0, 0, 0};
    if (!count)
        return r;
    double *v = malloc(count * sizeof *v);
    double sum = 0;
    for (size_t i = 0; i < count; i++)
        sum += values[i];
    r.mean = sum / (double)count;
    if (!v) { /* without room to sort, the mean and maximum are still right */
        for (size_t i = 0; i < count; i++)
            r.max = fmax(r.max, values[i]);
        r.p95 = r.max;
        return r;
    }
    memcpy(v, values, count * sizeof *v);
    qsort(v, count, sizeof *v, by_value);
    r.max = v[count - 1];
    double pos = 0.95 * (double)(count - 1);
    size_t lo = (size_t)pos;
    r.p95 = lo + 1 < count ? v[lo] + (pos - (double)lo) * (v[lo + 1] - v[lo]) : v[lo];
    free(v);
    return r;
}

icg_status icg_flicker_stats_compute(const icg_flicker_series *s, double *bfm, icg_flicker_stats *st,
                                     icg_error *err)
{
    memset(st, 0, sizeof *st);
    int n = s->frames, tiles = s->tiles_x * s->tiles_y, counted = 0;
    for (int j = 0; j < tiles; j++)
        counted += s->tile_pixels[j] > 0;
    size_t first = (size_t)counted * (size_t)(n - 1), second = n > 2 ? (size_t)counted * (size_t)(n - 2) : 0;
    double *d1 = malloc((first + 1) * sizeof *d1), *d2 = malloc((second + 1) * sizeof *d2);
    if (!d1 || !d2) {
        free(d1);
        free(d2);
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the flicker statistics");
    }
    double sum = 0;
    for (int t = 0; t < n; t++) {
        sum += s->brightness[t];
        if (t > 0)
            bfm[t - 1] = fabs(s->brightness[t] - s->brightness[t - 1]);
    }
    st->mean_brightness = sum / n;
    st->bfm = icg_summarize(bfm, (size_t)(n - 1));
    size_t a = 0, b = 0;
    for (int j = 0; j < tiles; j++) {
        if (!s->tile_pixels[j])
            continue;
        for (int t = 1; t < n; t++) {
            const double *m = s->tile_mean + j;
            double now = m[(size_t)t * tiles], before = m[(size_t)(t - 1) * tiles];
            d1[a++] = fabs(now - before);
            if (t + 1 < n)
                d2[b++] = fabs(m[(size_t)(t + 1) * tiles] - 2 * now + before);
        }
    }
    st->tile_bfm = icg_summarize(d1, a);
    st->index = icg_summarize(d2, b);
    double mb = st->mean_brightness > 0 ? st->mean_brightness : 1;
    st->index_relative = (icg_summary){st->index.mean / mb, st->index.max / mb, st->index.p95 / mb};
    free(d1);
    free(d2);
    return ICG_OK;
}

icg_status icg_flicker_tile_bfm(const icg_flicker_series *s, double **map, icg_error *err)
{
    int tiles = s->tiles_x * s->tiles_y;
    double *m = malloc((size_t)tiles * sizeof *m);
    if (!m)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %d tiles", tiles);
    for (int j = 0; j < tiles; j++) {
        if (!s->tile_pixels[j]) {
            m[j] = NAN;
            continue;
        }
        double sum = 0;
        for (int t = 1; t < s->frames; t++)
            sum += fabs(s->tile_mean[(size_t)t * tiles + j] - s->tile_mean[(size_t)(t - 1) * tiles + j]);
        m[j] = sum / (s->frames - 1);
    }
    *map = m;
    return ICG_OK;
}
