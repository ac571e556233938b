/* build.c: the Embree BVH over triangles and quadrics (after the light table), and
 * ray queries that turn Embree hits into icg_hit records. */
#include <math.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/color.h"
#include "base/hash.h"
#include "scene_internal.h"

void icg_triangle_geometry(const icg_scene *s, size_t t, float n[3], float *area)
{
    const uint32_t *v = s->triangles + 3 * t;
    const float *a = s->vertices + 3 * v[0], *b = s->vertices + 3 * v[1], *c = s->vertices + 3 * v[2];
    float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    float l = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (area)
        *area = 0.5f * l;
    if (l > 0)
        n[0] /= l, n[1] /= l, n[2] /= l;
}

static icg_status embree_error(RTCDevice dev, const char *what, icg_error *err)
{
    return icg_error_set(err, ICG_ERR_LIB, "Embree: %s failed (error %d)", what, (int)rtcGetDeviceError(dev));
}

icg_status icg_triangles_attach(RTCDevice device, icg_scene *g, RTCScene rtc, unsigned *id, icg_error *err)
{
    *id = RTC_INVALID_GEOMETRY_ID;
    if (!g->triangle_count)
        return ICG_OK;
    /* Embree reads 16 bytes at the last vertex: pad the shared buffer */
    float *v = realloc(g->vertices, (g->vertex_count + 2) * 3 * sizeof(float));
    if (!v)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    g->vertices = v;
    g->vertex_cap = g->vertex_count + 2;
    float *vn = realloc(g->vertex_normals, (g->vertex_count + 2) * 3 * sizeof(float));
    if (!vn)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    g->vertex_normals = vn;
    float *uv = realloc(g->vertex_uv, (g->vertex_count + 2) * 2 * sizeof(float)); /* the capacity all three share */
    if (!uv)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    g->vertex_uv = uv;
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    if (!geom)
        return embree_error(device, "rtcNewGeometry(triangles)", err);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, g->vertices, 0, 3 * sizeof(float),
                               g->vertex_count);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, g->triangles, 0,
                               3 * sizeof(uint32_t), g->triangle_count);
    rtcCommitGeometry(geom);
    *id = rtcAttachGeometry(rtc, geom);
    rtcReleaseGeometry(geom);
    return ICG_OK;
}

icg_status icg_scene_build(icg_scene *s, icg_error *err)
{
    icg_status pst = icg_scene_compile_patterns(s, err);
    if (pst)
        return pst;
#ifdef __GLIBC__
    /* The loaders (assimp above all) have freed their working memory, but
     * glibc keeps it in the heap: give it back before Embree builds the BVH
     * (the temple's 10^6 triangles: 110 -> 52 MiB resident here, a peak of
     * 182 MiB instead of 223). */
    malloc_trim(0);
#endif
    for (int k = 0; k < 3; k++) {
        s->lo[k] = INFINITY;
        s->hi[k] = -INFINITY;
    }
    for (size_t v = 0; v < s->vertex_count; v++)
        for (int k = 0; k < 3; k++) {
            s->lo[k] = fminf(s->lo[k], s->vertices[3 * v + k]);
            s->hi[k] = fmaxf(s->hi[k], s->vertices[3 * v + k]);
        }
    for (size_t q = 0; q < s->quadric_count; q++) {
        float lo[3], hi[3];
        icg_quadric_bounds(&s->quadrics[q], lo, hi);
        for (int k = 0; k < 3; k++) {
            s->lo[k] = fminf(s->lo[k], lo[k]);
            s->hi[k] = fmaxf(s->hi[k], hi[k]);
        }
    }
    icg_instances_bounds(s);
    if (!(s->lo[0] <= s->hi[0]))
        for (int k = 0; k < 3; k++)
            s->lo[k] = s->hi[k] = 0;
    icg_status st = icg_scene_build_lights(s, err);
    if (st)
        return st;

    s->device = rtcNewDevice("verbose=0");
    if (!s->device)
        return icg_error_set(err, ICG_ERR_LIB, "Embree: cannot create a device (error %d)",
                             (int)rtcGetDeviceError(NULL));
    s->rtc = rtcNewScene(s->device);
    if (!s->rtc)
        return embree_error(s->device, "rtcNewScene", err);
    rtcSetSceneBuildQuality(s->rtc, RTC_BUILD_QUALITY_HIGH);
    st = icg_triangles_attach(s->device, s, s->rtc, &s->triangle_geom, err);
    if (st)
        return st;
    if (s->quadric_count) {
        RTCGeometry g = rtcNewGeometry(s->device, RTC_GEOMETRY_TYPE_USER);
        if (!g)
            return embree_error(s->device, "rtcNewGeometry(user)", err);
        icg_quadric_attach(s, g);
        rtcCommitGeometry(g);
        s->quadric_geom = rtcAttachGeometry(s->rtc, g);
        rtcReleaseGeometry(g);
    }
    if ((st = icg_instances_attach(s, err)))
        return st;
    rtcCommitScene(s->rtc);
    if (rtcGetDeviceError(s->device) != RTC_ERROR_NONE)
        return embree_error(s->device, "building the BVH", err);
    return ICG_OK;
}

