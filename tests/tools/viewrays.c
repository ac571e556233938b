/* viewrays: icgrid's camera rays, to check them against Radiance's vwrays.
 *
 *   viewrays [-d] [-fa|-ff] [--compare RAYS.ff] [-x W] [-y H] [-pa A]
 *            [view options and -vf FILE, applied in order]
 *
 * Sizes the image as rpict does (-x, -y maxima, default 512, and -pa,
 * default 1; 0 keeps both), then writes one ray per pixel, top row first,
 * left to right, through each pixel's centre, as vwrays does: origin and
 * direction, six numbers, a direction scaled by the distance to the aft
 * clipping plane when there is one, and all zeros where the view has no
 * ray. -ff writes floats (vwrays -ff), -fa text (the default); -d prints
 * only "-x W -y H". With --compare, the rays are not written but compared
 * with vwrays -ff's for the same options: prints the largest difference and
 * how many pixels differ in having a ray, and exits 1 when a number differs
 * by more than --tolerance (default 1e-5, relative above 1) or a pixel has a
 * ray in one and not the other. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/number.h"
#include "render/render.h"

static int usage(void)
{
    fprintf(stderr, "usage: viewrays [-d] [-fa|-ff] [--compare RAYS.ff] [--tolerance T] [-x W] [-y H] [-pa A] "
                    "[-vt? -vp ... -vf FILE ...]\n");
    return 2;
}

static int fail(const char *message)
{
    fprintf(stderr, "viewrays: %s\n", message);
    return 2;
}

/* The ray of pixel (px, py), py counted from the top, as vwrays writes it. */
static void pixel_ray(const icg_view *v, int w, int h, int px, int py, float out[6])
{
    double org[3], dir[3], tmax;
    bool ok = icg_view_ray(v, (px + 0.5) / w, (h - 1 - py + 0.5) / h, org, dir, &tmax);
    double scale = ok && isfinite(tmax) ? tmax : 1;
    for (int k = 0; k < 3; k++) {
        out[k] = ok ? (float)org[k] : 0.0f;
        out[3 + k] = ok ? (float)(dir[k] * scale) : 0.0f;
    }
}

static bool has_ray(const float r[6]) { return r[3] != 0 || r[4] != 0 || r[5] != 0; }

static int compare(const icg_view *v, int w, int h, const char *path, double tolerance)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        fprintf(stderr, "viewrays: cannot open %s\n", path);
        return 2;
    }
    double worst = 0;
    long differ = 0, missing = 0, worst_pixel = -1;
    int status = 0;
    for (int py = 0; py < h && !status; py++)
        for (int px = 0; px < w; px++) {
            float ours[6], theirs[6];
            if (fread(theirs, sizeof theirs[0], 6, fp) != 6) {
                fprintf(stderr, "viewrays: %s ends at pixel (%d, %d) of %dx%d\n", path, px, py, w, h);
                status = 2;
                break;
            }
            pixel_ray(v, w, h, px, py, ours);
            if (has_ray(ours) != has_ray(theirs)) {
                if (missing++ < 5)
                    fprintf(stderr, "viewrays: pixel (%d, %d): %s ray, vwrays %s\n", px, py,
                            has_ray(ours) ? "a" : "no", has_ray(theirs) ? "has one" : "none");
                continue;
            }
            for (int k = 0; k < 6; k++) {
                double d = fabs((double)ours[k] - theirs[k]) / fmax(1.0, fabs((double)theirs[k]));
                if (d > worst) {
                    worst = d;
                    worst_pixel = (long)py * w + px;
                }
                if (d > tolerance && differ++ < 5)
                    fprintf(stderr, "viewrays: pixel (%d, %d) number %d: %.7g, vwrays %.7g\n", px, py, k,
                            ours[k], theirs[k]);
            }
        }
    if (!status && fgetc(fp) != EOF) {
        fprintf(stderr, "viewrays: %s has more than %dx%d rays\n", path, w, h);
        status = 2;
    }
    fclose(fp);
    if (status)
        return status;
    printf("%dx%d rays: largest difference %.3g (pixel %ld), %ld numbers above %g, %ld pixels with a ray in one only\n",
           w, h, worst, worst_pixel, differ, tolerance, missing);
    return differ || missing ? 1 : 0;
}

int main(int argc, char **argv)
{
    icg_view v;
    icg_view_default(&v);
    icg_error err;
    icg_error_clear(&err);
    long x = 512, y = 512;
    double pa = 1, tolerance = 1e-5;
    int dims = 0, binary = 0;
    const char *against = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        bool more = i + 1 < argc;
        if (!strcmp(a, "-d")) {
            dims = 1;
        } else if (!strcmp(a, "-fa") || !strcmp(a, "-ff")) {
            binary = a[2] == 'f';
        } else if (!strcmp(a, "--compare") && more) {
            against = argv[++i];
        } else if (!strcmp(a, "--tolerance") && more) {
            if (!icg_parse_double(argv[++i], &tolerance) || tolerance < 0)
                return fail("--tolerance needs a number from 0");
        } else if ((!strcmp(a, "-x") || !strcmp(a, "-y")) && more) {
            if (!icg_parse_long(argv[++i], 1, 100000, a[1] == 'x' ? &x : &y))
                return fail("-x and -y need sizes from 1 to 100000");
        } else if (!strcmp(a, "-pa") && more) {
            if (!icg_parse_double(argv[++i], &pa) || pa < 0)
                return fail("-pa needs a pixel aspect from 0");
        } else if (!strcmp(a, "-vf") && more) {
            if (icg_view_file(&v, argv[++i], ICG_VIEW_ALL_LINES, NULL, &err))
                return fail(err.message);
        } else {
            icg_status st;
            if (!icg_view_option(&v, argc, argv, &i, &err, &st))
                return usage();
            if (st)
                return fail(err.message);
        }
    }
    if (icg_view_setup(&v, &err))
        return fail(err.message);
    int w, h;
    icg_view_image_size(&v, (int)x, (int)y, pa, &w, &h);
    if (dims) {
        printf("-x %d -y %d\n", w, h);
        return 0;
    }
    if (against)
        return compare(&v, w, h, against, tolerance);
    for (int py = 0; py < h; py++)
        for (int px = 0; px < w; px++) {
            float r[6];
            pixel_ray(&v, w, h, px, py, r);
            if (binary)
                fwrite(r, sizeof r[0], 6, stdout);
            else
                printf("%.5e %.5e %.5e %.5e %.5e %.5e\n", r[0], r[1], r[2], r[3], r[4], r[5]);
        }
    return ferror(stdout) ? 2 : 0;
}
