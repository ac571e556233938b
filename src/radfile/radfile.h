/* radfile: readers for Radiance's two binary scene files, the frozen octree
 * (`oconv -f`, what an `instance` names) and the compiled mesh (`obj2mesh`,
 * a .rtm, what a `mesh` names).  docs/RADFILE.md describes the formats.
 *
 * How Radiance uses them (src/rt/o_instance.c, o_mesh.c, common/instance.c):
 *
 * instance: `MOD instance ID  N octree [xform args]  0  0`.  The string
 * arguments after the octree's name are an xform transform (-t -rx -s ...,
 * applied to the octree's contents; a negative scale counts as positive).
 * The octree's primitives live in their own name space: their modifiers are
 * the ones defined inside the octree (the file refers to them by position,
 * not by name), never the scene's.  If MOD is `void` every surface keeps its
 * own material from inside the octree; if MOD is a material, every surface
 * of the instance takes MOD instead (the octree's materials are then unused).
 * Nested instances and meshes inside the octree resolve their file names as
 * Radiance does, on RAYPATH (not relative to the octree).
 *
 * mesh: `MOD mesh ID  N file.rtm [xform args]  0  0`.  A triangle whose
 * material index is >= 0 uses that material of the mesh's own list (they
 * were read with `obj2mesh -a`, in the mesh's name space) only when MOD is
 * `void`; a non-void MOD overrides every triangle's material; a triangle
 * with no material (-1) takes MOD.  A triangle is smooth-shaded only when
 * all three of its vertices carry normals, and textured with (u,v) only when
 * all three carry (u,v) (Radiance's getmeshtri).
 *
 * Both readers read the whole file, check every count and index against
 * what the file holds and refuse bad input with an ICG_ERR_INPUT message
 * naming the file (ICG_ERR_IO when it cannot be read).  On failure the
 * output is left zeroed; the free functions accept a zeroed or freed value. */
#ifndef ICG_RADFILE_H
#define ICG_RADFILE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "base/error.h"

/* One primitive as Radiance text gives it:
 *   modifier type name
 *   nstr strs...
 *   nint            (always 0: Radiance's binary form stores no integers)
 *   nreal reals...
 * modifier is "void" (modifier_index -1) or the name of an earlier primitive
 * of the same list, modifier_index its position there.  Feeding the list in
 * order to a text reader that resolves modifiers by name gives the same
 * result unless a name is defined twice; modifier_index is exact.
 * An alias comes as Radiance text writes it, `MOD alias NAME TARGET` (one
 * string, the target's name): the binary form of a pass-through alias
 * (`inherit alias`, or `void alias` of a target whose modifier is void)
 * keeps only its target, so it comes back as `inherit alias NAME TARGET`
 * with modifier_index -1. */
typedef struct {
    const char *modifier;
    long modifier_index;
    const char *type;
    const char *name;
    int nstr;
    const char *const *strs;
    int nint;
    int nreal;
    const double *reals;
} icg_octree_prim;

/* A frozen octree: its primitives in the order oconv wrote them (the order
 * of the scene files given to oconv) and its bounding cube. */
typedef struct {
    double origin[3];     /* the cube's lowest corner */
    double size;          /* its side */
    icg_octree_prim *prims;
    size_t prim_count;
    char *header;         /* the information header (lines after "#?RADIANCE") */
    /* storage of the strings and reals the primitives point into */
    char *text_;
    const char **strs_;
    double *reals_;
} icg_octree_scene;

/* Reads a frozen octree.  An octree made without -f (it names its scene
 * files instead of holding them) is refused with a message naming those
 * files and saying to use `oconv -f`. */
icg_status icg_octree_read(const char *path, icg_octree_scene *out, icg_error *err);
void icg_octree_scene_free(icg_octree_scene *s);

/* Writes one primitive as Radiance text (names with spaces quoted, reals
 * with 17 digits so they read back to the same double, an alias as `MOD
 * alias NAME TARGET`).  Returns 0, or EOF on a write error. */
int icg_octree_prim_write(FILE *f, const icg_octree_prim *p);

/* Vertex flags (as Radiance's MT_N, MT_UV). */
#define ICG_RTM_NORMAL 2u
#define ICG_RTM_UV     4u

typedef struct {
    uint32_t v[3];        /* vertex indices, in Radiance's winding order */
    int32_t material;     /* index into materials, or -1: none (the mesh's modifier) */
} icg_rtm_triangle;

/* A patch: up to 256 vertices and the triangles stored with them (local ones
 * first, then those joining other patches). */
typedef struct {
    size_t first_vertex, vertex_count;
    size_t first_triangle, triangle_count;
} icg_rtm_patch;

typedef struct {
    double origin[3], size;    /* the mesh's bounding cube */
    double uv_min[2], uv_max[2];
    size_t vertex_count;
    double (*pos)[3];
    float (*normal)[3];        /* unit vectors; zero where flags lacks ICG_RTM_NORMAL */
    double (*uv)[2];           /* zero where flags lacks ICG_RTM_UV */
    unsigned char *flags;      /* per vertex: ICG_RTM_NORMAL | ICG_RTM_UV */
    size_t triangle_count;
    icg_rtm_triangle *triangles;
    size_t patch_count;
    icg_rtm_patch *patches;
    /* the mesh's materials (modifiers only), in the mesh's own name space */
    icg_octree_prim *materials;
    size_t material_count;
    char *header;
    char *text_;
    const char **strs_;
    double *reals_;
} icg_rtm;

icg_status icg_rtm_read(const char *path, icg_rtm *out, icg_error *err);
void icg_rtm_free(icg_rtm *m);

#endif
