/* genbox_mesh: the rounded box as polygons, for genbox -r with more than two
 * segments per quarter turn (-n) or with -i.  Radiance builds these in its
 * .OBJ scene library and prints them through its Radiance writer: faces last
 * made first, numbered name.1, name.2, ..., with faces of (almost) no area
 * left out.  The same faces, order and numbers are made here. */
#include "gen/genbox.h"

#include <math.h>
#include <stdlib.h>

typedef struct {
    int nv;
    double p[4][3];
} mesh_face;

typedef struct {
    mesh_face *f;
    size_t n, cap;
} mesh;

static icg_status add(mesh *m, int nv, const double (*p)[3], icg_error *err)
{
    if (m->n == m->cap) {
        size_t cap = m->cap ? 2 * m->cap : 256;
        mesh_face *f = realloc(m->f, cap * sizeof *f);
        if (!f)
            return icg_error_set(err, ICG_ERR_NOMEM, "genbox: out of memory for %zu faces", cap);
        m->f = f;
        m->cap = cap;
    }
    mesh_face *f = &m->f[m->n++];
    f->nv = nv;
    for (int k = 0; k < nv; k++)
        for (int i = 0; i < 3; i++)
            f->p[k][i] = p[k][i];
    return ICG_OK;
}

static icg_status add_corners(mesh *m, const icg_gen_box *b, const int *codes, int nv, icg_error *err)
{
    double p[4][3];
    for (int k = 0; k < nv; k++)
        icg_gen_box_corner(b, codes[k], p[k]);
    return add(m, nv, (const double (*)[3])p, err);
}

/* Radiance's normalisation, with its first-order shortcut near length 1, so
 * the subdivided corners land on the same points. */
static void normalize(double v[3])
{
    double d = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if (d == 0.0)
        return;
    double len;
    if ((d <= 1.0 + 1e-6) & (d >= 1.0 - 1e-6)) {
        len = 0.5 + 0.5 * d;
        d = 2.0 - len;
    } else {
        len = sqrt(d);
        d = 1.0 / len;
    }
    v[0] *= d, v[1] *= d, v[2] *= d;
}

/* Twice the area of a planar polygon (the fan's cross products). */
static double area(const mesh_face *f)
{
    double n[3] = {0, 0, 0}, a[3], c[3];
    for (int i = 0; i < 3; i++)
        a[i] = f->p[1][i] - f->p[0][i];
    for (int k = 2; k < f->nv; k++) {
        for (int i = 0; i < 3; i++)
            c[i] = f->p[k][i] - f->p[0][i];
        n[0] += a[1] * c[2] - a[2] * c[1];
        n[1] += a[2] * c[0] - a[0] * c[2];
        n[2] += a[0] * c[1] - a[1] * c[0];
        for (int i = 0; i < 3; i++)
            a[i] = c[i];
    }
    double len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (len2 == 0)
        return 0;
    if ((len2 <= 1.0 + 1e-6) & (len2 >= 1.0 - 1e-6))
        return 0.5 + 0.5 * len2;
    return sqrt(len2);
}

/* The rounded edge from corner v0 to v1 as nseg strips around it. */
static icg_status edge(mesh *m, const icg_gen_box *b, int v0, int v1, icg_error *err)
{
    const int nseg = 1 << b->rounde;
    const double step = 0.5 * ICG_GEN_PI / (double)nseg;
    double p0[3], p1[3], axis[2][3] = {{0, 0, 0}, {0, 0, 0}};
    icg_gen_box_corner(b, v0, p0);
    icg_gen_box_corner(b, v1, p1);
    /* the two radii pointing out of the box's faces beside the edge */
#define OUTWARD(i) (b->bevel * (1. - 2. * (p1[i] < .5 * b->size[i])))
    switch ((v0 ^ v1) & 07) {
    case 01:
        axis[1][1] = OUTWARD(1);
        axis[0][2] = OUTWARD(2);
        break;
    case 02:
        axis[0][0] = OUTWARD(0);
        axis[1][2] = OUTWARD(2);
        break;
    case 04:
        axis[0][1] = OUTWARD(1);
        axis[1][0] = OUTWARD(0);
        break;
    }
#undef OUTWARD
    double q[4][3];
    for (int i = 0; i < 3; i++) {
        q[0][i] = p0[i] + axis[0][i];
        q[1][i] = p1[i] + axis[0][i];
    }
    for (int s = 1; s <= nseg; s++) {
        double c = cos(step * s), sn = sin(step * s), off[3];
        for (int i = 0; i < 3; i++)
            off[i] = c * axis[0][i] + sn * axis[1][i];
        for (int i = 0; i < 3; i++) {
            q[3][i] = p0[i] + off[i];
            q[2][i] = p1[i] + off[i];
        }
        icg_status st = add(m, 4, (const double (*)[3])q, err);
        if (st)
            return st;
        for (int i = 0; i < 3; i++) {
            q[0][i] = q[3][i];
            q[1][i] = q[2][i];
        }
    }
    return ICG_OK;
}

