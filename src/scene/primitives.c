/* primitives.c: turns one parsed Radiance primitive into a material, polygon,
 * quadric, distant source or mesh, checking its arguments. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "base/number.h"
#include "base/path.h"
#include "scene_internal.h"

typedef struct {
    const char *file, *type, *name;
    int line;
} where;

#define WHERE_FMT "%s:%d: %s %s: "
#define WHERE_ARGS(w) (w)->file, (w)->line, (w)->type, (w)->name

/* A material's name, whose length the caller has checked: copied without
 * snprintf, whose truncation warning cannot see that check. */
static void set_name(char dst[64], const char *src)
{
    size_t n = strlen(src);
    if (n > 63)
        n = 63;
    memcpy(dst, src, n);
    dst[n] = '\0';
}

static icg_status bad(icg_error *err, const where *w, const char *msg)
{
    return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "%s", WHERE_ARGS(w), msg);
}

static icg_status check_counts(const where *w, int nstr, int nint, int nreal, int want_reals,
                               icg_error *err)
{
    if (nstr != 0)
        return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "takes no string arguments, got %d",
                             WHERE_ARGS(w), nstr);
    if (nint != 0)
        return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "takes no integer arguments, got %d",
                             WHERE_ARGS(w), nint);
    if (nreal != want_reals)
        return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "needs %d real arguments, got %d",
                             WHERE_ARGS(w), want_reals, nreal);
    return ICG_OK;
}

static icg_status check_color(const where *w, const double *c, const char *what, icg_error *err)
{
    for (int i = 0; i < 3; i++)
        if (c[i] < 0)
            return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "%s must not be negative, got %g",
                                 WHERE_ARGS(w), what, c[i]);
    return ICG_OK;
}

/* plastic, metal and their anisotropic kin: a reflectance r g b and a specularity in [0, 1] */
static icg_status check_reflector(const where *w, const double *r, icg_error *err)
{
    icg_status st = check_color(w, r, "reflectance", err);
    if (!st && (r[3] < 0 || r[3] > 1))
        st = icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "specularity must be in [0, 1], got %g", WHERE_ARGS(w),
                           r[3]);
    return st;
}

