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

/* m += s (a b^T + b a^T) */
static void add_sym(double m[3][3], double s, const double *a, const double *b)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            m[i][j] += s * (a[i] * b[j] + a[j] * b[i]);
}

/* The Hessian of one edge's term of a patch's form factor, from a to b (the
 * patch's vertices relative to the receiving point), with receiving normal
 * n, added to h times `value`. The patch's edges run clockwise as seen from
 * the point; the sign does not matter for the radii, only that every
 * triangle runs the same way. */
static void add_edge(double h[3][3], const double *a, const double *b, const double *n, double value)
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
    double nc = dot(n, c), m[3][3];
    memset(m, 0, sizeof m);
    add_sym(m, 1, ne, q);
    add_sym(m, 2 * nc * i3, a, a);
    add_sym(m, 2 * nc * k3, e, e);
    add_sym(m, 4 * nc * j3, a, e);
    for (int i = 0; i < 3; i++)
        m[i][i] -= nc * i2;
    double s = -value / PI;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            h[i][j] += s * m[i][j];
}

void icg_hessian_add_triangle(double h[3][3], const float x[3], const float normal[3], const float p0[3],
                              const float p1[3], const float p2[3], double value)
{
    vec3 r[3], n = {normal[0], normal[1], normal[2]};
    const float *p[3] = {p0, p1, p2};
    for (int v = 0; v < 3; v++)
        for (int k = 0; k < 3; k++)
            r[v][k] = (double)p[v][k] - x[k];
    for (int v = 0; v < 3; v++)
        add_edge(h, r[v], r[(v + 1) % 3], n, value);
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
