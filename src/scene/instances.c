/* instances.c: geometry shared between placements. A mesh (.rtm) or a
 * frozen octree placed many times is kept once, in its own coordinates
 * (a prototype), and each placement is an Embree instance of it: a
 * transform and a table from the prototype's material slots to the
 * placement's own materials (each placement has its own, because their
 * patterns see its transform). 100 placements cost one copy of the
 * triangles and 100 transforms. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scene_internal.h"

static icg_status nomem(icg_error *err) { return icg_error_set(err, ICG_ERR_NOMEM, "out of memory"); }

int icg_prototype_find(const icg_scene *s, const char *path, bool own_materials)
{
    for (int i = 0; i < s->prototype_count; i++)
        if (s->prototypes[i].own_materials == own_materials && !strcmp(s->prototypes[i].path, path))
            return i;
    return -1;
}

icg_status icg_prototype_add(icg_scene *s, const char *path, bool own_materials, int slot_count, int *index,
                             icg_error *err)
{
    if (s->prototype_count == s->prototype_cap) {
        int cap = s->prototype_cap ? 2 * s->prototype_cap : 4;
        icg_prototype *p = realloc(s->prototypes, (size_t)cap * sizeof *p);
        if (!p)
            return nomem(err);
        s->prototypes = p;
        s->prototype_cap = cap;
    }
    icg_prototype *p = &s->prototypes[s->prototype_count];
    *p = (icg_prototype){.own_materials = own_materials, .slot_count = slot_count, .shareable = true};
    if (strlen(path) >= sizeof p->path)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: path too long", path);
    strcpy(p->path, path);
    if (!(p->geometry = calloc(1, sizeof *p->geometry)) ||
        !(p->slot_used = calloc(slot_count > 0 ? (size_t)slot_count : 1, 1))) {
        free(p->geometry);
        return nomem(err);
    }
    *index = s->prototype_count++;
    return ICG_OK;
}

static void grow_bounds(float lo[3], float hi[3], const float p[3])
{
    for (int k = 0; k < 3; k++) {
        lo[k] = fminf(lo[k], p[k]);
        hi[k] = fmaxf(hi[k], p[k]);
    }
}

void icg_prototype_mark_slots(icg_prototype *p)
{
    const icg_scene *g = p->geometry;
    for (int k = 0; k < 3; k++)
        p->lo[k] = INFINITY, p->hi[k] = -INFINITY;
    for (size_t v = 0; v < g->vertex_count; v++)
        grow_bounds(p->lo, p->hi, g->vertices + 3 * v);
    for (size_t t = 0; t < g->triangle_count; t++)
        if (g->triangle_material[t] >= 0 && g->triangle_material[t] < p->slot_count)
            p->slot_used[g->triangle_material[t]] = 1;
}

/* Whether a material needs its surfaces in world space: the light table
 * samples emitters and the virtual sources relay mirrors by their
 * world-space triangles. */
static bool needs_world_copy(const icg_material *m)
{
    return m->type == ICG_MAT_LIGHT || m->type == ICG_MAT_ILLUM || m->type == ICG_MAT_MIRROR ||
           (m->type == ICG_MAT_GLOW && m->glow_radius > 0);
}

bool icg_prototype_can_place(const icg_scene *s, const icg_prototype *p, const int *material)
{
    if (!p->shareable)
        return false;
    for (int k = 0; k < p->slot_count; k++)
        if (p->slot_used[k] && (material[k] < 0 || needs_world_copy(&s->materials[material[k]])))
            return false;
    return true;
}

icg_status icg_instance_add(icg_scene *s, int prototype, const icg_xform *xf, int *material, icg_error *err)
{
    const icg_prototype *p = &s->prototypes[prototype];
    for (int c = 0; c < 8 && p->lo[0] <= p->hi[0]; c++) { /* the placed box stays within what icgrid traces */
        float corner[3] = {c & 1 ? p->hi[0] : p->lo[0], c & 2 ? p->hi[1] : p->lo[1], c & 4 ? p->hi[2] : p->lo[2]},
              w[3];
        icg_xform_point(xf, corner, w);
        icg_status st = icg_check_point(w, err);
        if (st) {
            free(material);
            return st;
        }
    }
    if (s->instance_count == s->instance_cap) {
        int cap = s->instance_cap ? 2 * s->instance_cap : 8;
        icg_instance *in = realloc(s->instances, (size_t)cap * sizeof *in);
        if (!in) {
            free(material);
            return nomem(err);
        }
        s->instances = in;
        s->instance_cap = cap;
    }
    s->instances[s->instance_count++] = (icg_instance){.prototype = prototype, .xf = *xf, .material = material};
    return ICG_OK;
}

void icg_instances_free(icg_scene *s)
{
    for (int i = 0; i < s->prototype_count; i++) {
        if (s->prototypes[i].rtc)
            rtcReleaseScene(s->prototypes[i].rtc);
        icg_scene_free(s->prototypes[i].geometry);
        free(s->prototypes[i].slot_used);
    }
    for (int i = 0; i < s->instance_count; i++)
        free(s->instances[i].material);
    free(s->prototypes);
    free(s->instances);
    free(s->geom_instance);
}

