/* mesh.c: triangle meshes (OBJ, PLY, glTF, ...) read with assimp, placed by
 * the node hierarchy's transforms and then by the scene's xform. */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <assimp/cimport.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "base/dynlib.h"
#include "scene_internal.h"

/* assimp, opened when the first mesh file is read (base/dynlib.h) */
static struct {
    __typeof__(aiImportFile) *import_file;
    __typeof__(aiApplyPostProcessing) *apply_post_processing;
    __typeof__(aiReleaseImport) *release_import;
    __typeof__(aiGetErrorString) *get_error_string;
    __typeof__(aiGetMaterialColor) *get_material_color;
    __typeof__(aiGetMaterialString) *get_material_string;
} ai;
static pthread_once_t ai_once = PTHREAD_ONCE_INIT;
static icg_error ai_err;

static void open_assimp(void)
{
    static const char *const names[] = {"aiImportFile",       "aiApplyPostProcessing", "aiReleaseImport",
                                        "aiGetErrorString",   "aiGetMaterialColor",    "aiGetMaterialString"};
    void *f[6];
    if (icg_dynlib_open(ICG_ASSIMP_SONAME, "reading meshes (.obj, .ply, .gltf, ...)", names, f, 6, &ai_err))
        return;
    ai.import_file = (__typeof__(ai.import_file))f[0];
    ai.apply_post_processing = (__typeof__(ai.apply_post_processing))f[1];
    ai.release_import = (__typeof__(ai.release_import))f[2];
    ai.get_error_string = (__typeof__(ai.get_error_string))f[3];
    ai.get_material_color = (__typeof__(ai.get_material_color))f[4];
    ai.get_material_string = (__typeof__(ai.get_material_string))f[5];
}

typedef struct {
    icg_scene *scene;
    const icg_xform *xf;
    int *mesh_material;   /* icgrid material per assimp material */
} mesh_ctx;

/* assimp matrices are row-major: a1..a4 is the first row. */
static void ai_point(const struct aiMatrix4x4 *m, const struct aiVector3D *v, float out[3], float w)
{
    out[0] = m->a1 * v->x + m->a2 * v->y + m->a3 * v->z + m->a4 * w;
    out[1] = m->b1 * v->x + m->b2 * v->y + m->b3 * v->z + m->b4 * w;
    out[2] = m->c1 * v->x + m->c2 * v->y + m->c3 * v->z + m->c4 * w;
}

static void ai_mul(const struct aiMatrix4x4 *a, const struct aiMatrix4x4 *b, struct aiMatrix4x4 *r)
{
    const float *pa = &a->a1, *pb = &b->a1;
    float *pr = &r->a1;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            float sum = 0;
            for (int k = 0; k < 4; k++)
                sum += pa[4 * i + k] * pb[4 * k + j];
            pr[4 * i + j] = sum;
        }
}

static icg_status add_mesh(mesh_ctx *c, const struct aiMesh *mesh, const struct aiMatrix4x4 *m,
                           icg_error *err)
{
    icg_scene *s = c->scene;
    uint32_t base = (uint32_t)s->vertex_count;
    bool normals = mesh->mNormals != NULL;
    /* node transforms may mirror too; the determinant says whether winding flips */
    float det = m->a1 * (m->b2 * m->c3 - m->b3 * m->c2) - m->a2 * (m->b1 * m->c3 - m->b3 * m->c1) +
                m->a3 * (m->b1 * m->c2 - m->b2 * m->c1);
    bool flip = ((det < 0) != c->xf->mirrored) != c->xf->inverted;
    icg_status rst = icg_scene_reserve(s, mesh->mNumVertices, mesh->mNumFaces, err);
    if (rst)
        return rst;
    for (unsigned i = 0; i < mesh->mNumVertices; i++) {
        float local[3], world[3], nl[3], nw[3];
        ai_point(m, &mesh->mVertices[i], local, 1.0f);
        icg_xform_point(c->xf, local, world);
        if (!isfinite(world[0]) || !isfinite(world[1]) || !isfinite(world[2]))
            return icg_error_set(err, ICG_ERR_INPUT, "vertex %u is not finite", i);
        float *np = NULL;
        if (normals) {
            ai_point(m, &mesh->mNormals[i], nl, 0.0f);
            icg_xform_vector(c->xf, nl, nw);
            float l = sqrtf(nw[0] * nw[0] + nw[1] * nw[1] + nw[2] * nw[2]);
            if (l > 0 && isfinite(l)) {
                for (int k = 0; k < 3; k++)
                    nw[k] /= l;
                np = nw;
            }
        }
        uint32_t id;
        icg_status st = icg_scene_add_vertex(s, world, np, &id, err);
        if (st)
            return st;
    }
    int material = c->mesh_material[mesh->mMaterialIndex];
    for (unsigned f = 0; f < mesh->mNumFaces; f++) {
        const struct aiFace *face = &mesh->mFaces[f];
        if (face->mNumIndices != 3)
            continue; /* points and lines left by aiProcess_SortByPType */
        uint32_t a = base + face->mIndices[0], b = base + face->mIndices[1], d = base + face->mIndices[2];
        icg_status st = flip ? icg_scene_add_triangle(s, a, d, b, material, normals, err)
                             : icg_scene_add_triangle(s, a, b, d, material, normals, err);
        if (st)
            return st;
    }
    return ICG_OK;
}

