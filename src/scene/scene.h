/* scene: the Radiance scene subset of DESIGN.md (materials, surfaces, inline
 * !xform/!genbox, meshes through assimp), its lights, and its Embree BVH. */
#ifndef ICG_SCENE_H
#define ICG_SCENE_H

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "base/error.h"
#include "cal/cal.h"
#include "pattern/pattern.h"

typedef enum {
    ICG_MAT_PLASTIC, /* diffuse colour*(1-spec) plus white Ward specular lobe */
    ICG_MAT_METAL,   /* as plastic, but the specular lobe takes the colour */
    ICG_MAT_TRANS,   /* Radiance's trans: plastic that also transmits, diffusely and straight through */
    ICG_MAT_MIRROR,  /* perfect specular reflection scaled by colour */
    ICG_MAT_GLASS,   /* thin pane: Fresnel reflection and straight transmission */
    ICG_MAT_DIELECTRIC, /* a refracting solid in air: Fresnel reflection, refraction, absorption inside */
    ICG_MAT_INTERFACE,  /* the boundary between two refracting media (1 inside, 2 outside) */
    ICG_MAT_LIGHT,   /* emits radiance `color` on the front side; sampled as a light */
    ICG_MAT_GLOW,    /* emits radiance `color`; a light source only within glow_radius */
    ICG_MAT_ANTIMATTER, /* cuts holes: inside it rays do not see the materials it names (Radiance's m_clip) */
    ICG_MAT_ILLUM,   /* a secondary light source (mkillum's windows): sampled as a light of radiance
                        `color`; otherwise its alternate material, or nothing when that is void */
    ICG_MAT_MIXTURE  /* Radiance's mixfunc, mixdata, mixpict of two materials: each hit is shaded
                        as `mix[0]` times the coefficient its pattern `mix_coef` gives plus `mix[1]`
                        times the rest (-1: void, the ray goes on) */
} icg_material_type;

#define ICG_MAX_CLIP 8 /* materials one antimatter names, and that a ray can be blind to at once */

typedef struct {
    icg_material_type type;
    char name[64];
    float color[3];      /* reflectance, transmissivity (glass) or radiance (light, glow), W/sr/m^2 */
    float specularity;   /* plastic, metal: fraction reflected specularly */
    float roughness;     /* plastic, metal: Ward alpha (rms slope); 0 is a perfect mirror lobe;
                            plastic2, metal2: along the orientation vector */
    bool aniso;          /* plastic2, metal2: an anisotropic lobe */
    float roughness_v;   /* plastic2, metal2: the roughness across the orientation vector */
    float transmissivity; /* trans: the fraction of what is not reflected specularly that goes through */
    float trans_specular; /* trans: the fraction of what goes through that goes straight (or in a lobe) */
    float orient[3];     /* plastic2, metal2: the orientation vector (turned by the xform it was read under) */
    float ior;           /* glass: refractive index (1.52 unless given); dielectric, interface: inside */
    float ior2;          /* dielectric (1, air), interface: refractive index outside */
    float color2[3];     /* interface: what is left of light after a unit of distance outside
                            (color: inside); dielectric: 1 */
    float glow_radius;   /* glow (Radiance's maxrad): > 0 a light source for points within this distance
                            and seen beyond it, 0 never a source and seen by every ray (skies), < 0
                            never lights anything: seen only from the camera and through pure
                            specular chains from it */
    bool mirror_alternate; /* mirror: `alternate` (or void, -1) stands in for it to rays that have not been
                              reflected (camera rays and what they send straight through) and at its back,
                              and to transparent alternates always; other rays see the mirror (m_mirror) */
    int pattern;         /* the pattern or texture that modifies it (its modifier), the head of a
                            chain through icg_pattern.modifier, or -1 (void) */
    int alternate;       /* illum: the material it is for every ray but the direct calculation's, or -1
                            (void: transparent); antimatter: the material that shades the wall of
                            its hole, or -1 (void: none) */
    int mix[2];          /* mixture: the foreground and background materials, -1 for void */
    int mix_coef;        /* mixture: the pattern that gives the foreground's share */
    int clip[8];         /* antimatter: the materials whose surfaces it cuts (ICG_MAX_CLIP) */
    int clip_count;
    bool spot;           /* a light from a `spotlight`: it emits within a cone only */
    float spot_cos;      /* spotlight: cos of half its cone angle */
    float spot_aim[3];   /* spotlight: unit direction of its cone (transformed by the xform it was read under) */
    float spot_focus;    /* spotlight: length of its direction vector, the distance behind the light from
                            which its intensity falls off (Radiance's flen) */
    float emission[3];   /* emitted radiance on the front side: `color` for light and glow, else 0
                            (tests set it on reflecting materials to build furnaces) */
} icg_material;

