/* scene.c: storage of the scene, its builders, loading and accessors. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/hash.h"
#include "base/number.h"
#include "scene_internal.h"

/* Grows an array to hold at least `need` elements of `size` bytes. */
static icg_status grow(void **array, size_t *cap, size_t need, size_t size, icg_error *err)
{
    if (need <= *cap)
        return ICG_OK;
    size_t n = *cap ? *cap : 64;
    while (n < need)
        n *= 2;
    void *p = realloc(*array, n * size);
    if (!p)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory growing the scene to %zu elements", n);
    *array = p;
    *cap = n;
    return ICG_OK;
}

/* Room for exactly `need` elements (a mesh's size is known before it is
 * added: doubling would leave up to half of the largest arrays unused). */
static icg_status reserve(void **array, size_t cap, size_t need, size_t size, icg_error *err)
{
    if (need <= cap)
        return ICG_OK;
    void *p = realloc(*array, need * size);
    if (!p)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory reserving the scene %zu elements", need);
    *array = p;
    return ICG_OK;
}

icg_status icg_scene_reserve(icg_scene *s, size_t vertices, size_t triangles, icg_error *err)
{
    size_t nv = s->vertex_count + vertices, nt = s->triangle_count + triangles;
    icg_status st = reserve((void **)&s->vertices, s->vertex_cap, nv, 3 * sizeof(float), err);
    if (!st)
        st = reserve((void **)&s->vertex_normals, s->vertex_cap, nv, 3 * sizeof(float), err);
    if (!st)
        st = reserve((void **)&s->vertex_uv, s->vertex_cap, nv, 2 * sizeof(float), err);
    if (st)
        return st;
    if (nv > s->vertex_cap)
        s->vertex_cap = nv;
    st = reserve((void **)&s->triangles, s->triangle_cap, nt, 3 * sizeof(uint32_t), err);
    if (!st)
        st = reserve((void **)&s->triangle_material, s->triangle_cap, nt, sizeof(int), err);
    if (!st)
        st = reserve((void **)&s->triangle_smooth, s->triangle_cap, nt, sizeof(bool), err);
    if (!st)
        st = reserve((void **)&s->triangle_light, s->triangle_cap, nt, sizeof(int), err);
    if (st)
        return st;
    if (nt > s->triangle_cap)
        s->triangle_cap = nt;
    return ICG_OK;
}

static icg_status add_name(icg_scene *s, const char *name, bool is_pattern, int index, icg_error *err)
{
    size_t cap = (size_t)s->modifier_cap;
    icg_status st = grow((void **)&s->modifiers, &cap, (size_t)s->modifier_count + 1, sizeof *s->modifiers, err);
    s->modifier_cap = (int)cap;
    if (st)
        return st;
    icg_modifier_name *n = &s->modifiers[s->modifier_count++];
    snprintf(n->name, sizeof n->name, "%s", name);
    n->is_pattern = is_pattern;
    n->index = index;
    return ICG_OK;
}

icg_status icg_scene_add_material(icg_scene *s, const icg_material *m, icg_error *err)
{
    size_t cap = (size_t)s->material_cap;
    icg_status st = grow((void **)&s->materials, &cap, (size_t)s->material_count + 1,
                         sizeof *s->materials, err);
    s->material_cap = (int)cap;
    if (!st)
        st = add_name(s, m->name, false, s->material_count, err);
    if (st)
        return st;
    s->materials[s->material_count++] = *m;
    return ICG_OK;
}

icg_status icg_scene_add_pattern(icg_scene *s, const icg_pattern *p, icg_error *err)
{
    size_t cap = (size_t)s->pattern_cap;
    icg_status st = grow((void **)&s->patterns, &cap, (size_t)s->pattern_count + 1, sizeof *s->patterns, err);
    s->pattern_cap = (int)cap;
    if (!st)
        st = add_name(s, p->name, true, s->pattern_count, err);
    if (st)
        return st;
    s->patterns[s->pattern_count++] = *p;
    return ICG_OK;
}

static int find_modifier(const icg_scene *s, const char *name, bool pattern)
{
    for (int i = s->modifier_count - 1; i >= 0; i--)
        if (strcmp(s->modifiers[i].name, name) == 0)
            return s->modifiers[i].is_pattern == pattern ? s->modifiers[i].index : -1;
    return -1;
}

int icg_scene_find_material(const icg_scene *s, const char *name) { return find_modifier(s, name, false); }
int icg_scene_find_pattern(const icg_scene *s, const char *name) { return find_modifier(s, name, true); }

