/* record.c: where a record may be used and with what weight (Radiance 5+'s
 * elliptical test and tent weight), extrapolation with Ward & Heckbert's
 * gradients, and the limits on a record's radii. */
#include <math.h>
#include <string.h>

#include "base/color.h"
#include "base/onb.h"
#include "icache_internal.h"

static inline float dot3(const float *a, const float *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static inline void cross3(const float *a, const float *b, float *out)
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* The tangent along the longer radius: N x axis. */
static inline void across_of(const icg_record *rec, float across[3]) { cross3(rec->normal, rec->axis, across); }

double icg_record_distance(const icg_record *rec, const float pos[3])
{
    float d[3] = {pos[0] - rec->pos[0], pos[1] - rec->pos[1], pos[2] - rec->pos[2]}, across[3];
    across_of(rec, across);
    double u = dot3(d, rec->axis) / rec->radius[0], v = dot3(d, across) / rec->radius[1];
    double w = dot3(d, rec->normal) / rec->radius[0];
    return sqrt(u * u + v * v + w * w);
}

double icg_record_max_angle(float a) { return 10.0 * M_PI / 180.0 + a; }

double icg_normal_angle(const float a[3], const float b[3])
{
    /* 2 - 2 cos is the squared chord between the normals: the angle, nearly */
    double c = dot3(a, b);
    return c >= 1.0 ? 0.0 : c <= 0 ? M_PI : sqrt(2.0 - 2.0 * c);
}

double icg_record_weight(const icg_record *rec, const float pos[3], const float normal[3], float a)
{
    /* beyond the angle, or facing away: the other side of a thin wall */
    double angle = icg_normal_angle(normal, rec->normal), max_angle = icg_record_max_angle(a);
    if (!(angle < max_angle))
        return 0;
    /* Ward 1988: a record in front of the point (above its tangent plane)
     * sees a different hemisphere; a small tolerance keeps records on the
     * same curved or noisy surface */
    float d[3] = {pos[0] - rec->pos[0], pos[1] - rec->pos[1], pos[2] - rec->pos[2]};
    float n[3] = {0.5f * (normal[0] + rec->normal[0]), 0.5f * (normal[1] + rec->normal[1]),
                  0.5f * (normal[2] + rec->normal[2])};
    if (dot3(d, n) < -0.05f * rec->radius[0])
        return 0;
    double e = icg_record_distance(rec, pos);
    if (!(e < a))
        return 0;
    return (1.0 - e / a) * (1.0 - angle / max_angle);
}

bool icg_record_usable(const icg_record *rec, const float pos[3], const float normal[3], float a)
{
    return icg_record_weight(rec, pos, normal, a) > 0;
}

void icg_record_extrapolate(const icg_record *rec, const float pos[3], const float normal[3],
                            float irradiance[3])
{
    /* gradients are of luminance; colour follows proportionally, as in Radiance */
    float axis[3], d[3] = {pos[0] - rec->pos[0], pos[1] - rec->pos[1], pos[2] - rec->pos[2]};
    cross3(rec->normal, normal, axis);
    float y = icg_luminance_f(rec->irradiance);
    float change = dot3(axis, rec->rot_grad) + dot3(d, rec->trans_grad);
    float scale = y > 0 ? 1.0f + change / y : 1.0f;
    if (scale < 0)
        scale = 0;
    for (int k = 0; k < 3; k++)
        irradiance[k] = rec->irradiance[k] * scale;
}

void icg_record_clamp_radius(icg_record *rec, float r_min, float r_max)
{
    float *r = rec->radius;
    if (r[0] > r[1]) { /* keep [0] the shorter: its axis turns by a right angle */
        float t = r[0];
        r[0] = r[1], r[1] = t;
        float across[3];
        across_of(rec, across);
        memcpy(rec->axis, across, sizeof across);
    }
    if (r[0] < r_min)
        r[0] = r_min;
    if (r[1] < r[0])
        r[1] = r[0];
    if (r[1] > 2 * r[0]) /* Radiance's limit on the ellipse's elongation */
        r[1] = 2 * r[0];
    if (r[1] > r_max)
        r[1] = r_max;
    if (r[0] > r[1])
        r[0] = r[1];
    /* a gradient may change the value by at most its own size across the
     * ellipse (Radiance caps its position gradient the same way), which
     * also keeps a record stretched to R_min from extrapolating a steep
     * gradient over the longer distance */
    float y = icg_luminance_f(rec->irradiance), g[2];
    icg_record_tangent_gradient(rec, g);
    double gu = g[0] * r[0], gv = g[1] * r[1], change2 = gu * gu + gv * gv;
    if (y > 0 && change2 > (double)y * y) {
        float s = (float)(y / sqrt(change2));
        for (int k = 0; k < 3; k++)
            rec->trans_grad[k] *= s;
    }
}

void icg_record_tangent_gradient(const icg_record *rec, float g[2])
{
    float across[3];
    across_of(rec, across);
    g[0] = dot3(rec->trans_grad, rec->axis);
    g[1] = dot3(rec->trans_grad, across);
}

void icg_record_make_round(icg_record *rec, float r)
{
    float b[3];
    icg_onb(rec->normal, rec->axis, b);
    rec->radius[0] = rec->radius[1] = r;
}