/* Radiance's patterns and textures: modifiers that scale a material's
 * colour (patterns) or tilt its normal (textures) by a function of the
 * hit, written in the function language (src/cal/) or read from data files
 * and pictures. Kept as written until the scene is built, then compiled
 * (patterns.c); evaluated per hit with icg_scene_pattern_apply. */
typedef enum {
    ICG_PATTERN_BRIGHTFUNC, /* a brightness: one expression */
    ICG_PATTERN_COLORFUNC,  /* a colour: three expressions */
    ICG_PATTERN_BRIGHTDATA, /* a brightness from a data file at coordinates given by expressions */
    ICG_PATTERN_COLORDATA,  /* a colour from three data files */
    ICG_PATTERN_COLORPICT,  /* a colour from a picture (Radiance RGBE) at (u, v) given by expressions */
    ICG_PATTERN_TEXFUNC,    /* a normal perturbation: three expressions */
    /* mixtures (Radiance's mixfunc, mixdata, mixpict): a coefficient that weighs the foreground
       against the background; of two materials they are an ICG_MAT_MIXTURE, of two patterns a
       pattern that mixes theirs (mix_pattern) */
    ICG_PATTERN_MIXFUNC,    /* the coefficient from an expression */
    ICG_PATTERN_MIXDATA,    /* from a data file */
    ICG_PATTERN_MIXPICT,    /* from a picture, through a function of its r, g, b */
    /* text (Radiance's brighttext, colortext, mixtext): the foreground where a character is */
    ICG_PATTERN_TEXT,       /* brighttext, colortext: the foreground or background colour */
    ICG_PATTERN_MIXTEXT,    /* a mixture's coefficient: 1 on a character, else 0 */
    /* Radiance 6's spectra, turned to RGB as its RGB mode does (src/pattern/spectrum.c) */
    ICG_PATTERN_SPECTRUM,   /* spectrum: a constant colour from the reals (nmA nmB values...) */
    ICG_PATTERN_SPECFILE,   /* specfile: a constant colour from a 1-D data file over wavelength */
    ICG_PATTERN_SPECFUNC,   /* specfunc: a function of wavelength over the reals' range */
    ICG_PATTERN_SPECDATA,   /* specdata: a data file whose last dimension is wavelength, at coordinates */
    ICG_PATTERN_SPECPICT    /* specpict: a hyperspectral picture (.hsr) at (u, v) */
} icg_pattern_type;

#define ICG_PATTERN_MAX_EXPR 8 /* expressions of one pattern (data coordinates up to 6, colours 3) */

typedef struct {
    icg_pattern_type type;
    char name[64];
    int modifier;        /* the pattern that modifies this one, or -1 */
    int mix_pattern[2];  /* a mixture of patterns: the foreground's and background's chains (-1 void);
                            both -1 for a mixture of materials (or of void and void) */
    char funcs[3][128];  /* *data, *pict: the functions of the interpolated values (colordata, colorpict:
                            one a channel, of its own value or of all three; the others: one) */
    int func_count;
    char files[3][4096]; /* data files (colordata: r g b) or the picture, resolved; unused: "" */
    char calfile[4096];  /* the .cal file ("" for "."), found on RAYPATH when compiled */
    char *text;          /* text patterns: the words of the text joined by spaces, or NULL for the lines of
                            files[1] (files[0] is the font) */
    char *expr[ICG_PATTERN_MAX_EXPR]; /* the expressions, as written */
    int expr_count;
    double *args;        /* the real arguments: arg(1) ... */
    int arg_count;
    double to_pattern[4][4]; /* world -> pattern coordinates, row-vector form (p' = [p 1] M), the inverse of
                                the enclosing xforms and the pattern's own transform */
    double from_pattern[4][4]; /* pattern -> world, row-vector form (texfunc's perturbation) */
    double scale;        /* pattern units per world unit (Radiance's S) */
    char origin[4160];   /* "file:line" where it was defined, for messages */
    char dir[4096];      /* the folder of that file: where its .cal file is looked for first */
} icg_pattern;