static icg_status add_material(icg_scene *s, const where *w, int nstr, const char *const *strs, int nint,
                               int nreal, const double *r, const icg_xform *xf, icg_error *err)
{
    icg_material m;
    memset(&m, 0, sizeof m);
    m.pattern = -1;
    set_name(m.name, w->name);
    const char *t = w->type;
    icg_status st;
    if (!strcmp(t, "plastic") || !strcmp(t, "metal")) {
        if ((st = check_counts(w, nstr, nint, nreal, 5, err)) || (st = check_reflector(w, r, err)))
            return st;
        if (r[4] < 0)
            return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "roughness must not be negative, got %g",
                                 WHERE_ARGS(w), r[4]);
        m.type = t[0] == 'p' ? ICG_MAT_PLASTIC : ICG_MAT_METAL;
        m.specularity = (float)r[3];
        m.roughness = (float)r[4];
    } else if (!strcmp(t, "trans")) {
        /* Radiance's translucent plastic: r g b spec rough trans tspec */
        if ((st = check_counts(w, nstr, nint, nreal, 7, err)) || (st = check_reflector(w, r, err)))
            return st;
        if (r[4] < 0)
            return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "roughness must not be negative, got %g",
                                 WHERE_ARGS(w), r[4]);
        for (int k = 5; k < 7; k++)
            if (!(r[k] >= 0 && r[k] <= 1))
                return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "%s must be in [0, 1], got %g", WHERE_ARGS(w),
                                     k == 5 ? "transmissivity" : "transmitted specularity", r[k]);
        m.type = ICG_MAT_TRANS;
        m.specularity = (float)r[3];
        m.roughness = (float)r[4];
        m.transmissivity = (float)r[5];
        m.trans_specular = (float)r[6];
    } else if (!strcmp(t, "plastic2") || !strcmp(t, "metal2") || !strcmp(t, "trans2")) {
        /* Radiance's anisotropic lobes: 4 strings, the orientation vector's
         * three expressions and a function file, then r g b spec urough vrough
         * (trans2: and trans tspec, as trans) */
        bool through = t[0] == 't';
        if (nstr != 4)
            return icg_error_set(err, ICG_ERR_INPUT,
                                 WHERE_FMT "needs 4 string arguments (ux uy uz funcfile), got %d%s", WHERE_ARGS(w),
                                 nstr, nstr > 4 ? " (transforms of the function file are not supported)" : "");
        float o[3];
        for (int k = 0; k < 3; k++) {
            double d;
            if (!icg_parse_double(strs[k], &d))
                return icg_error_set(err, ICG_ERR_INPUT,
                                     WHERE_FMT "orientation '%s' is an expression; icgrid takes numbers only until it "
                                               "has Radiance's function language",
                                     WHERE_ARGS(w), strs[k]);
            o[k] = (float)d;
        }
        if ((st = check_counts(w, 0, nint, nreal, through ? 8 : 6, err)) || (st = check_reflector(w, r, err)))
            return st;
        for (int k = 6; through && k < 8; k++)
            if (!(r[k] >= 0 && r[k] <= 1))
                return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "%s must be in [0, 1], got %g", WHERE_ARGS(w),
                                     k == 6 ? "transmissivity" : "transmitted specularity", r[k]);
        if (!(r[4] > 1e-6 && r[5] > 1e-6))
            return icg_error_set(err, ICG_ERR_INPUT,
                                 WHERE_FMT "roughness must be above 0 in both directions, got %g and %g",
                                 WHERE_ARGS(w), r[4], r[5]);
        icg_xform_vector(xf, o, m.orient);
        if (!(m.orient[0] * m.orient[0] + m.orient[1] * m.orient[1] + m.orient[2] * m.orient[2] > 0))
            return bad(err, w, "the orientation vector must not be zero");
        m.type = through ? ICG_MAT_TRANS : !strcmp(t, "plastic2") ? ICG_MAT_PLASTIC : ICG_MAT_METAL;
        if (through) {
            m.transmissivity = (float)r[6];
            m.trans_specular = (float)r[7];
        }
        m.aniso = true;
        m.specularity = (float)r[3];
        m.roughness = (float)r[4];
        m.roughness_v = (float)r[5];
    } else if (!strcmp(t, "mirror") || !strcmp(t, "light")) {
        bool alternate = !strcmp(t, "mirror") && nstr == 1;
        if (alternate) { /* Radiance's mirror with a substitute for rays not on their way to a light */
            m.mirror_alternate = true;
            m.alternate = strcmp(strs[0], "void") ? icg_scene_find_material(s, strs[0]) : -1;
            if (strcmp(strs[0], "void") && m.alternate < 0)
                return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "its alternate material '%s' is not defined before it",
                                     WHERE_ARGS(w), strs[0]);
            nstr = 0;
        }
        if ((st = check_counts(w, nstr, nint, nreal, 3, err)) ||
            (st = check_color(w, r, t[0] == 'm' ? "reflectance" : "radiance", err)))
            return st;
        m.type = t[0] == 'm' ? ICG_MAT_MIRROR : ICG_MAT_LIGHT;
    } else if (!strcmp(t, "spotlight")) {
        /* Radiance's spotlight: a light that emits within a cone only, its
         * intensity falling as if it stood `focus` behind its surface */
        if ((st = check_counts(w, nstr, nint, nreal, 7, err)) || (st = check_color(w, r, "radiance", err)))
            return st;
        if (!(r[3] > 0 && r[3] <= 360))
            return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "cone angle must be in (0, 360] degrees, got %g",
                                 WHERE_ARGS(w), r[3]);
        float aim[3] = {(float)r[4], (float)r[5], (float)r[6]}, world[3];
        icg_xform_vector(xf, aim, world);
        float len = sqrtf(world[0] * world[0] + world[1] * world[1] + world[2] * world[2]);
        if (!(len > 0))
            return bad(err, w, "a spotlight needs a direction vector that is not zero");
        m.type = ICG_MAT_LIGHT;
        m.spot = true;
        m.spot_cos = cosf((float)(r[3] * M_PI / 360));
        for (int k = 0; k < 3; k++)
            m.spot_aim[k] = world[k] / len;
        m.spot_focus = len;
    } else if (!strcmp(t, "illum")) {
        /* Radiance's illum: a light source for the direct calculation, its
         * alternate material (or nothing) for every other ray */
        m.alternate = -1;
        if (nstr == 1 && strcmp(strs[0], "void")) {
            m.alternate = icg_scene_find_material(s, strs[0]);
            if (m.alternate < 0)
                return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "undefined alternate material '%s'",
                                     WHERE_ARGS(w), strs[0]);
            int at = s->materials[m.alternate].type;
            if (at == ICG_MAT_ILLUM || at == ICG_MAT_LIGHT || at == ICG_MAT_GLOW)
                return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "alternate material '%s' must not emit light",
                                     WHERE_ARGS(w), strs[0]);
        }
        if ((st = check_counts(w, 0, nint, nreal, 3, err)) || (st = check_color(w, r, "radiance", err)))
            return st;
        if (nstr > 1)
            return icg_error_set(err, ICG_ERR_INPUT,
                                 WHERE_FMT "takes at most 1 string argument (the alternate material), got %d",
                                 WHERE_ARGS(w), nstr);
        m.type = ICG_MAT_ILLUM;
    } else if (!strcmp(t, "antimatter")) {
        /* Radiance's antimatter (m_clip.c): a closed surface inside which
         * rays do not see the surfaces of the materials it names; the first,
         * unless void, shades the antimatter's surface where a ray leaves it
         * inside one of them (the wall of the hole it cuts) */
        if ((st = check_counts(w, 0, nint, nreal, 0, err)))
            return st;
        if (nstr < 1 || nstr > ICG_MAX_CLIP)
            return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "needs 1 to %d material names, got %d", WHERE_ARGS(w),
                                 ICG_MAX_CLIP, nstr);
        m.type = ICG_MAT_ANTIMATTER;
        m.alternate = -1;
        for (int i = 0; i < nstr; i++) {
            if (!strcmp(strs[i], "void"))
                continue;
            int c = icg_scene_find_material(s, strs[i]);
            if (c < 0)
                return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "undefined material '%s'", WHERE_ARGS(w), strs[i]);
            if (i == 0)
                m.alternate = c;
            bool seen = false;
            for (int j = 0; j < m.clip_count; j++)
                seen |= m.clip[j] == c;
            if (!seen)
                m.clip[m.clip_count++] = c;
        }
    } else if (!strcmp(t, "glass")) {
        if (nreal != 3 && nreal != 4)
            return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "needs 3 or 4 real arguments, got %d",
                                 WHERE_ARGS(w), nreal);
        if ((st = check_counts(w, nstr, nint, nreal, nreal, err)) ||
            (st = check_color(w, r, "transmissivity", err)))
            return st;
        m.type = ICG_MAT_GLASS;
        m.ior = nreal == 4 ? (float)r[3] : 1.52f;
        if (m.ior < 1.0f)
            return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "refractive index must be at least 1, got %g",
                                 WHERE_ARGS(w), r[3]);
    } else if (!strcmp(t, "dielectric") || !strcmp(t, "interface")) {
        /* Radiance's refracting solids: the colour is what is left of light
         * after a unit of distance inside; dielectric r g b n hartmann
         * (air outside), interface r1 g1 b1 n1 r2 g2 b2 n2 (medium 1
         * inside, 2 outside) */
        bool dielectric = t[0] == 'd';
        if ((st = check_counts(w, nstr, nint, nreal, dielectric ? 5 : 8, err)) ||
            (st = check_color(w, r, "transmission", err)) ||
            (!dielectric && (st = check_color(w, r + 4, "transmission", err))))
            return st;
        double n1 = dielectric ? r[3] + r[4] / 500 : r[3], n2 = dielectric ? 1 : r[7];
        if (!(n1 > 0) || !(n2 > 0))
            return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "refractive index must be positive, got %g",
                                 WHERE_ARGS(w), n1 > 0 ? n2 : n1);
        m.type = dielectric ? ICG_MAT_DIELECTRIC : ICG_MAT_INTERFACE;
        m.ior = (float)n1;
        m.ior2 = (float)n2;
        for (int k = 0; k < 3; k++)
            m.color2[k] = dielectric ? 1.0f : (float)r[4 + k];
    } else { /* glow */
        if ((st = check_counts(w, nstr, nint, nreal, 4, err)) || (st = check_color(w, r, "radiance", err)))
            return st;
        m.type = ICG_MAT_GLOW;
        m.glow_radius = (float)r[3];
    }
    for (int i = 0; i < 3 && m.type != ICG_MAT_ANTIMATTER; i++) { /* antimatter has no reals */
        m.color[i] = (float)r[i];
        if (m.type == ICG_MAT_LIGHT || m.type == ICG_MAT_GLOW || m.type == ICG_MAT_ILLUM)
            m.emission[i] = m.color[i];
    }
    return icg_scene_add_material(s, &m, err);
}

