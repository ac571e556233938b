/* direct: light that reaches a surface point straight from the scene's light
 * sources, Radiance's direct() made steady (docs/RENDERING.md, "Direct
 * light"): every light, cut into pieces (-ds), each piece's shadow ray;
 * lights sorted by their potential and the faint ones left untested (-dt,
 * -dc); the unoccluded irradiance in closed form times the visible fraction
 * the rays measure. Private to src/render/. */
#ifndef ICG_DIRECT_H
#define ICG_DIRECT_H

#include "brdf.h"
#include "integrator.h"

/* What direct lighting needs of a plastic or metal surface. */
typedef struct {
    const float *ns, *ng, *wo;    /* shading normal, geometric normal, towards the viewer (unit) */
    const float *diffuse;         /* diffuse reflectance, RGB */
    const float *spec_color;      /* colour of the specular lobe */
    float rspec;                  /* specular reflectance */
    const icg_lobe *lobe;         /* the rough lobe (glossy only) */
    bool glossy;                  /* a rough lobe that light samples must evaluate */
    bool fresnel_diffuse;         /* smooth and specular (Radiance's SP_PURE with rspec >= FRESTHRESH):
                                     the diffuse part of each light sample loses what Fresnel
                                     reflection at its incidence takes, 1 - fresne(cos_i) */
    /* a surface that transmits (trans): lights behind it shine through */
    const float *below;           /* the point lifted to the back side, or NULL: nothing goes through */
    const float *tdiffuse;        /* diffuse transmittance, RGB */
    const float *tspec_color;     /* colour of the rough transmitted lobe */
    const icg_lobe *tlobe;        /* its lobe (the reflection's roughness and frame), or NULL: none,
                                     straight through only */
} icg_surface;

/* How finely and how randomly. Camera quality (`fine`) is for points the
 * camera sees directly or through mirrors and glass: finer pieces
 * (--camera-ds) at positions fixed on each light (the pattern), so the same
 * point gets the same light in every frame. Elsewhere the pieces follow -ds
 * and are jittered with the path's random stream. */
typedef struct {
    bool fine;
    uint32_t pattern;             /* fine: which fixed set of positions */
    float weight;                 /* the path's weight: -dt is relative to it, as in Radiance */
} icg_direct_query;

/* Per-thread working memory. */
typedef struct icg_direct_scratch icg_direct_scratch;
icg_status icg_direct_scratch_create(icg_direct_scratch **scratch, int light_count, icg_error *err);
void icg_direct_scratch_free(icg_direct_scratch *scratch);

/* Adds the light reflected towards wo at `above` (the point, lifted off the
 * surface) to out. */
void icg_direct_light(const icg_integrator *in, icg_path *path, const float above[3], const icg_surface *sf,
                      const icg_direct_query *q, float out[3]);

/* A shadow ray on its way to its light: where it is and goes, what is left
 * of the way to the light sample, the medium it is in, whether a dielectric
 * has bent it (then it must meet the light itself), what it is blind to. */
typedef struct {
    float p[3], d[3];
    float dist;
    float ext[3];
    bool bent;
    icg_clipset clip;
} icg_shadow_ray;

typedef enum { ICG_SHADOW_ARRIVED, ICG_SHADOW_BLOCKED, ICG_SHADOW_AT_MIRROR } icg_shadow_end;

/* r leaving org along dir, dist to the light sample, blind to what the ray
 * being shaded (path->clip) is blind to. */
void icg_shadow_ray_start(const icg_path *path, const float org[3], const float dir[3], float dist,
                          icg_shadow_ray *r);

/* Follows r on towards light `light` past what lets light through: glass
 * and a smooth trans straight on, a dielectric refracting it (its colour
 * absorbing along the way), what antimatter hides; tr is multiplied by
 * what gets through. It ends ARRIVED, BLOCKED, or (mirror >= 0) AT_MIRROR
 * when the first surface that stops it is that mirror, whose hit *at is
 * then: a virtual source's ray reflects there and goes on (virtual.c). */
icg_shadow_end icg_shadow_follow(const icg_integrator *in, icg_path *path, int light, int mirror, icg_shadow_ray *r,
                                 float tr[3], icg_hit *at);

/* The fraction of light `light` that gets from org to org + dist*dir, as
 * icg_shadow_follow finds it: 0 when blocked. */
void icg_shadow_transmittance(const icg_integrator *in, icg_path *path, int light, const float org[3],
                              const float dir[3], float dist, float tr[3]);

/* Whether shadow rays pass a `trans` (smooth, with a straight-through part). */
bool icg_trans_passes_shadows(const icg_material *m);

/* Virtual sources (virtual.c). icg_virtuals_build makes every light's
 * images in the scene's planar mirrors, up to opt->direct_relays mirrors
 * deep, and drops those the pretest (-dp) finds no light through; the
 * caller frees *out. */
icg_status icg_virtuals_build(const icg_integrator *in, icg_virtual **out, int *count, icg_error *err);

/* The mirror image of pos (a point, or with point false a direction)
 * through v's mirrors from the first-th on: where the light is sampled from. */
void icg_virtual_image(const icg_integrator *in, const icg_virtual *v, int first, bool point, const float pos[3],
                       float out[3]);

/* A direction in the image back into the world (the inverse of the above). */
void icg_virtual_unfold(const icg_integrator *in, const icg_virtual *v, int first, const float dir[3], float out[3]);

/* Whether light from v can reach pos at all: pos before the first mirror's
 * reflecting side and within the beam the mirror's disc lets through. */
bool icg_virtual_reaches(const icg_integrator *in, const icg_virtual *v, const float pos[3]);

/* The fraction of v's light that arrives along dir (unit, world) from org,
 * dist the whole unfolded way to the light: the ray must meet v's mirrors
 * from the first-th on, on their reflecting side and where they are, with
 * only glass between; their reflectances included. */
void icg_virtual_transmittance(const icg_integrator *in, icg_path *path, const icg_virtual *v, int first,
                               const float org[3], const float dir[3], float dist, float tr[3]);

#endif
