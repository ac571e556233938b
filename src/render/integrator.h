/* integrator: radiance along a ray, Radiance's way: emitters seen directly or
 * through pure specular events, light sources by direct lighting (direct.h),
 * -ab diffuse bounces from the irradiance cache or by cosine-weighted Monte
 * Carlo, both branches of glass. Every random decision at a surface point
 * comes from a stream seeded by that point, never by the pixel or the frame,
 * so a still scene shades the same in every frame. Private to src/render/. */
#ifndef ICG_INTEGRATOR_H
#define ICG_INTEGRATOR_H

#include "base/rng.h"
#include "render.h"

/* One thread's ray counts, on a cache line of their own (threads that
 * shared one spent their time passing it back and forth). */
typedef struct {
    _Alignas(64) uint64_t camera, shadow, diffuse, specular;
} icg_ray_counts;

/* A virtual light source (Radiance's, -dr): a light seen in one or more
 * planar mirrors. The direct calculation samples the real light from the
 * shading point's mirror image and sends the shadow ray back through the
 * mirrors: it must meet each one where the mirror is (render/virtual.c). */
#define ICG_MAX_RELAYS 4 /* -dr at most (render_cmd.c checks it) */
typedef struct {
    int light;                   /* the real light */
    int relays;                  /* mirrors on the way, 1 .. ICG_MAX_RELAYS */
    int mirror[ICG_MAX_RELAYS];  /* in the order a shadow ray from the lit point meets them */
    float color[3];              /* the mirrors' reflectances multiplied */
    float image[3];              /* the light's centre seen in the mirrors (distant: the direction to it) */
    float radius;                /* half the light's extent (distant: the tangent of half its angle) */
} icg_virtual;

/* What a ray is blind to inside antimatter (Radiance's clipset), and how
 * many times it has gone in through the surfaces of those materials without
 * seeing them (in +1, out -1): where it leaves antimatter while inside one,
 * it meets the wall of the hole. */
typedef struct {
    unsigned char count, tracked;
    short material[ICG_MAX_CLIP];
    short entered_material[ICG_MAX_CLIP];
    signed char entered[ICG_MAX_CLIP];
} icg_clipset;

/* Antimatter `m` met from the front (entering) or from behind: the
 * materials it names join the set or leave it; true when the ray is then
 * inside one of them, where `m`'s first material shades the hole's wall. */
bool icg_clip_antimatter(icg_clipset *c, const icg_material *m, bool entering);
/* Whether the ray does not see surfaces of `material`. */
bool icg_clip_hides(const icg_clipset *c, int material);
/* The ray went unseeing through a surface of `material`, in (front) or out. */
void icg_clip_pass(icg_clipset *c, int material, bool front);

/* Shared, read-only during a render. */
typedef struct {
    const icg_scene *scene;
    const icg_material *materials;
    const icg_light *lights;
    int light_count;
    const icg_virtual *virtuals; /* after the lights in the direct calculation's list */
    int virtual_count;
    const icg_mirror *mirrors;
    int mirror_count;
    const icg_render_options *opt;
    bool has_see_through; /* surfaces shadow rays pass through (glass, illum): a blocked ray looks on */
    bool has_antimatter; /* rays must look past antimatter and what it cuts */
    icg_cache *cache;    /* irradiance cache, or NULL: brute force */
} icg_integrator;

/* What the first camera hit was, for the AOV channels. */
typedef struct {
    float depth;
    float normal[3];
    float albedo[3];
} icg_first_hit;

typedef struct icg_direct_scratch icg_direct_scratch;

/* State of one pixel sample's paths, on one thread. */
typedef struct {
    icg_rng rng;         /* reseeded from each surface point that decides something (rng.h) */
    icg_ray_counts *counts;
    icg_direct_scratch *scratch; /* the thread's working memory for direct light */
    icg_level_stats *cache_counts; /* the thread's cache hits and misses, a level each */
    icg_error *err;      /* where a failure (out of memory in the cache) is told */
    bool failed;
    uint32_t pattern;    /* which fixed light positions camera-quality points use */
    const icg_clipset *clip; /* what the ray being shaded is blind to: its shadow rays are too */
    icg_cal_state *cal;  /* the thread's evaluation state of the scene's patterns, or NULL without any */
} icg_path;

void icg_integrator_init(icg_integrator *in, const icg_scene *scene, const icg_render_options *opt);

/* Radiance arriving at the camera along a camera ray that found `hit` (or
 * nothing when hit is NULL) before tmax, the view's aft clipping distance
 * (-va; INFINITY: none): with nothing before it the ray is black, as in
 * rpict, where without -va it sees the background. Fills first when
 * non-NULL. */
void icg_integrator_camera(const icg_integrator *in, icg_path *path, const float org[3], const float dir[3],
                           const icg_hit *hit, float tmax, float radiance[3], icg_first_hit *first);

#endif