static icg_status add_polygon(icg_scene *s, const where *w, int material, int nstr, int nint,
                              int nreal, const double *r, const icg_xform *xf, icg_error *err)
{
    icg_status st;
    if (nreal % 3 != 0 || nreal < 9) {
        if (nreal % 3 == 0 || nreal < 9)
            st = icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "polygon needs at least 3 vertices, got %d%s",
                               WHERE_ARGS(w), nreal / 3, nreal % 3 ? " and a part" : "");
        else
            st = icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "polygon needs 3 reals per vertex, got %d reals",
                               WHERE_ARGS(w), nreal);
        return st;
    }
    if ((st = check_counts(w, nstr, nint, nreal, nreal, err)))
        return st;
    int n = nreal / 3;
    float(*pts)[3] = malloc(sizeof(float[3]) * (size_t)n);
    if (!pts)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    for (int i = 0; i < n; i++) {
        /* a mirroring transform reverses the vertex order, as Radiance's xform
         * does, so the normal stays the mirror image of the original one */
        int src = xf->mirrored != xf->inverted ? n - 1 - i : i; /* -I turns it over */
        float p[3] = {(float)r[3 * src], (float)r[3 * src + 1], (float)r[3 * src + 2]};
        icg_xform_point(xf, p, pts[i]);
    }
    size_t first = s->triangle_count;
    st = icg_polygon_add(s, (const float(*)[3])pts, n, material, err);
    free(pts);
    if (!st && s->materials[material].type == ICG_MAT_MIRROR)
        st = icg_scene_add_mirror_polygon(s, first, s->triangle_count - first, err);
    if (st)
        return icg_error_prefix(err, WHERE_FMT, WHERE_ARGS(w));
    return ICG_OK;
}

