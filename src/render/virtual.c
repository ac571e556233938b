/* virtual.c: Radiance's virtual light sources (src/rt/virtuals.c and
 * m_mirror.c there): a light seen in a planar mirror lights the scene
 * through the direct calculation, as if it stood at its mirror image.
 *
 * Each light gets an image in every planar mirror (polygon or ring of
 * `mirror`) whose reflecting side some of it is in front of; an image gets
 * images in the other mirrors in turn, up to -dr mirrors deep. A pretest
 * (-dp) shoots rays from points on the mirror to the light and drops the
 * images no ray reaches: a light shelf in the shade of its building makes
 * none. At a shading point the light is sampled from the point's own mirror
 * image (distances and solid angles are the same there), and each shadow
 * ray is folded back: it must meet the mirrors in turn, on their reflecting
 * side and where they are, and then reach the light, with only glass on
 * the way. The mirrors' reflectances multiply what arrives. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/hash.h"
#include "direct.h"

#define MAX_VIRTUALS 100000  /* images of lights in mirrors: beyond this the scene wants -dr 0 */
#define MIN_PRETEST 16       /* Radiance's MINSAMPLES */
#define MAX_PRETEST 4096

static inline float dot3(const float *a, const float *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* x through the plane of m: a point, or (point false) a direction. */
static void reflect(const icg_mirror *m, bool point, const float x[3], float out[3])
{
    float h = dot3(m->normal, x) - (point ? m->offset : 0);
    for (int k = 0; k < 3; k++)
        out[k] = x[k] - 2 * h * m->normal[k];
}

void icg_virtual_image(const icg_integrator *in, const icg_virtual *v, int first, bool point, const float pos[3],
                       float out[3])
{
    memcpy(out, pos, 3 * sizeof *out);
    for (int i = first; i < v->relays; i++)
        reflect(&in->mirrors[v->mirror[i]], point, out, out);
}

void icg_virtual_unfold(const icg_integrator *in, const icg_virtual *v, int first, const float dir[3], float out[3])
{
    memcpy(out, dir, 3 * sizeof *out);
    for (int i = v->relays - 1; i >= first; i--)
        reflect(&in->mirrors[v->mirror[i]], false, out, out);
}

bool icg_virtual_reaches(const icg_integrator *in, const icg_virtual *v, const float pos[3])
{
    const icg_mirror *m = &in->mirrors[v->mirror[0]];
    float h = dot3(m->normal, pos) - m->offset;
    if (h <= 0)
        return false; /* behind the mirror */
    bool distant = in->lights[v->light].kind == ICG_LIGHT_DISTANT;
    float dir[3], len = 1;
    for (int k = 0; k < 3; k++)
        dir[k] = distant ? v->image[k] : v->image[k] - pos[k];
    if (!distant) {
        len = sqrtf(dot3(dir, dir));
        if (!(len > 0))
            return false;
        for (int k = 0; k < 3; k++)
            dir[k] /= len;
    }
    float towards = -dot3(dir, m->normal);
    if (towards < 1e-3f)
        return true; /* the image grazes the plane or stands before it: let the shadow rays decide */
    /* where the line to the image's centre crosses the plane, against the
     * disc that holds the mirror, widened by how far off that line the
     * light's edges pass there */
    float t = h / towards, x[3];
    for (int k = 0; k < 3; k++)
        x[k] = pos[k] + t * dir[k] - m->centre[k];
    float slack = distant ? v->radius * t : v->radius * t / len;
    float reach = m->radius + slack;
    return dot3(x, x) <= reach * reach;
}

void icg_virtual_transmittance(const icg_integrator *in, icg_path *path, const icg_virtual *v, int first,
                               const float org[3], const float dir[3], float dist, float tr[3])
{
    icg_shadow_ray r;
    icg_shadow_ray_start(path, org, dir, dist, &r);
    tr[0] = tr[1] = tr[2] = 1;
    for (int i = first; i < v->relays; i++) {
        const icg_mirror *m = &in->mirrors[v->mirror[i]];
        icg_hit h;
        /* towards the mirror's reflecting side, and meeting it first */
        if (!(dot3(r.d, m->normal) < 0) ||
            icg_shadow_follow(in, path, v->light, v->mirror[i], &r, tr, &h) != ICG_SHADOW_AT_MIRROR) {
            tr[0] = tr[1] = tr[2] = 0;
            return;
        }
        const float *c = in->materials[m->material].color;
        for (int k = 0; k < 3; k++) {
            tr[k] *= c[k];
            r.p[k] = h.pos[k] + h.offset * m->normal[k];
        }
        reflect(m, false, r.d, r.d);
        r.dist -= h.t;
    }
    if (icg_shadow_follow(in, path, v->light, -1, &r, tr, NULL) != ICG_SHADOW_ARRIVED)
        tr[0] = tr[1] = tr[2] = 0;
}

/* Radiance's pretest (vstestvis): from points on v's first mirror, rays
 * to the light through the rest of the way; false when none gets there.
 * The number of points grows with the mirror's share of what the light
 * sees (of the scene, for a distant light), as Radiance counts them. */
static bool pretest(const icg_integrator *in, const icg_virtual *v, const float target[3], uint64_t salt)
{
    int density = in->opt->direct_pretest;
    if (density <= 0)
        return true;
    const icg_mirror *m = &in->mirrors[v->mirror[0]];
    const icg_light *l = &in->lights[v->light];
    double n;
    if (l->kind == ICG_LIGHT_DISTANT) {
        float lo[3], hi[3], cube = 0;
        icg_scene_bounds(in->scene, lo, hi);
        for (int k = 0; k < 3; k++)
            cube = fmaxf(cube, hi[k] - lo[k]);
        n = cube > 0 ? 32.0 * m->radius * m->radius / ((double)cube * cube) * density : MAX_PRETEST;
    } else {
        float d[3] = {target[0] - m->centre[0], target[1] - m->centre[1], target[2] - m->centre[2]};
        double d2 = dot3(d, d), r2 = (double)m->radius * m->radius;
        n = d2 > 0 ? 2 * M_PI * (1 - sqrt(1 / (1 + r2 / d2))) * density : 2 * M_PI * density;
    }
    int count = n < MIN_PRETEST ? MIN_PRETEST : n > MAX_PRETEST ? MAX_PRETEST : (int)(n + 0.5);
    icg_ray_counts counts = {0};
    icg_path path = {.counts = &counts};
    for (int s = 0; s < count; s++) {
        uint64_t h = icg_hash_mix(salt * 0x9e3779b97f4a7c15ULL + (uint64_t)s);
        float u[5];
        for (int k = 0; k < 5; k++) {
            h = icg_hash_mix(h + (uint64_t)k);
            u[k] = (float)(h >> 40) * (1.0f / 16777216.0f);
        }
        float p[3], from[3], dir[3];
        icg_mirror_sample(in->scene, v->mirror[0], u[0], u[1], u[2], p);
        icg_virtual_image(in, v, 1, true, p, from);
        icg_light_sample ls;
        if (!icg_light_sample_at(in->scene, v->light, from, u[3], u[4], &ls))
            continue;
        icg_virtual_unfold(in, v, 1, ls.dir, dir);
        if (dot3(dir, m->normal) <= 0)
            continue;
        float off = icg_ray_offset(p, 0);
        for (int k = 0; k < 3; k++)
            p[k] += off * m->normal[k];
        float dist = isinf(ls.distance) ? INFINITY : ls.distance * (1 - 1e-4f) - icg_ray_offset(ls.pos, ls.distance), tr[3];
        if (!(dist > 0))
            continue;
        icg_virtual_transmittance(in, &path, v, 1, p, dir, dist, tr);
        if (tr[0] > 0 || tr[1] > 0 || tr[2] > 0)
            return true;
    }
    return false;
}

typedef struct {
    const icg_integrator *in;
    icg_virtual *list;
    int count, cap;
    icg_error *err;
} builder;

/* The images of `from` (a light, or an image of it: v with its chain, or
 * v.relays 0 for the light itself) in every mirror it stands before, and
 * theirs in turn while relays are left. */
static icg_status project(builder *b, const icg_virtual *from, int relays_left)
{
    const icg_integrator *in = b->in;
    const icg_light *l = &in->lights[from->light];
    const icg_material *emitter = &in->materials[l->material];
    bool distant = l->kind == ICG_LIGHT_DISTANT;
    for (int j = 0; j < in->mirror_count; j++) {
        const icg_mirror *m = &in->mirrors[j];
        if (from->relays > 0 && j == from->mirror[0])
            continue;
        /* some of the light before the reflecting side (mir_proj) */
        float ahead = dot3(m->normal, from->image) - (distant ? 0 : m->offset);
        if (ahead <= -from->radius)
            continue;
        if (from->relays > 0) { /* the new mirror partly before the one the light comes from next */
            const icg_mirror *next = &in->mirrors[from->mirror[0]];
            if (dot3(next->normal, m->centre) - next->offset <= -m->radius)
                continue;
        }
        if (!distant && emitter->type == ICG_MAT_GLOW) { /* a glow lights nothing beyond its radius */
            float d[3] = {m->centre[0] - from->image[0], m->centre[1] - from->image[1],
                          m->centre[2] - from->image[2]};
            if (sqrtf(dot3(d, d)) - m->radius > emitter->glow_radius)
                continue;
        }
        icg_virtual v = *from;
        memmove(v.mirror + 1, v.mirror, (size_t)v.relays * sizeof v.mirror[0]);
        v.mirror[0] = j;
        v.relays++;
        const float *c = in->materials[m->material].color;
        for (int k = 0; k < 3; k++)
            v.color[k] *= c[k];
        reflect(m, !distant, from->image, v.image);
        if (!(v.color[0] > 0 || v.color[1] > 0 || v.color[2] > 0) ||
            !pretest(in, &v, from->image, (uint64_t)b->count * 131 + (uint64_t)j))
            continue;
        if (b->count == MAX_VIRTUALS)
            return icg_error_set(b->err, ICG_ERR_INPUT,
                                 "more than %d images of lights in mirrors (virtual sources): use -dr 0, or "
                                 "a smaller -dr",
                                 MAX_VIRTUALS);
        if (b->count == b->cap) {
            int cap = b->cap ? 2 * b->cap : 16;
            icg_virtual *p = realloc(b->list, (size_t)cap * sizeof *p);
            if (!p)
                return icg_error_set(b->err, ICG_ERR_NOMEM, "out of memory for %d virtual sources", cap);
            b->list = p, b->cap = cap;
        }
        b->list[b->count++] = v;
        icg_status st;
        if (relays_left > 1 && v.relays < ICG_MAX_RELAYS && (st = project(b, &v, relays_left - 1)))
            return st;
    }
    return ICG_OK;
}

icg_status icg_virtuals_build(const icg_integrator *in, icg_virtual **out, int *count, icg_error *err)
{
    *out = NULL;
    *count = 0;
    if (in->opt->direct_relays <= 0 || in->mirror_count == 0)
        return ICG_OK;
    int distant_count;
    const icg_distant *distants = icg_scene_distants(in->scene, &distant_count);
    builder b = {.in = in, .err = err};
    icg_status st = ICG_OK;
    for (int l = 0; l < in->light_count && !st; l++) {
        const icg_light *light = &in->lights[l];
        icg_virtual v = {.light = l, .color = {1, 1, 1}};
        if (light->kind == ICG_LIGHT_DISTANT) {
            memcpy(v.image, distants[light->index].dir, sizeof v.image);
            v.radius = tanf(0.5f * light->size);
        } else {
            memcpy(v.image, light->centre, sizeof v.image);
            v.radius = 0.5f * light->size;
        }
        st = project(&b, &v, in->opt->direct_relays);
    }
    if (st) {
        free(b.list);
        return st;
    }
    *out = b.list;
    *count = b.count;
    return ICG_OK;
}
