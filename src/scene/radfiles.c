/* radfiles.c: Radiance's binary scene files in a scene (src/radfile/ reads
 * them): a `mesh` of a .rtm (obj2mesh) and an `instance` of a frozen octree
 * (oconv -f). Their own materials and patterns live in a name space of
 * their own, as in Radiance, where they refer to each other by position:
 * each gets a name no scene file can write (NAME`iN), and their patterns
 * see the primitive's transform. Their triangles are kept once per file and
 * placed as Embree instances (instances.c); a placement whose materials
 * emit or mirror light is copied into the scene instead, as are the
 * octree's other surfaces (spheres, cones, ..., nested meshes and instances,
 * which get prototypes of their own). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/path.h"
#include "radfile/radfile.h"
#include "scene_internal.h"

/* What add_private adds of a list of primitives. */
enum { ADD_MODIFIERS = 1, ADD_POLYGONS = 2, ADD_OTHER_SURFACES = 4 };

/* The private names of a list of primitives, by position (NAME`iN, N the
 * scene's count of such name spaces; NAME`iN`P for a name defined again at
 * position P, so references by position stay exact), and the material each
 * modifier made (-1 for patterns, surfaces and those not added). */
typedef struct {
    char (*names)[64];
    int *material;
    size_t count;
} private_names;

static void private_names_free(private_names *pn)
{
    free(pn->names);
    free(pn->material);
}

static icg_status name_privately(icg_scene *s, const icg_octree_prim *prims, size_t count, const char *file,
                                 private_names *pn, icg_error *err)
{
    int space = ++s->name_spaces;
    pn->count = count;
    pn->names = calloc(count ? count : 1, sizeof *pn->names);
    pn->material = malloc((count ? count : 1) * sizeof *pn->material);
    if (!pn->names || !pn->material)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < count; i++) {
        pn->material[i] = -1;
        bool again = false;
        for (size_t j = i; !icg_surface_type(prims[i].type) && !again && j-- > 0;)
            again = !icg_surface_type(prims[j].type) && !strcmp(prims[j].name, prims[i].name);
        int n = again ? snprintf(pn->names[i], sizeof pn->names[i], "%s`i%d`%zu", prims[i].name, space, i)
                      : snprintf(pn->names[i], sizeof pn->names[i], "%s`i%d", prims[i].name, space);
        if (n >= (int)sizeof pn->names[i])
            return icg_error_set(err, ICG_ERR_INPUT, "%s: the name '%s' is too long for icgrid (at most 55 "
                                 "characters in a mesh or an instance)", file, prims[i].name);
    }
    return ICG_OK;
}

static icg_status add_private(icg_scene *s, const icg_octree_prim *prims, size_t count, const char *file,
                              const char *dir, const icg_xform *xf, int what, private_names *pn, icg_error *err)
{
    icg_status st = pn->names ? ICG_OK : name_privately(s, prims, count, file, pn, err);
    for (size_t i = 0; !st && i < count; i++) {
        const icg_octree_prim *p = &prims[i];
        const char *mod = p->modifier_index >= 0 && (size_t)p->modifier_index < i ? pn->names[p->modifier_index]
                                                                                    : p->modifier;
        bool surface = icg_surface_type(p->type);
        int kind = !surface ? ADD_MODIFIERS : !strcmp(p->type, "polygon") ? ADD_POLYGONS : ADD_OTHER_SURFACES;
        if (!(what & kind))
            continue;
        if (!surface && xf->modifier[0])
            continue; /* an instance under a material of its own: its materials are never used */
        /* the string arguments that name other modifiers name them in the list's own name space */
        int refs = !strcmp(p->type, "alias") || !strcmp(p->type, "illum") || !strcmp(p->type, "mirror") ? 1
                   : !strncmp(p->type, "mix", 3)                                                        ? 2
                   : !strcmp(p->type, "antimatter")                                                     ? p->nstr
                                                                                                         : 0;
        const char **sa = NULL;
        if (refs > 0 && p->nstr > 0) {
            if (!(sa = malloc((size_t)p->nstr * sizeof *sa)))
                return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
            for (int k = 0; k < p->nstr; k++) {
                sa[k] = p->strs[k];
                for (size_t j = i; k < refs && j-- > 0;)
                    if (!strcmp(prims[j].name, p->strs[k])) {
                        sa[k] = pn->names[j];
                        break;
                    }
            }
        }
        st = icg_primitive_add(s, mod, p->type, surface ? p->name : pn->names[i], p->nstr, sa ? sa : p->strs,
                               p->nint, p->nreal, p->reals, file, 0, dir, xf, err);
        free(sa);
        if (!st && !surface)
            pn->material[i] = icg_scene_find_material(s, pn->names[i]);
    }
    return st;
}

/* Places prototype `proto` under xf with these slot materials, or says it
 * cannot (*placed false: the caller copies the triangles). */
