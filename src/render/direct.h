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

/* Fraction of light `light` that gets from org to org + dist*dir: 0 when
 * blocked, the product of glass and trans transmittances along the way
 * otherwise; a dielectric refracts the ray (and its colour absorbs), after
 * which it counts only if it meets the light itself. */
void icg_shadow_transmittance(const icg_integrator *in, icg_path *path, int light, const float org[3],
                              const float dir[3], float dist, float tr[3]);

/* Whether a shadow ray passes the surface it hit (glass, an illum whose
 * alternate is glass or void); tr is multiplied by what gets through. */
bool icg_see_through(const icg_integrator *in, const icg_hit *hit, const float dir[3], float tr[3]);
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