static float length3(const float v[3]) { return sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* Adds a quadric whose box lies within what icgrid traces (ICG_COORD_MAX). */
static icg_status put_quadric(icg_scene *s, const where *w, const icg_quadric *q, icg_error *err)
{
    float lo[3], hi[3];
    icg_quadric_bounds(q, lo, hi);
    icg_status st = icg_check_point(lo, err);
    if (!st)
        st = icg_check_point(hi, err);
    if (st)
        return icg_error_prefix(err, WHERE_FMT, WHERE_ARGS(w));
    return icg_scene_add_quadric(s, q, err);
}

static icg_status add_quadric(icg_scene *s, const where *w, int material, int nstr, int nint,
                              int nreal, const double *r, const icg_xform *xf, icg_error *err)
{
    icg_quadric q;
    memset(&q, 0, sizeof q);
    q.material = material;
    const char *t = w->type;
    icg_status st;
    float a[3], b[3];
    if (!strcmp(t, "sphere") || !strcmp(t, "bubble")) {
        if ((st = check_counts(w, nstr, nint, nreal, 4, err)))
            return st;
        if (r[3] == 0)
            return bad(err, w, "radius must not be zero");
        q.kind = ICG_QUADRIC_SPHERE;
        q.inward = ((r[3] < 0) != (t[0] == 'b')) != xf->inverted;
        a[0] = (float)r[0], a[1] = (float)r[1], a[2] = (float)r[2];
        icg_xform_point(xf, a, q.p0);
        q.r0 = q.r1 = (float)fabs(r[3]) * xf->scale;
        return put_quadric(s, w, &q, err);
    }
    if (!strcmp(t, "ring")) {
        if ((st = check_counts(w, nstr, nint, nreal, 8, err)))
            return st;
        a[0] = (float)r[0], a[1] = (float)r[1], a[2] = (float)r[2];
        b[0] = (float)r[3], b[1] = (float)r[4], b[2] = (float)r[5];
        if (length3(b) == 0)
            return bad(err, w, "ring normal must not be zero");
        double r0 = fmin(r[6], r[7]), r1 = fmax(r[6], r[7]);
        if (r0 < 0 || r1 <= r0)
            return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "ring radii must satisfy 0 <= r0 < r1, got %g %g",
                                 WHERE_ARGS(w), r[6], r[7]);
        q.kind = ICG_QUADRIC_RING;
        icg_xform_point(xf, a, q.p0);
        icg_xform_vector(xf, b, q.axis);
        float l = length3(q.axis);
        for (int i = 0; i < 3; i++)
            q.axis[i] /= xf->inverted ? -l : l;
        q.r0 = (float)r0 * xf->scale;
        q.r1 = (float)r1 * xf->scale;
        if ((st = put_quadric(s, w, &q, err)))
            return st;
        return s->materials[material].type == ICG_MAT_MIRROR
                   ? icg_scene_add_mirror_ring(s, (int)s->quadric_count - 1, err)
                   : ICG_OK;
    }
    bool cylinder = !strcmp(t, "cylinder") || !strcmp(t, "tube");
    if ((st = check_counts(w, nstr, nint, nreal, cylinder ? 7 : 8, err)))
        return st;
    a[0] = (float)r[0], a[1] = (float)r[1], a[2] = (float)r[2];
    b[0] = (float)r[3], b[1] = (float)r[4], b[2] = (float)r[5];
    double r0 = r[6], r1 = cylinder ? r[6] : r[7];
    if (cylinder && r0 <= 0)
        return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "radius must be positive, got %g", WHERE_ARGS(w), r0);
    if (!cylinder && (r0 < 0 || r1 < 0 || (r0 == 0 && r1 == 0)))
        return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "cone radii must be non-negative and not both zero, got %g %g",
                             WHERE_ARGS(w), r0, r1);
    q.kind = cylinder ? ICG_QUADRIC_CYLINDER : ICG_QUADRIC_CONE;
    q.inward = (!strcmp(t, "tube") || !strcmp(t, "cup")) != xf->inverted;
    icg_xform_point(xf, a, q.p0);
    icg_xform_point(xf, b, q.p1);
    for (int i = 0; i < 3; i++)
        q.axis[i] = q.p1[i] - q.p0[i];
    q.length = length3(q.axis);
    if (!(q.length > 0))
        return bad(err, w, "the two end points must differ");
    for (int i = 0; i < 3; i++)
        q.axis[i] /= q.length;
    q.r0 = (float)r0 * xf->scale;
    q.r1 = (float)r1 * xf->scale;
    return put_quadric(s, w, &q, err);
}

