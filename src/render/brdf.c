/* brdf.c: see brdf.h; after Radiance's normal.c (the W-G-M-D lobe) and glass.c. */
#include <math.h>
#include <string.h>

#include "brdf.h"
#include "base/onb.h"

#define PI_F 3.14159265358979f

static inline float dot3(const float *a, const float *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

float icg_ward(const float wo[3], const float wi[3], const float n[3], float alpha2)
{
    if (dot3(wi, n) <= 0 || dot3(wo, n) <= 0)
        return 0;
    float h[3] = {wi[0] + wo[0], wi[1] + wo[1], wi[2] + wo[2]};
    float hn2 = dot3(h, n), hh = dot3(h, h);
    if (hn2 <= 0)
        return 0;
    hn2 *= hn2;
    float tan2 = (hh - hn2) / hn2;
    return expf(-tan2 / alpha2) * hh / (PI_F * alpha2 * hn2 * hn2);
}

/* wo mirrored about the unit half vector h into wi, and the sample's weight.
 * wi's density is the half vector's, exp(-tan2 / alpha2) / (pi alpha2
 * cos_h^3) (with sqrt(au2 av2) for alpha2 when anisotropic), over 4 h.wo;
 * the lobe x cos_i over it leaves cos_i / (h.wo cos_h), and
 * cos_i + cos_o = 2 h.wo cos_h: Radiance's W-G-M-D weight. */
static float mirror_and_weigh(const float h[3], const float wo[3], const float n[3], float wi[3])
{
    float ho = dot3(h, wo);
    for (int k = 0; k < 3; k++)
        wi[k] = 2 * ho * h[k] - wo[k];
    float cos_i = dot3(wi, n), cos_o = dot3(wo, n);
    if (ho <= 0 || cos_i <= 0 || cos_o <= 0)
        return 0;
    return 2 * cos_i / (cos_i + cos_o);
}

float icg_ward_sample(const float wo[3], const float n[3], float alpha2, float u1, float u2, float wi[3])
{
    float tan2 = -alpha2 * logf(fmaxf(u1, 1e-7f)), cos_h = 1.0f / sqrtf(1 + tan2);
    float sin_h = sqrtf(fmaxf(0, 1 - cos_h * cos_h)), phi = 2 * PI_F * u2, h[3];
    icg_onb_to_world(n, sin_h * cosf(phi), sin_h * sinf(phi), cos_h, h);
    return mirror_and_weigh(h, wo, n, wi);
}

void icg_lobe_setup(icg_lobe *l, const float n[3], const float *orient, float au, float av)
{
    memcpy(l->n, n, sizeof l->n);
    l->au2 = au * au, l->av2 = av * av;
    /* v = n x orient, u = v x n: u is the orientation made perpendicular to n */
    float v[3] = {0, 0, 0}, len = 0;
    if (orient) {
        v[0] = n[1] * orient[2] - n[2] * orient[1];
        v[1] = n[2] * orient[0] - n[0] * orient[2];
        v[2] = n[0] * orient[1] - n[1] * orient[0];
        len = sqrtf(dot3(v, v));
    }
    l->aniso = l->au2 != l->av2 && len > 1e-6f;
    if (!l->aniso) { /* along the normal Radiance punts to the mean square roughness */
        l->au2 = l->av2 = 0.5f * (l->au2 + l->av2);
        icg_onb(n, l->u, l->v); /* any frame: the transmitted lobe's sampler wants one */
        return;
    }
    for (int k = 0; k < 3; k++)
        l->v[k] = v[k] / len;
    l->u[0] = l->v[1] * n[2] - l->v[2] * n[1];
    l->u[1] = l->v[2] * n[0] - l->v[0] * n[2];
    l->u[2] = l->v[0] * n[1] - l->v[1] * n[0];
}

float icg_lobe_value(const icg_lobe *l, const float wo[3], const float wi[3])
{
    if (!l->aniso)
        return icg_ward(wo, wi, l->n, l->au2);
    if (dot3(wi, l->n) <= 0 || dot3(wo, l->n) <= 0)
        return 0;
    float h[3] = {wi[0] + wo[0], wi[1] + wo[1], wi[2] + wo[2]};
    float hn2 = dot3(h, l->n), hu = dot3(h, l->u), hv = dot3(h, l->v);
    if (hn2 <= 0)
        return 0;
    hn2 *= hn2;
    float e = (hu * hu / l->au2 + hv * hv / l->av2) / hn2;
    return expf(-e) * dot3(h, h) / (PI_F * hn2 * hn2 * sqrtf(l->au2 * l->av2));
}

float icg_lobe_sample(const icg_lobe *l, const float wo[3], float u1, float u2, float wi[3])
{
    if (!l->aniso)
        return icg_ward_sample(wo, l->n, l->au2, u1, u2, wi);
    float phi = 2 * PI_F * u2, au = sqrtf(l->au2), av = sqrtf(l->av2);
    float cu = cosf(phi) * au, sv = sinf(phi) * av, r = 1 / sqrtf(cu * cu + sv * sv);
    cu *= r, sv *= r;
    /* the half vector's slope: tan^2 = -ln u1 / (cu^2 / au2 + sv^2 / av2) */
    float tan_h = sqrtf(-logf(fmaxf(u1, 1e-7f)) / (cu * cu / l->au2 + sv * sv / l->av2)), h[3];
    for (int k = 0; k < 3; k++)
        h[k] = l->n[k] + tan_h * (cu * l->u[k] + sv * l->v[k]);
    float hl = sqrtf(dot3(h, h));
    for (int k = 0; k < 3; k++)
        h[k] /= hl;
    return mirror_and_weigh(h, wo, l->n, wi);
}

float icg_fresnel_estimate(float cos_i)
{
    return fmaxf(expf(-5.85f * cos_i) - 0.00287989916f, 0.0f);
}

void icg_glass_coefficients(const icg_material *m, float cos_i, float refl[3], float trans[3])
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

void icg_extinction(const float c[3], float ext[3])
{
    for (int k = 0; k < 3; k++) /* Radiance's mylog: a colour of 0 stops light within a few units */
        ext[k] = c[k] < 1e-40f ? 100.0f : c[k] >= 1 ? 0.0f : -logf(c[k]);
}

void icg_extinguish(float c[3], const float ext[3], float distance)
{
    for (int k = 0; k < 3; k++)
        if (ext[k] > 0)
            c[k] *= isinf(distance) ? 0.0f : expf(-ext[k] * distance);
}

/* Of a dielectric or interface m: inside, its solid's medium; outside, an
 * interface's outer one, a dielectric's air */
static void media(const icg_material *m, float inside[3], float outside[3])
{
    icg_extinction(m->color, inside);
    outside[0] = outside[1] = outside[2] = 0;
    if (m->type == ICG_MAT_INTERFACE)
        icg_extinction(m->color2, outside);
}

void icg_medium_arrived(const icg_material *m, bool front, const float ray_ext[3], float ext[3])
{
    if (m->type != ICG_MAT_DIELECTRIC && m->type != ICG_MAT_INTERFACE) {
        memcpy(ext, ray_ext, 3 * sizeof *ext);
        return;
    }
    float inside[3], outside[3];
    media(m, inside, outside);
    /* the solid's when hit from inside, the outer medium's when an
     * interface is hit from outside, else the ray's own (a dielectric
     * stands in air) */
    memcpy(ext, !front ? inside : m->type == ICG_MAT_INTERFACE ? outside : ray_ext, 3 * sizeof *ext);
}

void icg_refract(const icg_material *m, bool front, const float dir[3], const float n[3], const float ray_ext[3],
                 icg_refraction *out)
{
    float inside[3], outside[3];
    media(m, inside, outside);
    icg_medium_arrived(m, front, ray_ext, out->ext_arrived);
    memcpy(out->ext_through, front ? inside : outside, sizeof out->ext_through);
    double nratio = front ? (double)m->ior2 / m->ior : (double)m->ior / m->ior2; /* n_from / n_to */
    double cos1 = -((double)dir[0] * n[0] + (double)dir[1] * n[1] + (double)dir[2] * n[2]);
    cos1 = cos1 < 1e-6 ? 1e-6 : cos1;
    double d2 = 1 - nratio * nratio * (1 - cos1 * cos1);
    if (d2 < 1e-6) { /* total internal reflection */
        out->refl = 1;
        out->trans = 0;
        return;
    }
    double cos2 = sqrt(d2);
    double rs = (cos1 - nratio * cos2) / (cos1 + nratio * cos2);
    double rp = (1 / cos1 - nratio / cos2) / (1 / cos1 + nratio / cos2);
    out->refl = (float)(0.5 * (rs * rs + rp * rp));
    out->trans = (float)((1 - out->refl) * nratio * nratio);
    double bend = nratio * cos1 - cos2, len = 0;
    for (int k = 0; k < 3; k++) {
        out->dir[k] = (float)(nratio * dir[k] + bend * n[k]);
        len += (double)out->dir[k] * out->dir[k];
    }
    len = sqrt(len);
    for (int k = 0; k < 3; k++)
        out->dir[k] = (float)(out->dir[k] / len);
}

float icg_through_value(const icg_lobe *l, const float d[3], const float wi[3], float cos_o, float omega)
{
    float au2 = l->au2 + omega / PI_F, av2 = l->av2 + omega / PI_F, h[3];
    for (int k = 0; k < 3; k++)
        h[k] = wi[k] - d[k];
    float hh = dot3(h, h), e = 0;
    if (hh > 1e-12f) {
        float hn = dot3(h, l->n), t = 1 - hn * hn / hh;
        if (t > 1e-12f) {
            float hu = dot3(h, l->u), hv = dot3(h, l->v);
            e = (hu * hu / au2 + hv * hv / av2) / t;
        }
    }
    float cos_i = -dot3(wi, l->n);
    if (!(cos_i > 0))
        return 0;
    return expf(-e) / PI_F * sqrtf(cos_i / (fmaxf(cos_o, 1e-3f) * au2 * av2)) * omega;
}

bool icg_through_sample(const icg_lobe *l, const float d[3], float u1, float u2, float wi[3])
{
    float au = sqrtf(l->au2), av = sqrtf(l->av2), phi = 2 * PI_F * u2;
    float c = cosf(phi) * au, s = sinf(phi) * av, len = sqrtf(c * c + s * s);
    c /= len, s /= len;
    float slope = u1 <= 1e-6f ? 1.0f : sqrtf(-logf(u1) / (c * c / l->au2 + s * s / l->av2));
    for (int k = 0; k < 3; k++)
        wi[k] = d[k] + slope * (c * l->u[k] + s * l->v[k]);
    float n = sqrtf(dot3(wi, wi));
    if (!(n > 0))
        return false;
    for (int k = 0; k < 3; k++)
        wi[k] /= n;
    return dot3(wi, l->n) < 0;
}
