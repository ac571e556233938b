/* lights.c: what direct lighting needs of a light: how to cut it into pieces
 * for a shading point (Radiance's -ds), a point in a piece, and what rays
 * that escape the scene see. The closed-form irradiance is light_form.c. */
#include <math.h>
#include <string.h>

#include "base/onb.h"
#include "scene_internal.h"

static float length3(const float d[3]) { return sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]); }

/* Distance from pos to the nearest point of a planar light's parallelogram
 * (for a triangle, of the parallelogram it is half of: never farther). */
static float planar_distance(const icg_light *l, const float pos[3])
{
    float d[3] = {pos[0] - l->corner[0], pos[1] - l->corner[1], pos[2] - l->corner[2]};
    float uu = 0, vv = 0, uv = 0, du = 0, dv = 0;
    for (int k = 0; k < 3; k++) {
        uu += l->side_u[k] * l->side_u[k], vv += l->side_v[k] * l->side_v[k], uv += l->side_u[k] * l->side_v[k];
        du += d[k] * l->side_u[k], dv += d[k] * l->side_v[k];
    }
    /* the nearest point of the plane, then clamped into the sides' range */
    float det = uu * vv - uv * uv;
    float s = det > 0 ? (du * vv - dv * uv) / det : 0, t = det > 0 ? (dv * uu - du * uv) / det : 0;
    s = fminf(fmaxf(s, 0), 1), t = fminf(fmaxf(t, 0), 1);
    float e[3];
    for (int k = 0; k < 3; k++)
        e[k] = d[k] - s * l->side_u[k] - t * l->side_v[k];
    return length3(e);
}

/* A sphere light seen from outside: sampled as the cone it fills. */
static bool sphere_cone(const icg_scene *s, const icg_light *l, const float pos[3], float *dist, float *sin_a)
{
    if (l->kind != ICG_LIGHT_QUADRIC)
        return false;
    const icg_quadric *q = &s->quadrics[l->index];
    if (q->kind != ICG_QUADRIC_SPHERE || q->inward)
        return false;
    float d[3] = {q->p0[0] - pos[0], q->p0[1] - pos[1], q->p0[2] - pos[2]};
    *dist = length3(d);
    if (!(*dist > 1.0001f * q->r0))
        return false;
    *sin_a = q->r0 / *dist;
    return true;
}

static int pieces_for(float ratio, float ds, int max_side)
{
    float k = ceilf(ratio / ds);
    return !(k >= 1) ? 1 : k > (float)max_side ? max_side : (int)k;
}

void icg_light_pieces(const icg_scene *s, int light, const float pos[3], float ds, int max_side, int *ku, int *kv)
{
    *ku = *kv = 1;
    if (!(ds > 0) || max_side <= 1)
        return;
    const icg_light *l = &s->lights[light];
    float ratio_u, ratio_v, dist, sin_a;
    if (l->kind == ICG_LIGHT_DISTANT) {
        ratio_u = ratio_v = l->size;
    } else if (l->kind == ICG_LIGHT_TRIANGLE || l->kind == ICG_LIGHT_PARALLELOGRAM) {
        /* a light far enough that even its longest extent is below ds
         * times the distance to its nearest point is one piece: no need to
         * find that point (most hits of a cache record's rays) */
        float d[3] = {l->centre[0] - pos[0], l->centre[1] - pos[1], l->centre[2] - pos[2]};
        float near = length3(d) - l->size; /* the nearest point is at least this far */
        if (near > 0 && l->size < ds * near)
            return;
        /* each side over the distance to the light's nearest point */
        dist = fmaxf(planar_distance(l, pos), 1e-6f * l->size);
        ratio_u = length3(l->side_u) / dist;
        ratio_v = length3(l->side_v) / dist;
    } else if (sphere_cone(s, l, pos, &dist, &sin_a)) {
        ratio_u = ratio_v = 2 * asinf(sin_a);
    } else {
        float d[3] = {l->centre[0] - pos[0], l->centre[1] - pos[1], l->centre[2] - pos[2]};
        dist = length3(d);
        ratio_u = ratio_v = dist > 0.5f * l->size ? l->size / dist : 2.0f; /* on or in it: as from its edge */
    }
    *ku = pieces_for(ratio_u, ds, max_side);
    *kv = pieces_for(ratio_v, ds, max_side);
}

/* Shirley and Chiu's concentric map of the unit square onto the unit disc:
 * it keeps areas, so equal pieces of the square are equal pieces of the disc,
 * and compact ones. */
static void concentric_disc(float s, float t, float *x, float *y)
{
    float a = 2 * s - 1, b = 2 * t - 1, r, phi;
    if (a == 0 && b == 0) {
        *x = *y = 0;
        return;
    }
    const float quarter = (float)M_PI / 4;
    if (fabsf(a) > fabsf(b))
        r = a, phi = quarter * (b / a);
    else
        r = b, phi = 2 * quarter - quarter * (a / b);
    *x = r * cosf(phi), *y = r * sinf(phi);
}

