/* xform.c: Radiance's xform transforms (translate, uniform scale, rotations,
 * mirrors, repeated blocks), composed with cglm, applied in the order given. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cglm/cglm.h>

#include "scene_internal.h"

void icg_xform_identity(icg_xform *xf)
{
    memset(xf, 0, sizeof *xf);
    glm_mat4_identity(xf->m);
    xf->scale = 1.0f;
}

void icg_xform_point(const icg_xform *xf, const float in[3], float out[3])
{
    vec3 v = {in[0], in[1], in[2]};
    vec3 r;
    glm_mat4_mulv3((vec4 *)xf->m, v, 1.0f, r);
    memcpy(out, r, sizeof r);
}

void icg_xform_vector(const icg_xform *xf, const float in[3], float out[3])
{
    vec3 v = {in[0], in[1], in[2]};
    vec3 r;
    glm_mat4_mulv3((vec4 *)xf->m, v, 0.0f, r);
    memcpy(out, r, sizeof r);
}

static int parse_real(const char *s, double *v)
{
    char *end;
    *v = strtod(s, &end);
    return *s && !*end && isfinite(*v);
}

/* One transform option at args[0] (with its values) as a matrix; *used is
 * how many words it took, *sign -1 when it mirrors. */
static icg_status one_step(const char *const *args, int n, mat4 step, float *scale, int *sign, int *used,
                           icg_error *err)
{
    const char *a = args[0];
    int need = 0;
    double v[3];
    if (!strcmp(a, "-t"))
        need = 3;
    else if (!strcmp(a, "-s") || !strcmp(a, "-rx") || !strcmp(a, "-ry") || !strcmp(a, "-rz"))
        need = 1;
    else if (strcmp(a, "-mx") && strcmp(a, "-my") && strcmp(a, "-mz"))
        return icg_error_set(err, ICG_ERR_INPUT,
                             "transform option '%s' is not supported (use -t -s -rx -ry -rz -mx -my -mz -i)", a);
    if (need > 0 && need >= n)
        return icg_error_set(err, ICG_ERR_INPUT, "transform option %s needs %d number%s", a, need,
                             need == 1 ? "" : "s");
    for (int k = 0; k < need; k++)
        if (!parse_real(args[1 + k], &v[k]) || fabs(v[k]) > 1e30)
            return icg_error_set(err, ICG_ERR_INPUT, "transform option %s: '%s' is not a finite number", a,
                                 args[1 + k]);
    *scale = 1.0f;
    *sign = 1;
    if (!strcmp(a, "-t")) {
        glm_translate_make(step, (vec3){(float)v[0], (float)v[1], (float)v[2]});
    } else if (!strcmp(a, "-s")) {
        /* a negative factor mirrors through the origin, as Radiance's xform allows */
        if (v[0] == 0 || fabs(v[0]) < 1e-30)
            return icg_error_set(err, ICG_ERR_INPUT, "transform option -s needs a non-zero factor, got %g", v[0]);
        glm_scale_make(step, (vec3){(float)v[0], (float)v[0], (float)v[0]});
        *scale = (float)fabs(v[0]);
        *sign = v[0] < 0 ? -1 : 1;
    } else if (a[1] == 'r') {
        vec3 axis = {a[2] == 'x', a[2] == 'y', a[2] == 'z'};
        glm_rotate_make(step, (float)(v[0] * M_PI / 180.0), axis);
    } else {
        vec3 m = {a[2] == 'x' ? -1.f : 1.f, a[2] == 'y' ? -1.f : 1.f, a[2] == 'z' ? -1.f : 1.f};
        glm_scale_make(step, m);
        *sign = -1;
    }
    *used = need + 1;
    return ICG_OK;
}

/* The options between two -i are a block that the earlier -i repeats:
 * `-t 1 0 0 -i 3 -rz 40 -i 1 -t 5 0 0` moves by 1, turns 3 x 40 degrees,
 * then moves by 5 (Radiance's xf.c). */
typedef struct {
    mat4 total, block;
    float total_scale, block_scale;
    bool total_mirror, block_mirror;
    long repeat;
} xform_blocks;

static void flush_block(xform_blocks *b)
{
    for (long k = 0; k < b->repeat; k++) {
        glm_mat4_mul(b->block, b->total, b->total); /* the block applies after what came before */
        b->total_scale *= b->block_scale;
        b->total_mirror ^= b->block_mirror;
    }
    glm_mat4_identity(b->block);
    b->block_scale = 1.0f;
    b->block_mirror = false;
}

icg_status icg_xform_parse(const char *const *args, int n, const icg_xform *parent,
                           icg_xform *out, int *first_file, icg_error *err)
{
    xform_blocks b;
    glm_mat4_identity(b.total);
    glm_mat4_identity(b.block);
    b.total_scale = b.block_scale = 1.0f;
    b.total_mirror = b.block_mirror = false;
    b.repeat = 1;
    int i = 0;
    while (i < n) {
        const char *a = args[i];
        if (a[0] != '-' || !a[1]) {
            if (first_file)
                break;
            return icg_error_set(err, ICG_ERR_INPUT, "expected a transform option, got '%s'", a);
        }
        if (!strcmp(a, "-i")) {
            char *end;
            long count = i + 1 < n ? strtol(args[i + 1], &end, 10) : -1;
            if (i + 1 >= n || *end || end == args[i + 1] || count < 0 || count > 100000)
                return icg_error_set(err, ICG_ERR_INPUT, "transform option -i needs a count from 0 to 100000");
            flush_block(&b);
            b.repeat = count;
            i += 2;
            continue;
        }
        mat4 step = GLM_MAT4_IDENTITY_INIT;
        float scale = 1.0f;
        int sign = 1, used = 1;
        icg_status st = one_step(args + i, n - i, step, &scale, &sign, &used, err);
        if (st)
            return st;
        glm_mat4_mul(step, b.block, b.block); /* later options apply after earlier ones */
        b.block_scale *= scale;
        b.block_mirror ^= sign < 0;
        i += used;
    }
    flush_block(&b);
    if (first_file)
        *first_file = i;
    *out = *parent;
    glm_mat4_mul((vec4 *)parent->m, b.total, out->m);
    out->scale = parent->scale * b.total_scale;
    out->mirrored = parent->mirrored != b.total_mirror;
    return ICG_OK;
}
