/* radfiles.c: Radiance's binary scene files in a scene (src/radfile/ reads
 * them): a `mesh` of a .rtm (obj2mesh) and an `instance` of a frozen octree
 * (oconv -f). Their own materials and patterns live in a name space of
 * their own, as in Radiance, where they refer to each other by position:
 * each gets a name no scene file can write (NAME`iN), and their patterns
 * see the primitive's transform. Their geometry is copied under it (one
 * copy per instance; Embree instancing would share it, and is left for
 * later). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/path.h"
#include "radfile/radfile.h"
#include "scene_internal.h"

/* The private names of a list of primitives: NAME`iN (N the scene's
 * count of such name spaces), and their modifiers by position. */
typedef struct {
    char (*names)[64];
    size_t count;
} private_names;

static icg_status add_private(icg_scene *s, const icg_octree_prim *prims, size_t count, const char *file,
                              const char *dir, const icg_xform *xf, bool modifiers_only, private_names *pn,
                              icg_error *err)
{
    int space = ++s->name_spaces;
    pn->count = count;
    if (!(pn->names = calloc(count ? count : 1, sizeof *pn->names)))
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < count; i++) {
        const icg_octree_prim *p = &prims[i];
        if (snprintf(pn->names[i], sizeof pn->names[i], "%s`i%d", p->name, space) >= (int)sizeof pn->names[i])
            return icg_error_set(err, ICG_ERR_INPUT, "%s: the name '%s' is too long for icgrid (at most 55 "
                                 "characters in a mesh or an instance)", file, p->name);
        const char *mod = p->modifier_index >= 0 && (size_t)p->modifier_index < i ? pn->names[p->modifier_index]
                                                                                    : p->modifier;
        bool surface = !strcmp(p->type, "polygon") || !strcmp(p->type, "sphere") || !strcmp(p->type, "bubble") ||
                       !strcmp(p->type, "cone") || !strcmp(p->type, "cup") || !strcmp(p->type, "cylinder") ||
                       !strcmp(p->type, "tube") || !strcmp(p->type, "ring") || !strcmp(p->type, "mesh") ||
                       !strcmp(p->type, "instance") || !strcmp(p->type, "source");
        if (modifiers_only && surface)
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
        icg_status st = icg_primitive_add(s, mod, p->type, surface ? p->name : pn->names[i], p->nstr,
                                          sa ? sa : p->strs, p->nint, p->nreal, p->reals, file, 0, dir, xf, err);
        free(sa);
        if (st)
            return st;
    }
    return ICG_OK;
}

icg_status icg_rtm_mesh_load(icg_scene *s, const char *path, const icg_xform *xf, int material, icg_error *err)
{
    icg_rtm m;
    icg_status st = icg_scene_hash_file(s, path, err); /* its bytes are part of the scene */
    if (!st)
        st = icg_rtm_read(path, &m, err);
    if (st)
        return st;
    char dir[ICG_SCENE_PATH_MAX];
    icg_path_dirname(path, dir, sizeof dir);
    private_names pn = {0};
    int *mat = calloc(m.material_count ? m.material_count : 1, sizeof *mat);
    uint32_t *vid = calloc(m.vertex_count ? m.vertex_count : 1, sizeof *vid);
    if (!mat || !vid)
        st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory reading %s", path);
    /* a void mesh uses its own materials, which see the mesh's transform */
    if (!st && material < 0)
        st = add_private(s, m.materials, m.material_count, path, dir, xf, true, &pn, err);
    for (size_t i = 0; !st && i < m.material_count; i++)
        mat[i] = material >= 0 ? material : icg_scene_find_material(s, pn.names[i]);
    for (size_t i = 0; !st && i < m.vertex_count; i++) {
        float p[3] = {(float)m.pos[i][0], (float)m.pos[i][1], (float)m.pos[i][2]}, w[3], n[3];
        icg_xform_point(xf, p, w);
        bool has_normal = m.flags[i] & ICG_RTM_NORMAL;
        if (has_normal) {
            icg_xform_vector(xf, m.normal[i], n);
            float l = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            for (int k = 0; k < 3; k++)
                n[k] = l > 0 ? n[k] / l * (xf->inverted ? -1.0f : 1.0f) : 0;
        }
        if (!(st = icg_scene_add_vertex(s, w, has_normal ? n : NULL, &vid[i], err)) && (m.flags[i] & ICG_RTM_UV)) {
            s->vertex_uv[2 * vid[i]] = (float)m.uv[i][0];
            s->vertex_uv[2 * vid[i] + 1] = (float)m.uv[i][1];
        }
    }
    bool flip = xf->mirrored != xf->inverted; /* keep the facing the right-hand rule gave */
    for (size_t t = 0; !st && t < m.triangle_count; t++) {
        const icg_rtm_triangle *tr = &m.triangles[t];
        int tm = tr->material >= 0 && (size_t)tr->material < m.material_count ? mat[tr->material] : material;
        if (material >= 0)
            tm = material;
        if (tm < 0)
            continue; /* void: Radiance drops it */
        bool smooth = true;
        for (int k = 0; k < 3; k++)
            smooth = smooth && (m.flags[tr->v[k]] & ICG_RTM_NORMAL);
        uint32_t a = vid[tr->v[0]], b = vid[tr->v[flip ? 2 : 1]], c = vid[tr->v[flip ? 1 : 2]];
        st = icg_scene_add_triangle(s, a, b, c, tm, smooth, err);
    }
    free(pn.names);
    free(mat);
    free(vid);
    icg_rtm_free(&m);
    return st;
}

icg_status icg_instance_load(icg_scene *s, const char *path, const icg_xform *xf, const char *modifier,
                             icg_error *err)
{
    if (s->instance_depth >= ICG_SCENE_MAX_DEPTH)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: instances nested more than %d deep", path, ICG_SCENE_MAX_DEPTH);
    icg_octree_scene o;
    icg_status st = icg_scene_hash_file(s, path, err); /* its bytes are part of the scene */
    if (!st)
        st = icg_octree_read(path, &o, err);
    if (st)
        return st;
    char dir[ICG_SCENE_PATH_MAX];
    icg_path_dirname(path, dir, sizeof dir);
    icg_xform local = *xf;
    /* a void instance keeps the octree's materials; a material of its own replaces every one */
    if (strcmp(modifier, "void") && !local.modifier[0])
        snprintf(local.modifier, sizeof local.modifier, "%s", modifier);
    private_names pn = {0};
    s->instance_depth++;
    st = add_private(s, o.prims, o.prim_count, path, dir, &local, false, &pn, err);
    s->instance_depth--;
    free(pn.names);
    icg_octree_scene_free(&o);
    return st;
}
