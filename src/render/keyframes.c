/* keyframes.c: the γ rule that picks pass 1's keyframes (DESIGN.md, after
 * thesis Section 5.2.2). Frames are spread evenly over the path's change,
 * where change is the turning and the travel of the camera, each normalised
 * to the whole path, so a path that turns a lot and moves little still gets
 * keyframes where it turns. And `icgrid keyframes`. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/number.h"
#include "render.h"

icg_status icg_keyframes_select(const icg_view *frames, int count, int n, int *picked, int *picked_count,
                                icg_keyframe_table *table, icg_error *err)
{
    if (count < 1 || n < 1)
        return icg_error_set(err, ICG_ERR_INPUT, "keyframes: need at least one frame and N >= 1 (got %d frames, N %d)",
                             count, n);
    icg_keyframe_table own = {NULL, NULL, NULL};
    icg_keyframe_table *t = table ? table : &own;
    bool *used = calloc((size_t)count, sizeof *used);
    if (!table) {
        own.alpha = calloc((size_t)count, sizeof *own.alpha);
        own.beta = calloc((size_t)count, sizeof *own.beta);
        own.cumulative = calloc((size_t)count, sizeof *own.cumulative);
    }
    icg_status st = ICG_OK;
    if (!used || !t->alpha || !t->beta || !t->cumulative)
        st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %d frames", count);
    double sum_a = 0, sum_b = 0;
    for (int i = 1; !st && i < count; i++) {
        const double *p = frames[i - 1].vp, *q = frames[i].vp;
        t->alpha[i] = icg_angle_between(frames[i - 1].vd, frames[i].vd);
        t->beta[i] = sqrt((q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) + (q[2] - p[2]) * (q[2] - p[2]));
        sum_a += t->alpha[i], sum_b += t->beta[i];
    }
    double *c = t->cumulative;
    int m = 0;
    if (!st) {
        t->alpha[0] = t->beta[0] = c[0] = 0;
        for (int i = 1; i < count; i++) /* γ_i = α̂_i + β̂_i; a zero sum makes its term 0 */
            c[i] = c[i - 1] + (sum_a > 0 ? t->alpha[i] / sum_a : 0) + (sum_b > 0 ? t->beta[i] / sum_b : 0);
        for (int k = 0; k < (n < count ? n : 0); k++) {
            double target = (k + 0.5) * c[count - 1] / n;
            int best = -1;
            for (int i = 0; i < count; i++) /* closest unused C_i; ties to the lower index */
                if (!used[i] && (best < 0 || fabs(c[i] - target) < fabs(c[best] - target)))
                    best = i;
            used[best] = true;
        }
        /* in frame order, for the jobs and the reader; N >= F: every frame */
        for (int i = 0; i < count; i++)
            if (n >= count || used[i])
                picked[m++] = i;
    }
    *picked_count = m;
    free(used);
    free(own.alpha);
    free(own.beta);
    free(own.cumulative);
    return st;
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
            if (i + 1 >= argc || !icg_parse_long(argv[i + 1], 1, 1000000, &n))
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
    icg_keyframe_table t = {NULL, NULL, NULL};
    if (!st)
        st = icg_view_file_all(path, &views, &count, &err);
    if (!st && (!(picked = calloc((size_t)count, sizeof *picked)) || !(t.alpha = calloc((size_t)count, sizeof *t.alpha)) ||
                !(t.beta = calloc((size_t)count, sizeof *t.beta)) ||
                !(t.cumulative = calloc((size_t)count, sizeof *t.cumulative))))
        st = icg_error_set(&err, ICG_ERR_NOMEM, "out of memory");
    if (!st)
        st = icg_keyframes_select(views, count, n < count ? (int)n : count, picked, &m, &t, &err);
    if (!st && table) {
        const double *c = t.cumulative;
        printf("# frame alpha_deg beta gamma C keyframe\n");
        for (int i = 0, k = 0; i < count; i++) {
            bool key = k < m && picked[k] == i;
            k += key;
            printf("%d %.6f %.6f %.6f %.6f%s\n", i, t.alpha[i] * 180 / M_PI, t.beta[i], i ? c[i] - c[i - 1] : 0.0, c[i],
                   key ? " *" : "");
        }
    } else if (!st) {
        for (int k = 0; k < m; k++)
            printf("%d\n", picked[k]);
    }
    free(views);
    free(picked);
    free(t.alpha);
    free(t.beta);
    free(t.cumulative);
    if (st) {
        fprintf(stderr, "icgrid keyframes: %s\n", err.message);
        return icg_error_exit_code(st);
    }
    return 0;
}
