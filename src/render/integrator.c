/* integrator.c: see integrator.h. Material models follow Radiance's
 * normal.c and m_glass (plastic, metal, glass), with Ward's isotropic lobe. */
#include <math.h>
#include <string.h>

#include "base/color.h"
#include "base/onb.h"
#include "integrator.h"

#define PI_F 3.14159265358979f

static inline float dot3(const float *a, const float *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static inline void madd3(float *out, const float *a, float s)
{
    out[0] += a[0] * s, out[1] += a[1] * s, out[2] += a[2] * s;
}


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
    int count, lights;
    in->materials = icg_scene_materials(scene, &count);
    for (int i = 0; i < count; i++)
        in->has_glass |= in->materials[i].type == ICG_MAT_GLASS;
    icg_scene_lights(scene, &lights);
    in->has_lights = lights > 0;
    in->cache = opt->cache;
    float lo[3], hi[3], extent = 0;
    icg_scene_bounds(scene, lo, hi);
    for (int k = 0; k < 3; k++)
        extent = fmaxf(extent, fmaxf(fabsf(lo[k]), fabsf(hi[k])));
    /* float positions carry ~1e-7 relative error; stay well clear of it */
    in->offset = 1e-5f * fmaxf(extent, 1e-3f);
}

/* Radiance's thin glass pane (m_glass): Fresnel reflection for both
 * polarisations with the interreflections inside the pane, and the
 * transmissivity raised to the path length through it. */
static void glass_coefficients(const icg_material *m, float cos_i, float refl[3], float trans[3])
{
    double n = m->ior, ci = fmax(cos_i, 1e-6);
    double ct = sqrt(1.0 - (1.0 - ci * ci) / (n * n));
    double re = (ci - n * ct) / (ci + n * ct), rm = (1.0 / ci - n / ct) / (1.0 / ci + n / ct);
    re *= re;
    rm *= rm;
    for (int k = 0; k < 3; k++) {
        double d = pow(m->color[k], 1.0 / ct), d2 = d * d;
        trans[k] = (float)(0.5 * (1 - re) * (1 - re) * d / (1 - re * re * d2) +
                           0.5 * (1 - rm) * (1 - rm) * d / (1 - rm * rm * d2));
        refl[k] = (float)(0.5 * re * (1 + (1 - 2 * re) * d2) / (1 - re * re * d2) +
                          0.5 * rm * (1 + (1 - 2 * rm) * d2) / (1 - rm * rm * d2));
    }
}

/* Fraction of light that gets from org to org + dist*dir: 0 when blocked,
 * the product of glass transmittances along the way otherwise. */
static void shadow_transmittance(const icg_integrator *in, icg_path *path, const float org[3],
                                 const float dir[3], float dist, float tr[3])
{
    path->counts->shadow++;
    tr[0] = tr[1] = tr[2] = 1;
    if (!in->has_glass) {
        if (icg_scene_occluded(in->scene, org, dir, 0, dist))
            tr[0] = tr[1] = tr[2] = 0;
        return;
    }
    float p[3] = {org[0], org[1], org[2]};
    for (int pass = 0; pass < 16; pass++) {
        icg_hit h;
        if (!icg_scene_intersect(in->scene, p, dir, 0, dist, &h))
            return;
        const icg_material *m = &in->materials[h.material];
        if (m->type != ICG_MAT_GLASS)
            break;
        float refl[3], t[3];
        glass_coefficients(m, fabsf(dot3(dir, h.geo_normal)), refl, t);
        for (int k = 0; k < 3; k++)
            tr[k] *= t[k];
        for (int k = 0; k < 3; k++)
            p[k] = h.pos[k] + in->offset * dir[k];
        dist -= h.t + in->offset;
        if (dist <= 0)
            return;
    }
    tr[0] = tr[1] = tr[2] = 0;
}