static icg_status add_source(icg_scene *s, const where *w, int material, int nstr, int nint,
                             int nreal, const double *r, const icg_xform *xf, icg_error *err)
{
    icg_status st = check_counts(w, nstr, nint, nreal, 4, err);
    if (st)
        return st;
    icg_material_type mt = s->materials[material].type;
    if (mt != ICG_MAT_LIGHT && mt != ICG_MAT_GLOW)
        return bad(err, w, "a source needs a light or glow material");
    if (s->materials[material].spot)
        return bad(err, w, "a distant source cannot be a spotlight (Radiance only warns and then aims it oddly)");
    if (!(r[3] > 0 && r[3] <= 360))
        return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "angle must be in (0, 360] degrees, got %g",
                             WHERE_ARGS(w), r[3]);
    float d[3] = {(float)r[0], (float)r[1], (float)r[2]};
    icg_distant ds;
    memset(&ds, 0, sizeof ds);
    icg_xform_vector(xf, d, ds.dir);
    float l = length3(ds.dir);
    if (!(l > 0) || !isfinite(l))
        return bad(err, w, "direction must not be zero (nor so long its length overflows)");
    for (int i = 0; i < 3; i++)
        ds.dir[i] /= l;
    double half = r[3] * M_PI / 360.0;
    ds.cos_half_angle = (float)cos(half);
    ds.solid_angle = (float)(2.0 * M_PI * (1.0 - cos(half)));
    ds.material = material;
    return icg_scene_add_distant(s, &ds, err);
}


