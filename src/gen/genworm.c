/* genworm: a worm, a string of varying thickness along a curve, Radiance's
 * `genworm material name 'x(t)' 'y(t)' 'z(t)' 'r(t)' nseg [-e expr] [-f
 * file]`.  The curve for t from 0 to 1 is cut into nseg pieces: a sphere at
 * each of the nseg + 1 points (name.s0 ...) and between them a cylinder
 * where the radius stays the same, else a cone tangent to both spheres
 * (name.c1 ...).  nseg is an expression too. */
#include "gen/gen_internal.h"

#include <math.h>
#include <string.h>

#define PROG "genworm"
#define MAX_SEGMENTS 500000L /* 2 x 500,000 + 1 primitives */
#define SAME_RADIUS 1e-6     /* Radiance's FTINY */

static const char synopsis[] = "genworm material name x(t) y(t) z(t) r(t) nseg [-e expr] [-f file]";

static icg_status usage(const char *msg, const char *word, icg_error *err)
{
    return icg_gen_usage(synopsis, msg, word, err);
}

typedef struct {
    icg_gen_cal g;
    icg_cal_expr f[4]; /* x, y, z, r */
} worm;

static const char *const fname[4] = {"X`SYS", "Y`SYS", "Z`SYS", "R`SYS"};
static const char *const what[4] = {"x(t)", "y(t)", "z(t)", "r(t)"};

static icg_status joint(const char *mat, const char *name, long i, const double p[3], double r,
                        icg_gen_text *out, icg_error *err)
{
    return icg_gen_printf(out, err, "\n%s sphere %s.s%ld\n0\n0\n4 %18.12g %18.12g %18.12g %18.12g\n", mat, name, i,
                          p[0], p[1], p[2], r);
}

static icg_status piece(const char *mat, const char *name, long i, const double lastp[3], double lastr,
                        const double p[3], double r, icg_gen_text *out, icg_error *err)
{
    if (lastr <= r + SAME_RADIUS && lastr >= r - SAME_RADIUS)
        return icg_gen_printf(out, err,
                              "\n%s cylinder %s.c%ld\n0\n0\n7\n%18.12g %18.12g %18.12g\n%18.12g %18.12g %18.12g\n"
                              "%18.12g\n",
                              mat, name, i, lastp[0], lastp[1], lastp[2], p[0], p[1], p[2], r);
    /* the cone touches both spheres: its ends move along the axis by
       r * (lastr - r) / d^2 and its radii shrink by sqrt(1 - (lastr - r)^2 / d^2) */
    double d2 = 0;
    for (int k = 0; k < 3; k++)
        d2 += (p[k] - lastp[k]) * (p[k] - lastp[k]);
    double f = (lastr - r) / d2;
    double v[8];
    for (int k = 0; k < 3; k++) {
        v[k] = lastp[k] + f * lastr * (p[k] - lastp[k]);
        v[3 + k] = p[k] + f * r * (p[k] - lastp[k]);
    }
    f = 1.0 - (lastr - r) * f;
    f = f <= 0.0 ? 0.0 : sqrt(f);
    v[6] = f * lastr;
    v[7] = f * r;
    icg_status st = icg_gen_finite(PROG, v, 8, err);
    if (st)
        return icg_error_set(err, ICG_ERR_INPUT,
                             PROG ": the cone %s.c%ld joins two points at the same place with different radii",
                             name, i);
    return icg_gen_printf(out, err,
                          "\n%s cone %s.c%ld\n0\n0\n8\n%18.12g %18.12g %18.12g\n%18.12g %18.12g %18.12g\n"
                          "%18.12g %18.12g\n",
                          mat, name, i, v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]);
}

static icg_status run(worm *w, int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                      icg_error *err)
{
    icg_status st;
    for (int i = 8; i < argc; i++) {
        bool taken;
        if ((st = icg_gen_cal_option(&w->g, argc, argv, &i, dir, &taken, err)))
            return st;
        if (!taken)
            return usage("unknown option", argv[i], err);
    }
    for (int k = 0; k < 4; k++)
        if ((st = icg_gen_cal_function(&w->g, fname[k], "t", argv[3 + k], what[k], &w->f[k], err)))
            return st;
    icg_cal_expr count;
    long nseg;
    if ((st = icg_gen_cal_compile(&w->g, argv[7], "nseg", &count, err)) || (st = icg_gen_cal_finalize(&w->g, err)) ||
        (st = icg_gen_cal_count(&w->g, count, "the number of segments", argv[7], MAX_SEGMENTS, &nseg, err)))
        return st;
    if ((st = icg_gen_print_command(out, argc, argv, err)))
        return st;
    double lastp[3] = {0, 0, 0}, lastr = 0;
    for (long i = 0; i <= nseg; i++) {
        double t = (double)i / nseg, v[4];
        for (int k = 0; k < 4; k++)
            if ((st = icg_gen_cal_value(&w->g, w->f[k], &t, 1, what[k], &v[k], err)))
                return st;
        if (i && (st = piece(argv[1], argv[2], i, lastp, lastr, v, v[3], out, err)))
            return st;
        if ((st = joint(argv[1], argv[2], i, v, v[3], out, err)))
            return st;
        memcpy(lastp, v, sizeof lastp);
        lastr = v[3];
    }
    return ICG_OK;
}

icg_status icg_gen_genworm(int argc, const char *const *argv, const char *dir, icg_gen_text *out, icg_error *err)
{
    if (argc < 8)
        return usage("needs a material, a name, x(t), y(t), z(t), r(t) and the number of segments", NULL, err);
    worm w;
    icg_status st = icg_gen_cal_open(&w.g, PROG, err);
    if (st)
        return st;
    st = run(&w, argc, argv, dir, out, err);
    icg_gen_cal_close(&w.g);
    return st;
}
