/* path.c: camera paths from a few key views. Positions follow a centripetal
 * Catmull-Rom spline (Yuksel et al. 2011: no cusps or self-intersections
 * between keys, unlike the uniform one); view directions, up vectors and
 * fields of view follow the same spline and knots, directions and ups
 * renormalised, so they turn smoothly (C1) with the motion. The spline is
 * then resampled at constant speed by a dense table of path length. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "render.h"

enum { VALUES = 15, STEPS = 512 }; /* vp, dir, vu, vh, vv, vs, vl, vo, va; table steps per segment */

static double len3(const double *a) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

double icg_angle_between(const double a[3], const double b[3])
{
    double c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (len3(a) * len3(b));
    return acos(c > 1 ? 1 : c < -1 ? -1 : c);
}

static void to_values(const icg_view *v, double x[VALUES])
{
    double d = len3(v->vd), u = len3(v->vu);
    for (int k = 0; k < 3; k++) {
        x[k] = v->vp[k];
        x[3 + k] = v->vd[k] / d;
        x[6 + k] = v->vu[k] / u;
    }
    x[9] = v->vh, x[10] = v->vv, x[11] = v->vs, x[12] = v->vl, x[13] = v->vo, x[14] = v->va;
}

static void to_view(const double x[VALUES], icg_view_type type, icg_view *v)
{
    icg_view_default(v);
    v->type = type;
    double d = len3(x + 3), u = len3(x + 6);
    for (int k = 0; k < 3; k++) {
        v->vp[k] = x[k];
        v->vd[k] = x[3 + k] / d;
        v->vu[k] = x[6 + k] / u;
    }
    v->vh = x[9], v->vv = x[10], v->vs = x[11], v->vl = x[12], v->vo = fmax(x[13], 0), v->va = fmax(x[14], 0);
}

typedef struct {
    int count;          /* key views */
    double (*x)[VALUES]; /* count + 2: a mirrored phantom key at each end */
    double *t;          /* count + 2 knots */
    double turn_weight; /* metres per radian in the path measure */
} spline;

/* Barry and Goldman's pyramid: the Catmull-Rom value at t in [t1, t2]. */
static void eval_segment(const spline *s, int seg, double u, double out[VALUES])
{
    const double *p0 = s->x[seg], *p1 = s->x[seg + 1], *p2 = s->x[seg + 2], *p3 = s->x[seg + 3];
    double t0 = s->t[seg], t1 = s->t[seg + 1], t2 = s->t[seg + 2], t3 = s->t[seg + 3];
    double t = t1 + u * (t2 - t1);
    for (int k = 0; k < VALUES; k++) {
        double a1 = ((t1 - t) * p0[k] + (t - t0) * p1[k]) / (t1 - t0);
        double a2 = ((t2 - t) * p1[k] + (t - t1) * p2[k]) / (t2 - t1);
        double a3 = ((t3 - t) * p2[k] + (t - t2) * p3[k]) / (t3 - t2);
        double b1 = ((t2 - t) * a1 + (t - t0) * a2) / (t2 - t0);
        double b2 = ((t3 - t) * a2 + (t - t1) * a3) / (t3 - t1);
        out[k] = ((t2 - t) * b1 + (t - t1) * b2) / (t2 - t1);
    }
}

/* How far the camera goes between two states: metres plus weighted turning. */
static double measure(const spline *s, const double *a, const double *b)
{
    double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    return len3(d) + s->turn_weight * icg_angle_between(a + 3, b + 3);
}

static icg_status build_spline(spline *s, const icg_view *keys, int n, double turn_weight, icg_error *err)
{
    s->count = n;
    s->x = calloc((size_t)n + 2, sizeof *s->x);
    s->t = calloc((size_t)n + 2, sizeof *s->t);
    if (!s->x || !s->t)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %d key views", n);
    for (int i = 0; i < n; i++)
        to_values(&keys[i], s->x[i + 1]);
    double travel = 0;
    for (int i = 0; i + 1 < n; i++) {
        double d[3] = {s->x[i + 2][0] - s->x[i + 1][0], s->x[i + 2][1] - s->x[i + 1][1], s->x[i + 2][2] - s->x[i + 1][2]};
        travel += len3(d);
        double turn = icg_angle_between(s->x[i + 1] + 3, s->x[i + 2] + 3) * 180 / M_PI;
        if (turn > 150)
            return icg_error_set(err, ICG_ERR_INPUT,
                                 "key views %d and %d turn by %.0f degrees: at most 150 between two keys (add a key between them)",
                                 i + 1, i + 2, turn);
    }
    /* a camera that only turns in place moves at constant angular speed */
    s->turn_weight = travel == 0 && turn_weight == 0 ? 1.0 : turn_weight;
    for (int i = 0; i + 1 < n; i++) {
        double d = measure(s, s->x[i + 1], s->x[i + 2]);
        if (!(d > 1e-9))
            return icg_error_set(err, ICG_ERR_INPUT,
                                 "key views %d and %d are at the same place%s", i + 1, i + 2,
                                 s->turn_weight > 0 ? " and look the same way"
                                                    : "; to turn in place on a moving path give --turn-weight (metres per radian)");
        s->t[i + 2] = s->t[i + 1] + sqrt(d); /* centripetal knots */
    }
    /* phantom end keys mirror their neighbours, so the ends run straight */
    for (int k = 0; k < VALUES; k++) {
        s->x[0][k] = 2 * s->x[1][k] - s->x[2][k];
        s->x[n + 1][k] = 2 * s->x[n][k] - s->x[n - 1][k];
    }
    s->t[0] = s->t[1] - (s->t[2] - s->t[1]);
    s->t[n + 1] = s->t[n] + (s->t[n] - s->t[n - 1]);
    return ICG_OK;
}