/* Ward's isotropic Gaussian lobe, without the specular reflectance. */
static float ward(const float wo[3], const float wi[3], const float n[3], float alpha2)
{
    float ci = dot3(wi, n), co = dot3(wo, n);
    if (ci <= 0 || co <= 0)
        return 0;
    float h[3] = {wi[0] + wo[0], wi[1] + wo[1], wi[2] + wo[2]};
    float hn = dot3(h, n), hh = dot3(h, h);
    if (hn <= 0)
        return 0;
    float tan2 = (hh - hn * hn) / (hn * hn);
    return expf(-tan2 / alpha2) / (4.0f * PI_F * alpha2 * sqrtf(ci * co));
}

static void trace(const icg_integrator *in, icg_path *path, const float org[3], const float dir[3],
                  int bounces, int spec_depth, bool count_emitters, float out[3], float *distance);

/* The irradiance cache's view of the scene: one hemisphere ray of a new
 * record, traced from the offset origin with one bounce fewer. */
typedef struct {
    const icg_integrator *in;
    icg_path *path;
    const float *above;
    int bounces, spec_depth;
    float weight;        /* of the hemisphere rays: the path's times the diffuse reflectance */
} record_tracer;

static void trace_for_record(void *user, const float org[3], const float dir[3], float radiance[3], float *distance)
{
    const record_tracer *rt = user;
    (void)org; /* the record's own point; rays leave from just above it */
    rt->path->counts->diffuse++;
    float saved = rt->path->weight;
    rt->path->weight = rt->weight;
    trace(rt->in, rt->path, rt->above, dir, rt->bounces, rt->spec_depth, false, radiance, distance);
    rt->path->weight = saved;
}

/* Radiance leaving hit towards -dir. */

/* What light sampling needs of a plastic or metal surface. */
typedef struct {
    const float *ns, *ng, *wo;    /* shading normal, geometric normal, towards the viewer */
    const float *diffuse, *spec_color;
    float rspec, alpha2;
    bool pure;                    /* mirror-smooth: no glossy lobe for light samples */
} surface_brdf;

/* Direct light from one light chosen by power, weighted by `weight`.
 * Radiance's -ds: a large or near light is cut into k x k pieces, each
 * sampled once (stratified), at every hit; in cache records this takes out
 * the noise that near lights put into their hemisphere samples. */
static void light_sample(const icg_integrator *in, icg_path *path, const float above[3], const surface_brdf *b,
                         float weight, float out[3])
{
    float u0 = icg_rng_float(&path->rng);
    int k = icg_scene_light_pieces(in->scene, above, u0, in->opt->source_subdivision);
    float piece_weight = weight / (float)(k * k);
    for (int piece = 0; piece < k * k; piece++) {
        icg_light_sample ls;
        float u1 = ((float)(piece % k) + icg_rng_float(&path->rng)) / (float)k;
        float u2 = ((float)(piece / k) + icg_rng_float(&path->rng)) / (float)k;
        if (!icg_scene_sample_light(in->scene, above, u0, u1, u2, &ls) || !(ls.pdf_solid_angle > 0))
            continue;
        float cos_i = dot3(ls.dir, b->ns);
        if (cos_i <= 0 || dot3(ls.dir, b->ng) <= 0)
            continue;
        float f[3], tr[3];
        float spec_f = !b->pure && b->rspec > 0 ? b->rspec * ward(b->wo, ls.dir, b->ns, b->alpha2) : 0;
        for (int c = 0; c < 3; c++)
            f[c] = b->diffuse[c] / PI_F + spec_f * b->spec_color[c];
        float dist = isinf(ls.distance) ? INFINITY : ls.distance * (1 - 1e-4f) - in->offset;
        if (icg_luminance_f(f) > 0 && dist > 0) {
            shadow_transmittance(in, path, above, ls.dir, dist, tr);
            float s = cos_i / ls.pdf_solid_angle * piece_weight;
            for (int c = 0; c < 3; c++)
                out[c] += ls.radiance[c] * f[c] * tr[c] * s;
        }
    }
}