static icg_status place(icg_scene *s, int proto, const icg_xform *xf, const int *material, size_t count, bool *placed,
                        icg_error *err)
{
    *placed = icg_prototype_can_place(s, &s->prototypes[proto], material);
    if (!*placed || !s->prototypes[proto].geometry->triangle_count)
        return ICG_OK;
    int *own = malloc((count ? count : 1) * sizeof *own);
    if (!own)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    memcpy(own, material, count * sizeof *own);
    return icg_instance_add(s, proto, xf, own, err);
}

/* The prototype of a mesh: its vertices and triangles in its own
 * coordinates; own materials: slot = the mesh's material index (triangles of
 * none are void and dropped, as Radiance does), else one slot. */
static icg_status rtm_prototype(icg_scene *s, const icg_rtm *m, const char *path, bool own, int *proto,
                                icg_error *err)
{
    icg_status st = icg_prototype_add(s, path, own, own ? (int)m->material_count : 1, proto, err);
    if (st)
        return st;
    icg_prototype *p = &s->prototypes[*proto];
    icg_scene *g = p->geometry;
    for (size_t i = 0; !st && i < m->vertex_count; i++) {
        float pos[3] = {(float)m->pos[i][0], (float)m->pos[i][1], (float)m->pos[i][2]};
        uint32_t id;
        st = icg_scene_add_vertex(g, pos, m->flags[i] & ICG_RTM_NORMAL ? m->normal[i] : NULL, &id, err);
        if (!st && (m->flags[i] & ICG_RTM_UV)) {
            g->vertex_uv[2 * id] = (float)m->uv[i][0];
            g->vertex_uv[2 * id + 1] = (float)m->uv[i][1];
        }
    }
    for (size_t t = 0; !st && t < m->triangle_count; t++) {
        const icg_rtm_triangle *tr = &m->triangles[t];
        int slot = !own ? 0 : tr->material >= 0 && (size_t)tr->material < m->material_count ? tr->material : -1;
        if (slot < 0)
            continue;
        bool smooth = true;
        for (int k = 0; k < 3; k++)
            smooth = smooth && (m->flags[tr->v[k]] & ICG_RTM_NORMAL);
        st = icg_scene_add_triangle(g, tr->v[0], tr->v[1], tr->v[2], slot, smooth, err);
    }
    icg_prototype_mark_slots(&s->prototypes[*proto]);
    return st;
}

/* Copies a mesh's triangles into the scene under xf (a placement that
 * cannot share them). */
static icg_status rtm_copy(icg_scene *s, const icg_rtm *m, const icg_xform *xf, int material, const int *mat,
                           icg_error *err)
{
    uint32_t *vid = calloc(m->vertex_count ? m->vertex_count : 1, sizeof *vid);
    if (!vid)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    icg_status st = ICG_OK;
    for (size_t i = 0; !st && i < m->vertex_count; i++) {
        float p[3] = {(float)m->pos[i][0], (float)m->pos[i][1], (float)m->pos[i][2]}, w[3], n[3];
        icg_xform_point(xf, p, w);
        bool has_normal = m->flags[i] & ICG_RTM_NORMAL;
        if (has_normal) {
            icg_xform_vector(xf, m->normal[i], n);
            float l = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            for (int k = 0; k < 3; k++)
                n[k] = l > 0 ? n[k] / l * (xf->inverted ? -1.0f : 1.0f) : 0;
        }
        if (!(st = icg_scene_add_vertex(s, w, has_normal ? n : NULL, &vid[i], err)) &&
            (m->flags[i] & ICG_RTM_UV)) {
            s->vertex_uv[2 * vid[i]] = (float)m->uv[i][0];
            s->vertex_uv[2 * vid[i] + 1] = (float)m->uv[i][1];
        }
    }
    bool flip = xf->mirrored != xf->inverted; /* keep the facing the right-hand rule gave */
    for (size_t t = 0; !st && t < m->triangle_count; t++) {
        const icg_rtm_triangle *tr = &m->triangles[t];
        int tm = material >= 0                                                  ? material
                 : tr->material >= 0 && (size_t)tr->material < m->material_count ? mat[tr->material]
                                                                                 : -1;
        if (tm < 0)
            continue; /* void: Radiance drops it */
        bool smooth = true;
        for (int k = 0; k < 3; k++)
            smooth = smooth && (m->flags[tr->v[k]] & ICG_RTM_NORMAL);
        uint32_t a = vid[tr->v[0]], b = vid[tr->v[flip ? 2 : 1]], c = vid[tr->v[flip ? 1 : 2]];
        st = icg_scene_add_triangle(s, a, b, c, tm, smooth, err);
    }
    free(vid);
    return st;
}

/* Before a file is read: its bytes are part of the scene (hash), and its
 * folder is where the names it holds are looked for first. */
static icg_status open_binary(icg_scene *s, const char *path, const char *what, char dir[ICG_SCENE_PATH_MAX],
                              icg_error *err)
{
    icg_path_dirname(path, dir, ICG_SCENE_PATH_MAX);
    return icg_scene_hash_file(s, path, what, err);
}