static icg_status add_mesh(icg_scene *s, const where *w, int material, int nstr,
                           const char *const *strs, int nint, int nreal, const char *dir,
                           const icg_xform *xf, icg_error *err)
{
    if (nstr < 1)
        return bad(err, w, "mesh needs the mesh file as its first string argument");
    if (nint || nreal)
        return bad(err, w, "mesh takes no integer or real arguments");
    icg_xform local;
    icg_status st = icg_xform_parse(strs + 1, nstr - 1, xf, &local, NULL, err);
    if (st)
        return icg_error_prefix(err, WHERE_FMT, WHERE_ARGS(w));
    char path[ICG_SCENE_PATH_MAX];
    if ((st = icg_scene_find_file(dir, strs[0], path, sizeof path, err)))
        return icg_error_prefix(err, WHERE_FMT, WHERE_ARGS(w));
    size_t n = strlen(path);
    bool rtm = n > 4 && !strcmp(path + n - 4, ".rtm"); /* Radiance's own (obj2mesh), else through assimp */
    if ((st = rtm ? icg_rtm_mesh_load(s, path, &local, material, err) : icg_mesh_load(s, path, &local, material, err)))
        return icg_error_prefix(err, WHERE_FMT, WHERE_ARGS(w));
    return ICG_OK;
}

/* `mod instance name  N octree [transform]  0  0`: a frozen octree's scene. */
static icg_status add_instance(icg_scene *s, const where *w, const char *modifier, int nstr, const char *const *strs,
                               int nint, int nreal, const char *dir, const icg_xform *xf, icg_error *err)
{
    if (nstr < 1)
        return bad(err, w, "instance needs the octree (made by oconv -f) as its first string argument");
    if (nint || nreal)
        return bad(err, w, "instance takes no integer or real arguments");
    icg_xform local;
    icg_status st = icg_xform_parse(strs + 1, nstr - 1, xf, &local, NULL, err);
    char path[ICG_SCENE_PATH_MAX];
    if (!st)
        st = icg_scene_find_file(dir, strs[0], path, sizeof path, err);
    if (!st)
        st = icg_instance_load(s, path, &local, modifier, err);
    return st ? icg_error_prefix(err, WHERE_FMT, WHERE_ARGS(w)) : ICG_OK;
}

static int is_one_of(const char *t, const char *const *list)
{
    for (; *list; list++)
        if (!strcmp(t, *list))
            return 1;
    return 0;
}

