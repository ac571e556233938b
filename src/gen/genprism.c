/* genprism: a prism, Radiance's `genprism mat name { N x1 y1 ... xN yN |
 * vfile } [-l lx ly lz] [-r radius] [-c] [-e]`: the polygon of N points in
 * the xy plane (from the arguments or a file of x y pairs) extruded along
 * the vector -l (default 0 0 1).  -r rounds the edges with cylinders and
 * spheres, -c treats the polygon as closed already (no side from the last
 * point back to the first), -e leaves out the ends. */
#include "base/input.h"
#include "gen/gen_internal.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/path.h"

#define FTINY 1e-6
#define MAX_VERTS 1000000 /* Radiance stops at 1024; a generous bound against runaway files */

typedef struct {
    const char *mat, *name;
    double (*v)[2];    /* the points */
    double (*u)[2];    /* unit vector along each side, from point i back to point i-1 */
    double *a;         /* how far each corner is trimmed by the rounding, signed by its turn */
    int n;
    double l[3];       /* extrusion vector */
    int ldir;          /* sign of l[2] */
    double llen;
    double crad;       /* rounding radius, signed by ldir */
    bool ends, complete;
} prism;

static icg_status grow(prism *p, int need, int *cap, icg_error *err)
{
    if (need <= *cap)
        return ICG_OK;
    int c = *cap ? 2 * *cap : 64;
    while (c < need)
        c *= 2;
    double(*v)[2] = realloc(p->v, (size_t)c * sizeof *v);
    if (!v)
        return icg_error_set(err, ICG_ERR_NOMEM, "genprism: out of memory for %d points", c);
    p->v = v;
    *cap = c;
    return ICG_OK;
}

/* x y pairs from a file, as many as parse; the first word that is no
 * number ends the list, as in Radiance. */
static icg_status read_points(prism *p, const char *file, const char *dir, icg_error *err)
{
    char path[4096];
    icg_status st = icg_path_join(dir ? dir : "", file, path, sizeof path, err);
    if (st)
        return icg_error_prefix(err, "genprism: ");
    FILE *fp;
    if (icg_input_open(path, "r", "point file", &fp, NULL, err))
        return icg_error_prefix(err, "genprism: ");
    int cap = 0;
    char word[2][128];
    for (;;) {
        if (fscanf(fp, "%127s %127s", word[0], word[1]) != 2)
            break;
        double x, y;
        char *end;
        x = strtod(word[0], &end);
        if (*end || !isfinite(x))
            break;
        y = strtod(word[1], &end);
        if (*end || !isfinite(y))
            break;
        if (p->n >= MAX_VERTS) {
            fclose(fp);
            return icg_error_set(err, ICG_ERR_INPUT, "genprism: %s: more than %d points", path, MAX_VERTS);
        }
        if ((st = grow(p, p->n + 1, &cap, err))) {
            fclose(fp);
            return st;
        }
        p->v[p->n][0] = x;
        p->v[p->n][1] = y;
        p->n++;
    }
    bool bad = ferror(fp);
    fclose(fp);
    if (bad)
        return icg_error_set(err, ICG_ERR_IO, "genprism: cannot read the point file %s", path);
    return ICG_OK;
}

static icg_status pt(icg_gen_text *out, icg_error *err, double x, double y, double z)
{
    const double v[3] = {x, y, z};
    icg_status st = icg_gen_finite("genprism", v, 3, err);
    if (st)
        return st;
    return icg_gen_printf(out, err, "\t%18.12g\t%18.12g\t%18.12g\n", x, y, z);
}

static icg_status side(const prism *p, int n0, int n1, icg_gen_text *out, icg_error *err)
{
    icg_status st = icg_gen_printf(out, err, "\n%s polygon %s.%d\n0\n0\n12\n", p->mat, p->name, n0 + 1);
    if (!st)
        st = pt(out, err, p->v[n0][0], p->v[n0][1], 0.0);
    if (!st)
        st = pt(out, err, p->v[n0][0] + p->l[0], p->v[n0][1] + p->l[1], p->l[2]);
    if (!st)
        st = pt(out, err, p->v[n1][0] + p->l[0], p->v[n1][1] + p->l[1], p->l[2]);
    if (!st)
        st = pt(out, err, p->v[n1][0], p->v[n1][1], 0.0);
    return st;
}

