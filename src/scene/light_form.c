/* light_form.c: the unoccluded irradiance a light gives a surface point, in
 * closed form. Direct lighting multiplies it by the visible fraction that
 * shadow rays measure, so where a light is wholly visible the result is
 * exact and does not depend on how finely the light was cut: no noise, and
 * no seams where the number of pieces changes with distance. */
#include <math.h>

#include "scene_internal.h"

typedef struct {
    double p[3];
} point;

static double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Clips a polygon (points relative to the shading point) to the half-space
 * above the surface, n . x >= 0 (Sutherland and Hodgman, one plane). */
static int clip_to_horizon(const point *in, int n, const double normal[3], point *out)
{
    int m = 0;
    for (int i = 0; i < n; i++) {
        const point *a = &in[i], *b = &in[(i + 1) % n];
        double da = dot(a->p, normal), db = dot(b->p, normal);
        if (da >= 0)
            out[m++] = *a;
        if ((da >= 0) != (db >= 0)) {
            double t = da / (da - db);
            for (int k = 0; k < 3; k++)
                out[m].p[k] = a->p[k] + t * (b->p[k] - a->p[k]);
            m++;
        }
    }
    return m;
}

/* Lambert's formula: the projected solid angle of a polygon above the
 * horizon is half the sum, over its edges, of the angle each edge subtends
 * times the cosine between the normal and the edge's plane normal. */
static double polygon_projected_solid_angle(const point *v, int n, const double normal[3])
{
    double sum = 0;
    for (int i = 0; i < n; i++) {
        const double *a = v[i].p, *b = v[(i + 1) % n].p;
        double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
        double sin_len = sqrt(dot(c, c)); /* |a||b| sin(angle) */
        if (!(sin_len > 0))
            continue;
        double angle = atan2f((float)sin_len, (float)dot(a, b)); /* float: 1e-7, and twice as fast */
        sum += angle * dot(c, normal) / sin_len;
    }
    return 0.5 * fabs(sum);
}

/* pi sin^2(a) cos(t) for a cone of half-angle a whose axis is at angle t
 * from the normal, when it is wholly above the horizon. */
static bool cone_form(const float axis[3], double sin_a, const double normal[3], double *psa)
{
    double cos_t = axis[0] * normal[0] + axis[1] * normal[1] + axis[2] * normal[2];
    if (cos_t <= -sin_a) { /* wholly below */
        *psa = 0;
        return true;
    }
    if (cos_t < sin_a) /* across the horizon: no simple form */
        return false;
    *psa = M_PI * sin_a * sin_a * cos_t;
    return true;
}

bool icg_light_projected_solid_angle(const icg_scene *s, int light, const float pos[3], const float normal[3],
                                     double *psa)
{
    const icg_light *l = &s->lights[light];
    double n[3] = {normal[0], normal[1], normal[2]};
    *psa = 0;
    if (l->kind == ICG_LIGHT_DISTANT) {
        const icg_distant *d = &s->distants[l->index];
        double c = d->cos_half_angle;
        return cone_form(d->dir, sqrt(fmax(0, 1 - c * c)), n, psa);
    }
    if (l->kind == ICG_LIGHT_QUADRIC) {
        const icg_quadric *q = &s->quadrics[l->index];
        if (q->kind != ICG_QUADRIC_SPHERE || q->inward)
            return false;
        float axis[3] = {q->p0[0] - pos[0], q->p0[1] - pos[1], q->p0[2] - pos[2]};
        float dist = sqrtf(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
        if (!(dist > 1.0001f * q->r0))
            return false;
        for (int k = 0; k < 3; k++)
            axis[k] /= dist;
        return cone_form(axis, q->r0 / dist, n, psa);
    }
    /* planar: emits on the side its normal points to only */
    point corners[4], clipped[8];
    int count = l->kind == ICG_LIGHT_PARALLELOGRAM ? 4 : 3;
    double side = 0;
    for (int k = 0; k < 3; k++) {
        double c = (double)l->corner[k] - pos[k];
        side += -c * l->normal[k];
        corners[0].p[k] = c;
        corners[1].p[k] = c + l->side_u[k];
        if (count == 4) {
            corners[2].p[k] = c + l->side_u[k] + l->side_v[k];
            corners[3].p[k] = c + l->side_v[k];
        } else {
            corners[2].p[k] = c + l->side_v[k];
        }
    }
    if (side <= 0)
        return true; /* behind the light, or in its plane */
    int m = clip_to_horizon(corners, count, n, clipped);
    if (m >= 3)
        *psa = polygon_projected_solid_angle(clipped, m, n);
    return true;
}
