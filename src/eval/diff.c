/* diff.c: how far an image is from a reference, in luminance. */
#include <math.h>
#include <string.h>

#include "eval.h"

icg_status icg_image_diff(const icg_image *a, const icg_image *b, const icg_region *region, double clamp,
                          icg_diff_result *r, float *abs_map, icg_error *err)
{
    memset(r, 0, sizeof *r);
    if (a->width != b->width || a->height != b->height)
        return icg_error_set(err, ICG_ERR_INPUT, "the images differ in size: %dx%d and %dx%d", a->width, a->height,
                             b->width, b->height);
    icg_region all = {0, 0, a->width, a->height};
    if (!region)
        region = &all;
    icg_status st = icg_region_check(region, a->width, a->height, err);
    if (st)
        return st;
    if (abs_map)
        memset(abs_map, 0, (size_t)a->width * a->height * sizeof *abs_map);
    double sq = 0, sum_a = 0, sum_b = 0, peak = 0;
    for (int y = region->y0; y < region->y1; y++)
        for (int x = region->x0; x < region->x1; x++) {
            size_t i = (size_t)y * a->width + x;
            double la = icg_luminance(a->rgb + 3 * i), lb = icg_luminance(b->rgb + 3 * i);
            if (clamp > 0)
                la = fmin(la, clamp), lb = fmin(lb, clamp);
            double d = fabs(la - lb);
            sq += d * d, sum_a += la, sum_b += lb;
            peak = fmax(peak, lb);
            r->max_error = fmax(r->max_error, d);
            if (abs_map)
                abs_map[i] = (float)d;
        }
    r->pixels = (size_t)(region->x1 - region->x0) * (size_t)(region->y1 - region->y0);
    r->rmse = sqrt(sq / (double)r->pixels);
    r->mean_a = sum_a / (double)r->pixels;
    r->mean_b = sum_b / (double)r->pixels;
    r->relative_rmse = r->mean_b > 0 ? r->rmse / r->mean_b : (r->rmse > 0 ? INFINITY : 0);
    r->psnr = r->rmse > 0 ? 20 * log10(peak / r->rmse) : INFINITY;
    return ICG_OK;
}