icg_status icg_check_point(const float p[3], icg_error *err)
{
    for (int k = 0; k < 3; k++)
        if (!(fabsf(p[k]) <= ICG_COORD_MAX))
            return icg_error_set(err, ICG_ERR_INPUT, "a point at (%g, %g, %g) lies beyond the %g scene units icgrid "
                                 "can trace (single-precision rays); move or scale the scene", (double)p[0],
                                 (double)p[1], (double)p[2], ICG_COORD_MAX);
    return ICG_OK;
}

icg_status icg_scene_add_vertex(icg_scene *s, const float p[3], const float *normal,
                                uint32_t *index, icg_error *err)
{
    icg_status pst = icg_check_point(p, err);
    if (pst)
        return pst;
    if (s->vertex_count >= UINT32_MAX)
        return icg_error_set(err, ICG_ERR_INPUT, "too many vertices (more than %u)", UINT32_MAX);
    size_t need = s->vertex_count + 1, cap = s->vertex_cap, c2 = cap, c3 = cap;
    icg_status st = grow((void **)&s->vertices, &cap, need, 3 * sizeof(float), err);
    if (!st) /* normals are stored for every vertex; zero where the input had none */
        st = grow((void **)&s->vertex_normals, &c2, need, 3 * sizeof(float), err);
    if (!st) /* and (u, v) too, for patterns (Radiance's Lu, Lv) */
        st = grow((void **)&s->vertex_uv, &c3, need, 2 * sizeof(float), err);
    if (st)
        return st;
    s->vertex_cap = cap;
    float *v = s->vertices + 3 * s->vertex_count, *n = s->vertex_normals + 3 * s->vertex_count;
    s->vertex_uv[2 * s->vertex_count] = s->vertex_uv[2 * s->vertex_count + 1] = 0;
    memcpy(v, p, 3 * sizeof(float));
    if (normal)
        memcpy(n, normal, 3 * sizeof(float));
    else
        n[0] = n[1] = n[2] = 0;
    *index = (uint32_t)s->vertex_count++;
    return ICG_OK;
}

icg_status icg_scene_add_triangle(icg_scene *s, uint32_t a, uint32_t b, uint32_t c,
                                  int material, bool smooth, icg_error *err)
{
    size_t need = s->triangle_count + 1, cap = s->triangle_cap, c2 = cap, c3 = cap, c4 = cap;
    icg_status st = grow((void **)&s->triangles, &cap, need, 3 * sizeof(uint32_t), err);
    if (!st)
        st = grow((void **)&s->triangle_material, &c2, need, sizeof(int), err);
    if (!st)
        st = grow((void **)&s->triangle_smooth, &c3, need, sizeof(bool), err);
    if (!st)
        st = grow((void **)&s->triangle_light, &c4, need, sizeof(int), err);
    if (st)
        return st;
    s->triangle_cap = cap;
    uint32_t *t = s->triangles + 3 * s->triangle_count;
    t[0] = a;
    t[1] = b;
    t[2] = c;
    s->triangle_material[s->triangle_count] = material;
    s->triangle_smooth[s->triangle_count] = smooth;
    s->triangle_light[s->triangle_count] = -1;
    s->triangle_count++;
    return ICG_OK;
}

icg_status icg_scene_add_quadric(icg_scene *s, const icg_quadric *q, icg_error *err)
{
    size_t need = s->quadric_count + 1, cap = s->quadric_cap, c2 = cap;
    icg_status st = grow((void **)&s->quadrics, &cap, need, sizeof *s->quadrics, err);
    if (!st)
        st = grow((void **)&s->quadric_light, &c2, need, sizeof(int), err);
    if (st)
        return st;
    s->quadric_cap = cap;
    s->quadrics[s->quadric_count] = *q;
    s->quadric_light[s->quadric_count] = -1;
    s->quadric_count++;
    return ICG_OK;
}

icg_status icg_scene_add_distant(icg_scene *s, const icg_distant *d, icg_error *err)
{
    size_t cap = (size_t)s->distant_cap;
    icg_status st = grow((void **)&s->distants, &cap, (size_t)s->distant_count + 1,
                         sizeof *s->distants, err);
    s->distant_cap = (int)cap;
    if (st)
        return st;
    s->distants[s->distant_count++] = *d;
    return ICG_OK;
}

icg_status icg_scene_cap_option(const char *name, const char *value, icg_scene_options *o, icg_error *err)
{
    long v;
    if (!icg_parse_long(value, 1, 1L << 62, &v))
        return icg_error_set(err, ICG_ERR_INPUT, "%s: '%s' is not a whole number from 1 to 2^62", name, value);
    if (!strcmp(name, "--max-scene-bytes"))
        o->max_bytes = (uint64_t)v;
    else
        o->max_primitives = (uint64_t)v;
    return ICG_OK;
}

