/* light_table.c: the sampled emitters of a scene. Every `light` surface,
 * `glow` with a positive radius and `light` source becomes an entry; the two
 * triangles of a rectangle (any parallelogram) become one planar light, so
 * its pieces are cut along its own sides, as Radiance cuts a polygon source. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scene_internal.h"

static bool sampled_emitter(const icg_material *m)
{
    return m->type == ICG_MAT_LIGHT || m->type == ICG_MAT_ILLUM || (m->type == ICG_MAT_GLOW && m->glow_radius > 0);
}

static const float *vertex(const icg_scene *s, uint32_t v) { return s->vertices + 3 * v; }

static float distance(const float *a, const float *b)
{
    float d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    return sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

static void set_planar(icg_light *l, const float *corner, const float *u_end, const float *v_end,
                       const float normal[3], bool parallelogram)
{
    for (int k = 0; k < 3; k++) {
        l->corner[k] = corner[k];
        l->side_u[k] = u_end[k] - corner[k];
        l->side_v[k] = v_end[k] - corner[k];
        /* the middle of the parallelogram, or the triangle's centroid */
        l->centre[k] = parallelogram ? corner[k] + 0.5f * (l->side_u[k] + l->side_v[k])
                                     : (corner[k] + u_end[k] + v_end[k]) / 3;
    }
    memcpy(l->normal, normal, sizeof l->normal);
    float du = distance(corner, u_end), dv = distance(corner, v_end);
    float far_u[3], far_v[3];
    for (int k = 0; k < 3; k++) {
        far_u[k] = corner[k] + l->side_u[k] + l->side_v[k];
        far_v[k] = v_end[k];
    }
    /* the longest extent: the diagonal of a parallelogram, the longest edge of a triangle */
    l->size = parallelogram ? fmaxf(distance(corner, far_u), distance(u_end, far_v))
                            : fmaxf(fmaxf(du, dv), distance(u_end, v_end));
}

/* Triangle t as a light: its corner is the vertex opposite the longest edge. */
static void triangle_light(const icg_scene *s, size_t t, icg_light *l)
{
    const uint32_t *v = s->triangles + 3 * t;
    int opposite = 0;
    float longest = -1;
    for (int i = 0; i < 3; i++) {
        float e = distance(vertex(s, v[(i + 1) % 3]), vertex(s, v[(i + 2) % 3]));
        if (e > longest)
            longest = e, opposite = i;
    }
    float n[3], area;
    icg_triangle_geometry(s, t, n, &area);
    *l = (icg_light){.kind = ICG_LIGHT_TRIANGLE, .material = s->triangle_material[t], .index = (int)t, .area = area};
    set_planar(l, vertex(s, v[opposite]), vertex(s, v[(opposite + 1) % 3]), vertex(s, v[(opposite + 2) % 3]), n,
               false);
}

/* Whether triangles t and t + 1 (consecutive, as a polygon is cut) share an
 * edge and make a parallelogram of one material; if so, l becomes it. */
static bool parallelogram_light(const icg_scene *s, size_t t, icg_light *l)
{
    if (t + 1 >= s->triangle_count || s->triangle_material[t] != s->triangle_material[t + 1])
        return false;
    const uint32_t *a = s->triangles + 3 * t, *b = s->triangles + 3 * (t + 1);
    int shared = 0, lone_a = -1, lone_b = -1;
    for (int i = 0; i < 3; i++) {
        bool in_b = a[i] == b[0] || a[i] == b[1] || a[i] == b[2];
        bool in_a = b[i] == a[0] || b[i] == a[1] || b[i] == a[2];
        shared += in_b;
        if (!in_b)
            lone_a = i;
        if (!in_a)
            lone_b = i;
    }
    if (shared != 2 || lone_a < 0 || lone_b < 0)
        return false;
    /* the shared edge is the diagonal: a parallelogram when the two lone
     * corners mirror each other through its middle */
    const float *p = vertex(s, a[lone_a]), *q = vertex(s, b[lone_b]);
    const float *e0 = vertex(s, a[(lone_a + 1) % 3]), *e1 = vertex(s, a[(lone_a + 2) % 3]);
    float n0[3], n1[3], area0, area1;
    icg_triangle_geometry(s, t, n0, &area0);
    icg_triangle_geometry(s, t + 1, n1, &area1);
    float size = fmaxf(distance(p, q), distance(e0, e1));
    for (int k = 0; k < 3; k++)
        if (fabsf(p[k] + q[k] - e0[k] - e1[k]) > 1e-5f * size || fabsf(n0[k] - n1[k]) > 1e-4f)
            return false;
    *l = (icg_light){.kind = ICG_LIGHT_PARALLELOGRAM, .material = s->triangle_material[t], .index = (int)t,
                     .area = area0 + area1};
    set_planar(l, p, e0, e1, n0, true);
    return true;
}

static void quadric_light(const icg_scene *s, size_t q, icg_light *l)
{
    const icg_quadric *qd = &s->quadrics[q];
    *l = (icg_light){.kind = ICG_LIGHT_QUADRIC, .material = qd->material, .index = (int)q,
                     .area = icg_quadric_area(qd)};
    float r = fmaxf(qd->r0, qd->r1);
    bool along = qd->kind == ICG_QUADRIC_CYLINDER || qd->kind == ICG_QUADRIC_CONE;
    for (int k = 0; k < 3; k++)
        l->centre[k] = along ? 0.5f * (qd->p0[k] + qd->p1[k]) : qd->p0[k];
    l->size = along ? fmaxf(2 * r, qd->length) : 2 * r;
}

icg_status icg_scene_build_lights(icg_scene *s, icg_error *err)
{
    int count = 0;
    for (size_t t = 0; t < s->triangle_count; t++)
        count += sampled_emitter(&s->materials[s->triangle_material[t]]);
    for (size_t q = 0; q < s->quadric_count; q++)
        count += sampled_emitter(&s->materials[s->quadrics[q].material]);
    for (int d = 0; d < s->distant_count; d++)
        count += s->materials[s->distants[d].material].type == ICG_MAT_LIGHT;
    if (count == 0)
        return ICG_OK;
    s->lights = calloc((size_t)count, sizeof *s->lights);
    if (!s->lights)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %d lights", count);
    int n = 0;
    for (size_t t = 0; t < s->triangle_count; t++) {
        if (!sampled_emitter(&s->materials[s->triangle_material[t]]))
            continue;
        if (parallelogram_light(s, t, &s->lights[n])) {
            s->triangle_light[t] = s->triangle_light[t + 1] = n++;
            t++;
            continue;
        }
        triangle_light(s, t, &s->lights[n]);
        s->triangle_light[t] = n++;
    }
    for (size_t q = 0; q < s->quadric_count; q++) {
        if (!sampled_emitter(&s->materials[s->quadrics[q].material]))
            continue;
        quadric_light(s, q, &s->lights[n]);
        s->quadric_light[q] = n++;
    }
    for (int d = 0; d < s->distant_count; d++) {
        if (s->materials[s->distants[d].material].type != ICG_MAT_LIGHT)
            continue;
        s->lights[n++] = (icg_light){.kind = ICG_LIGHT_DISTANT, .material = s->distants[d].material, .index = d,
                                     .area = s->distants[d].solid_angle,
                                     .size = 2 * acosf(s->distants[d].cos_half_angle)};
    }
    s->light_count = n;
    return ICG_OK;
}