static const char *const material_types[] = {"plastic",    "metal",     "plastic2",   "metal2", "trans",
                                             "trans2",     "mirror",    "glass",      "dielectric", "interface",
                                             "antimatter", "light",     "glow",       "spotlight",  "illum",
                                             NULL};
static const char *const surface_types[] = {"polygon", "sphere", "bubble", "ring", "cylinder", "tube",
                                            "cone", "cup", "source", "mesh", "instance", NULL};
bool icg_surface_type(const char *type) { return is_one_of(type, surface_types); }
/* Radiance types icgrid knows of but does not render: a clearer message than "unknown". */
static const char *const unsupported_types[] = {
    "plasfunc", "metfunc",
    "transfunc", "plasdata", "metdata", "transdata", "BRTDfunc", "BSDF", "aBSDF",
    "prism1", "prism2", "mist", "texdata",
    "ashik2", "WGMDfunc", NULL};

/* `mod alias name target`: a second name for a material (Radiance 5+):
 * the target as it is now under its own modifier when `mod` is `inherit`
 * or that same modifier, else the target's type and arguments under `mod`
 * (a pattern, or void for none). */
static icg_status add_alias(icg_scene *s, const where *w, const char *modifier, int nstr, const char *const *strs,
                            int nint, int nreal, icg_error *err)
{
    if (nstr != 1 || nint || nreal)
        return bad(err, w, "alias needs exactly one word after its name: the material it stands for");
    int target = icg_scene_find_material(s, strs[0]);
    if (target < 0)
        return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "alias of '%s', which is not a material defined before it"
                             " (aliases of patterns are not supported)", WHERE_ARGS(w), strs[0]);
    int pattern = s->materials[target].pattern;
    if (!strcmp(modifier, "void")) {
        pattern = -1;
    } else if (strcmp(modifier, "inherit")) {
        pattern = icg_scene_find_pattern(s, modifier);
        if (pattern < 0)
            return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "undefined modifier '%s' (an alias's modifier is a "
                                 "pattern, void or inherit)", WHERE_ARGS(w), modifier);
    }
    if (strlen(w->name) >= sizeof s->materials[0].name)
        return bad(err, w, "material name longer than 63 characters");
    icg_material m = s->materials[target];
    set_name(m.name, w->name);
    m.pattern = pattern;
    return icg_scene_add_material(s, &m, err);
}

/* `mat texfunc Phong` then `Phong polygon ...`: a pattern or texture whose
 * modifier is a material, as genrev -s and gensurf -s write them.  Radiance
 * applies it to the surfaces it modifies and then shades them with the
 * material (and the material's own patterns), so it becomes a pattern ahead
 * of the material's chain and a copy of the material under its name that
 * starts the chain there. */
static icg_status add_pattern_before_material(icg_scene *s, const where *w, const char *type, int material,
                                              int nstr, const char *const *strs, int nint, int nreal,
                                              const double *reals, const char *dir, const icg_xform *xf,
                                              icg_error *err)
{
    if (strlen(w->name) >= sizeof s->patterns[0].name || strlen(w->name) >= sizeof s->materials[0].name)
        return bad(err, w, "pattern name longer than 63 characters");
    if (nint)
        return bad(err, w, "takes no integer arguments");
    icg_status st = icg_pattern_parse(s, type, w->name, s->materials[material].pattern, nstr, strs, nreal, reals,
                                      w->file, w->line, dir, xf, err);
    if (st)
        return st;
    icg_material m = s->materials[material];
    set_name(m.name, w->name);
    m.pattern = s->pattern_count - 1;
    return icg_scene_add_material(s, &m, err);
}