/* A side of the rounded prism, set in by the radius, and the cylinder along
 * its far corner when that corner turns outward. */
static icg_status rside(const prism *p, int n0, int n1, icg_gen_text *out, icg_error *err)
{
    const double *u = p->u[n1], cr = p->crad;
    double t[3] = {0., 0., 0.};
    /* offset that tilts the side's inset along the slanted extrusion */
    double s = p->ldir * (p->l[1] * u[0] - p->l[0] * u[1]) / p->llen;
    if (s < -FTINY || s > FTINY) {
        double c = sqrt(1. - s * s);
        t[0] = (c - 1.) * u[1];
        t[1] = (1. - c) * u[0];
        t[2] = s;
    }
    const double *v0 = p->v[n0], *v1 = p->v[n1], *l = p->l, a0 = p->a[n0], a1 = p->a[n1];
    icg_status st = icg_gen_printf(out, err, "\n%s polygon %s.%d\n0\n0\n12\n", p->mat, p->name, n0 + 1);
    if (!st)
        st = pt(out, err, v0[0] + cr * (t[0] - a0 * u[0]), v0[1] + cr * (t[1] - a0 * u[1]), cr * (t[2] + 1.));
    if (!st)
        st = pt(out, err, v0[0] + l[0] + cr * (t[0] - a0 * u[0]), v0[1] + l[1] + cr * (t[1] - a0 * u[1]),
                l[2] + cr * (t[2] - 1.));
    if (!st)
        st = pt(out, err, v1[0] + l[0] + cr * (t[0] + a1 * u[0]), v1[1] + l[1] + cr * (t[1] + a1 * u[1]),
                l[2] + cr * (t[2] - 1.));
    if (!st)
        st = pt(out, err, v1[0] + cr * (t[0] + a1 * u[0]), v1[1] + cr * (t[1] + a1 * u[1]), cr * (t[2] + 1.));
    if (st || p->ldir * a1 < 0.)
        return st;
    st = icg_gen_printf(out, err, "\n%s cylinder %s.e%d\n0\n0\n7\n", p->mat, p->name, n0 + 1);
    if (!st)
        st = pt(out, err, v1[0] + cr * (a1 * u[0] - u[1]), v1[1] + cr * (a1 * u[1] + u[0]), cr);
    if (!st)
        st = pt(out, err, v1[0] + l[0] + cr * (a1 * u[0] - u[1]), v1[1] + l[1] + cr * (a1 * u[1] + u[0]),
                l[2] - cr);
    if (!st)
        st = icg_gen_printf(out, err, "\t%18.12g\n", p->ldir * cr);
    return st;
}

/* The unit side vectors and the corners' trims; fails on a side of no
 * length or two sides folding back on each other. */
static icg_status rounding(prism *p, icg_error *err)
{
    p->u = malloc((size_t)p->n * sizeof *p->u);
    p->a = malloc((size_t)p->n * sizeof *p->a);
    if (!p->u || !p->a)
        return icg_error_set(err, ICG_ERR_NOMEM, "genprism: out of memory");
    const double *v0 = p->v[p->n - 1];
    for (int i = 0; i < p->n; i++) {
        const double *v1 = p->v[i];
        p->u[i][0] = v0[0] - v1[0];
        p->u[i][1] = v0[1] - v1[1];
        double l = sqrt(p->u[i][0] * p->u[i][0] + p->u[i][1] * p->u[i][1]);
        if (l <= FTINY)
            return icg_error_set(err, ICG_ERR_INPUT,
                                 "genprism: degenerate side in prism (points %d and %d coincide)",
                                 i == 0 ? p->n : i, i + 1);
        p->u[i][0] /= l;
        p->u[i][1] /= l;
        v0 = v1;
    }
    const double *w1 = p->u[0];
    for (int i = p->n; i--;) {
        const double *w0 = p->u[i];
        double l = w0[0] * w1[0] + w0[1] * w1[1];
        if (1 + l <= FTINY)
            return icg_error_set(err, ICG_ERR_INPUT, "genprism: overlapping sides in prism (at point %d)", i + 1);
        if (1 - l <= 0.) {
            p->a[i] = 0.;
        } else {
            p->a[i] = sqrt((1 - l) / (1 + l));
            if (w1[0] * w0[1] - w1[1] * w0[0] < 0.)
                p->a[i] = -p->a[i];
        }
        w1 = w0;
    }
    return ICG_OK;
}

