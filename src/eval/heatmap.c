/* heatmap.c: a grid of values as a colour-mapped PNG. */
#include <math.h>
#include <stdlib.h>

#include "eval.h"

/* Dark blue through red to pale yellow (sRGB), near "inferno": brightness
 * grows with the value, so the map reads in grey too. */
static const float ramp[][3] = {
    {0.00f, 0.00f, 0.02f}, {0.25f, 0.04f, 0.42f}, {0.62f, 0.15f, 0.40f},
    {0.90f, 0.36f, 0.14f}, {0.98f, 0.70f, 0.10f}, {0.99f, 1.00f, 0.64f},
};
#define RAMP_STEPS ((int)(sizeof ramp / sizeof ramp[0]) - 1)

static float srgb_to_linear(float c)
{
    return c <= 0.04045f ? c / 12.92f : powf((c + 0.055f) / 1.055f, 2.4f);
}

static void colour_of(double v, float rgb[3])
{
    if (isnan(v)) {
        rgb[0] = rgb[1] = rgb[2] = srgb_to_linear(0.5f);
        return;
    }
    double p = (v < 0 ? 0 : v > 1 ? 1 : v) * RAMP_STEPS;
    int i = (int)p < RAMP_STEPS ? (int)p : RAMP_STEPS - 1;
    float f = (float)(p - i);
    for (int k = 0; k < 3; k++) /* the PNG writer applies the sRGB curve */
        rgb[k] = srgb_to_linear(ramp[i][k] + f * (ramp[i + 1][k] - ramp[i][k]));
}

icg_status icg_heatmap_write_to(const double *values, int columns, int rows, int cell, double scale,
                                icg_atomic_file *af, icg_error *err)
{
    if (scale <= 0)
        for (int i = 0; i < columns * rows; i++)
            if (!isnan(values[i]))
                scale = fmax(scale, values[i]);
    if (!(scale > 0))
        scale = 1; /* all zero: the darkest colour everywhere */
    icg_image img;
    icg_status st = icg_image_init(&img, columns * cell, rows * cell, err);
    if (st)
        return st;
    for (int y = 0; y < img.height; y++)
        for (int x = 0; x < img.width; x++)
            colour_of(values[(y / cell) * columns + x / cell] / scale, img.rgb + 3 * ((size_t)y * img.width + x));
    st = icg_image_write_png_to(&img, 0, af, err);
    icg_image_free(&img);
    return st;
}

icg_status icg_heatmap_write(const double *values, int columns, int rows, int cell, double scale,
                             const char *path, icg_error *err)
{
    icg_atomic_file af;
    icg_status st = icg_atomic_open(&af, path, err);
    if (!st)
        st = icg_heatmap_write_to(values, columns, rows, cell, scale, &af, err);
    if (st) {
        icg_atomic_abort(&af);
        return st;
    }
    return icg_atomic_commit(&af, err);
}
