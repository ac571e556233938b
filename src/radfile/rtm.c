/* rtm: Radiance's compiled mesh (obj2mesh): header, format number (319 plus
 * the size of an object id), the bounding cube as four number strings, the
 * (u,v) limits as four reals, the octree of triangle ids, the materials as
 * a scene block, then the patches: vertices quantised to 32 bits across the
 * cube, optional 32-bit direction codes and (u,v), local triangles, their
 * materials, and triangles joining one or two other patches. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "radfile_internal.h"

#define ICG_RTM_MAGIC 319   /* 1 * 8 + 311 */
#define RTM_JOINED 0x80u    /* in `pending`: a vertex still holds a raw patch:index id */

typedef struct {
    icg_rtm *m;
    size_t vcap, tcap;
    unsigned char *pending;   /* per triangle: bit k set when v[k] is a raw id */
} rtm_build;

static icg_status grow(void **p, size_t *cap, size_t need, size_t elsize, const char *path,
                       icg_error *err)
{
    if (need <= *cap)
        return ICG_OK;
    size_t n = *cap ? *cap : 1024;
    while (n < need)
        n *= 2;
    void *q = realloc(*p, n * elsize);
    if (!q)
        return icg_error_set(err, ICG_ERR_NOMEM, "%s: no memory for the mesh", path);
    *p = q;
    *cap = n;
    return ICG_OK;
}

static icg_status reserve(rtm_build *b, size_t verts, size_t tris, const char *path, icg_error *err)
{
    icg_rtm *m = b->m;
    size_t vc = b->vcap, tc = b->tcap;
    size_t nv = m->vertex_count + verts, nt = m->triangle_count + tris;
    icg_status st = grow((void **)&m->pos, &vc, nv, sizeof *m->pos, path, err);
    if (st == ICG_OK) { vc = b->vcap; st = grow((void **)&m->normal, &vc, nv, sizeof *m->normal, path, err); }
    if (st == ICG_OK) { vc = b->vcap; st = grow((void **)&m->uv, &vc, nv, sizeof *m->uv, path, err); }
    if (st == ICG_OK) { vc = b->vcap; st = grow((void **)&m->flags, &vc, nv, 1, path, err); }
    if (st == ICG_OK) { tc = b->tcap; st = grow((void **)&m->triangles, &tc, nt, sizeof *m->triangles, path, err); }
    if (st == ICG_OK) { tc = b->tcap; st = grow((void **)&b->pending, &tc, nt, 1, path, err); }
    if (st == ICG_OK) {
        b->vcap = vc;
        b->tcap = tc;
    }
    return st;
}

/* Radiance's 32-bit direction code: the smaller of |x|,|y| in bits 5-17,
 * the smaller of |z| and the larger of |x|,|y| in bits 18-30 (both scaled by
 * 11584.5), the third component from the unit length; bit 3 tells whether x
 * is the smaller of the first pair, bit 4 whether z is the smaller of the
 * second, bits 0-2 the signs of x, y, z.  0 means no normal. */
static void decode_normal(uint32_t code, float n[3])
{
    const double scale = 1.0 / 11584.5;
    double a = (double)(code >> 5 & 0x1fff) * scale;
    double b = (double)(code >> 18 & 0x1fff) * scale;
    double c2 = 1.0 - a * a - b * b;
    double c = c2 > 0 ? sqrt(c2) : 0.0;
    double big_xy = (code & 16) ? c : b;
    double z = (code & 16) ? b : c;
    double x = (code & 8) ? a : big_xy;
    double y = (code & 8) ? big_xy : a;
    if (code & 1) x = -x;
    if (code & 2) y = -y;
    if (code & 4) z = -z;
    double len = sqrt(x * x + y * y + z * z);
    if (len > 0) {
        x /= len; y /= len; z /= len;
    }
    n[0] = (float)x;
    n[1] = (float)y;
    n[2] = (float)z;
}

static icg_status get_int(icg_octree_in *in, int siz, const char *why, int64_t lo, int64_t hi,
                          int64_t *v, icg_error *err)
{
    icg_status st = icg_octree_in_int(in, siz, why, v, err);
    if (st != ICG_OK)
        return st;
    if (*v < lo || *v > hi) {
        in->pos -= (size_t)siz;
        return icg_octree_in_bad(in, err, "%s is %lld (%lld to %lld expected)", why, (long long)*v,
                                 (long long)lo, (long long)hi);
    }
    return ICG_OK;
}