void icg_instances_bounds(icg_scene *s)
{
    for (int i = 0; i < s->instance_count; i++) {
        const icg_prototype *p = &s->prototypes[s->instances[i].prototype];
        if (!(p->lo[0] <= p->hi[0]))
            continue; /* no triangles */
        for (int c = 0; c < 8; c++) { /* the corners of its box, placed */
            float corner[3] = {c & 1 ? p->hi[0] : p->lo[0], c & 2 ? p->hi[1] : p->lo[1], c & 4 ? p->hi[2] : p->lo[2]},
                  w[3];
            icg_xform_point(&s->instances[i].xf, corner, w);
            grow_bounds(s->lo, s->hi, w);
        }
    }
}

/* Frees the prototypes no placement uses (every placement of them was copied). */
static void drop_unplaced(icg_scene *s)
{
    for (int i = 0; i < s->prototype_count; i++) {
        bool used = false;
        for (int k = 0; k < s->instance_count && !used; k++)
            used = s->instances[k].prototype == i;
        if (!used) {
            icg_scene_free(s->prototypes[i].geometry);
            s->prototypes[i].geometry = NULL;
        }
    }
}

icg_status icg_instances_attach(icg_scene *s, icg_error *err)
{
    drop_unplaced(s);
    for (int i = 0; i < s->prototype_count; i++) {
        icg_prototype *p = &s->prototypes[i];
        if (!p->geometry)
            continue;
        if (!(p->rtc = rtcNewScene(s->device)))
            return icg_error_set(err, ICG_ERR_LIB, "Embree: rtcNewScene failed (error %d)",
                                 (int)rtcGetDeviceError(s->device));
        rtcSetSceneBuildQuality(p->rtc, RTC_BUILD_QUALITY_HIGH);
        unsigned id;
        icg_status st = icg_triangles_attach(s->device, p->geometry, p->rtc, &id, err);
        if (st)
            return st;
        rtcCommitScene(p->rtc);
    }
    if (!(s->geom_instance = malloc(((size_t)s->instance_count + 2) * sizeof *s->geom_instance)))
        return nomem(err);
    s->geom_instance_count = 0;
    for (int i = 0; i < s->instance_count; i++) {
        RTCGeometry g = rtcNewGeometry(s->device, RTC_GEOMETRY_TYPE_INSTANCE);
        if (!g)
            return icg_error_set(err, ICG_ERR_LIB, "Embree: rtcNewGeometry(instance) failed (error %d)",
                                 (int)rtcGetDeviceError(s->device));
        rtcSetGeometryInstancedScene(g, s->prototypes[s->instances[i].prototype].rtc);
        rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, s->instances[i].xf.m);
        rtcCommitGeometry(g);
        unsigned id = rtcAttachGeometry(s->rtc, g);
        rtcReleaseGeometry(g);
        while (s->geom_instance_count <= id) /* IDs come in order, after the scene's own geometries */
            s->geom_instance[s->geom_instance_count++] = -1;
        s->geom_instance[id] = i;
    }
    return ICG_OK;
}

void icg_instance_fill_hit(const icg_scene *s, unsigned inst_geom, unsigned prim, float u, float v, icg_hit *hit)
{
    const icg_instance *in = &s->instances[s->geom_instance[inst_geom]];
    const icg_scene *g = s->prototypes[in->prototype].geometry;
    icg_triangle_fill_hit(g, prim, u, v, hit); /* in the prototype's coordinates */
    /* to the world: the transform is a similarity, so it turns normals as it turns
     * directions; under xform -I the surfaces were turned inside out */
    float sign = in->xf.inverted ? -1.0f : 1.0f;
    float *normals[2] = {hit->geo_normal, hit->shading_normal};
    for (int j = 0; j < 2; j++) {
        float w[3];
        icg_xform_vector(&in->xf, normals[j], w);
        float l = sqrtf(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        for (int k = 0; k < 3; k++)
            normals[j][k] = l > 0 ? sign * w[k] / l : 0;
    }
    hit->material = in->material[g->triangle_material[prim]];
    hit->light = -1; /* placements never hold emitters (icg_prototype_can_place) */
    hit->geom_id = inst_geom;
}

size_t icg_instances_triangle_count(const icg_scene *s)
{
    size_t n = 0;
    for (int i = 0; i < s->instance_count; i++)
        n += s->prototypes[s->instances[i].prototype].geometry->triangle_count;
    return n;
}

size_t icg_prototypes_triangle_count(const icg_scene *s)
{
    size_t n = 0;
    for (int i = 0; i < s->prototype_count; i++)
        n += s->prototypes[i].geometry ? s->prototypes[i].geometry->triangle_count : 0;
    return n;
}