static icg_status ends(const prism *p, bool round, icg_gen_text *out, icg_error *err)
{
    const double cr = p->crad;
    icg_status st = icg_gen_printf(out, err, "\n%s polygon %s.b\n0\n0\n%d\n", p->mat, p->name, p->n * 3);
    for (int i = 0; i < p->n && !st; i++)
        st = round ? pt(out, err, p->v[i][0] + cr * (p->a[i] * p->u[i][0] - p->u[i][1]),
                        p->v[i][1] + cr * (p->a[i] * p->u[i][1] + p->u[i][0]), 0.0)
                   : pt(out, err, p->v[i][0], p->v[i][1], 0.0);
    if (!st)
        st = icg_gen_printf(out, err, "\n%s polygon %s.t\n0\n0\n%d\n", p->mat, p->name, p->n * 3);
    for (int i = p->n; i-- && !st;)
        st = round ? pt(out, err, p->v[i][0] + p->l[0] + cr * (p->a[i] * p->u[i][0] - p->u[i][1]),
                        p->v[i][1] + p->l[1] + cr * (p->a[i] * p->u[i][1] + p->u[i][0]), p->l[2])
                   : pt(out, err, p->v[i][0] + p->l[0], p->v[i][1] + p->l[1], p->l[2]);
    if (st || !round)
        return st;
    /* the rounded rims of the bottom (z = radius) then the top: a sphere at
     * each outward corner and a cylinder along each side */
    for (int top = 0; top <= 1 && !st; top++) {
        const double dx = top ? p->l[0] : 0, dy = top ? p->l[1] : 0, z = top ? p->l[2] - cr : cr;
        const char *tag = top ? "t" : "b";
        int last = p->n - 1;
        double c0[3] = {p->v[last][0] + dx + cr * (p->a[last] * p->u[last][0] - p->u[last][1]),
                        p->v[last][1] + dy + cr * (p->a[last] * p->u[last][1] + p->u[last][0]), z};
        const double cl[3] = {c0[0], c0[1], c0[2]};
        for (int i = 0; i < p->n && !st; i++) {
            double c1[3];
            if (i < p->n - 1) {
                c1[0] = p->v[i][0] + dx + cr * (p->a[i] * p->u[i][0] - p->u[i][1]);
                c1[1] = p->v[i][1] + dy + cr * (p->a[i] * p->u[i][1] + p->u[i][0]);
                c1[2] = z;
            } else {
                memcpy(c1, cl, sizeof c1);
            }
            if (p->ldir * p->a[i] > 0. && !(st = icg_gen_finite("genprism", c1, 3, err)))
                st = icg_gen_printf(out, err, "\n%s sphere %s.%sc%d\n0\n0\n4 %18.12g %18.12g %18.12g %18.12g\n",
                                    p->mat, p->name, tag, i + 1, c1[0], c1[1], c1[2], p->ldir * cr);
            if (!st)
                st = icg_gen_printf(out, err, "\n%s cylinder %s.%se%d\n0\n0\n7\n", p->mat, p->name, tag, i + 1);
            if (!st)
                st = pt(out, err, c0[0], c0[1], c0[2]);
            if (!st)
                st = pt(out, err, c1[0], c1[1], c1[2]);
            if (!st)
                st = icg_gen_printf(out, err, "\t%18.12g\n", p->ldir * cr);
            memcpy(c0, c1, sizeof c0);
        }
    }
    return st;
}

static const char synopsis[] = "genprism material name { N x1 y1 .. xN yN | vfile } [-l lvect] [-r radius] [-c] [-e]";

static icg_status usage(const char *msg, const char *word, icg_error *err)
{
    return icg_gen_usage(synopsis, msg, word, err);
}

