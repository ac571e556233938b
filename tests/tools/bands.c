/* bands: the mean luminance of a sphere's image by angle band, so an error of
 * a reflection lobe cannot hide in the average over the sphere. The sphere
 * is centred in a square view from far away (near-orthographic), its radius
 * FRACTION of the image's half-width (default 0.9); a pixel at distance r
 * from the centre sees the sphere where the normal makes the angle asin(r/R)
 * with the view. Bands: centre r/R < 0.5 (0 to 30 degrees), middle 0.5 to
 * 0.85 (to 58), rim 0.85 to 0.96 (to 74; the last pixels are left out, half
 * sphere and half background). Prints "centre C middle M rim R". */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "image/image.h"

int main(int argc, char **argv)
{
    if (argc != 2 && argc != 3) {
        fprintf(stderr, "usage: bands IMAGE [FRACTION]\n");
        return 2;
    }
    double fraction = argc == 3 ? atof(argv[2]) : 0.9;
    if (!(fraction > 0 && fraction <= 1)) {
        fprintf(stderr, "bands: FRACTION must be in (0, 1], got %s\n", argv[2]);
        return 2;
    }
    icg_image img;
    icg_error err;
    if (icg_image_read(&img, argv[1], &err) != ICG_OK) {
        fprintf(stderr, "bands: %s\n", err.message);
        return 1;
    }
    const double edge[4] = {0, 0.5, 0.85, 0.96};
    double sum[3] = {0, 0, 0};
    long count[3] = {0, 0, 0};
    double cx = img.width / 2.0, cy = img.height / 2.0, radius = fraction * img.width / 2.0;
    for (int y = 0; y < img.height; y++)
        for (int x = 0; x < img.width; x++) {
            double rho = hypot(x + 0.5 - cx, y + 0.5 - cy) / radius;
            for (int b = 0; b < 3; b++)
                if (rho >= edge[b] && rho < edge[b + 1]) {
                    sum[b] += icg_luminance(img.rgb + 3 * ((size_t)y * img.width + x));
                    count[b]++;
                }
        }
    icg_image_free(&img);
    if (!count[0] || !count[1] || !count[2]) {
        fprintf(stderr, "bands: %s is too small for three bands\n", argv[1]);
        return 1;
    }
    printf("centre %.6g middle %.6g rim %.6g\n", sum[0] / count[0], sum[1] / count[1], sum[2] / count[2]);
    return 0;
}