icg_status icg_path_make(const icg_view *keys, int key_count, const icg_path_options *opt, icg_view **frames,
                         int *frame_count, icg_error *err)
{
    *frames = NULL;
    *frame_count = 0;
    if (key_count < 2)
        return icg_error_set(err, ICG_ERR_INPUT, "a camera path needs at least 2 key views, got %d", key_count);
    if (opt->frames == 1 || opt->frames < 0 || (opt->frames == 0 && !(opt->speed > 0)))
        return icg_error_set(err, ICG_ERR_INPUT, "give --frames N (at least 2) or --speed V (greater than 0)");
    for (int i = 1; i < key_count; i++)
        if (keys[i].type != keys[0].type)
            return icg_error_set(err, ICG_ERR_INPUT, "key views 1 and %d have different view types (-vt%c, -vt%c): a path keeps one",
                                 i + 1, (char)keys[0].type, (char)keys[i].type);
    spline s;
    memset(&s, 0, sizeof s);
    double *table = NULL;
    icg_view *out = NULL;
    icg_status st = build_spline(&s, keys, key_count, opt->turn_weight, err);
    int segments = key_count - 1;
    if (!st && !(table = malloc(((size_t)segments * STEPS + 1) * sizeof *table)))
        st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the path table");
    int n = opt->frames;
    if (!st) {
        /* cumulative measure at STEPS points per segment */
        double prev[VALUES], cur[VALUES];
        memcpy(prev, s.x[1], sizeof prev);
        table[0] = 0;
        for (int seg = 0; seg < segments; seg++)
            for (int j = 1; j <= STEPS; j++) {
                eval_segment(&s, seg, (double)j / STEPS, cur);
                int i = seg * STEPS + j;
                table[i] = table[i - 1] + measure(&s, prev, cur);
                memcpy(prev, cur, sizeof prev);
            }
        double total = table[segments * STEPS];
        if (n == 0) {
            double wanted = floor(total / opt->speed + 0.5) + 1;
            if (wanted > 1e6)
                st = icg_error_set(err, ICG_ERR_INPUT, "--speed %g makes %.0f frames of a path %g long: at most 10^6",
                                   opt->speed, wanted, total);
            n = wanted < 2 ? 2 : (int)wanted;
        } else if (n > 1000000) {
            st = icg_error_set(err, ICG_ERR_INPUT, "--frames %d: at most 10^6", n);
        }
        if (!st && !(out = calloc((size_t)n, sizeof *out)))
            st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %d frames", n);
        int lo = 0;
        for (int f = 0; !st && f < n; f++) {
            double target = total * f / (n - 1), x[VALUES];
            while (lo < segments * STEPS - 1 && table[lo + 1] < target)
                lo++;
            double step = table[lo + 1] - table[lo];
            double frac = step > 0 ? (target - table[lo]) / step : 0;
            frac = frac < 0 ? 0 : frac > 1 ? 1 : frac;
            int seg = lo / STEPS;
            eval_segment(&s, seg, ((lo % STEPS) + frac) / STEPS, x);
            if (f == 0 || f == n - 1) /* the ends are the key views exactly */
                memcpy(x, s.x[f == 0 ? 1 : key_count], sizeof x);
            to_view(x, keys[0].type, &out[f]);
            if (!(len3(x + 3) > 1e-6) || !(len3(x + 6) > 1e-6))
                st = icg_error_set(err, ICG_ERR_INPUT, "the view direction vanishes near frame %d: add key views where the path turns", f);
            else
                st = icg_view_setup(&out[f], err);
        }
    }
    free(s.x);
    free(s.t);
    free(table);
    if (st) {
        free(out);
        return st;
    }
    *frames = out;
    *frame_count = n;
    return ICG_OK;
}
