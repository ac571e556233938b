/* shadow.c: shadow rays (see direct.h): followed through glass and
 * transparent surfaces, bent by dielectrics, and ended at a mirror when a
 * virtual source asks; what light gets through. */
#include <math.h>
#include <string.h>

#include "base/color.h"
#include "brdf.h"
#include "direct.h"

static inline float dot3(const float *a, const float *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Whether a ray that left along dir, bent by refraction, still reaches the
 * distant light `light` (the sun seen through a window of dielectric). */
static bool reaches_distant(const icg_integrator *in, int light, const float dir[3])
{
    const icg_light *l = &in->lights[light];
    if (l->kind != ICG_LIGHT_DISTANT)
        return false;
    int count;
    const icg_distant *d = &icg_scene_distants(in->scene, &count)[l->index];
    return dot3(dir, d->dir) >= d->cos_half_angle;
}

bool icg_trans_passes_shadows(const icg_material *m)
{
    return m->type == ICG_MAT_TRANS && m->roughness <= 1e-6f && m->transmissivity > 0 && m->trans_specular > 0;
}

/* Whether a shadow ray goes on past the surface it hit straight on (glass,
 * a smooth trans, an illum whose alternate is glass or void); tr takes
 * what gets through. */
static bool see_through(const icg_integrator *in, const icg_hit *h, const float dir[3], float tr[3])
{
    const icg_material *m = &in->materials[h->material];
    if (m->type == ICG_MAT_ILLUM) /* another light's illum: its alternate material, or nothing */
        m = m->alternate >= 0 ? &in->materials[m->alternate] : NULL;
    float cos_i = fabsf(dot3(dir, h->geo_normal));
    if (m && m->type == ICG_MAT_TRANS) {
        /* Radiance lets shadow rays through a smooth trans only, with what
         * goes straight through at their incidence (normal.c) */
        if (!icg_trans_passes_shadows(m))
            return false;
        float rspec = m->specularity;
        if (rspec >= ICG_FRESNEL_THRESHOLD)
            rspec += icg_fresnel_estimate(fmaxf(cos_i, 1e-3f)) * (1 - rspec);
        float tspec = m->transmissivity * (1 - rspec) * m->trans_specular;
        for (int k = 0; k < 3; k++)
            tr[k] *= m->color[k] * tspec;
        return true;
    }
    if (m && m->type != ICG_MAT_GLASS)
        return false;
    float refl[3], t[3] = {1, 1, 1};
    if (m)
        icg_glass_coefficients(m, cos_i, refl, t);
    for (int k = 0; k < 3; k++)
        tr[k] *= t[k];
    return true;
}

void icg_shadow_ray_start(const icg_path *path, const float org[3], const float dir[3], float dist,
                          icg_shadow_ray *r)
{
    memcpy(r->p, org, sizeof r->p);
    memcpy(r->d, dir, sizeof r->d);
    r->dist = dist;
    r->ext[0] = r->ext[1] = r->ext[2] = 0;
    r->bent = false;
    /* blind to what the ray from the point was blind to (Radiance's shadow
     * rays inherit the clipset) */
    memset(&r->clip, 0, sizeof r->clip);
    if (path->clip)
        r->clip = *path->clip;
}

icg_shadow_end icg_shadow_follow(const icg_integrator *in, icg_path *path, int light, int mirror, icg_shadow_ray *r,
                                 float tr[3], icg_hit *at)
{
    path->counts->shadow++;
    if (!in->has_see_through && mirror < 0 && !r->bent)
        return icg_scene_occluded(in->scene, r->p, r->d, 0, r->dist) ? ICG_SHADOW_BLOCKED : ICG_SHADOW_ARRIVED;
    for (int pass = 0; pass < 64; pass++) {
        icg_hit h;
        if (!icg_scene_intersect(in->scene, r->p, r->d, 0, r->bent ? INFINITY : r->dist, &h)) {
            /* straight on: through to the sample; bent: out of the scene,
             * which is the light only for a distant one in that direction */
            if (r->bent && !reaches_distant(in, light, r->d))
                return ICG_SHADOW_BLOCKED;
            icg_extinguish(tr, r->ext, r->bent ? INFINITY : r->dist);
            return ICG_SHADOW_ARRIVED;
        }
        const icg_material *m = &in->materials[h.material];
        float seg[3]; /* the medium of the way to h */
        icg_medium_arrived(m, h.front, r->ext, seg);
        icg_extinguish(tr, seg, h.t);
        if (r->bent && h.light == light)
            return ICG_SHADOW_ARRIVED;
        bool unseen = false;
        if (m->type == ICG_MAT_ANTIMATTER) {
            if (icg_clip_antimatter(&r->clip, m, h.front))
                m = &in->materials[h.material = m->alternate]; /* the wall of a hole */
            else
                unseen = true;
        } else if (in->has_antimatter && icg_clip_hides(&r->clip, h.material)) {
            icg_clip_pass(&r->clip, h.material, h.front);
            unseen = true;
        }
        if (!unseen) {
            if (mirror >= 0 && icg_scene_hit_on_mirror(in->scene, mirror, &h)) {
                *at = h;
                return ICG_SHADOW_AT_MIRROR;
            }
            if (m->type == ICG_MAT_MIXTURE) {
                /* Radiance's raymixture on a shadow ray: a void side lets its share through, an
                   opaque material stops the rest */
                icg_pattern_ray pr = icg_pattern_ray_at(&h, r->d);
                double coef = icg_scene_mixture_coefficient(in->scene, m, &pr, path->cal);
                float through = (float)((m->mix[0] < 0 ? coef : 0) + (m->mix[1] < 0 ? 1 - coef : 0));
                if (!(through > 0))
                    return ICG_SHADOW_BLOCKED;
                for (int k = 0; k < 3; k++)
                    tr[k] *= through;
            } else if (m->type == ICG_MAT_DIELECTRIC || m->type == ICG_MAT_INTERFACE) {
                float n[3], sign = h.front ? 1.0f : -1.0f;
                for (int k = 0; k < 3; k++)
                    n[k] = sign * h.geo_normal[k];
                icg_refraction rf;
                icg_refract(m, h.front, r->d, n, r->ext, &rf);
                if (!(rf.trans > 0))
                    return ICG_SHADOW_BLOCKED;
                for (int k = 0; k < 3; k++)
                    tr[k] *= rf.trans;
                r->bent = r->bent || dot3(rf.dir, r->d) < 1 - 1e-6f;
                memcpy(r->d, rf.dir, sizeof r->d);
                memcpy(r->ext, rf.ext_through, sizeof r->ext);
            } else if (!see_through(in, &h, r->d, tr)) {
                return ICG_SHADOW_BLOCKED;
            }
        }
        for (int k = 0; k < 3; k++)
            r->p[k] = h.pos[k] + h.offset * r->d[k];
        r->dist -= h.t + h.offset;
        if (!r->bent && r->dist <= 0)
            return ICG_SHADOW_ARRIVED;
    }
    return ICG_SHADOW_BLOCKED;
}

void icg_shadow_transmittance(const icg_integrator *in, icg_path *path, int light, const float org[3],
                              const float dir[3], float dist, float tr[3])
{
    icg_shadow_ray r;
    icg_shadow_ray_start(path, org, dir, dist, &r);
    tr[0] = tr[1] = tr[2] = 1;
    if (icg_shadow_follow(in, path, light, -1, &r, tr, NULL) != ICG_SHADOW_ARRIVED)
        tr[0] = tr[1] = tr[2] = 0;
}