typedef enum {
    ICG_QUADRIC_SPHERE,   /* p0 centre, r0 radius */
    ICG_QUADRIC_CYLINDER, /* axis p0 -> p1, radius r0 == r1, open ends */
    ICG_QUADRIC_CONE,     /* axis p0 -> p1, radii r0 at p0 and r1 at p1, open ends */
    ICG_QUADRIC_RING      /* centre p0, unit normal axis, radii r0 (inner) < r1 (outer) */
} icg_quadric_kind;

typedef struct {
    icg_quadric_kind kind;
    int material;
    bool inward;         /* bubble, tube, cup, negative sphere radius: normals point inside */
    float p0[3], p1[3];  /* world-space points (ring: p1 unused) */
    float axis[3];       /* unit axis: p1-p0 normalised, or the ring normal */
    float length;        /* |p1 - p0| (cylinder, cone) */
    float r0, r1;
} icg_quadric;

typedef enum {
    ICG_LIGHT_TRIANGLE,      /* one emitting triangle */
    ICG_LIGHT_PARALLELOGRAM, /* two emitting triangles that make a parallelogram (a rectangular lamp) */
    ICG_LIGHT_QUADRIC,       /* an emitting sphere, ring, cylinder or cone */
    ICG_LIGHT_DISTANT        /* a `source`: a cone of directions at infinity */
} icg_light_kind;

typedef struct {
    icg_light_kind kind;
    int material;
    int index;           /* (first) triangle index, quadric index or distant index */
    float area;          /* m^2 (planar, quadric); solid angle in sr (distant) */
    float centre[3];     /* middle of the emitter (distant: unused) */
    float size;          /* largest extent in m; distant: angular diameter in radians */
    /* planar lights: a corner and the two sides from it; a parallelogram is
     * corner + s side_u + t side_v for s, t in [0, 1], a triangle the half of
     * it with s + t <= 1 (the corner is the one opposite the longest edge, so
     * the sides are the two shortest) */
    float corner[3], side_u[3], side_v[3];
    float normal[3];     /* planar: unit normal of the emitting side */
} icg_light;
typedef struct {
    float dir[3];        /* unit world direction towards the source */
    float cos_half_angle;/* cosine of half the angular diameter */
    float solid_angle;   /* 2*pi*(1 - cos_half_angle) */
    int material;
} icg_distant;

/* A planar mirror: a `polygon` or `ring` of material `mirror`, which
 * relays light sources into the scene (Radiance's virtual source objects). */
typedef struct {
    int material;
    float normal[3];     /* unit normal of the reflecting side */
    float offset;        /* normal . x on its plane */
    float centre[3];
    float radius;        /* of the disc about centre that holds it */
    float area;
    size_t first_triangle, triangle_count; /* a polygon's triangles */
    int quadric;         /* a ring's quadric, or -1 */
} icg_mirror;

/* What a ray found. Normals face the side the surface was defined with
 * (right-hand rule for polygons); `front` says whether the ray hit that side. */
typedef struct {
    float t;             /* distance along the (unit) ray direction */
    float pos[3];        /* world position */
    float geo_normal[3]; /* unit geometric normal, defined side */
    float shading_normal[3]; /* unit, interpolated for meshes with normals, defined side */
    bool front;          /* dot(dir, geo_normal) < 0 */
    int material;
    int light;           /* index into lights[] when the surface is a sampled emitter, else -1 */
    bool flat;           /* a facet of a polygon or of a mesh without vertex normals */
    float uv[2];         /* a mesh's local (u, v) there (Radiance's Lu, Lv), else 0 */
    float offset;        /* how far rays leaving it start from it (icg_ray_offset of pos and t) */
    unsigned geom_id, prim_id;
} icg_hit;