icg_status icg_rtm_mesh_load(icg_scene *s, const char *path, const icg_xform *xf, int material, icg_error *err)
{
    icg_rtm m;
    char dir[ICG_SCENE_PATH_MAX];
    icg_status st = open_binary(s, path, "mesh", dir, err);
    if (st || (st = icg_rtm_read(path, &m, err)))
        return st;
    private_names pn = {0};
    bool own = material < 0;
    /* a void mesh uses its own materials, which see the mesh's transform */
    if (own)
        st = add_private(s, m.materials, m.material_count, path, dir, xf, ADD_MODIFIERS, &pn, err);
    int proto = icg_prototype_find(s, path, own);
    if (!st && proto < 0)
        st = rtm_prototype(s, &m, path, own, &proto, err);
    bool placed = false;
    if (!st)
        st = own ? place(s, proto, xf, pn.material, m.material_count, &placed, err)
                 : place(s, proto, xf, &material, 1, &placed, err);
    if (!st && !placed)
        st = rtm_copy(s, &m, xf, material, pn.material, err);
    private_names_free(&pn);
    icg_rtm_free(&m);
    return st;
}

/* The prototype of an octree: its polygons in its own coordinates; own
 * materials: slot = the position of the polygon's modifier (void ones are
 * dropped, as Radiance does), else one slot. */
static icg_status octree_prototype(icg_scene *s, const icg_octree_scene *o, const char *path, bool own, int *proto,
                                   icg_error *err)
{
    icg_status st = icg_prototype_add(s, path, own, own ? (int)o->prim_count : 1, proto, err);
    icg_scene *g = st ? NULL : s->prototypes[*proto].geometry;
    float (*pts)[3] = NULL;
    for (size_t i = 0; !st && i < o->prim_count; i++) {
        const icg_octree_prim *p = &o->prims[i];
        if (strcmp(p->type, "polygon"))
            continue;
        bool inside = p->modifier_index >= 0 && (size_t)p->modifier_index < i;
        if (own && !inside && !strcmp(p->modifier, "void"))
            continue;
        if (own && !inside) /* a modifier from outside the file: only a copy can name it */
            s->prototypes[*proto].shareable = false;
        if (p->nstr || p->nint || p->nreal % 3 || p->nreal < 9) {
            st = icg_error_set(err, ICG_ERR_INPUT, "%s: polygon '%s' needs 0 strings, 0 integers and 3 reals a "
                               "vertex, at least 3 vertices; got %d, %d and %d", path, p->name, p->nstr, p->nint,
                               p->nreal);
            break;
        }
        int n = p->nreal / 3;
        float (*grown)[3] = realloc(pts, sizeof(float[3]) * (size_t)n);
        if (!grown) {
            st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
            break;
        }
        pts = grown;
        for (int k = 0; k < 3 * n; k++)
            pts[k / 3][k % 3] = (float)p->reals[k];
        if ((st = icg_polygon_add(g, (const float(*)[3])pts, n, own ? (inside ? (int)p->modifier_index : 0) : 0, err)))
            icg_error_prefix(err, "%s: polygon '%s': ", path, p->name);
    }
    free(pts);
    if (!st)
        icg_prototype_mark_slots(&s->prototypes[*proto]);
    return st;
}

icg_status icg_instance_load(icg_scene *s, const char *path, const icg_xform *xf, const char *modifier,
                             icg_error *err)
{
    if (s->instance_depth >= ICG_SCENE_MAX_DEPTH)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: instances nested more than %d deep", path, ICG_SCENE_MAX_DEPTH);
    icg_octree_scene o;
    char dir[ICG_SCENE_PATH_MAX];
    icg_status st = open_binary(s, path, "octree", dir, err);
    if (st || (st = icg_octree_read(path, &o, err)))
        return st;
    icg_xform local = *xf;
    /* a void instance keeps the octree's materials; a material of its own replaces every one */
    if (strcmp(modifier, "void") && !local.modifier[0])
        snprintf(local.modifier, sizeof local.modifier, "%s", modifier);
    bool own = !local.modifier[0];
    private_names pn = {0};
    s->instance_depth++;
    st = add_private(s, o.prims, o.prim_count, path, dir, &local, ADD_MODIFIERS, &pn, err);
    int proto = st ? -1 : icg_prototype_find(s, path, own);
    if (!st && proto < 0)
        st = octree_prototype(s, &o, path, own, &proto, err);
    int one = own ? -1 : icg_scene_find_material(s, local.modifier);
    bool placed = false;
    if (!st)
        st = own ? place(s, proto, &local, pn.material, o.prim_count, &placed, err)
                 : place(s, proto, &local, &one, 1, &placed, err);
    if (!st)
        st = add_private(s, o.prims, o.prim_count, path, dir, &local, ADD_OTHER_SURFACES | (placed ? 0 : ADD_POLYGONS),
                         &pn, err);
    s->instance_depth--;
    private_names_free(&pn);
    icg_octree_scene_free(&o);
    return st;
}
