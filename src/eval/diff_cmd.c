/* diff_cmd.c: `icgrid diff`, an image against a reference. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/number.h"
#include "base/path.h"
#include "eval.h"

static void usage(FILE *fp)
{
    fprintf(fp,
            "usage: icgrid diff [options] IMAGE REFERENCE\n\n"
            "How far IMAGE is from REFERENCE, in luminance (0.2126 R + 0.7152 G + 0.0722 B):\n"
            "RMSE, relative RMSE (over the reference's mean luminance), the largest absolute\n"
            "difference and PSNR (peak: the reference's largest luminance). Each image is an\n"
            "OpenEXR file or a Radiance picture (rpict's .hdr or .pic, read as radiance:\n"
            "EXPOSURE= divided out), told apart by content.\n\n"
            "options:\n"
            "  --region X0 Y0 X1 Y1   only pixels x in [X0, X1), y in [Y0, Y1), y = 0 the top row\n"
            "  --heatmap F.png        the absolute difference per pixel as a heat map\n"
            "  --scale S              the difference shown brightest in the heat map (default: the largest)\n"
            "  --clamp L              clamp both images' luminance at L first (e.g. 1: what a display shows, so\n"
            "                         a small overexposed window's aliased edge does not swamp the error)\n"
            "  -h, --help             this help\n");
}

int icg_diff_command(int argc, char **argv)
{
    icg_error err;
    icg_error_clear(&err);
    icg_region region;
    bool has_region = false;
    const char *heatmap = NULL, *files[2];
    double scale = 0, clamp = 0;
    int nfiles = 0;
    icg_status st = ICG_OK;
    for (int i = 1; i < argc && !st; i++) {
        const char *o = argv[i];
        if (!strcmp(o, "-h") || !strcmp(o, "--help")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(o, "--region")) {
            st = icg_region_parse(argv + i + 1, argc - i - 1, &region, &err);
            has_region = true;
            i += 4;
        } else if ((!strcmp(o, "--heatmap") || !strcmp(o, "--scale") || !strcmp(o, "--clamp")) && i + 1 >= argc) {
            st = icg_error_set(&err, ICG_ERR_INPUT, "%s needs a value", o);
        } else if (!strcmp(o, "--heatmap")) {
            heatmap = argv[++i];
        } else if (!strcmp(o, "--clamp")) {
            if (!icg_parse_double(argv[++i], &clamp) || !(clamp > 0))
                st = icg_error_set(&err, ICG_ERR_INPUT, "--clamp: '%s' is not a luminance above 0", argv[i]);
        } else if (!strcmp(o, "--scale")) {
            if (!icg_parse_double(argv[++i], &scale) || !(scale > 0))
                st = icg_error_set(&err, ICG_ERR_INPUT, "--scale: '%s' is not a number above 0", argv[i]);
        } else if (o[0] == '-' && o[1]) {
            st = icg_error_set(&err, ICG_ERR_INPUT, "unknown option '%s' (see icgrid diff --help)", o);
        } else if (nfiles == 2) {
            st = icg_error_set(&err, ICG_ERR_INPUT, "give two images, IMAGE and REFERENCE; '%s' is a third", o);
        } else {
            files[nfiles++] = o;
        }
    }
    if (!st && nfiles != 2)
        st = icg_error_set(&err, ICG_ERR_INPUT, "give two images, IMAGE and REFERENCE");
    if (!st)
        st = icg_path_check_writable(heatmap, "--heatmap", &err);
    icg_image a, b;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    if (!st)
        st = icg_image_read(&a, files[0], &err);
    if (!st)
        st = icg_image_read(&b, files[1], &err);
    if (!st && (a.width != b.width || a.height != b.height))
        st = icg_error_set(&err, ICG_ERR_INPUT, "%s is %dx%d, %s is %dx%d: images must have one size", files[0],
                           a.width, a.height, files[1], b.width, b.height);
    float *map = NULL;
    double *cells = NULL;
    size_t n = (size_t)a.width * (size_t)a.height;
    if (!st && heatmap && (!(map = malloc(n * sizeof *map)) || !(cells = malloc(n * sizeof *cells))))
        st = icg_error_set(&err, ICG_ERR_NOMEM, "out of memory for the heat map");
    icg_diff_result r;
    if (!st)
        st = icg_image_diff(&a, &b, has_region ? &region : NULL, clamp, &r, map, &err);
    if (!st) {
        printf("pixels          %zu\n", r.pixels);
        printf("mean            %.6e %.6e\n", r.mean_a, r.mean_b);
        printf("rmse            %.6e\n", r.rmse);
        printf("relative_rmse   %.6e\n", r.relative_rmse);
        printf("max_error       %.6e\n", r.max_error);
        if (isinf(r.psnr))
            printf("psnr            inf\n");
        else
            printf("psnr            %.3f dB\n", r.psnr);
    }
    if (!st && heatmap) {
        for (size_t i = 0; i < n; i++)
            cells[i] = map[i];
        st = icg_heatmap_write(cells, a.width, a.height, 1, scale, heatmap, &err);
    }
    free(map);
    free(cells);
    if (a.rgb)
        icg_image_free(&a);
    if (b.rgb)
        icg_image_free(&b);
    if (st) {
        fprintf(stderr, "icgrid diff: %s\n", err.message);
        return icg_error_exit_code(st);
    }
    return 0;
}
