/* brdf.c: see brdf.h; after Radiance's normal.c (Ward's lobe) and glass.c. */
#include <math.h>

#include "brdf.h"

#define PI_F 3.14159265358979f

static inline float dot3(const float *a, const float *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

float icg_ward(const float wo[3], const float wi[3], const float n[3], float alpha2)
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