/* One eighth of a sphere about orig, its spherical triangle (c0, c1, c2)
 * split into four, lvl times over. */
static icg_status subcorner(mesh *m, const icg_gen_box *b, const double orig[3], const double c0[3],
                            const double c1[3], const double c2[3], int lvl, icg_error *err)
{
    if (lvl-- <= 0) {
        double p[3][3];
        for (int i = 0; i < 3; i++) {
            p[0][i] = orig[i] + b->bevel * c0[i];
            p[1][i] = orig[i] + b->bevel * c1[i];
            p[2][i] = orig[i] + b->bevel * c2[i];
        }
        return add(m, 3, (const double (*)[3])p, err);
    }
    double m01[3], m12[3], m20[3];
    for (int i = 0; i < 3; i++) {
        m01[i] = c0[i] + c1[i];
        m12[i] = c1[i] + c2[i];
        m20[i] = c2[i] + c0[i];
    }
    normalize(m01), normalize(m12), normalize(m20);
    icg_status st = subcorner(m, b, orig, c0, m01, m20, lvl, err);
    if (!st)
        st = subcorner(m, b, orig, c1, m12, m01, lvl, err);
    if (!st)
        st = subcorner(m, b, orig, c2, m20, m12, lvl, err);
    if (!st)
        st = subcorner(m, b, orig, m01, m12, m20, lvl, err);
    return st;
}

static icg_status corner(mesh *m, const icg_gen_box *b, int v0, icg_error *err)
{
    double dir[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, orig[3];
    for (int i = 0; i < 3; i++)
        dir[i][i] = 2 * (((v0 >> i) & 1) ^ b->rev) - 1;
    switch (v0 & 07) {
    case 0:
    case 3:
    case 5:
    case 6:
        /* swap the first two so the triangles wind outward at these corners */
        for (int i = 0; i < 3; i++) {
            double t = dir[0][i];
            dir[0][i] = dir[1][i];
            dir[1][i] = t;
        }
    }
    icg_gen_box_corner(b, v0, orig);
    return subcorner(m, b, orig, dir[0], dir[1], dir[2], b->rounde, err);
}

static const int minor_faces[6][4] = {{051, 055, 054, 050}, {064, 066, 062, 060}, {032, 033, 031, 030},
                                      {053, 052, 056, 057}, {065, 061, 063, 067}, {036, 034, 035, 037}};
static const int edges[12][2] = {{070, 071}, {070, 074}, {070, 072}, {073, 071}, {073, 072}, {073, 077},
                                 {075, 071}, {075, 074}, {075, 077}, {076, 072}, {076, 074}, {076, 077}};

icg_status icg_gen_box_mesh(const icg_gen_box *b, icg_gen_text *out, icg_error *err)
{
    mesh m = {NULL, 0, 0};
    icg_status st = ICG_OK;
    for (int k = 0; k < 6 && !st; k++)
        st = add_corners(&m, b, minor_faces[k], 4, err);
    for (int k = 0; k < 12 && !st; k++)
        st = edge(&m, b, edges[k][0], edges[k][1], err);
    for (int v = 070; v <= 077 && !st; v++)
        st = corner(&m, b, v, err);
    /* Radiance's writer: newest face first, nothing of area below 1e-12 */
    int count = 0;
    for (size_t k = m.n; k-- > 0 && !st;) {
        const mesh_face *f = &m.f[k];
        if (0.5 * area(f) <= 1e-12)
            continue;
        st = icg_gen_finite("genbox", &f->p[0][0], 3 * f->nv, err);
        if (!st)
            st = icg_gen_printf(out, err, "\n%s polygon %s.%d\n0\n0\n%d\n", b->material, b->name, ++count, 3 * f->nv);
        for (int j = 0; j < f->nv && !st; j++)
            st = icg_gen_printf(out, err, "\t%18.12g %18.12g %18.12g\n", f->p[j][0], f->p[j][1], f->p[j][2]);
    }
    free(m.f);
    return st;
}
