/* hessian.c: the irradiance Hessian of a record from its hemisphere samples,
 * and the ellipse it gives (Schwarzhaupt, Jensen & Jarosz 2012, "Practical
 * Hessian-based error control for irradiance caching"; Radiance 5+ sizes
 * its records this way).
 *
 * The samples' hit points, joined into triangles, approximate the scene
 * around the point as a mesh of flat patches, each of one radiance (that of
 * its farthest vertex: the nearer ones are more likely to belong to an
 * occluder in front of it). The irradiance a patch gives is its radiance
 * times its form factor, a sum of one term per edge; the paper gives the
 * second derivatives of those terms with respect to the receiving point in
 * closed form, so the Hessian is a sum over the mesh's triangles of the
 * patch's radiance times the Hessians of its three edges. The error of
 * interpolating a value that curves by lambda over a disc of radius R grows
 * as lambda R^4, so the radius along each principal direction is
 * (4 / |lambda|)^(1/4) of the normalised irradiance, which is what -aa then
 * scales. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "icache_internal.h"

#define PI 3.14159265358979323846

typedef double vec3[3];

static double dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross(const double *a, const double *b, double *out)
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* A symmetric 3x3 matrix as its six entries: xx yy zz xy xz yz. */
enum { XX, YY, ZZ, XY, XZ, YZ };

/* m += s (a b^T + b a^T) */
static inline void add_sym(double m[6], double s, const double *a, const double *b)
{
    m[XX] += 2 * s * a[0] * b[0];
    m[YY] += 2 * s * a[1] * b[1];
    m[ZZ] += 2 * s * a[2] * b[2];
    m[XY] += s * (a[0] * b[1] + a[1] * b[0]);
    m[XZ] += s * (a[0] * b[2] + a[2] * b[0]);
    m[YZ] += s * (a[1] * b[2] + a[2] * b[1]);
}

/* The Hessian of one edge's term of a patch's form factor, from a to b (the
 * patch's vertices relative to the receiving point), with receiving normal
 * n, times `value`, added to h. Running the edge the other way negates it. */
static void add_edge(double h[6], const double *a, const double *b, const double *n, double value)
{
    vec3 e = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, c;
    cross(a, b, c);
    double c2 = dot(c, c), e2 = dot(e, e), a2 = dot(a, a), b2 = dot(b, b);
    if (!(c2 > 1e-20 * a2 * b2) || !(e2 > 0)) /* a degenerate edge: points in line with the receiver */
        return;
    double ea = dot(e, a), eb = dot(e, b);
    double cos_ab = dot(a, b) / sqrt(a2 * b2);
    double theta = acos(cos_ab > 1 ? 1 : cos_ab < -1 ? -1 : cos_ab);
    /* the integrals along the edge of the paper's Appendix, in closed form */
    double i1 = theta / sqrt(c2);
    double i2 = (eb / b2 - ea / a2 + e2 * i1) / (2 * c2);
    double j2 = (0.5 * (1 / a2 - 1 / b2) - ea * i2) / e2;
    double i3 = (eb / (b2 * b2) - ea / (a2 * a2) + 3 * e2 * i2) / (4 * c2);
    double j3 = (1 / (a2 * a2) - 1 / (b2 * b2)) / (4 * e2) - ea * i3 / e2;
    double k3 = (i2 - i3 * a2 - 2 * ea * j3) / e2;
    vec3 q = {i2 * a[0] + j2 * e[0], i2 * a[1] + j2 * e[1], i2 * a[2] + j2 * e[2]}, ne;
    cross(n, e, ne);
    double nc = dot(n, c), s = -value / PI;
    add_sym(h, s, ne, q);
    add_sym(h, s * 2 * nc * i3, a, a);
    add_sym(h, s * 2 * nc * k3, e, e);
    add_sym(h, s * 4 * nc * j3, a, e);
    for (int i = XX; i <= ZZ; i++)
        h[i] -= s * nc * i2;
}

/* Edges are shared by two triangles, which run them opposite ways: each is
 * computed once, with the difference of its two triangles' values. */
static uint64_t edge_key(int p, int q) { return ((uint64_t)(uint32_t)p << 32 | (uint32_t)q) + 1; }

static icg_hessian_edge *find_edge(icg_hessian_mesh *m, int p, int q)
{
    uint64_t key = edge_key(p, q);
    size_t mask = m->capacity - 1, i = (size_t)(key * 0x9E3779B97F4A7C15ull >> 20) & mask;
    while (m->edges[i].key && m->edges[i].key != key)
        i = (i + 1) & mask;
    if (!m->edges[i].key) {
        m->edges[i].key = key;
        m->edges[i].value = 0;
        m->used[m->count++] = (uint32_t)i;
    }
    return &m->edges[i];
}

