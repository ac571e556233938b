/* mirrors.c: the planar mirrors of a scene, Radiance's virtual source
 * objects. A `polygon` or `ring` whose material is `mirror` relays light
 * sources into the scene (the renderer's virtual sources, render/virtual.c);
 * its triangles are consecutive, as icg_polygon_add cut them. Mirrors of a
 * mesh are not relays, as in Radiance (they have no single plane). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scene_internal.h"

static icg_status add_mirror(icg_scene *s, const icg_mirror *m, icg_error *err)
{
    if (s->mirror_count == s->mirror_cap) {
        int cap = s->mirror_cap ? 2 * s->mirror_cap : 8;
        icg_mirror *p = realloc(s->mirrors, (size_t)cap * sizeof *p);
        if (!p)
            return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %d mirrors", cap);
        s->mirrors = p, s->mirror_cap = cap;
    }
    s->mirrors[s->mirror_count++] = *m;
    return ICG_OK;
}

icg_status icg_scene_add_mirror_polygon(icg_scene *s, size_t first, size_t count, icg_error *err)
{
    if (count == 0)
        return ICG_OK;
    icg_mirror m = {.material = s->triangle_material[first], .first_triangle = first, .triangle_count = count,
                    .quadric = -1};
    float n[3], area = 0;
    double c[3] = {0, 0, 0};
    int corners = 0;
    for (size_t t = first; t < first + count; t++) {
        float a;
        icg_triangle_geometry(s, t, n, &a);
        area += a;
        for (int i = 0; i < 3; i++, corners++)
            for (int k = 0; k < 3; k++)
                c[k] += s->vertices[3 * s->triangles[3 * t + i] + k];
    }
    icg_triangle_geometry(s, first, m.normal, NULL); /* one plane: every triangle has the polygon's normal */
    for (int k = 0; k < 3; k++)
        m.centre[k] = (float)(c[k] / corners);
    for (size_t t = first; t < first + count; t++)
        for (int i = 0; i < 3; i++) {
            const float *v = s->vertices + 3 * s->triangles[3 * t + i];
            float d[3] = {v[0] - m.centre[0], v[1] - m.centre[1], v[2] - m.centre[2]};
            m.radius = fmaxf(m.radius, sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
        }
    m.offset = m.normal[0] * m.centre[0] + m.normal[1] * m.centre[1] + m.normal[2] * m.centre[2];
    m.area = area;
    return add_mirror(s, &m, err);
}

icg_status icg_scene_add_mirror_ring(icg_scene *s, int quadric, icg_error *err)
{
    const icg_quadric *q = &s->quadrics[quadric];
    icg_mirror m = {.material = q->material, .quadric = quadric, .radius = q->r1,
                    .area = (float)M_PI * (q->r1 * q->r1 - q->r0 * q->r0)};
    memcpy(m.normal, q->axis, sizeof m.normal);
    memcpy(m.centre, q->p0, sizeof m.centre);
    m.offset = m.normal[0] * m.centre[0] + m.normal[1] * m.centre[1] + m.normal[2] * m.centre[2];
    return add_mirror(s, &m, err);
}

const icg_mirror *icg_scene_mirrors(const icg_scene *s, int *count)
{
    *count = s->mirror_count;
    return s->mirrors;
}

bool icg_scene_hit_on_mirror(const icg_scene *s, int mirror, const icg_hit *hit)
{
    const icg_mirror *m = &s->mirrors[mirror];
    if (m->quadric >= 0)
        return hit->geom_id == s->quadric_geom && hit->prim_id == (unsigned)m->quadric;
    return hit->geom_id == s->triangle_geom && hit->prim_id >= m->first_triangle &&
           hit->prim_id < m->first_triangle + m->triangle_count;
}

void icg_mirror_sample(const icg_scene *s, int mirror, float u1, float u2, float u3, float pos[3])
{
    const icg_mirror *m = &s->mirrors[mirror];
    if (m->quadric >= 0) {
        const icg_quadric *q = &s->quadrics[m->quadric];
        float n[3];
        icg_quadric_sample(q, u1, u2, pos, n);
        (void)u3;
        return;
    }
    /* a triangle by its share of the area (a polygon has few), then a
     * point uniform on it */
    size_t t = m->first_triangle, last = m->first_triangle + m->triangle_count - 1;
    float target = u1 * m->area, sum = 0, n[3], a = 0;
    for (; t < last; t++) {
        icg_triangle_geometry(s, t, n, &a);
        if ((sum += a) >= target)
            break;
    }
    float su = sqrtf(u2), b0 = 1 - su, b1 = u3 * su;
    const float *p0 = s->vertices + 3 * s->triangles[3 * t], *p1 = s->vertices + 3 * s->triangles[3 * t + 1],
                *p2 = s->vertices + 3 * s->triangles[3 * t + 2];
    for (int k = 0; k < 3; k++)
        pos[k] = b0 * p0[k] + b1 * p1[k] + (1 - b0 - b1) * p2[k];
}