icg_status icg_primitive_add(icg_scene *s, const char *modifier, const char *type, const char *name,
                             int nstr, const char *const *strs, int nint, int nreal,
                             const double *reals, const char *file, int line, const char *dir,
                             const icg_xform *xf, icg_error *err)
{
    /* what one load adds is capped (--max-primitives), so an include bomb
     * or a runaway generator stops here rather than when memory runs out */
    if (s->max_primitives && s->primitives >= s->max_primitives)
        return icg_error_set(err, ICG_ERR_INPUT,
                             "%s:%d: the scene has more than %llu primitives (--max-primitives); an include loop? "
                             "if the scene is that big, give a larger --max-primitives N",
                             file, line, (unsigned long long)s->max_primitives);
    s->primitives++;
    char prefixed[2 * ICG_XFORM_NAME_MAX];
    if (xf->prefix[0] && is_one_of(type, surface_types)) { /* xform -n names surfaces, not modifiers */
        snprintf(prefixed, sizeof prefixed, "%s.%s", xf->prefix, name);
        name = prefixed;
    }
    if (xf->modifier[0] && is_one_of(type, surface_types)) /* xform -m */
        modifier = xf->modifier;
    where w = {file, type, name, line};
    if (!strcmp(type, "alias"))
        return add_alias(s, &w, modifier, nstr, strs, nint, nreal, err);
    bool is_void = !strcmp(modifier, "void");
    int material = is_void ? -1 : icg_scene_find_material(s, modifier);
    bool modifies = is_one_of(type, material_types) || icg_pattern_type_known(type);
    int pattern = is_void || !modifies ? -1 : icg_scene_find_pattern(s, modifier);
    if (icg_pattern_type_known(type) && material >= 0 && pattern < 0)
        return add_pattern_before_material(s, &w, type, material, nstr, strs, nint, nreal, reals, dir, xf, err);
    if (modifies && !is_void && pattern < 0)
        return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "%s '%s'", WHERE_ARGS(&w),
                             material >= 0 ? "the modifier of a material or pattern must be a pattern or texture, "
                                             "not the material"
                                           : "undefined modifier",
                             modifier);
    if (icg_pattern_type_known(type)) {
        if (strlen(name) >= sizeof s->patterns[0].name)
            return bad(err, &w, "pattern name longer than 63 characters");
        if (nint)
            return bad(err, &w, "takes no integer arguments");
        return icg_pattern_parse(s, type, name, pattern, nstr, strs, nreal, reals, file, line, dir, xf, err);
    }
    if (is_one_of(type, material_types)) {
        if (strlen(name) >= sizeof s->materials[0].name)
            return bad(err, &w, "material name longer than 63 characters");
        icg_status st = add_material(s, &w, nstr, strs, nint, nreal, reals, xf, err);
        if (!st)
            s->materials[s->material_count - 1].pattern = pattern;
        return st;
    }
    if (is_one_of(type, surface_types)) {
        if (!is_void && material < 0)
            return icg_error_set(err, ICG_ERR_INPUT, WHERE_FMT "undefined modifier '%s'", WHERE_ARGS(&w), modifier);
        if (!strcmp(type, "instance"))
            return add_instance(s, &w, modifier, nstr, strs, nint, nreal, dir, xf, err);
        if (is_void && !strcmp(type, "mesh")) /* a void mesh has materials of its own */
            return add_mesh(s, &w, -1, nstr, strs, nint, nreal, dir, xf, err);
        if (is_void) /* Radiance drops surfaces of the void material: they are invisible */
            return ICG_OK;
        if (!strcmp(type, "polygon"))
            return add_polygon(s, &w, material, nstr, nint, nreal, reals, xf, err);
        if (!strcmp(type, "source"))
            return add_source(s, &w, material, nstr, nint, nreal, reals, xf, err);
        if (!strcmp(type, "mesh"))
            return add_mesh(s, &w, material, nstr, strs, nint, nreal, dir, xf, err);
        return add_quadric(s, &w, material, nstr, nint, nreal, reals, xf, err);
    }
    if (is_one_of(type, unsupported_types))
        return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: Radiance type '%s' (%s) is not supported by icgrid",
                             file, line, type, name);
    return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: unknown type '%s' (%s)", file, line, type, name);
}