static icg_status get_material(icg_octree_in *in, size_t nmats, int32_t *mat, icg_error *err)
{
    int64_t v;
    icg_status st = icg_octree_in_int(in, 2, "a triangle's material", &v, err);
    if (st != ICG_OK)
        return st;
    if (v < -1 || v >= (int64_t)nmats) {
        in->pos -= 2;
        return icg_octree_in_bad(in, err, "a triangle has material %lld; the mesh has %zu",
                                 (long long)v, nmats);
    }
    *mat = (int32_t)v;
    return ICG_OK;
}

static icg_status read_patch(icg_octree_in *in, rtm_build *b, size_t pn, icg_error *err)
{
    icg_rtm *m = b->m;
    int64_t flags, nv, nt, nmat, nj1, nj2, v;
    icg_status st;
    size_t at = in->pos;
    if ((st = icg_octree_in_int(in, 1, "a patch's flags", &flags, err)) != ICG_OK)
        return st;
    if (!(flags & 1) || (flags & ~7)) {
        in->pos = at;
        return icg_octree_in_bad(in, err, "patch %zu has flags %lld", pn, (long long)flags);
    }
    if ((st = get_int(in, 2, "a patch's vertex count", 1, 256, &nv, err)) != ICG_OK)
        return st;
    size_t bytes = (size_t)nv * (12 + ((flags & 2) ? 4 : 0) + ((flags & 4) ? 8 : 0));
    if (bytes > in->size - in->pos)
        return icg_octree_in_truncated(in, "a patch's vertices", err);
    /* at most 512 + 256 + 256 triangles */
    if ((st = reserve(b, (size_t)nv, 1024, in->path, err)) != ICG_OK)
        return st;
    icg_rtm_patch *p = &m->patches[pn];
    p->first_vertex = m->vertex_count;
    p->vertex_count = (size_t)nv;
    p->first_triangle = m->triangle_count;
    const double step = m->size / 4294967296.0;
    size_t v0 = m->vertex_count;
    for (size_t i = 0; i < (size_t)nv; i++) {
        for (int k = 0; k < 3; k++) {
            icg_octree_in_int(in, 4, "a vertex", &v, err);
            m->pos[v0 + i][k] = m->origin[k] + ((double)(uint32_t)v + 0.5) * step;
        }
        m->flags[v0 + i] = 0;
        m->normal[v0 + i][0] = m->normal[v0 + i][1] = m->normal[v0 + i][2] = 0.0f;
        m->uv[v0 + i][0] = m->uv[v0 + i][1] = 0.0;
    }
    if (flags & 2)
        for (size_t i = 0; i < (size_t)nv; i++) {
            icg_octree_in_int(in, 4, "a vertex normal", &v, err);
            if ((uint32_t)v) {
                decode_normal((uint32_t)v, m->normal[v0 + i]);
                m->flags[v0 + i] |= ICG_RTM_NORMAL;
            }
        }
    if (flags & 4) {
        if (!(m->uv_max[0] - m->uv_min[0] > 1e-6) || !(m->uv_max[1] - m->uv_min[1] > 1e-6))
            return icg_octree_in_bad(in, err, "patch %zu has (u,v) but the mesh has no (u,v) limits", pn);
        for (size_t i = 0; i < (size_t)nv; i++) {
            int64_t uv[2];
            icg_octree_in_int(in, 4, "a vertex (u,v)", &uv[0], err);
            icg_octree_in_int(in, 4, "a vertex (u,v)", &uv[1], err);
            if ((uint32_t)uv[0]) {
                for (int k = 0; k < 2; k++)
                    m->uv[v0 + i][k] = m->uv_min[k] + (m->uv_max[k] - m->uv_min[k]) *
                                       ((double)(uint32_t)uv[k] + 0.5) / 4294967296.0;
                m->flags[v0 + i] |= ICG_RTM_UV;
            }
        }
    }
    m->vertex_count += (size_t)nv;
    /* local triangles */
    if ((st = get_int(in, 2, "a patch's triangle count", 0, 512, &nt, err)) != ICG_OK)
        return st;
    size_t t0 = m->triangle_count;
    for (size_t i = 0; i < (size_t)nt; i++) {
        icg_rtm_triangle *t = &m->triangles[t0 + i];
        for (int k = 0; k < 3; k++) {
            if ((st = icg_octree_in_int(in, 1, "a triangle", &v, err)) != ICG_OK)
                return st;
            if ((v & 0xff) >= nv) {
                in->pos--;
                return icg_octree_in_bad(in, err, "a triangle of patch %zu uses vertex %lld of %lld",
                                         pn, (long long)(v & 0xff), (long long)nv);
            }
            t->v[k] = (uint32_t)(v0 + (size_t)(v & 0xff));
        }
        b->pending[t0 + i] = 0;
    }
    if ((st = icg_octree_in_int(in, 2, "a patch's material count", &nmat, err)) != ICG_OK)
        return st;
    if (nmat > 1 && nmat != nt) {
        in->pos -= 2;
        return icg_octree_in_bad(in, err, "patch %zu has %lld triangles but %lld materials", pn,
                                 (long long)nt, (long long)nmat);
    }
    int32_t sole = -1;
    if (nmat <= 1 && (st = get_material(in, m->material_count, &sole, err)) != ICG_OK)
        return st;
    for (size_t i = 0; i < (size_t)nt; i++) {
        m->triangles[t0 + i].material = sole;
        if (nmat > 1 && (st = get_material(in, m->material_count, &m->triangles[t0 + i].material,
                                           err)) != ICG_OK)
            return st;
    }
    m->triangle_count += (size_t)nt;
    /* triangles joining another patch (one raw vertex) or two (two) */
    for (int joins = 1; joins <= 2; joins++) {
        int64_t *count = joins == 1 ? &nj1 : &nj2;
        if ((st = get_int(in, 2, joins == 1 ? "a patch's joiner count" : "a patch's double joiner count",
                          0, 256, count, err)) != ICG_OK)
            return st;
        size_t j0 = m->triangle_count;
        for (size_t i = 0; i < (size_t)*count; i++) {
            icg_rtm_triangle *t = &m->triangles[j0 + i];
            b->pending[j0 + i] = 0;
            for (int k = 0; k < 3; k++) {
                if (k < joins) {
                    if ((st = icg_octree_in_int(in, 4, "a joiner triangle", &v, err)) != ICG_OK)
                        return st;
                    t->v[k] = (uint32_t)v;
                    b->pending[j0 + i] |= (unsigned char)(1u << k);
                    continue;
                }
                if ((st = icg_octree_in_int(in, 1, "a joiner triangle", &v, err)) != ICG_OK)
                    return st;
                if ((v & 0xff) >= nv) {
                    in->pos--;
                    return icg_octree_in_bad(in, err, "a joiner triangle of patch %zu uses vertex %lld of %lld",
                                             pn, (long long)(v & 0xff), (long long)nv);
                }
                t->v[k] = (uint32_t)(v0 + (size_t)(v & 0xff));
            }
            if ((st = get_material(in, m->material_count, &t->material, err)) != ICG_OK)
                return st;
        }
        m->triangle_count += (size_t)*count;
    }
    p->triangle_count = m->triangle_count - p->first_triangle;
    return ICG_OK;
}