static icg_status add_node(mesh_ctx *c, const struct aiScene *sc, const struct aiNode *node,
                           const struct aiMatrix4x4 *parent, int depth, icg_error *err)
{
    if (depth > 256)
        return icg_error_set(err, ICG_ERR_INPUT, "node hierarchy deeper than 256");
    struct aiMatrix4x4 m;
    ai_mul(parent, &node->mTransformation, &m);
    for (unsigned i = 0; i < node->mNumMeshes; i++) {
        icg_status st = add_mesh(c, sc->mMeshes[node->mMeshes[i]], &m, err);
        if (st)
            return st;
    }
    for (unsigned i = 0; i < node->mNumChildren; i++) {
        icg_status st = add_node(c, sc, node->mChildren[i], &m, depth + 1, err);
        if (st)
            return st;
    }
    return ICG_OK;
}

/* The mesh's own materials become Lambertian plastic of their diffuse colour
 * (grey 0.5 when none is given), named "file:material". */
static icg_status own_materials(mesh_ctx *c, const struct aiScene *sc, const char *path, icg_error *err)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    for (unsigned i = 0; i < sc->mNumMaterials; i++) {
        icg_material m;
        memset(&m, 0, sizeof m);
        m.type = ICG_MAT_PLASTIC;
        m.color[0] = m.color[1] = m.color[2] = 0.5f;
        struct aiColor4D col;
        if (ai.get_material_color(sc->mMaterials[i], AI_MATKEY_COLOR_DIFFUSE, &col) == aiReturn_SUCCESS) {
            m.color[0] = fminf(fmaxf(col.r, 0.0f), 1.0f);
            m.color[1] = fminf(fmaxf(col.g, 0.0f), 1.0f);
            m.color[2] = fminf(fmaxf(col.b, 0.0f), 1.0f);
        }
        struct aiString name;
        if (ai.get_material_string(sc->mMaterials[i], AI_MATKEY_NAME, &name) != aiReturn_SUCCESS)
            snprintf(name.data, sizeof name.data, "%u", i);
        snprintf(m.name, sizeof m.name, "%.31s:%.30s", base, name.data);
        icg_status st = icg_scene_add_material(c->scene, &m, err);
        if (st)
            return st;
        c->mesh_material[i] = c->scene->material_count - 1;
    }
    return ICG_OK;
}

/* Whether a mesh came as a soup: a vertex of its own for every face corner,
 * as assimp's OBJ and STL readers give them. Only then is joining identical
 * vertices worth it (6x fewer vertices); on a mesh already indexed (PLY,
 * glTF) assimp's join finds nothing to join and held 385 MiB and 0.8 s for
 * the temple's 10^6-triangle columns, against 66 MiB and 0.2 s to read them. */
static bool soup(const struct aiScene *sc)
{
    for (unsigned i = 0; i < sc->mNumMeshes; i++) {
        const struct aiMesh *m = sc->mMeshes[i];
        size_t corners = 0;
        for (unsigned f = 0; f < m->mNumFaces; f++)
            corners += m->mFaces[f].mNumIndices;
        if (m->mNumVertices > 3 && m->mNumVertices >= corners)
            return true;
    }
    return false;
}

icg_status icg_mesh_load(icg_scene *s, const char *path, const icg_xform *xf, int material,
                         icg_error *err)
{
    if (access(path, R_OK) != 0)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: cannot open mesh: %s", path, strerror(errno));
    char *text;
    size_t len;
    icg_status st = icg_scene_read_file(s, path, "mesh", &text, &len, err); /* for the scene hash */
    if (st)
        return st;
    free(text);
    pthread_once(&ai_once, open_assimp);
    if (ai_err.status)
        return icg_error_set(err, ai_err.status, "%s: %s", path, ai_err.message);
    const struct aiScene *sc =
        ai.import_file(path, aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_FindInvalidData);
    if (sc && sc->mRootNode && soup(sc))
        sc = ai.apply_post_processing(sc, aiProcess_JoinIdenticalVertices);
    if (!sc || !sc->mRootNode) {
        st = icg_error_set(err, ICG_ERR_INPUT, "%s: assimp cannot read this mesh: %s", path, ai.get_error_string());
        if (sc)
            ai.release_import(sc);
        return st;
    }
    mesh_ctx c = {.scene = s, .xf = xf};
    c.mesh_material = calloc(sc->mNumMaterials + 1, sizeof(int));
    if (!c.mesh_material) {
        ai.release_import(sc);
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    }
    if (material >= 0)
        for (unsigned i = 0; i < sc->mNumMaterials; i++)
            c.mesh_material[i] = material;
    else
        st = own_materials(&c, sc, path, err);
    size_t before = s->triangle_count;
    struct aiMatrix4x4 identity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    if (!st)
        st = add_node(&c, sc, sc->mRootNode, &identity, 0, err);
    if (!st && s->triangle_count == before)
        st = icg_error_set(err, ICG_ERR_INPUT, "%s: mesh has no triangles", path);
    else if (st)
        icg_error_prefix(err, "%s: ", path);
    free(c.mesh_material);
    ai.release_import(sc);
    return st;
}
