/* brdf: the reflection models of Radiance's materials that both direct
 * lighting and the integrator evaluate. Private to src/render/. */
#ifndef ICG_BRDF_H
#define ICG_BRDF_H

#include "scene/scene.h"

/* Ward's isotropic Gaussian lobe at (wo, wi) about the unit normal n, per
 * steradian, without the specular reflectance; alpha2 is roughness^2. */
float icg_ward(const float wo[3], const float wi[3], const float n[3], float alpha2);

/* Radiance's thin glass pane: the fractions reflected and transmitted at
 * incidence cos_i, per channel (Fresnel for both polarisations, the
 * interreflections inside the pane, the transmissivity raised to the path
 * length through it). */
void icg_glass_coefficients(const icg_material *m, float cos_i, float refl[3], float trans[3]);

#endif