static icg_status build(prism *p, int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                        icg_error *err)
{
    if (argc < 4)
        return usage("needs a material, a name and the points", NULL, err);
    p->mat = argv[1];
    p->name = argv[2];
    icg_status st;
    int an;
    if (!strcmp(argv[3], "-")) {
        return icg_error_set(err, ICG_ERR_INPUT,
                             "genprism: points from the standard input ('-') cannot be read inside a scene; "
                             "give them as arguments or in a file");
    } else if (isdigit((unsigned char)argv[3][0])) {
        long n;
        if ((st = icg_gen_int("genprism", "the number of points", argv[3], 0, MAX_VERTS, &n, err)))
            return st;
        if (argc - 4 < 2 * n)
            return icg_error_set(err, ICG_ERR_INPUT, "genprism: %ld points need %ld coordinates, got %d", n, 2 * n,
                                 argc - 4);
        int cap = 0;
        if ((st = grow(p, (int)n > 0 ? (int)n : 1, &cap, err)))
            return st;
        for (int k = 0; k < n; k++) {
            char what[48];
            snprintf(what, sizeof what, "coordinate %d", 2 * k + 1);
            if ((st = icg_gen_real("genprism", what, argv[2 * k + 4], &p->v[k][0], err)))
                return st;
            snprintf(what, sizeof what, "coordinate %d", 2 * k + 2);
            if ((st = icg_gen_real("genprism", what, argv[2 * k + 5], &p->v[k][1], err)))
                return st;
        }
        p->n = (int)n;
        an = 2 * (int)n + 4;
    } else {
        if ((st = read_points(p, argv[3], dir, err)))
            return st;
        an = 4;
    }
    if (p->n < 3)
        return icg_error_set(err, ICG_ERR_INPUT, "genprism: not enough vertices (%d; a prism needs 3 or more)", p->n);
    double radius = 0.0;
    for (; an < argc; an++) {
        const char *opt = argv[an];
        if (opt[0] != '-')
            return usage("expected an option, got", opt, err);
        switch (opt[1]) {
        case 'l':
            for (int k = 0; k < 3; k++)
                if ((st = icg_gen_optreal("genprism", opt, argc, argv, &an, &p->l[k], err)))
                    return st;
            if (p->l[2] < -FTINY)
                p->ldir = -1;
            else if (p->l[2] > FTINY)
                p->ldir = 1;
            else
                return icg_error_set(err, ICG_ERR_INPUT,
                                     "genprism: illegal extrusion vector (its z component must not be 0)");
            p->llen = sqrt(p->l[0] * p->l[0] + p->l[1] * p->l[1] + p->l[2] * p->l[2]);
            break;
        case 'r':
            if ((st = icg_gen_optreal("genprism", opt, argc, argv, &an, &radius, err)))
                return st;
            break;
        case 'e':
            p->ends = !p->ends;
            break;
        case 'c':
            p->complete = !p->complete;
            break;
        default:
            return usage("unknown option", opt, err);
        }
    }
    bool round = radius > FTINY;
    if (round) {
        if (radius > p->ldir * p->l[2])
            return icg_error_set(err, ICG_ERR_INPUT, "genprism: rounding greater than height (%g > %g)", radius,
                                 p->ldir * p->l[2]);
        p->crad = radius * p->ldir;
        if ((st = rounding(p, err)))
            return st;
    }
    if ((st = icg_gen_print_command(out, argc, argv, err)))
        return st;
    if (p->ends && (st = ends(p, round, out, err)))
        return st;
    for (int i = 0; i < p->n - 1 && !st; i++)
        st = round ? rside(p, i, i + 1, out, err) : side(p, i, i + 1, out, err);
    if (!st && !p->complete)
        st = round ? rside(p, p->n - 1, 0, out, err) : side(p, p->n - 1, 0, out, err);
    return st;
}

icg_status icg_gen_genprism(int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                            icg_error *err)
{
    prism p;
    memset(&p, 0, sizeof p);
    p.l[2] = 1.0;
    p.ldir = 1;
    p.llen = 1.0;
    p.ends = true;
    icg_status st = build(&p, argc, argv, dir, out, err);
    free(p.v);
    free(p.u);
    free(p.a);
    return st;
}
