/* integrator.c: see integrator.h. Material models follow Radiance's
 * normal.c and glass.c (plastic, metal, mirror, glass), with Ward's
 * isotropic lobe; direct light is direct.c. */
#include <math.h>
#include <string.h>

#include "base/color.h"
#include "base/onb.h"
#include "brdf.h"
#include "direct.h"
#include "integrator.h"

#define PI_F 3.14159265358979f

/* A specular branch (mirror, glass, smooth plastic, trans) whose weight in
 * the pixel falls below -lw is not traced: a fixed rule, so the same
 * branches are cut in every frame. Diffuse bounces are never cut (-ab is
 * exact), unlike Radiance's, whose -lw cuts them too. */
#define MIN_BRANCH_WEIGHT (in->opt->min_weight)

/* Seed salts: which decision a point's stream is for. */
enum { SALT_CAMERA = 1, SALT_RECORD = 2 };

static inline float dot3(const float *a, const float *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void reflect(const float d[3], const float n[3], float r[3])
{
    float c = 2 * dot3(d, n);
    for (int k = 0; k < 3; k++)
        r[k] = d[k] - c * n[k];
}

static void offset_point(const float p[3], const float n[3], float eps, float out[3])
{
    for (int k = 0; k < 3; k++)
        out[k] = p[k] + eps * n[k];
}

void icg_integrator_init(icg_integrator *in, const icg_scene *scene, const icg_render_options *opt)
{
    memset(in, 0, sizeof *in);
    in->scene = scene;
    in->opt = opt;
    int count;
    in->materials = icg_scene_materials(scene, &count);
    for (int i = 0; i < count; i++) {
        icg_material_type t = in->materials[i].type;
        in->has_antimatter |= t == ICG_MAT_ANTIMATTER;
        /* what a shadow ray may find a way past */
        in->has_see_through |= t == ICG_MAT_GLASS || t == ICG_MAT_ILLUM || t == ICG_MAT_DIELECTRIC ||
                               t == ICG_MAT_INTERFACE || t == ICG_MAT_ANTIMATTER ||
                               (t == ICG_MAT_MIXTURE && (in->materials[i].mix[0] < 0 || in->materials[i].mix[1] < 0)) ||
                               icg_trans_passes_shadows(&in->materials[i]);
    }
    in->lights = icg_scene_lights(scene, &in->light_count);
    in->mirrors = icg_scene_mirrors(scene, &in->mirror_count);
    in->cache = opt->cache;
}

/* What a ray carries down the path. */
typedef struct {
    int bounces;          /* diffuse bounces left (-ab) */
    int reflections;      /* reflections so far, -lr's count as Radiance keeps it (ray.h, RAYREFL):
                             mirror, specular and diffuse reflections; what goes through a surface
                             is free */
    int depth;            /* every event so far, against a path that never ends */
    bool count_emitters;  /* sampled emitters are seen: camera rays and the pure specular chains
                             that descend from them; once a path has made a diffuse bounce or a
                             rough-lobe sample, never again (Radiance's badcomponent(): their
                             light arrives through the direct calculation) */
    bool fine;            /* camera quality: seen from the camera, directly or through mirrors and glass */
    float ext[3];         /* extinction per unit distance of the medium the ray is in (a dielectric's) */
    icg_clipset clip;     /* what it does not see inside antimatter */
    float weight;         /* the luminance of every coefficient so far: what the pixel sees of this ray */
    float reach;          /* how far the ray may go before the view's aft clipping plane (-va), as
                             Radiance's rmax: a camera ray's, passed on through surfaces
                             (transmissions, illum, antimatter), never to a reflection; INFINITY: none */
} ray_state;

static void trace(const icg_integrator *in, icg_path *path, const float org[3], const float dir[3],
                  const ray_state *st, float out[3], float *distance);

/* The irradiance cache's view of the scene: one hemisphere ray of a new
 * record, traced from the offset origin with one bounce fewer. */
typedef struct {
    const icg_integrator *in;
    icg_path *path;
    const float *above;
    ray_state child;
} record_tracer;

static void trace_for_record(void *user, const float org[3], const float dir[3], float radiance[3], float *distance)
{
    const record_tracer *rt = user;
    (void)org; /* the record's own point; rays leave from just above it */
    rt->path->counts->diffuse++;
    trace(rt->in, rt->path, rt->above, dir, &rt->child, radiance, distance);
}

/* The most events of any kind along a path: transmissions do not count for
 * -lr, and a straight line meets finitely many surfaces, but a scene may
 * be built so that it does not end. */
#define MAX_DEPTH 100

static ray_state specular_child(const ray_state *st, float coefficient, bool see_emitters, bool reflects)
{
    ray_state c = *st;
    c.reflections += reflects;
    if (reflects)
        c.reach = INFINITY;
    c.depth++;
    c.count_emitters = see_emitters;
    c.weight *= coefficient;
    return c;
}

/* One pure specular branch: the ray from org along d, carrying coef, whose
 * share of the pixel's weight is `weight`; not traced when that falls
 * below -lw, nor, for a reflection, past -lr. It sees what the ray before it
 * saw, in the medium ext (NULL: the same as before). */
static void specular_branch(const icg_integrator *in, icg_path *path, const ray_state *st, const float org[3],
                            const float d[3], const float coef[3], float weight, bool reflects, const float *ext,
                            float out[3])
{
    if (reflects && st->reflections >= in->opt->max_reflections)
        return;
    ray_state child = specular_child(st, weight, st->count_emitters, reflects);
    if (ext)
        memcpy(child.ext, ext, sizeof child.ext);
    if (!(child.weight >= MIN_BRANCH_WEIGHT))
        return;
    float tmp[3];
    path->counts->specular++;
    trace(in, path, org, d, &child, tmp, NULL);
    for (int k = 0; k < 3; k++)
        out[k] += coef[k] * tmp[k];
}

/* Past a diffuse bounce a mirror's images of light sources are not
 * counted, as in Radiance: a planar mirror's arrive through its virtual
 * sources (-dr, virtual.c), a curved mirror's are dropped. */
static void shade_mirror(const icg_integrator *in, icg_path *path, const float dir[3], const float ns[3],
                         const float above[3], const icg_material *m, const ray_state *st, float out[3])
{
    float r[3];
    reflect(dir, ns, r);
    specular_branch(in, path, st, above, r, m->color, icg_luminance_f(m->color), true, NULL, out);
}

/* Glass and the refracting solids trace both branches, as Radiance does:
 * one random branch would be noise that changes from frame to frame. */
static void shade_glass(const icg_integrator *in, icg_path *path, const float dir[3], const icg_hit *hit,
                        const float ng[3], const float ns[3], const float above[3], const icg_material *m,
                        const ray_state *st, float out[3])
{
    float refl[3], trans[3], wo[3] = {-dir[0], -dir[1], -dir[2]}, r[3], below[3];
    icg_glass_coefficients(m, dot3(wo, ns), refl, trans);
    reflect(dir, ns, r);
    specular_branch(in, path, st, above, r, refl, icg_luminance_f(refl), true, NULL, out);
    offset_point(hit->pos, ng, -hit->offset, below);
    specular_branch(in, path, st, below, dir, trans, icg_luminance_f(trans), false, NULL, out);
}

/* A dielectric or interface (Radiance's dielectric.c): the reflected and
 * the refracted ray; light dies away inside by the solid's colour per unit
 * distance (trace() applies it to the way a ray came, with the extinction
 * the hit says that way had). A refracted ray does not count for -lr, as
 * in Radiance. */
static void shade_dielectric(const icg_integrator *in, icg_path *path, const float dir[3], const icg_hit *hit,
                             const float ng[3], const float ns[3], const float above[3], const icg_material *m,
                             const ray_state *st, float out[3])
{
    icg_refraction rf;
    icg_refract(m, hit->front, dir, ns, st->ext, &rf);
    float r[3], below[3], refl[3] = {rf.refl, rf.refl, rf.refl}, trans[3] = {rf.trans, rf.trans, rf.trans};
    reflect(dir, ns, r);
    specular_branch(in, path, st, above, r, refl, rf.refl, true, rf.ext_arrived, out);
    if (rf.trans > 0) {
        offset_point(hit->pos, ng, -hit->offset, below);
        specular_branch(in, path, st, below, rf.dir, trans, rf.trans, false, rf.ext_through, out);
    }
}

/* Indirect diffuse light at a plastic or metal point: from the cache, by one
 * Monte Carlo bounce, or -av where the bounces have run out. */
static void shade_indirect(const icg_integrator *in, icg_path *path, const icg_hit *hit, const float ng[3],
                           const float ns[3], const float above[3], const float diffuse[3], const ray_state *st,
                           float out[3])
{
    ray_state child = *st;
    child.reach = INFINITY;
    child.bounces--;
    child.reflections++; /* a diffuse reflection counts for -lr as well, as in Radiance */
    child.depth++;
    child.count_emitters = child.fine = false;
    child.weight *= icg_luminance_f(diffuse);
    bool bounce = st->bounces > 0 && st->reflections < in->opt->max_reflections;
    if (bounce && in->cache && !path->failed) {
        /* a new record's hemisphere rays are drawn from the record's own
         * point, so a record made in two frames is the same record */
        float irr[3];
        int level = in->opt->ambient_bounces - st->bounces;
        record_tracer rt = {in, path, above, child};
        icg_rng saved = path->rng;
        icg_rng_seed_point(&path->rng, hit->pos, ((uint64_t)in->opt->seed << 16) ^ (uint64_t)(SALT_RECORD + 16 * level));
        icg_status s = icg_cache_irradiance(in->cache, level, hit->pos, ns, st->weight, trace_for_record, &rt,
                                            &path->rng, irr, path->cache_counts, path->err);
        path->rng = saved;
        if (s != ICG_OK)
            path->failed = true;
        else
            for (int k = 0; k < 3; k++)
                out[k] += diffuse[k] / PI_F * irr[k];
    } else if (bounce) {
        float u1 = icg_rng_float(&path->rng), u2 = icg_rng_float(&path->rng);
        float r = sqrtf(u1), phi = 2 * PI_F * u2, wi[3], tmp[3];
        icg_onb_to_world(ns, r * cosf(phi), r * sinf(phi), sqrtf(fmaxf(0, 1 - u1)), wi);
        if (dot3(wi, ng) > 0) {
            path->counts->diffuse++;
            trace(in, path, above, wi, &child, tmp, NULL);
            for (int k = 0; k < 3; k++) /* cosine sampling cancels cos/pi */
                out[k] += diffuse[k] * tmp[k];
        }
    } else {
        for (int k = 0; k < 3; k++)
            out[k] += diffuse[k] * in->opt->ambient_value[k];
    }
}

/* Rays of a rough lobe at camera quality: a fixed g x g set of lobe
 * positions, more where the lobe is stronger, the same for every point (a
 * steady blur instead of noise); elsewhere one from the path's stream. */
static int lobe_side(float rspec, bool fine)
{
    return !fine ? 1 : rspec >= 0.1f ? 4 : rspec >= 0.03f ? 2 : 1;
}

/* Sample i of a rough lobe, try `trial`: at camera quality fixed numbers
 * from the pattern, the first try stratified on a g x g grid, a second try
 * anywhere (in the same stratum it would mostly fall below the horizon
 * again, which would bias the weighted rule low); elsewhere from the path's
 * stream. */
static void lobe_numbers(icg_path *path, const ray_state *st, int i, int g, int trial, float *u1, float *u2)
{
    if (st->fine) {
        uint64_t h = icg_hash_mix(((uint64_t)path->pattern << 20) ^ (uint64_t)(0x9100 + i + 64 * trial));
        float a = (float)(h >> 40) * (1.0f / 16777216.0f), b = (float)((h >> 8) & 0xffffff) * (1.0f / 16777216.0f);
        if (trial > 0) {
            *u1 = a, *u2 = b;
            return;
        }
        *u1 = ((float)(i % g) + a) / (float)g;
        *u2 = ((float)(i / g) + b) / (float)g;
    } else {
        *u1 = icg_rng_float(&path->rng), *u2 = icg_rng_float(&path->rng);
    }
}

/* Radiance redraws a lobe sample below the horizon up to this many times
 * (its MAXITER) under its one-sample rule. */
#define LOBE_TRIALS 10

/* The rough lobe's reflection, sampled (brdf.h: the W-G-M-D lobe and its
 * weight), by Radiance's rules for -ss. A sample below the horizon is drawn
 * again (up to LOBE_TRIALS times). Above 1.5 every sample carries its
 * W-G-M-D weight and the sum is over all the draws, those below the
 * horizon included, which comes close to the lobe's albedo, the energy the
 * light samples give it; otherwise (rpict's default, -ss 1) a sample counts
 * with weight 1 and the sum is over those taken, as if the albedo were 1
 * (brighter than the weighted rule by up to 10% for roughness 0.2 seen at
 * 60 degrees). */
/* The transmitted lobe of trans and trans2, sampled by Radiance's rule
 * (normal.c's and aniso.c's gaussamp: no weight) about dir. */
typedef struct {
    const float *dir;
    const icg_lobe *lobe;
} through_lobe;

static void shade_glossy(const icg_integrator *in, icg_path *path, const float ng[3], const float wo[3],
                         const float above[3], const float spec_color[3], float rspec, const icg_lobe *lobe,
                         const through_lobe *through, const ray_state *st, float out[3])
{
    int g = lobe_side(rspec, st->fine), n = g * g;
    ray_state child = specular_child(st, rspec / (float)n, false, !through);
    child.fine = false;
    if (!(child.weight >= MIN_BRANCH_WEIGHT / (float)n))
        return;
    float ss = in->opt->spec_jitter, sum[3] = {0, 0, 0};
    bool weighted = ss > 1.5f;
    int taken = 0, draws = 0;
    for (int i = 0; i < n; i++) {
        for (int trial = 0; trial < LOBE_TRIALS; trial++) {
            float u1, u2, wi[3];
            draws++;
            lobe_numbers(path, st, i, g, trial, &u1, &u2);
            if (ss < 1) /* a narrower lobe, Radiance's -ss below 1 */
                u1 = 1 - ss * u1;
            /* the transmitted lobe has no weight: Radiance averages over the
                 * samples asked for (-ss above 1.5) or those taken */
            float w = 1;
            if (through ? !icg_through_sample(through->lobe, through->dir, u1, u2, wi)
                        : (!((w = icg_lobe_sample(lobe, wo, u1, u2, wi)) > 0) || dot3(wi, ng) <= 0))
                continue;
            float tmp[3];
            path->counts->specular++;
            trace(in, path, above, wi, &child, tmp, NULL);
            if (!weighted)
                w = 1;
            for (int k = 0; k < 3; k++)
                sum[k] += w * tmp[k];
            taken++;
            break;
        }
    }
    /* weighted: the mean over every draw (through: every sample asked for);
     * one-sample rule: over those taken */
    int over = weighted ? (through ? n : draws) : taken;
    for (int k = 0; over > 0 && k < 3; k++)
        out[k] += rspec * spec_color[k] * sum[k] / (float)over;
}

/* plastic, metal and trans (Radiance normal.c): a diffuse part, a
 * specular part (a mirror direction when smooth, else a lobe), and for
 * trans what goes through: diffusely (light and indirect light from the
 * back) and straight on (a ray when smooth, else a lobe about the ray's
 * direction). */
static void shade_normal(const icg_integrator *in, icg_path *path, const float dir[3], const icg_hit *hit,
                         const float ng[3], const float ns[3], const float above[3], const icg_material *m,
                         const ray_state *st, float out[3])
{
    float wo[3] = {-dir[0], -dir[1], -dir[2]};
    float cos_o = fmaxf(dot3(wo, ns), 1e-6f);
    bool pure = m->roughness <= 1e-6f;
    float rspec = m->specularity;
    float spec_color[3], diffuse[3];
    for (int k = 0; k < 3; k++)
        spec_color[k] = m->type == ICG_MAT_METAL ? m->color[k] : 1.0f;
    bool fresnel = pure && rspec >= ICG_FRESNEL_THRESHOLD;
    if (fresnel) { /* Radiance's Fresnel approximation for smooth surfaces */
        float fest = icg_fresnel_estimate(cos_o);
        rspec += fest * (1 - rspec);
        for (int k = 0; k < 3; k++)
            spec_color[k] = spec_color[k] * (1 - fest) + fest;
    }
    /* trans: of what is not reflected specularly, `transmissivity` goes
     * through, `trans_specular` of that straight on */
    float trans = m->type == ICG_MAT_TRANS ? m->transmissivity * (1 - rspec) : 0;
    float tspec = trans * m->trans_specular, tdiff = trans - tspec;
    float tdiffuse[3], tspec_color[3], below[3];
    for (int k = 0; k < 3; k++) {
        diffuse[k] = m->color[k] * (1 - trans - rspec);
        tdiffuse[k] = m->color[k] * tdiff;
        tspec_color[k] = m->color[k] * tspec;
    }
    offset_point(hit->pos, ng, -hit->offset, below);
    bool glossy = !pure && rspec > 1e-6f, rough_through = !pure && tspec > 1e-6f;
    icg_lobe lobe; /* reflected, and transmitted about the ray's direction */
    if (glossy || rough_through)
        icg_lobe_setup(&lobe, ns, m->aniso ? m->orient : NULL, m->roughness,
                       m->aniso ? m->roughness_v : m->roughness);
    if (in->light_count > 0) {
        bool lit_through = tdiff > 1e-6f || rough_through;
        icg_surface sf = {ns, ng, wo, diffuse, spec_color, rspec, glossy ? &lobe : NULL, glossy, fresnel,
                          lit_through ? below : NULL, tdiffuse, tspec_color, rough_through ? &lobe : NULL};
        icg_direct_query q = {st->fine, path->pattern, st->weight};
        path->clip = in->has_antimatter ? &st->clip : NULL;
        icg_direct_light(in, path, above, &sf, &q, out);
    }
    /* Radiance's -st: a faint rough lobe is not sampled; its reflection is
     * taken with the diffuse part's indirect light (normal.c, SP_RBLT), and
     * a faint transmitted lobe with the indirect light from the back (SP_TBLT) */
    bool sampled = glossy && rspec > in->opt->spec_threshold;
    bool sampled_through = rough_through && tspec > in->opt->spec_threshold;
    float ambient[3], ambient_back[3];
    for (int k = 0; k < 3; k++) {
        ambient[k] = diffuse[k] + (glossy && !sampled ? rspec * spec_color[k] : 0);
        ambient_back[k] = rough_through && !sampled_through ? m->color[k] * trans : tdiffuse[k];
    }
    if (icg_luminance_f(diffuse) > 0)
        shade_indirect(in, path, hit, ng, ns, above, ambient, st, out);
    if (icg_luminance_f(ambient_back) > 0) { /* the indirect light from the back */
        float bg[3] = {-ng[0], -ng[1], -ng[2]}, bs[3] = {-ns[0], -ns[1], -ns[2]};
        shade_indirect(in, path, hit, bg, bs, below, ambient_back, st, out);
    }
    if (tspec > 1e-6f && pure) {
        /* the straight-through ray, from the back: a pure specular event */
        specular_branch(in, path, st, below, dir, tspec_color, icg_luminance_f(tspec_color), false, NULL, out);
    } else if (sampled_through) {
        through_lobe t = {dir, &lobe};
        shade_glossy(in, path, ng, wo, below, m->color, tspec, NULL, &t, st, out);
    }
    if (rspec > 1e-6f && st->reflections < in->opt->max_reflections) {
        if (sampled) {
            shade_glossy(in, path, ng, wo, above, spec_color, rspec, &lobe, NULL, st, out);
        } else if (!glossy) { /* a faint rough lobe was taken with the indirect light above */
            float wi[3], coef[3];
            reflect(dir, ns, wi);
            for (int k = 0; k < 3; k++)
                coef[k] = rspec * spec_color[k];
            if (dot3(wi, ng) > 0)
                specular_branch(in, path, st, above, wi, coef, rspec, true, NULL, out);
        }
    }
}

/* Whether a ray sees the emitter it hit (docs/RENDERING.md, "Which rays see
 * light sources"): camera rays and pure specular chains from the camera see
 * every one; a path past a diffuse bounce or a lobe sample only what direct
 * light does not sample for it: a glow of radius 0, or one farther away than
 * its radius (Radiance's distglow), never a glow of negative radius; a
 * spotlight only from within its cone. */
static bool emitter_seen(const icg_material *m, const float dir[3], const icg_hit *hit, const ray_state *st)
{
    if (!hit->front)
        return false;
    if (m->spot && -dot3(dir, m->spot_aim) < m->spot_cos) /* outside a spotlight's cone: dark */
        return false;
    if (st->count_emitters)
        return true;
    if (m->type == ICG_MAT_GLOW)
        return m->glow_radius >= 0 && hit->t > m->glow_radius;
    return hit->light < 0;
}

/* A normal tilted by textures' perturbation (Radiance's raynormal). */
static void perturb(float normal[3], const float pert[3])
{
    if (pert[0] == 0 && pert[1] == 0 && pert[2] == 0)
        return;
    float n[3] = {normal[0] + pert[0], normal[1] + pert[1], normal[2] + pert[2]};
    float len = sqrtf(dot3(n, n));
    if (len > 1e-6f)
        for (int k = 0; k < 3; k++)
            normal[k] = n[k] / len;
}

/* The material as its patterns make it at this hit (Radiance's raytexture
 * and pcol): its colour and emission scaled, the normal tilted by textures
 * (before the surface is turned to face the ray, as Radiance does). */
static const icg_material *apply_patterns(const icg_integrator *in, icg_path *path, const icg_material *m,
                                          const float dir[3], const icg_hit *hit, icg_material *patterned,
                                          float normal[3])
{
    icg_pattern_ray pr = icg_pattern_ray_at(hit, dir);
    float tint[3] = {1, 1, 1}, pert[3] = {0, 0, 0};
    icg_scene_pattern_apply(in->scene, m->pattern, &pr, path->cal, tint, pert);
    *patterned = *m;
    for (int k = 0; k < 3; k++) {
        patterned->color[k] *= tint[k];
        patterned->emission[k] *= tint[k];
    }
    perturb(normal, pert);
    return patterned;
}

static void shade_with(const icg_integrator *in, icg_path *path, const float dir[3], const icg_hit *hit,
                       const ray_state *st, const float *tint, float out[3]);

/* Radiance's raymixture: the hit shaded as each material, weighed by the
 * coefficient (a side of weight 0 is not shaded; void lets the ray go on). */
static void shade_mixture(const icg_integrator *in, icg_path *path, const float dir[3], const icg_hit *hit,
                          const icg_material *m, const ray_state *st, const float *tint_in, float out[3])
{
    icg_pattern_ray pr = icg_pattern_ray_at(hit, dir);
    double coef = icg_scene_mixture_coefficient(in->scene, m, &pr, path->cal);
    /* what modifies the mixture (a genrev -s surface's Phong texture) is
     * passed to both sides, as Radiance copies the ray's pattern and
     * perturbation to each: the normal through the hit, the colour along */
    icg_hit base = *hit;
    float tint[3] = {1, 1, 1};
    if (tint_in)
        memcpy(tint, tint_in, sizeof tint);
    if (m->pattern >= 0) {
        float t[3] = {1, 1, 1}, pert[3] = {0, 0, 0};
        icg_scene_pattern_apply(in->scene, m->pattern, &pr, path->cal, t, pert);
        perturb(base.shading_normal, pert);
        for (int k = 0; k < 3; k++)
            tint[k] *= t[k];
    }
    for (int side = 0; side < 2; side++) {
        float w = (float)(side == 0 ? coef : 1 - coef), part[3] = {0, 0, 0};
        if (!(w > 1e-6f))
            continue;
        ray_state child = *st;
        child.weight *= w;
        if (m->mix[side] < 0) { /* void: what lies beyond */
            float beyond[3];
            for (int k = 0; k < 3; k++)
                beyond[k] = hit->pos[k] + hit->offset * dir[k];
            trace(in, path, beyond, dir, &child, part, NULL);
        } else {
            icg_hit h = base;
            h.material = m->mix[side];
            shade_with(in, path, dir, &h, &child, tint, part);
        }
        for (int k = 0; k < 3; k++)
            out[k] += w * part[k];
    }
}

static void shade(const icg_integrator *in, icg_path *path, const float dir[3], const icg_hit *hit,
                  const ray_state *st, float out[3])
{
    shade_with(in, path, dir, hit, st, NULL, out);
}

/* tint: what patterns of a mixture around the material make of its colour (NULL: nothing). */
static void shade_with(const icg_integrator *in, icg_path *path, const float dir[3], const icg_hit *hit,
                       const ray_state *st, const float *tint, float out[3])
{
    const icg_material *m = &in->materials[hit->material];
    out[0] = out[1] = out[2] = 0;
    if (m->type == ICG_MAT_MIXTURE) {
        shade_mixture(in, path, dir, hit, m, st, tint, out);
        return;
    }
    if (m->type == ICG_MAT_MIRROR && m->mirror_alternate) {
        /* Radiance's m_mirror: a ray not yet reflected, or at the back, sees
         * the alternate (void: nothing, it goes on); a reflected one sees it
         * only when it is transparent, else the mirror. The mirror's light
         * reaches the scene through its virtual sources either way. */
        const icg_material *alt = m->alternate >= 0 ? &in->materials[m->alternate] : NULL;
        bool unreflected = st->reflections == 0 || !hit->front;
        bool transparent = alt && (alt->type == ICG_MAT_GLASS || alt->type == ICG_MAT_DIELECTRIC ||
                                   alt->type == ICG_MAT_INTERFACE || alt->type == ICG_MAT_TRANS);
        if (unreflected && !alt) {
            float beyond[3];
            for (int k = 0; k < 3; k++)
                beyond[k] = hit->pos[k] + hit->offset * dir[k];
            trace(in, path, beyond, dir, st, out, NULL);
            return;
        }
        if (unreflected || transparent) {
            icg_hit h = *hit;
            h.material = m->alternate;
            shade(in, path, dir, &h, st, out);
            return;
        }
    }
    if (m->type == ICG_MAT_ILLUM) {
        /* Radiance's illum: its light comes through the direct calculation
         * alone; a path past a diffuse bounce finds its front opaque and
         * dark (its light was sampled there); a camera chain, or any ray at
         * its back, finds its alternate material, or nothing and goes on */
        if (!st->count_emitters && hit->front)
            return;
        if (m->alternate < 0) {
            float beyond[3];
            for (int k = 0; k < 3; k++)
                beyond[k] = hit->pos[k] + hit->offset * dir[k];
            trace(in, path, beyond, dir, st, out, NULL);
            return;
        }
        m = &in->materials[m->alternate];
    }
    icg_material patterned;
    float normal[3]; /* the shading normal as defined, perturbed by textures */
    memcpy(normal, hit->shading_normal, sizeof normal);
    if (m->pattern >= 0)
        m = apply_patterns(in, path, m, dir, hit, &patterned, normal);
    if (tint && (tint[0] != 1 || tint[1] != 1 || tint[2] != 1)) {
        if (m != &patterned)
            patterned = *m;
        for (int k = 0; k < 3; k++) {
            patterned.color[k] *= tint[k];
            patterned.emission[k] *= tint[k];
        }
        m = &patterned;
    }
    if (emitter_seen(m, dir, hit, st))
        memcpy(out, m->emission, 3 * sizeof(float));
    if (m->type == ICG_MAT_LIGHT || m->type == ICG_MAT_GLOW)
        return;
    float sign = hit->front ? 1.0f : -1.0f; /* surfaces are two-sided: face the ray */
    float ng[3], ns[3];
    for (int k = 0; k < 3; k++) {
        ng[k] = sign * hit->geo_normal[k];
        ns[k] = sign * normal[k];
    }
    float above[3];
    offset_point(hit->pos, ng, hit->offset, above);
    if (st->depth >= MAX_DEPTH)
        return;
    if (m->type == ICG_MAT_MIRROR) {
        shade_mirror(in, path, dir, ns, above, m, st, out);
    } else if (m->type == ICG_MAT_GLASS) {
        shade_glass(in, path, dir, hit, ng, ns, above, m, st, out);
    } else if (m->type == ICG_MAT_DIELECTRIC || m->type == ICG_MAT_INTERFACE) {
        shade_dielectric(in, path, dir, hit, ng, ns, above, m, st, out);
    } else {
        shade_normal(in, path, dir, hit, ng, ns, above, m, st, out);
    }
}

/* What the way to `hit` took of out: the medium's extinction, which a
 * dielectric hit from inside says is its own (and an interface hit from
 * outside, its outer medium's), as Radiance's m_dielectric sets it. */
static void absorb(const icg_integrator *in, const icg_hit *hit, const ray_state *st, float out[3])
{
    float ext[3];
    icg_medium_arrived(&in->materials[hit->material], hit->front, st->ext, ext);
    icg_extinguish(out, ext, hit->t);
}

/* Antimatter and what it hides (Radiance's m_clip and raycont): from the
 * ray's hit on, surfaces the ray does not see are passed, counting the ways
 * in and out, and antimatter changes what it does not see, until a surface
 * it sees; that is `hit` (its t from where the ray began), or the antimatter
 * itself shaded as the hole's wall, which is its first material. False
 * when the ray leaves the scene. */
#define MAX_PASSES 64
static bool settle(const icg_integrator *in, const float dir[3], float tmax, icg_hit *hit, ray_state *st)
{
    for (int pass = 0; pass < MAX_PASSES; pass++) {
        const icg_material *m = &in->materials[hit->material];
        if (m->type == ICG_MAT_ANTIMATTER) {
            icg_clipset before = st->clip;
            if (icg_clip_antimatter(&st->clip, m, hit->front)) {
                /* the hole's wall, seen from inside the solid; the rays it
                 * sends (shadow, reflected) are as blind as the ray that
                 * met it, as Radiance's inherit its clipset */
                st->clip = before;
                hit->material = m->alternate;
                hit->light = -1;
                return true;
            }
        } else if (icg_clip_hides(&st->clip, hit->material)) {
            icg_clip_pass(&st->clip, hit->material, hit->front);
        } else {
            return true;
        }
        float p[3], t0 = hit->t + hit->offset;
        for (int k = 0; k < 3; k++)
            p[k] = hit->pos[k] + hit->offset * dir[k];
        if (!icg_scene_intersect(in->scene, p, dir, 0, fmaxf(tmax - t0, 0), hit))
            return false;
        hit->t += t0;
    }
    return false;
}

static void trace(const icg_integrator *in, icg_path *path, const float org[3], const float dir[3],
                  const ray_state *st_in, float out[3], float *distance)
{
    const ray_state *st = st_in;
    ray_state local; /* settle() changes what the ray is blind to; the reach is shortened */
    icg_hit hit;
    bool found = icg_scene_intersect(in->scene, org, dir, 0, st->reach, &hit);
    if (found && in->has_antimatter) {
        local = *st_in;
        st = &local;
        found = settle(in, dir, st_in->reach, &hit, &local);
    }
    if (found && isfinite(st->reach)) {
        if (st != &local) {
            local = *st_in;
            st = &local;
        }
        local.reach -= hit.t;
    }
    if (!found && isfinite(st->reach)) {
        out[0] = out[1] = out[2] = 0; /* beyond the aft clipping plane: black, as in rpict */
        if (distance)
            *distance = INFINITY;
        return;
    }
    if (!found) {
        icg_scene_background(in->scene, dir, st->count_emitters, path->cal, out);
        icg_extinguish(out, st->ext, INFINITY); /* an endless way through a medium */
        if (distance)
            *distance = INFINITY;
        return;
    }
    if (distance)
        *distance = hit.t;
    shade(in, path, dir, &hit, st, out);
    absorb(in, &hit, st, out);
}

/* What a camera ray that meets nothing before tmax sees: the background,
 * or black beyond an aft clipping plane. */
static void camera_miss(const icg_integrator *in, icg_path *path, const float dir[3], float tmax, float radiance[3],
                        icg_first_hit *first)
{
    if (isinf(tmax))
        icg_scene_background(in->scene, dir, true, path->cal, radiance);
    else
        radiance[0] = radiance[1] = radiance[2] = 0;
    if (first)
        memset(first, 0, sizeof *first);
}

void icg_integrator_camera(const icg_integrator *in, icg_path *path, const float org[3], const float dir[3],
                           const icg_hit *hit, float tmax, float radiance[3], icg_first_hit *first)
{
    (void)org;
    path->counts->camera++;
    if (!hit || !(hit->t < tmax)) {
        camera_miss(in, path, dir, tmax, radiance, first);
        return;
    }
    /* what is random below the camera hit follows from the point it hit */
    icg_rng_seed_point(&path->rng, hit->pos, ((uint64_t)path->pattern << 8) ^ SALT_CAMERA);
    ray_state st = {.bounces = in->opt->ambient_bounces, .count_emitters = true, .fine = true, .weight = 1.0f,
                    .reach = tmax};
    icg_hit seen = *hit;
    if (in->has_antimatter && !settle(in, dir, tmax, &seen, &st)) {
        camera_miss(in, path, dir, tmax, radiance, first);
        return;
    }
    hit = &seen;
    st.reach -= hit->t; /* what goes on through the surface has the rest (INFINITY stays) */
    shade(in, path, dir, hit, &st, radiance);
    absorb(in, hit, &st, radiance);
    if (first) {
        const icg_material *m = &in->materials[hit->material];
        float sign = hit->front ? 1.0f : -1.0f;
        first->depth = hit->t;
        for (int k = 0; k < 3; k++) {
            first->normal[k] = sign * hit->shading_normal[k];
            float a = m->color[k];
            if (m->type == ICG_MAT_PLASTIC || m->type == ICG_MAT_METAL || m->type == ICG_MAT_TRANS)
                a *= (1 - m->specularity) * (m->type == ICG_MAT_TRANS ? 1 - m->transmissivity : 1);
            first->albedo[k] = fminf(a, 1.0f);
        }
    }
}
