/* brdf.c: see brdf.h; after Radiance's normal.c (the W-G-M-D lobe) and glass.c. */
#include <math.h>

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

float icg_ward_sample(const float wo[3], const float n[3], float alpha2, float u1, float u2, float wi[3])
{
    float tan2 = -alpha2 * logf(fmaxf(u1, 1e-7f)), cos_h = 1.0f / sqrtf(1 + tan2);
    float sin_h = sqrtf(fmaxf(0, 1 - cos_h * cos_h)), phi = 2 * PI_F * u2, h[3];
    icg_onb_to_world(n, sin_h * cosf(phi), sin_h * sinf(phi), cos_h, h);
    float ho = dot3(h, wo);
    for (int k = 0; k < 3; k++)
        wi[k] = 2 * ho * h[k] - wo[k];
    float cos_i = dot3(wi, n), cos_o = dot3(wo, n);
    /* wi's density is the half vector's, exp(-tan2 / alpha2) / (pi alpha2
     * cos_h^3), over 4 h.wo; the lobe x cos_i over it leaves
     * cos_i / (h.wo cos_h), and cos_i + cos_o = 2 h.wo cos_h */
    if (ho <= 0 || cos_i <= 0 || cos_o <= 0)
        return 0;
    return 2 * cos_i / (cos_i + cos_o);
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