/* A direction in the cone around `axis` of half-angle acos(cos_max), at
 * (s, t) of the unit square; equal areas of the square are equal solid angles. */
static void cone_direction(const float axis[3], float cos_max, float s, float t, float dir[3])
{
    float x, y;
    concentric_disc(s, t, &x, &y);
    float r2 = x * x + y * y;
    float cos_t = 1 - r2 * (1 - cos_max), sin_t = sqrtf(fmaxf(0, 1 - cos_t * cos_t));
    float scale = r2 > 0 ? sin_t / sqrtf(r2) : 0;
    icg_onb_to_world(axis, x * scale, y * scale, cos_t, dir);
}

bool icg_light_sample_at(const icg_scene *s, int light, const float pos[3], float u, float v, icg_light_sample *ls)
{
    const icg_light *l = &s->lights[light];
    float dist, sin_a;
    if (l->kind == ICG_LIGHT_DISTANT) {
        const icg_distant *d = &s->distants[l->index];
        cone_direction(d->dir, d->cos_half_angle, u, v, ls->dir);
        ls->distance = INFINITY;
        ls->solid_angle = d->solid_angle;
        for (int k = 0; k < 3; k++) {
            ls->pos[k] = pos[k] + 1e10f * ls->dir[k]; /* far away, for patterns that ask where */
            ls->normal[k] = -ls->dir[k];
        }
        return true;
    }
    if (l->kind == ICG_LIGHT_TRIANGLE || l->kind == ICG_LIGHT_PARALLELOGRAM)
        return icg_planar_light_sample(l, pos, u, v, ls);
    const icg_quadric *q = &s->quadrics[l->index];
    if (sphere_cone(s, l, pos, &dist, &sin_a)) {
        float axis[3], cos_max = sqrtf(fmaxf(0, 1 - sin_a * sin_a));
        for (int k = 0; k < 3; k++)
            axis[k] = (q->p0[k] - pos[k]) / dist;
        cone_direction(axis, cos_max, u, v, ls->dir);
        /* the near intersection with the sphere */
        float along = dist * (ls->dir[0] * axis[0] + ls->dir[1] * axis[1] + ls->dir[2] * axis[2]);
        float half = sqrtf(fmaxf(0, q->r0 * q->r0 - (dist * dist - along * along)));
        ls->distance = along - half;
        for (int k = 0; k < 3; k++) {
            ls->pos[k] = pos[k] + ls->distance * ls->dir[k];
            ls->normal[k] = (ls->pos[k] - q->p0[k]) / q->r0 * (q->inward ? -1.0f : 1.0f);
        }
        ls->solid_angle = 2 * (float)M_PI * (1 - cos_max);
        return ls->distance > 0 && cos_max < 1;
    }
    float normal[3];
    icg_quadric_sample(q, u, v, ls->pos, normal);
    memcpy(ls->normal, normal, sizeof ls->normal);
    return icg_light_towards(pos, normal, l->area, ls);
}

void icg_scene_background(const icg_scene *s, const float dir[3], bool count_sampled, icg_cal_state *cal,
                          float radiance[3])
{
    radiance[0] = radiance[1] = radiance[2] = 0;
    /* where distant sources overlap, the smallest one is seen (as in Radiance) */
    int best = -1;
    for (int i = 0; i < s->distant_count; i++) {
        const icg_distant *d = &s->distants[i];
        float c = dir[0] * d->dir[0] + dir[1] * d->dir[1] + dir[2] * d->dir[2];
        if (c >= d->cos_half_angle && (best < 0 || d->solid_angle < s->distants[best].solid_angle))
            best = i;
    }
    if (best < 0)
        return;
    const icg_material *m = &s->materials[s->distants[best].material];
    /* past a diffuse bounce: a light source is sampled instead, and a glow
     * of negative radius never lights anything (Radiance's badcomponent) */
    if (!count_sampled && (m->type == ICG_MAT_LIGHT || (m->type == ICG_MAT_GLOW && m->glow_radius < 0)))
        return;
    memcpy(radiance, m->color, 3 * sizeof(float));
    if (m->pattern >= 0) { /* a sky's distribution: only the direction means anything at infinity */
        icg_pattern_ray pr = {.dist = 1e10f};
        for (int k = 0; k < 3; k++) {
            pr.pos[k] = 1e10f * dir[k];
            pr.dir[k] = dir[k];
            pr.normal[k] = -dir[k];
        }
        float pert[3] = {0, 0, 0};
        icg_scene_pattern_apply(s, m->pattern, &pr, cal, radiance, pert);
    }
}