icg_status icg_scene_load(icg_scene **out, const char *const *files, int file_count,
                          icg_error *err)
{
    icg_scene_options defaults = {.allow_commands = false};
    return icg_scene_load_with(out, files, file_count, &defaults, err);
}

icg_status icg_scene_load_with(icg_scene **out, const char *const *files, int file_count,
                               const icg_scene_options *options, icg_error *err)
{
    *out = NULL;
    if (file_count <= 0)
        return icg_error_set(err, ICG_ERR_INPUT, "no scene files given");
    icg_scene *s = calloc(1, sizeof *s);
    if (!s)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    s->hash = ICG_HASH_INIT;
    s->allow_commands = options->allow_commands;
    s->max_bytes = options->max_bytes ? options->max_bytes : ICG_SCENE_MAX_BYTES;
    s->max_primitives = options->max_primitives ? options->max_primitives : ICG_SCENE_MAX_PRIMITIVES;
    s->triangle_geom = s->quadric_geom = RTC_INVALID_GEOMETRY_ID;
    icg_xform identity;
    icg_xform_identity(&identity);
    icg_status st = ICG_OK;
    for (int i = 0; i < file_count && !st; i++) {
        const char *f = files[i];
        size_t len = strlen(f);
        const char *ext = strrchr(f, '.');
        if (ext && (strcmp(ext, ".rad") != 0) && len > 4 &&
            (!strcmp(ext, ".obj") || !strcmp(ext, ".ply") || !strcmp(ext, ".gltf") ||
             !strcmp(ext, ".glb") || !strcmp(ext, ".stl") || !strcmp(ext, ".fbx")))
            st = icg_mesh_load(s, f, &identity, -1, err);
        else
            st = icg_parse_file(s, f, &identity, 0, err);
    }
    if (!st && s->triangle_count == 0 && s->quadric_count == 0 && s->distant_count == 0 && s->instance_count == 0)
        st = icg_error_set(err, ICG_ERR_INPUT, "%s: the scene has no surfaces", files[0]);
    if (!st)
        st = icg_scene_build(s, err);
    if (st) {
        icg_scene_free(s);
        return st;
    }
    *out = s;
    return ICG_OK;
}

void icg_scene_free(icg_scene *s)
{
    if (!s)
        return;
    if (s->rtc)
        rtcReleaseScene(s->rtc);
    if (s->device)
        rtcReleaseDevice(s->device);
    free(s->materials);
    for (int i = 0; i < s->pattern_count; i++) {
        for (int k = 0; k < s->patterns[i].expr_count; k++)
            free(s->patterns[i].expr[k]);
        free(s->patterns[i].args);
        free(s->patterns[i].text);
    }
    icg_scene_free_patterns(s);
    icg_instances_free(s);
    free(s->patterns);
    free(s->modifiers);
    free(s->vertices);
    free(s->vertex_normals);
    free(s->vertex_uv);
    free(s->triangles);
    free(s->triangle_material);
    free(s->triangle_smooth);
    free(s->triangle_light);
    free(s->quadrics);
    free(s->quadric_light);
    free(s->distants);
    free(s->mirrors);
    free(s->lights);
    free(s);
}

const icg_material *icg_scene_materials(const icg_scene *s, int *count)
{
    *count = s->material_count;
    return s->materials;
}

const icg_light *icg_scene_lights(const icg_scene *s, int *count)
{
    *count = s->light_count;
    return s->lights;
}

const icg_distant *icg_scene_distants(const icg_scene *s, int *count)
{
    *count = s->distant_count;
    return s->distants;
}

size_t icg_scene_triangle_count(const icg_scene *s) { return s->triangle_count + icg_instances_triangle_count(s); }
size_t icg_scene_stored_triangle_count(const icg_scene *s)
{
    return s->triangle_count + icg_prototypes_triangle_count(s);
}
int icg_scene_instance_count(const icg_scene *s) { return s->instance_count; }
size_t icg_scene_quadric_count(const icg_scene *s) { return s->quadric_count; }
uint64_t icg_scene_hash(const icg_scene *s) { return s->hash; }
void *icg_scene_embree(const icg_scene *s) { return s->rtc; }


void icg_scene_bounds(const icg_scene *s, float lo[3], float hi[3])
{
    memcpy(lo, s->lo, sizeof s->lo);
    memcpy(hi, s->hi, sizeof s->hi);
}