static void shade(const icg_integrator *in, icg_path *path, const float dir[3], const icg_hit *hit,
                  int bounces, int spec_depth, bool count_emitters, float out[3])
{
    const icg_material *m = &in->materials[hit->material];
    out[0] = out[1] = out[2] = 0;
    /* an emitter that next-event estimation samples is counted there, so a
     * diffuse or glossy bounce that finds it adds nothing */
    if (hit->front && (hit->light < 0 || count_emitters))
        memcpy(out, m->emission, 3 * sizeof(float));
    if (m->type == ICG_MAT_LIGHT || m->type == ICG_MAT_GLOW)
        return;
    float sign = hit->front ? 1.0f : -1.0f; /* surfaces are two-sided: face the ray */
    float ng[3], ns[3], wo[3] = {-dir[0], -dir[1], -dir[2]};
    for (int k = 0; k < 3; k++) {
        ng[k] = sign * hit->geo_normal[k];
        ns[k] = sign * hit->shading_normal[k];
    }
    float above[3];
    offset_point(hit->pos, ng, in->offset, above);
    bool may_reflect = spec_depth < in->opt->max_reflections;
    float tmp[3];

    if (m->type == ICG_MAT_MIRROR) {
        if (!may_reflect)
            return;
        float r[3];
        reflect(dir, ns, r);
        path->counts->specular++;
        trace(in, path, above, r, bounces, spec_depth + 1, true, tmp, NULL);
        for (int k = 0; k < 3; k++)
            out[k] += m->color[k] * tmp[k];
        return;
    }
    if (m->type == ICG_MAT_GLASS) {
        if (!may_reflect)
            return;
        float refl[3], trans[3];
        glass_coefficients(m, dot3(wo, ns), refl, trans);
        float lr = icg_luminance_f(refl), lt = icg_luminance_f(trans);
        if (lr + lt <= 0)
            return;
        /* one branch, chosen by its share of the energy, keeps paths linear */
        float p_refl = lr / (lr + lt);
        bool take_refl = icg_rng_float(&path->rng) < p_refl;
        float r[3], below[3];
        const float *weight = take_refl ? refl : trans;
        float p = take_refl ? p_refl : 1 - p_refl;
        path->counts->specular++;
        if (take_refl) {
            reflect(dir, ns, r);
            trace(in, path, above, r, bounces, spec_depth + 1, true, tmp, NULL);
        } else {
            offset_point(hit->pos, ng, -in->offset, below);
            trace(in, path, below, dir, bounces, spec_depth + 1, count_emitters, tmp, NULL);
        }
        for (int k = 0; k < 3; k++)
            out[k] += weight[k] * tmp[k] / p;
        return;
    }

    /* plastic and metal (Radiance normal.c) */
    float cos_o = fmaxf(dot3(wo, ns), 1e-6f);
    bool pure = m->roughness <= 1e-6f;
    float rspec = m->specularity;
    float spec_color[3], diffuse[3];
    for (int k = 0; k < 3; k++)
        spec_color[k] = m->type == ICG_MAT_METAL ? m->color[k] : 1.0f;
    if (pure && rspec > 1e-6f) { /* Radiance's Fresnel approximation for smooth surfaces */
        float fest = fmaxf(expf(-5.85f * cos_o) - 0.00287f, 0.0f);
        rspec += fest * (1 - rspec);
        for (int k = 0; k < 3; k++)
            spec_color[k] = spec_color[k] * (1 - fest) + fest;
    }
    for (int k = 0; k < 3; k++)
        diffuse[k] = m->color[k] * (1 - rspec);
    float alpha2 = m->roughness * m->roughness;
    bool has_diffuse = icg_luminance_f(diffuse) > 0;

    if (in->has_lights) {
        /* camera hits may take several light samples (--direct-samples), so
         * soft shadows are smooth where the cache makes the indirect smooth */
        int n = path->primary ? in->opt->direct_samples : 1;
        surface_brdf brdf = {ns, ng, wo, diffuse, spec_color, rspec, alpha2, pure};
        for (int i = 0; i < n; i++)
            light_sample(in, path, above, &brdf, 1.0f / (float)n, out);
    }
    path->primary = false;
    if (has_diffuse) {
        if (bounces > 0 && in->cache && !path->failed) {
            /* indirect irradiance from the cache, or a new record */
            float irr[3];
            record_tracer rt = {in, path, above, bounces - 1, spec_depth, path->weight * icg_luminance_f(diffuse)};
            int level = in->opt->ambient_bounces - bounces;
            if (icg_cache_irradiance(in->cache, level, hit->pos, ns, path->weight, trace_for_record, &rt, &path->rng,
                                     irr, path->err) != ICG_OK)
                path->failed = true;
            else
                for (int k = 0; k < 3; k++)
                    out[k] += diffuse[k] / PI_F * irr[k];
        } else if (bounces > 0) {
            float u1 = icg_rng_float(&path->rng), u2 = icg_rng_float(&path->rng);
            float r = sqrtf(u1), phi = 2 * PI_F * u2, wi[3];
            icg_onb_to_world(ns, r * cosf(phi), r * sinf(phi), sqrtf(fmaxf(0, 1 - u1)), wi);
            if (dot3(wi, ng) > 0) {
                path->counts->diffuse++;
                trace(in, path, above, wi, bounces - 1, spec_depth, false, tmp, NULL);
                for (int k = 0; k < 3; k++) /* cosine sampling cancels cos/pi */
                    out[k] += diffuse[k] * tmp[k];
            }
        } else {
            for (int k = 0; k < 3; k++)
                out[k] += diffuse[k] * in->opt->ambient_value[k];
        }
    }
    if (rspec > 1e-6f && may_reflect) {
        float wi[3], weight = rspec;
        if (pure) {
            reflect(dir, ns, wi);
        } else { /* Ward lobe sampling, with Walter's (2005) sample weight */
            float u1 = fmaxf(icg_rng_float(&path->rng), 1e-7f), u2 = icg_rng_float(&path->rng);
            float tan2 = -alpha2 * logf(u1), cos_h = 1.0f / sqrtf(1 + tan2);
            float sin_h = sqrtf(fmaxf(0, 1 - cos_h * cos_h)), phi = 2 * PI_F * u2, h[3];
            icg_onb_to_world(ns, sin_h * cosf(phi), sin_h * sinf(phi), cos_h, h);
            float ho = dot3(h, wo);
            for (int k = 0; k < 3; k++)
                wi[k] = 2 * ho * h[k] - wo[k];
            float cos_i = dot3(wi, ns);
            weight = cos_i > 0 && ho > 0 ? rspec * ho * cos_h * cos_h * cos_h * sqrtf(cos_i / cos_o) : 0;
        }
        if (weight > 0 && dot3(wi, ng) > 0) {
            path->counts->specular++;
            trace(in, path, above, wi, bounces, spec_depth + 1, pure, tmp, NULL);
            for (int k = 0; k < 3; k++)
                out[k] += weight * spec_color[k] * tmp[k];
        }
    }
}