void icg_triangle_fill_hit(const icg_scene *g, unsigned prim, float u, float v, icg_hit *hit)
{
    const uint32_t *tv = g->triangles + 3 * prim;
    for (int k = 0; k < 2; k++)
        hit->uv[k] = (1 - u - v) * g->vertex_uv[2 * tv[0] + k] + u * g->vertex_uv[2 * tv[1] + k] +
                     v * g->vertex_uv[2 * tv[2] + k];
    icg_triangle_geometry(g, prim, hit->geo_normal, NULL);
    hit->material = g->triangle_material[prim];
    hit->light = g->triangle_light[prim];
    hit->flat = !g->triangle_smooth[prim];
    memcpy(hit->shading_normal, hit->geo_normal, sizeof hit->geo_normal);
    if (!g->triangle_smooth[prim])
        return;
    float w0 = 1 - u - v, n[3], l2 = 0;
    for (int k = 0; k < 3; k++) {
        n[k] = w0 * g->vertex_normals[3 * tv[0] + k] + u * g->vertex_normals[3 * tv[1] + k] +
               v * g->vertex_normals[3 * tv[2] + k];
        l2 += n[k] * n[k];
    }
    if (l2 > 1e-12f) {
        float l = sqrtf(l2);
        float sign = n[0] * hit->geo_normal[0] + n[1] * hit->geo_normal[1] + n[2] * hit->geo_normal[2] < 0
                         ? -1.0f : 1.0f; /* keep the shading normal on the defined side */
        for (int k = 0; k < 3; k++)
            hit->shading_normal[k] = sign * n[k] / l;
    }
}

/* Fills hit from an Embree hit; t, instance and geometry IDs, primID, u, v
 * and Ng as Embree gives them. */
static void fill_hit(const icg_scene *s, const float org[3], const float dir[3], float t, unsigned inst,
                     unsigned geom, unsigned prim, float u, float v, const float ng[3], icg_hit *hit)
{
    hit->t = t;
    for (int k = 0; k < 3; k++)
        hit->pos[k] = org[k] + t * dir[k];
    hit->geom_id = geom;
    hit->prim_id = prim;
    hit->uv[0] = hit->uv[1] = 0;
    hit->flat = false;
    if (inst != RTC_INVALID_GEOMETRY_ID) {
        icg_instance_fill_hit(s, inst, prim, u, v, hit);
    } else if (geom == s->triangle_geom) {
        icg_triangle_fill_hit(s, prim, u, v, hit);
    } else {
        memcpy(hit->geo_normal, ng, 3 * sizeof(float));
        memcpy(hit->shading_normal, ng, 3 * sizeof(float));
        hit->material = s->quadrics[prim].material;
        hit->light = s->quadric_light[prim];
    }
    hit->front = dir[0] * hit->geo_normal[0] + dir[1] * hit->geo_normal[1] + dir[2] * hit->geo_normal[2] < 0;
    hit->offset = icg_ray_offset(hit->pos, t);
}