/* How far a ray leaving point p, reached along a ray of length t, starts
 * from it against finding its own surface again: 1e-5 of p's largest
 * coordinate (at least 1e-8) plus 1e-6 of t. A float position carries about
 * 1e-7 of its magnitude (the first term stays about 100 times clear of it)
 * and a hit point the error of org + t dir, a few float steps of t (the
 * second term, about 10 times clear: more would shift the rays leaving a
 * small glass sphere seen from afar, 3% at its rim). It does not depend on
 * the scene's extent, so a small object far away does not push every ray
 * of the scene off its surfaces. */
static inline float icg_ray_offset(const float p[3], float t)
{
    /* comparisons rather than fmaxf, which is a call here: p is finite */
    float a = p[0] < 0 ? -p[0] : p[0], b = p[1] < 0 ? -p[1] : p[1], c = p[2] < 0 ? -p[2] : p[2];
    float m = a > b ? a : b;
    m = m > c ? m : c;
    return 1e-5f * (m > 1e-3f ? m : 1e-3f) + 1e-6f * t;
}

typedef struct icg_scene icg_scene;

/* The largest coordinate icgrid traces, in scene units, after every
 * transform: Embree's single-precision rays are valid only within about
 * 1.8e18, and rays start at hit points plus offsets, so scenes and views
 * are kept a thousand times inside that. Beyond it a scene or a view is
 * refused; long before it, float positions lose detail (at 1e7 a float
 * is good to about 1 unit). */
#define ICG_COORD_MAX 1e15

/* The largest real argument a scene may give (a radiance, a reflectance,
 * a coordinate before its transform): float's range is 3.4e38, and
 * radiance times solid angle times reflectance must stay inside it. */
#define ICG_REAL_MAX 1e30

/* Options of scene loading. */
typedef struct {
    bool allow_commands; /* run inline commands that are not built in, as programs without a shell
                            (--allow-commands); off: they are refused, naming them */
    uint64_t max_bytes;  /* bytes one load may read in all, every file counted each time it is read
                            (--max-scene-bytes); 0: ICG_SCENE_MAX_BYTES */
    uint64_t max_primitives; /* primitives one load may add (--max-primitives); 0: ICG_SCENE_MAX_PRIMITIVES */
} icg_scene_options;

/* The default caps: far above real scenes (the temple, 10^6 triangles, reads
 * 40 MB), far below what would exhaust a node's memory or time. */
#define ICG_SCENE_MAX_BYTES ((uint64_t)4 << 30)
#define ICG_SCENE_MAX_PRIMITIVES ((uint64_t)100000000)

/* Reads `--max-scene-bytes N` or `--max-primitives N` (a whole number from
 * 1 to 2^62) into o: what the commands that load scenes share. */
icg_status icg_scene_cap_option(const char *name, const char *value, icg_scene_options *o, icg_error *err);

/* Reads every file in order (as oconv does: one name space for all files),
 * builds the BVH and the light list. Errors are "file:line: message".
 * icg_scene_load takes the default options. */
icg_status icg_scene_load(icg_scene **scene, const char *const *files, int file_count,
                          icg_error *err);
icg_status icg_scene_load_with(icg_scene **scene, const char *const *files, int file_count,
                               const icg_scene_options *options, icg_error *err);

void icg_scene_free(icg_scene *scene);

/* Read-only views of the scene, valid until icg_scene_free. */
const icg_material *icg_scene_materials(const icg_scene *scene, int *count);
const icg_light *icg_scene_lights(const icg_scene *scene, int *count);
const icg_distant *icg_scene_distants(const icg_scene *scene, int *count);
const icg_mirror *icg_scene_mirrors(const icg_scene *scene, int *count);
/* Whether `hit` lies on mirror `mirror`. */
bool icg_scene_hit_on_mirror(const icg_scene *scene, int mirror, const icg_hit *hit);
/* A point on mirror `mirror` for u1, u2, u3 in [0, 1), uniform by area. */
void icg_mirror_sample(const icg_scene *scene, int mirror, float u1, float u2, float u3, float pos[3]);
/* Triangles in the scene, each placement of a mesh or an octree counted;
 * those stored (placements share theirs); and the placements (Embree
 * instances). */