static void trace(const icg_integrator *in, icg_path *path, const float org[3], const float dir[3],
                  int bounces, int spec_depth, bool count_emitters, float out[3], float *distance)
{
    icg_hit hit;
    if (!icg_scene_intersect(in->scene, org, dir, 0, INFINITY, &hit)) {
        icg_scene_background(in->scene, dir, count_emitters, out);
        if (distance)
            *distance = INFINITY;
        return;
    }
    if (distance)
        *distance = hit.t;
    shade(in, path, dir, &hit, bounces, spec_depth, count_emitters, out);
}


void icg_integrator_camera(const icg_integrator *in, icg_path *path, const float org[3], const float dir[3],
                           const icg_hit *hit, float radiance[3], icg_first_hit *first)
{
    (void)org;
    path->counts->camera++;
    if (!hit) {
        icg_scene_background(in->scene, dir, true, radiance);
        if (first)
            memset(first, 0, sizeof *first);
        return;
    }
    path->primary = true;
    path->weight = 1;
    shade(in, path, dir, hit, in->opt->ambient_bounces, 0, true, radiance);
    if (first) {
        const icg_material *m = &in->materials[hit->material];
        float sign = hit->front ? 1.0f : -1.0f;
        first->depth = hit->t;
        for (int k = 0; k < 3; k++) {
            first->normal[k] = sign * hit->shading_normal[k];
            float a = m->color[k];
            if (m->type == ICG_MAT_PLASTIC || m->type == ICG_MAT_METAL)
                a *= 1 - m->specularity;
            first->albedo[k] = fminf(a, 1.0f);
        }
    }
}