bool icg_scene_intersect(const icg_scene *s, const float org[3], const float dir[3], float tnear,
                         float tfar, icg_hit *hit)
{
    struct RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    struct RTCRayHit rh;
    rh.ray.org_x = org[0], rh.ray.org_y = org[1], rh.ray.org_z = org[2];
    rh.ray.dir_x = dir[0], rh.ray.dir_y = dir[1], rh.ray.dir_z = dir[2];
    rh.ray.tnear = tnear;
    rh.ray.tfar = tfar;
    rh.ray.time = 0;
    rh.ray.mask = 0xffffffffu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(s->rtc, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID)
        return false;
    float ng[3] = {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z};
    fill_hit(s, org, dir, rh.ray.tfar, rh.hit.instID[0], rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v, ng, hit);
    return true;
}

bool icg_scene_occluded(const icg_scene *s, const float org[3], const float dir[3], float tnear, float tfar)
{
    struct RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    struct RTCRay r;
    r.org_x = org[0], r.org_y = org[1], r.org_z = org[2];
    r.dir_x = dir[0], r.dir_y = dir[1], r.dir_z = dir[2];
    r.tnear = tnear;
    r.tfar = tfar;
    r.time = 0;
    r.mask = 0xffffffffu;
    r.id = 0;
    r.flags = 0;
    rtcOccluded1(s->rtc, &ctx, &r);
    return r.tfar < 0;
}

/* Coherent packets traverse together, except with instances: there Embree
 * 3.13.5's coherent path never returned from rtcOccluded16 (shadow rays from
 * a point beside a wall towards a lamp, mesh.rif of Radiance's suite). */
static enum RTCIntersectContextFlags packet_flags(const icg_scene *s)
{
    return s->instance_count ? RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT : RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
}

void icg_scene_intersect_packet(const icg_scene *s, int count, const float (*org)[3], const float (*dir)[3],
                                float tnear, float tfar, icg_hit *hits, bool *found)
{
    struct RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = packet_flags(s);
    _Alignas(32) struct RTCRayHit8 rh;
    _Alignas(32) int valid[8];
    for (int i = 0; i < 8; i++) {
        int j = i < count ? i : 0;
        valid[i] = i < count ? -1 : 0;
        rh.ray.org_x[i] = org[j][0], rh.ray.org_y[i] = org[j][1], rh.ray.org_z[i] = org[j][2];
        rh.ray.dir_x[i] = dir[j][0], rh.ray.dir_y[i] = dir[j][1], rh.ray.dir_z[i] = dir[j][2];
        rh.ray.tnear[i] = tnear;
        rh.ray.tfar[i] = tfar;
        rh.ray.time[i] = 0;
        rh.ray.mask[i] = 0xffffffffu;
        rh.ray.id[i] = (unsigned)i;
        rh.ray.flags[i] = 0;
        rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect8(valid, s->rtc, &ctx, &rh);
    for (int i = 0; i < count; i++) {
        found[i] = rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
        if (!found[i])
            continue;
        float ng[3] = {rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]};
        fill_hit(s, org[i], dir[i], rh.ray.tfar[i], rh.hit.instID[0][i], rh.hit.geomID[i], rh.hit.primID[i], rh.hit.u[i],
                 rh.hit.v[i], ng, &hits[i]);
    }
}

void icg_scene_occluded_packet(const icg_scene *s, int count, const float org[3], const float (*dir)[3],
                               const float *tfar, bool *blocked)
{
    struct RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = packet_flags(s);
    _Alignas(64) struct RTCRay16 r;
    _Alignas(64) int valid[ICG_SHADOW_PACKET];
    for (int i = 0; i < ICG_SHADOW_PACKET; i++) {
        int j = i < count ? i : 0;
        valid[i] = i < count ? -1 : 0;
        r.org_x[i] = org[0], r.org_y[i] = org[1], r.org_z[i] = org[2];
        r.dir_x[i] = dir[j][0], r.dir_y[i] = dir[j][1], r.dir_z[i] = dir[j][2];
        r.tnear[i] = 0;
        r.tfar[i] = tfar[j];
        r.time[i] = 0;
        r.mask[i] = 0xffffffffu;
        r.id[i] = (unsigned)i;
        r.flags[i] = 0;
    }
    rtcOccluded16(valid, s->rtc, &ctx, &r);
    for (int i = 0; i < count; i++)
        blocked[i] = r.tfar[i] < 0;
}
