/* lights.c: next-event estimation support: choosing a light by power,
 * sampling a point (or direction) on it, and what escaping rays see. */
#include <math.h>
#include <string.h>

#include "base/onb.h"
#include "scene_internal.h"

static int select_light(const icg_scene *s, float u)
{
    float total = s->light_cdf[s->light_count - 1];
    float target = u * total;
    int lo = 0, hi = s->light_count - 1;
    while (lo < hi) { /* first entry whose cumulative power exceeds target */
        int mid = (lo + hi) / 2;
        if (s->light_cdf[mid] > target)
            hi = mid;
        else
            lo = mid + 1;
    }
    return lo;
}

static float light_probability(const icg_scene *s, int i)
{
    float prev = i ? s->light_cdf[i - 1] : 0.0f;
    return (s->light_cdf[i] - prev) / s->light_cdf[s->light_count - 1];
}

static void cone_direction(const float axis[3], float cos_max, float u1, float u2, float out[3])
{
    float cos_t = 1.0f - u1 * (1.0f - cos_max), sin_t = sqrtf(fmaxf(0.0f, 1.0f - cos_t * cos_t));
    float phi = 2.0f * (float)M_PI * u2;
    icg_onb_to_world(axis, sin_t * cosf(phi), sin_t * sinf(phi), cos_t, out);
}

bool icg_scene_sample_light(const icg_scene *s, const float pos[3], float u_select, float u1, float u2,
                            icg_light_sample *ls)
{
    if (s->light_count == 0)
        return false;
    int i = select_light(s, u_select);
    const icg_light *l = &s->lights[i];
    const icg_material *m = &s->materials[l->material];
    float p_select = light_probability(s, i);
    memset(ls, 0, sizeof *ls);
    ls->light = i;
    if (l->kind == ICG_LIGHT_DISTANT) {
        const icg_distant *d = &s->distants[l->index];
        cone_direction(d->dir, d->cos_half_angle, u1, u2, ls->dir);
        ls->distance = INFINITY;
        ls->pdf_solid_angle = p_select / d->solid_angle;
        memcpy(ls->radiance, m->color, sizeof ls->radiance);
        return true;
    }
    if (l->kind == ICG_LIGHT_TRIANGLE) {
        const uint32_t *v = s->triangles + 3 * l->index;
        const float *a = s->vertices + 3 * v[0], *b = s->vertices + 3 * v[1], *c = s->vertices + 3 * v[2];
        float su = sqrtf(u1), ba = 1 - su, bb = u2 * su, bc = 1 - ba - bb;
        float e1[3], e2[3];
        for (int k = 0; k < 3; k++) {
            ls->pos[k] = ba * a[k] + bb * b[k] + bc * c[k];
            e1[k] = b[k] - a[k];
            e2[k] = c[k] - a[k];
        }
        float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        float nl = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (!(nl > 0))
            return false;
        for (int k = 0; k < 3; k++)
            ls->normal[k] = n[k] / nl;
    } else {
        icg_quadric_sample(&s->quadrics[l->index], u1, u2, ls->pos, ls->normal);
    }
    float d[3] = {ls->pos[0] - pos[0], ls->pos[1] - pos[1], ls->pos[2] - pos[2]};
    float dist2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    if (!(dist2 > 0))
        return false;
    ls->distance = sqrtf(dist2);
    for (int k = 0; k < 3; k++)
        ls->dir[k] = d[k] / ls->distance;
    /* the emitting side is the side the normal points to */
    float cos_light = -(ls->dir[0] * ls->normal[0] + ls->dir[1] * ls->normal[1] + ls->dir[2] * ls->normal[2]);
    if (cos_light <= 1e-7f)
        return false;
    ls->pdf_solid_angle = p_select * dist2 / (l->area * cos_light);
    memcpy(ls->radiance, m->color, sizeof ls->radiance);
    return true;
}

int icg_scene_light_pieces(const icg_scene *s, const float pos[3], float u_select, float ds)
{
    if (s->light_count == 0 || !(ds > 0))
        return 1;
    const icg_light *l = &s->lights[select_light(s, u_select)];
    float ratio; /* the light's size over its distance (distant: its angle) */
    if (l->kind == ICG_LIGHT_DISTANT) {
        ratio = l->size;
    } else {
        float d[3] = {l->centre[0] - pos[0], l->centre[1] - pos[1], l->centre[2] - pos[2]};
        float dist = sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        ratio = dist > 0.5f * l->size ? l->size / dist : 2.0f; /* on or in the light: as seen from its edge */
    }
    float pieces = ceilf(ratio / ds);
    return pieces < 1 ? 1 : pieces > ICG_MAX_LIGHT_PIECES ? ICG_MAX_LIGHT_PIECES : (int)pieces;
}

void icg_scene_background(const icg_scene *s, const float dir[3], bool count_sampled, float radiance[3])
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
    if (m->type == ICG_MAT_LIGHT && !count_sampled)
        return;
    memcpy(radiance, m->color, 3 * sizeof(float));
}