/* Joiner vertices name patch:index (patch in bits 8 and up); they may be
 * in any patch, so they are resolved once all are read. */
static icg_status resolve_joiners(rtm_build *b, const char *path, icg_error *err)
{
    icg_rtm *m = b->m;
    for (size_t t = 0; t < m->triangle_count; t++)
        for (int k = 0; k < 3; k++) {
            if (!(b->pending[t] & (1u << k)))
                continue;
            uint32_t id = m->triangles[t].v[k];
            size_t pn = id >> 8, idx = id & 0xff;
            if ((int32_t)id < 0 || pn >= m->patch_count || idx >= m->patches[pn].vertex_count)
                return icg_error_set(err, ICG_ERR_INPUT,
                                     "%s: damaged mesh: triangle %zu joins vertex %zu of patch %zu, "
                                     "which does not exist (%zu patches)",
                                     path, t, idx, pn, m->patch_count);
            m->triangles[t].v[k] = (uint32_t)(m->patches[pn].first_vertex + idx);
        }
    return ICG_OK;
}

static int is_surface_type(const char *t)
{
    static const char *const surfaces[] = {"polygon", "cone", "sphere", "ring", "cylinder",
                                           "instance", "cup", "bubble", "tube", "mesh", "source"};
    for (size_t i = 0; i < sizeof surfaces / sizeof *surfaces; i++)
        if (!strcmp(t, surfaces[i]))
            return 1;
    return 0;
}