size_t icg_scene_triangle_count(const icg_scene *scene);
size_t icg_scene_stored_triangle_count(const icg_scene *scene);
int icg_scene_instance_count(const icg_scene *scene);
size_t icg_scene_quadric_count(const icg_scene *scene);
/* Axis-aligned bounds of all finite geometry. */
void icg_scene_bounds(const icg_scene *scene, float lo[3], float hi[3]);
/* 64-bit hash of every input file's bytes, in order (for cache headers). */
uint64_t icg_scene_hash(const icg_scene *scene);
/* Closest hit along org + t*dir, t in (tnear, tfar); dir must be unit length.
 * Safe to call from many threads at once. */
bool icg_scene_intersect(const icg_scene *scene, const float org[3], const float dir[3],
                         float tnear, float tfar, icg_hit *hit);

/* Whether anything blocks org + t*dir for t in (tnear, tfar). Thread-safe. */
bool icg_scene_occluded(const icg_scene *scene, const float org[3], const float dir[3],
                        float tnear, float tfar);

/* Shadow rays from one point, up to ICG_SHADOW_PACKET at once (the pieces
 * of one light: coherent, so Embree traverses them together): blocked[i]
 * tells whether anything lies along dir[i] within (0, tfar[i]). */
#define ICG_SHADOW_PACKET 16
void icg_scene_occluded_packet(const icg_scene *scene, int count, const float org[3], const float (*dir)[3],
                               const float *tfar, bool *blocked);

/* Packet of up to ICG_PACKET rays traced together (coherent camera rays). */
#define ICG_PACKET 8
void icg_scene_intersect_packet(const icg_scene *scene, int count,
                                const float (*org)[3], const float (*dir)[3],
                                float tnear, float tfar, icg_hit *hits, bool *found);

/* Lights are sampled piece by piece (Radiance's source subdivision, -ds):
 * seen from a shading point, a light is cut into ku x kv pieces so that each
 * piece's size over its distance is below ds, at most max_side a side (1 x 1
 * when ds <= 0). Planar lights are cut along their two sides, spheres and
 * distant sources as the cone of directions they fill, other quadrics over
 * their surface parameters. */
#define ICG_MAX_PIECES_PER_SIDE 16
void icg_light_pieces(const icg_scene *scene, int light, const float pos[3], float ds, int max_side,
                      int *ku, int *kv);

/* A point on light `light` for shading point `pos`, at (u, v) of the unit
 * square the light is mapped from: piece (iu, iv) of a ku x kv cut, at
 * offsets (ju, jv) within it (0.5, 0.5 its centre), is u = (iu + ju) / ku,
 * v = (iv + jv) / kv (icg_light_piece_uv). `solid_angle` is the reciprocal of the pdf (per steradian)
 * of sampling the whole light uniformly (by area, or by solid angle for
 * spheres and distant sources); each piece holds 1 / (ku kv) of it. False
 * when the point cannot send light to pos (behind the emitting side, or pos
 * on the light). */
typedef struct {
    float pos[3];        /* point on the light (distant: unused) */
    float dir[3];        /* unit direction from the shading point to the light */
    float distance;      /* to the point (distant: INFINITY) */
    float solid_angle;   /* 1 / pdf: the light's solid angle if it all looked like this point */
    float normal[3];     /* the light's unit normal there as it was defined (distant: -dir), for patterns */
} icg_light_sample;

bool icg_light_sample_at(const icg_scene *scene, int light, const float pos[3], float u, float v,
                         icg_light_sample *ls);

/* From pos towards ls->pos on an emitter of unit normal `normal` and area
 * `area` sampled uniformly by area: ls's direction, distance and solid
 * angle; false when pos is behind the emitting side or on it. */
