/* imgcmp: compares an icgrid EXR frame with a reference: another EXR, or a
 * Radiance picture converted to raw floats (`pvalue -h -H -df -o pic.hdr >
 * pic.raw`, top row first). Prints the mean luminance of both, their ratio
 * and the per-pixel relative RMSE (RMSE of luminance over the reference's
 * mean luminance), and both images' largest luminance. With --clamp X, pixels where either image is brighter
 * than X, and their eight neighbours, are left out (a visible light and its
 * edges, whose anti-aliasing differs between sample counts, would swamp
 * the error of the rest). */
#include <string.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "image/image.h"

static int compare(icg_image *img, FILE *fp, const char *name);

static double clamp_at = INFINITY;

int main(int argc, char **argv)
{
    if (argc == 5 && !strcmp(argv[1], "--clamp")) {
        clamp_at = atof(argv[2]);
        argv += 2;
        argc -= 2;
    }
    if (argc != 3) {
        fprintf(stderr, "usage: imgcmp [--clamp X] ICGRID.exr REFERENCE.exr|RADIANCE.raw\n");
        return 2;
    }
    icg_error err;
    icg_image img;
    if (icg_image_read_exr(&img, argv[1], &err)) {
        fprintf(stderr, "imgcmp: %s\n", err.message);
        return 2;
    }
    size_t n = (size_t)img.width * (size_t)img.height;
    size_t len = strlen(argv[2]);
    if (len > 4 && !strcmp(argv[2] + len - 4, ".exr")) {
        icg_image other;
        if (icg_image_read_exr(&other, argv[2], &err)) {
            fprintf(stderr, "imgcmp: %s\n", err.message);
            icg_image_free(&img);
            return 2;
        }
        if (other.width != img.width || other.height != img.height) {
            fprintf(stderr, "imgcmp: %s is %dx%d, %s is %dx%d\n", argv[1], img.width, img.height, argv[2],
                    other.width, other.height);
            icg_image_free(&img);
            icg_image_free(&other);
            return 2;
        }
        FILE *tmp = tmpfile();
        if (tmp) { /* the same path as a raw file: one comparison below */
            fwrite(other.rgb, sizeof(float), n * 3, tmp);
            rewind(tmp);
        }
        icg_image_free(&other);
        return tmp ? compare(&img, tmp, argv[2]) : 2;
    }
    FILE *fp = fopen(argv[2], "rb");
    if (!fp) {
        fprintf(stderr, "imgcmp: %s: cannot open\n", argv[2]);
        icg_image_free(&img);
        return 2;
    }
    return compare(&img, fp, argv[2]);
}

static int compare(icg_image *img, FILE *fp, const char *name)
{
    size_t n = (size_t)img->width * (size_t)img->height;
    float *ref = malloc(n * 3 * sizeof(float));
    size_t got = ref ? fread(ref, sizeof(float), n * 3 + 1, fp) : 0;
    fclose(fp);
    if (got != n * 3) {
        fprintf(stderr, "imgcmp: %s: expected %zu floats (%dx%d RGB), got %zu\n", name, n * 3, img->width,
                img->height, got);
        free(ref);
        icg_image_free(img);
        return 2;
    }
    unsigned char *skip = calloc(n, 1);
    if (!skip) {
        free(ref);
        icg_image_free(img);
        return 2;
    }
    int w = img->width, h = img->height;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * (size_t)w + (size_t)x;
            if (icg_luminance(img->rgb + 3 * i) <= clamp_at && icg_luminance(ref + 3 * i) <= clamp_at)
                continue;
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++)
                    if (y + dy >= 0 && y + dy < h && x + dx >= 0 && x + dx < w)
                        skip[(size_t)(y + dy) * (size_t)w + (size_t)(x + dx)] = 1;
        }
    double sa = 0, sb = 0, se = 0, xa = 0, xb = 0;
    size_t used = 0;
    for (size_t i = 0; i < n; i++) {
        double a = icg_luminance(img->rgb + 3 * i), b = icg_luminance(ref + 3 * i);
        if (skip[i])
            continue;
        sa += a;
        sb += b;
        se += (a - b) * (a - b);
        xa = a > xa ? a : xa;
        xb = b > xb ? b : xb;
        used++;
    }
    n = used ? used : 1;
    double ma = sa / (double)n, mb = sb / (double)n;
    printf("icgrid_mean %.6g reference_mean %.6g ratio %.4f rel_rmse %.4f icgrid_max %.6g reference_max %.6g\n", ma,
           mb, ma / mb, sqrt(se / (double)n) / mb, xa, xb);
    free(skip);
    free(ref);
    icg_image_free(img);
    return 0;
}