static icg_status read_body(icg_octree_in *in, icg_rtm *m, rtm_build *b, icg_error *err)
{
    int64_t v;
    icg_status st;
    static const char *const cube_what[4] = {"the cube's x", "the cube's y", "the cube's z",
                                             "the cube's size"};
    if ((st = icg_octree_in_header(in, "Radiance_tmesh", &m->header, err)) != ICG_OK)
        return st;
    if ((st = icg_octree_in_int(in, 2, "the format number", &v, err)) != ICG_OK)
        return st;
    if (v - ICG_RTM_MAGIC < 1 || v - ICG_RTM_MAGIC > 8) {
        in->pos -= 2;
        return icg_octree_in_bad(in, err, "format number %lld (%d to %d expected)", (long long)v,
                                 ICG_RTM_MAGIC + 1, ICG_RTM_MAGIC + 8);
    }
    int objsize = (int)(v - ICG_RTM_MAGIC);
    double cube[4];
    for (int i = 0; i < 4; i++)
        if ((st = icg_octree_in_number(in, cube_what[i], &cube[i], err)) != ICG_OK)
            return st;
    if (!(cube[3] > 0))
        return icg_octree_in_bad(in, err, "the cube's size is %g", cube[3]);
    for (int i = 0; i < 3; i++)
        m->origin[i] = cube[i];
    m->size = cube[3];
    for (int i = 0; i < 2; i++) {
        if ((st = icg_octree_in_real(in, "the (u,v) limits", &m->uv_min[i], err)) != ICG_OK ||
            (st = icg_octree_in_real(in, "the (u,v) limits", &m->uv_max[i], err)) != ICG_OK)
            return st;
    }
    if ((st = icg_octree_in_skip_tree(in, objsize, 0, err)) != ICG_OK)
        return st;
    icg_octree_block mats;
    if ((st = icg_octree_in_scene(in, objsize, &mats, err)) != ICG_OK)
        return st;
    m->materials = mats.prims;
    m->material_count = mats.count;
    m->text_ = mats.text;
    m->strs_ = mats.strs;
    m->reals_ = mats.reals;
    for (size_t i = 0; i < m->material_count; i++)
        if (is_surface_type(m->materials[i].type))
            return icg_error_set(err, ICG_ERR_INPUT,
                                 "%s: damaged mesh: its material %zu is a %s (%s), not a modifier",
                                 in->path, i, m->materials[i].type, m->materials[i].name);
    int64_t np;
    if ((st = get_int(in, 4, "the patch count", 0, (int64_t)1 << 22, &np, err)) != ICG_OK)
        return st;
    if ((size_t)np * 25 > in->size - in->pos)   /* a patch takes 25 bytes at least */
        return icg_octree_in_truncated(in, "the patches", err);
    m->patches = calloc(np ? (size_t)np : 1, sizeof *m->patches);
    if (!m->patches)
        return icg_error_set(err, ICG_ERR_NOMEM, "%s: no memory for %lld patches", in->path,
                             (long long)np);
    m->patch_count = (size_t)np;
    for (size_t i = 0; i < m->patch_count; i++)
        if ((st = read_patch(in, b, i, err)) != ICG_OK)
            return st;
    return resolve_joiners(b, in->path, err);
}

icg_status icg_rtm_read(const char *path, icg_rtm *out, icg_error *err)
{
    memset(out, 0, sizeof *out);
    icg_octree_in in;
    icg_status st = icg_octree_in_open(&in, path, "mesh", err);
    if (st != ICG_OK)
        return st;
    rtm_build b = {out, 0, 0, NULL};
    st = read_body(&in, out, &b, err);
    free(b.pending);
    icg_octree_in_close(&in);
    if (st != ICG_OK)
        icg_rtm_free(out);
    return st;
}

void icg_rtm_free(icg_rtm *m)
{
    if (!m)
        return;
    free(m->pos);
    free(m->normal);
    free(m->uv);
    free(m->flags);
    free(m->triangles);
    free(m->patches);
    free(m->materials);
    free(m->header);
    free(m->text_);
    free(m->strs_);
    free(m->reals_);
    memset(m, 0, sizeof *m);
}