icg_status icg_hessian_mesh_init(icg_hessian_mesh *m, size_t triangles, icg_error *err)
{
    /* room for every edge unshared (3 a triangle) and one slot more, so a
     * probe always ends; a hemisphere's mesh shares nearly every edge, so
     * the table is about half full */
    size_t want = 3 * triangles + 1, cap = 16;
    while (cap < want)
        cap *= 2;
    m->capacity = cap;
    m->count = 0;
    m->edges = calloc(cap, sizeof *m->edges);
    m->used = malloc(cap * sizeof *m->used);
    if (!m->edges || !m->used) {
        icg_hessian_mesh_free(m);
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for a mesh of %zu triangles", triangles);
    }
    return ICG_OK;
}

void icg_hessian_mesh_free(icg_hessian_mesh *m)
{
    free(m->edges);
    free(m->used);
    m->edges = NULL;
    m->used = NULL;
}

void icg_hessian_mesh_triangle(icg_hessian_mesh *m, int p0, int p1, int p2, double value)
{
    int v[3] = {p0, p1, p2};
    for (int i = 0; i < 3; i++) {
        int p = v[i], q = v[(i + 1) % 3];
        if (p < q)
            find_edge(m, p, q)->value += value;
        else
            find_edge(m, q, p)->value -= value;
    }
}

void icg_hessian_mesh_sum(const icg_hessian_mesh *m, const float (*points)[3], const float x[3],
                          const float normal[3], double h[3][3])
{
    double s[6] = {0, 0, 0, 0, 0, 0}, n[3] = {normal[0], normal[1], normal[2]};
    for (size_t i = 0; i < m->count; i++) {
        const icg_hessian_edge *e = &m->edges[m->used[i]];
        if (e->value == 0) /* the same value on both sides: the terms cancel */
            continue;
        int p = (int)((e->key - 1) >> 32), q = (int)(uint32_t)(e->key - 1);
        double a[3], b[3];
        for (int k = 0; k < 3; k++) {
            a[k] = (double)points[p][k] - x[k];
            b[k] = (double)points[q][k] - x[k];
        }
        add_edge(s, a, b, n, e->value);
    }
    h[0][0] = s[XX], h[1][1] = s[YY], h[2][2] = s[ZZ];
    h[0][1] = h[1][0] = s[XY];
    h[0][2] = h[2][0] = s[XZ];
    h[1][2] = h[2][1] = s[YZ];
}

bool icg_hessian_ellipse(const double h[3][3], const float t[3], const float b[3], float radius[2], float axis[3])
{
    /* the Hessian projected onto the tangent plane (t, b) */
    double tv[3] = {t[0], t[1], t[2]}, bv[3] = {b[0], b[1], b[2]}, ht[3], hb[3];
    for (int i = 0; i < 3; i++) {
        ht[i] = dot(h[i], tv);
        hb[i] = dot(h[i], bv);
    }
    double h00 = dot(tv, ht), h01 = 0.5 * (dot(tv, hb) + dot(bv, ht)), h11 = dot(bv, hb);
    double mean = 0.5 * (h00 + h11), d = sqrt(0.25 * (h00 - h11) * (h00 - h11) + h01 * h01);
    double l1 = mean + d, l2 = mean - d; /* signed eigenvalues */
    double big = fabs(l1) >= fabs(l2) ? l1 : l2, small = fabs(l1) >= fabs(l2) ? l2 : l1;
    if (!isfinite(big) || !(fabs(big) > 1e-12)) /* flat: no limit from curvature */
        return false;
    radius[0] = (float)sqrt(sqrt(4 / fabs(big)));
    radius[1] = fabs(small) > 1e-12 ? (float)sqrt(sqrt(4 / fabs(small))) : INFINITY;
    /* the eigenvector of `big`, from whichever row of (H - big I) is the larger */
    double v0, v1;
    if (fabs(h01) <= 1e-12 * (fabs(h00) + fabs(h11))) {
        v0 = fabs(h00) >= fabs(h11) ? 1 : 0;
        v1 = 1 - v0;
    } else if (fabs(big - h00) >= fabs(big - h11)) {
        v0 = h01, v1 = big - h00;
    } else {
        v0 = big - h11, v1 = h01;
    }
    double len = sqrt(v0 * v0 + v1 * v1);
    for (int k = 0; k < 3; k++)
        axis[k] = (float)((v0 * t[k] + v1 * b[k]) / len);
    return true;
}