static inline bool icg_light_towards(const float pos[3], const float normal[3], float area, icg_light_sample *ls)
{
    float d[3] = {ls->pos[0] - pos[0], ls->pos[1] - pos[1], ls->pos[2] - pos[2]};
    float dist2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    if (!(dist2 > 0))
        return false;
    ls->distance = sqrtf(dist2);
    float inv = 1 / ls->distance;
    for (int k = 0; k < 3; k++)
        ls->dir[k] = d[k] * inv;
    /* the emitting side is the side the normal points to */
    float cos_light = -(ls->dir[0] * normal[0] + ls->dir[1] * normal[1] + ls->dir[2] * normal[2]);
    if (cos_light <= 1e-7f)
        return false;
    ls->solid_angle = area * cos_light * inv * inv;
    return true;
}

/* icg_light_sample_at for a planar light (triangle, parallelogram), inline:
 * direct lighting calls it for every piece of a light. */
static inline bool icg_planar_light_sample(const icg_light *l, const float pos[3], float u, float v,
                                           icg_light_sample *ls)
{
    if (l->kind == ICG_LIGHT_TRIANGLE && u + v > 1) /* fold the far half of the parallelogram back */
        u = 1 - u, v = 1 - v;
    for (int k = 0; k < 3; k++) {
        ls->pos[k] = l->corner[k] + u * l->side_u[k] + v * l->side_v[k];
        ls->normal[k] = l->normal[k];
    }
    return icg_light_towards(pos, l->normal, l->area, ls);
}

static inline float icg_light_piece_uv(int i, float j, int k) { return ((float)i + j) / (float)k; }

/* The projected solid angle of the whole light seen from pos on a surface
 * of unit normal `normal`, ignoring occlusion (the light's irradiance per
 * unit radiance), in closed form: Lambert's polygon formula for planar lights
 * (clipped at the surface's horizon), pi sin^2(a) cos(t) for spheres and
 * distant sources wholly above the horizon. False when there is no closed
 * form (other quadrics, cones crossing the horizon): integrate the pieces. */
bool icg_light_projected_solid_angle(const icg_scene *scene, int light, const float pos[3], const float normal[3],
                                     double *psa);

/* Radiance arriving along a ray that escaped to infinity: glow sources, and
 * (when count_sampled) the sampled distant lights, with their patterns
 * (cal: the thread's evaluation state). */
void icg_scene_background(const icg_scene *scene, const float dir[3], bool count_sampled, icg_cal_state *cal,
                          float radiance[3]);

/* What a pattern sees of a ray at a surface (world space): the hit point,
 * the ray's unit direction, the surface's unit normal as it was defined
 * (not turned to face the ray: Radiance evaluates patterns before it flips
 * a surface), and the distance along the ray. */
typedef struct {
    float pos[3], dir[3], normal[3];
    float dist;
    float uv[2];         /* a mesh's (u, v) at the hit (Lu, Lv), else 0 */
} icg_pattern_ray;

/* What a pattern sees of a ray of direction dir that found hit. */
icg_pattern_ray icg_pattern_ray_at(const icg_hit *hit, const float dir[3]);

/* The evaluation state of the scene's patterns that every thread that
 * shades needs (NULL without patterns). */
icg_status icg_scene_cal_state_create(const icg_scene *scene, icg_cal_state **state, icg_error *err);

/* Multiplies color by the patterns of the chain from `pattern` (a
 * material's) outwards and adds the textures' perturbations of the normal
 * (world space) to pert. */
void icg_scene_pattern_apply(const icg_scene *scene, int pattern, const icg_pattern_ray *ray, icg_cal_state *state,
                             float color[3], float pert[3]);

/* A mixture material's foreground share at this hit, in [0, 1]. */
double icg_scene_mixture_coefficient(const icg_scene *scene, const icg_material *mixture, const icg_pattern_ray *ray,
                                     icg_cal_state *state);

/* Raw Embree scene handle (RTCScene) for benchmarks comparing raw throughput. */
void *icg_scene_embree(const icg_scene *scene);

#endif
