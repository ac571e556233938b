/* keyframes.c: the γ rule that picks pass 1's keyframes (DESIGN.md, after
 * thesis Section 5.2.2). Frames are spread evenly over the path's change,
 * where change is the turning and the travel of the camera, each normalised
 * to the whole path, so a path that turns a lot and moves little still gets
 * keyframes where it turns. And `icgrid keyframes`. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render.h"

static double angle_between(const double *a, const double *b)
{
    double c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) /
               (sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) * sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]));
    return acos(c > 1 ? 1 : c < -1 ? -1 : c);
}

icg_status icg_keyframes_select(const icg_view *frames, int count, int n, int *picked, int *picked_count,
                                double *cumulative, icg_error *err)
{
    if (count < 1 || n < 1)
        return icg_error_set(err, ICG_ERR_INPUT, "keyframes: need at least one frame and N >= 1 (got %d frames, N %d)",
                             count, n);
    double *alpha = calloc((size_t)count, sizeof *alpha), *beta = calloc((size_t)count, sizeof *beta);
    double *c = cumulative ? cumulative : calloc((size_t)count, sizeof *c);
    if (!alpha || !beta || !c) {
        free(alpha);
        free(beta);
        if (!cumulative)
            free(c);
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %d frames", count);
    }
    double sum_a = 0, sum_b = 0;
    for (int i = 1; i < count; i++) {
        const double *p = frames[i - 1].vp, *q = frames[i].vp;
        alpha[i] = angle_between(frames[i - 1].vd, frames[i].vd);
        beta[i] = sqrt((q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) + (q[2] - p[2]) * (q[2] - p[2]));
        sum_a += alpha[i], sum_b += beta[i];
    }
    c[0] = 0;
    for (int i = 1; i < count; i++) /* γ_i = α̂_i + β̂_i; a zero sum makes its term 0 */
        c[i] = c[i - 1] + (sum_a > 0 ? alpha[i] / sum_a : 0) + (sum_b > 0 ? beta[i] / sum_b : 0);
    int m = 0;
    if (n >= count) { /* every frame */
        for (int i = 0; i < count; i++)
            picked[m++] = i;
    } else {
        double total = c[count - 1];
        bool *used = calloc((size_t)count, sizeof *used);
        if (!used) {
            free(alpha);
            free(beta);
            if (!cumulative)
                free(c);
            return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %d frames", count);
        }
        for (int k = 0; k < n; k++) {
            double target = (k + 0.5) * total / n;
            int best = -1;
            for (int i = 0; i < count; i++) /* closest unused C_i; ties to the lower index */
                if (!used[i] && (best < 0 || fabs(c[i] - target) < fabs(c[best] - target)))
                    best = i;
            used[best] = true;
            picked[m++] = best;
        }
        free(used);
        /* in frame order, for the jobs and the reader */
        for (int i = 1; i < m; i++)
            for (int j = i; j > 0 && picked[j - 1] > picked[j]; j--) {
                int t = picked[j];
                picked[j] = picked[j - 1];
                picked[j - 1] = t;
            }
    }
    *picked_count = m;
    free(alpha);
    free(beta);
    if (!cumulative)
        free(c);
    return ICG_OK;
}

static void usage(FILE *fp)
{
    fprintf(fp, "usage: icgrid keyframes -n N [--table] PATH.vf\n\n"
                "Picks N keyframes of a camera path for pass 1 by the γ rule (docs/PIPELINE.md):\n"
                "frames spread evenly over the path's cumulative change, the turning and the\n"
                "travel between frames each normalised to the whole path. Prints the frame\n"
                "indices (0 = first view line), one a line, in frame order; N >= frames picks\n"
                "every frame.\n\noptions:\n"
                "  -n N        keyframes to pick (at least 1)\n"
                "  --table     print alpha (degrees), beta, gamma and the cumulative sum C of\n"
                "              every frame, and mark the keyframes\n"
                "  -h, --help  this help\n");
}

int icg_keyframes_command(int argc, char **argv)
{
    icg_error err;
    icg_error_clear(&err);
    long n = 0;
    bool table = false;
    const char *path = NULL;
    icg_status st = ICG_OK;
    for (int i = 1; i < argc && !st; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(argv[i], "--table")) {
            table = true;
        } else if (!strcmp(argv[i], "-n")) {
            char *end;
            errno = 0;
            n = i + 1 < argc ? strtol(argv[i + 1], &end, 10) : 0;
            if (i + 1 >= argc || *end || errno || n < 1 || n > 1000000)
                st = icg_error_set(&err, ICG_ERR_INPUT, "-n needs a keyframe count from 1 to 10^6");
            i++;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            st = icg_error_set(&err, ICG_ERR_INPUT, "unknown option '%s' (see icgrid keyframes --help)", argv[i]);
        } else if (path) {
            st = icg_error_set(&err, ICG_ERR_INPUT, "give one camera path, got '%s' and '%s'", path, argv[i]);
        } else {
            path = argv[i];
        }
    }
    if (!st && !path)
        st = icg_error_set(&err, ICG_ERR_INPUT, "no camera path given (PATH.vf)");
    if (!st && n == 0)
        st = icg_error_set(&err, ICG_ERR_INPUT, "give the number of keyframes: -n N");
    icg_view *views = NULL;
    int count = 0, m = 0;
    int *picked = NULL;
    double *c = NULL;
    if (!st)
        st = icg_view_file_all(path, &views, &count, &err);
    if (!st && (!(picked = calloc((size_t)count, sizeof *picked)) || !(c = calloc((size_t)count, sizeof *c))))
        st = icg_error_set(&err, ICG_ERR_NOMEM, "out of memory");
    if (!st)
        st = icg_keyframes_select(views, count, n < count ? (int)n : count, picked, &m, c, &err);
    if (!st && table) {
        printf("# frame alpha_deg beta gamma C keyframe\n");
        for (int i = 0, k = 0; i < count; i++) {
            double a = i ? angle_between(views[i - 1].vd, views[i].vd) * 180 / M_PI : 0;
            const double *p = views[i ? i - 1 : 0].vp, *q = views[i].vp;
            double b = sqrt((q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) + (q[2] - p[2]) * (q[2] - p[2]));
            bool key = k < m && picked[k] == i;
            k += key;
            printf("%d %.6f %.6f %.6f %.6f%s\n", i, a, b, i ? c[i] - c[i - 1] : 0.0, c[i], key ? " *" : "");
        }
    } else if (!st) {
        for (int k = 0; k < m; k++)
            printf("%d\n", picked[k]);
    }
    free(views);
    free(picked);
    free(c);
    if (st) {
        fprintf(stderr, "icgrid keyframes: %s\n", err.message);
        return icg_error_exit_code(st);
    }
    return 0;
}
