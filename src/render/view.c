/* view.c: Radiance's view options, view files, rays and rpict's image
 * sizing (see render.h). The meaning of every view type, of -vs -vl and of
 * -vo -va follows Radiance 6.0's setview() and viewray() (src/common/image.c);
 * tests/integration/test_view_types.sh checks the rays against vwrays. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/input.h"
#include "base/number.h"
#include "render.h"

#define TINY 1e-6 /* Radiance's FTINY */

static const char view_types[] = "vlchas";

void icg_view_default(icg_view *v)
{
    memset(v, 0, sizeof *v);
    v->type = ICG_VIEW_PERSPECTIVE;
    v->vd[1] = 1;
    v->vu[2] = 1;
    v->vh = v->vv = 45;
}

/* The option's value count, or -1 when `a` is not a view option with values. */
static int value_count(const char *a)
{
    static const char *const three[] = {"-vp", "-vd", "-vu"};
    static const char *const one[] = {"-vh", "-vv", "-vs", "-vl", "-vo", "-va"};
    for (size_t k = 0; k < sizeof three / sizeof three[0]; k++)
        if (!strcmp(a, three[k]))
            return 3;
    for (size_t k = 0; k < sizeof one / sizeof one[0]; k++)
        if (!strcmp(a, one[k]))
            return 1;
    return -1;
}

static double *value_target(icg_view *v, char c)
{
    switch (c) {
    case 'p': return v->vp;
    case 'd': return v->vd;
    case 'u': return v->vu;
    case 'h': return &v->vh;
    case 'v': return &v->vv;
    case 's': return &v->vs;
    case 'l': return &v->vl;
    case 'o': return &v->vo;
    default: return &v->va;
    }
}

static icg_status view_type_option(icg_view *v, const char *a, icg_error *err)
{
    if (!a[3])
        return icg_error_set(err, ICG_ERR_INPUT,
                             "-vt needs a view type letter: -vtv perspective, -vtl parallel, -vtc cylindrical, "
                             "-vth hemispherical, -vta angular, -vts planispheric");
    if (a[4] || !strchr(view_types, a[3]))
        return icg_error_set(err, ICG_ERR_INPUT, "-vt: unknown view type '%s'; Radiance's are v l c h a s", a + 3);
    v->type = (icg_view_type)a[3];
    return ICG_OK;
}

int icg_view_option(icg_view *v, int argc, char **argv, int *i, icg_error *err, icg_status *st)
{
    const char *a = argv[*i];
    *st = ICG_OK;
    if (strncmp(a, "-v", 2) != 0 || !a[2] || !strcmp(a, "-vf"))
        return 0;
    if (a[2] == 't') {
        *st = view_type_option(v, a, err);
        return 1;
    }
    int n = value_count(a);
    if (n < 0) {
        *st = icg_error_set(err, ICG_ERR_INPUT,
                            "view option %s is not supported (use -vt? -vp -vd -vu -vh -vv -vs -vl -vo -va -vf)", a);
        return 1;
    }
    if (*i + n >= argc) {
        *st = icg_error_set(err, ICG_ERR_INPUT, "%s needs %d number%s", a, n, n > 1 ? "s" : "");
        return 1;
    }
    double x[3];
    for (int k = 0; k < n; k++)
        if (!icg_parse_double(argv[*i + 1 + k], &x[k])) {
            *st = icg_error_set(err, ICG_ERR_INPUT, "%s: '%s' is not a finite number", a, argv[*i + 1 + k]);
            return 1;
        }
    memcpy(value_target(v, a[2]), x, (size_t)n * sizeof x[0]);
    *i += n;
    return 1;
}

/* Splits a line into words in place. */
static int split(char *line, char **words, int max)
{
    int n = 0;
    char *p = line;
    while (n < max) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n' || *p == '\f' || *p == '\v')
            p++;
        if (!*p)
            break;
        words[n++] = p;
        while (*p && !(*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n' || *p == '\f' || *p == '\v'))
            p++;
        if (*p)
            *p++ = '\0';
    }
    return n;
}

static int is_view_word(const char *w)
{
    return !strncmp(w, "-vt", 3) || value_count(w) > 0;
}

/* 0: not a view line; 1: icgrid's own form, all -v options; 2: a program's
 * command line or a picture header's VIEW= (Radiance's isview(): the first
 * word's base name starts with a program name), whose other words are
 * skipped, and which counts only when it has a view option. */
static int view_line_kind(char **w, int n)
{
    static const char *const names[] = {"VIEW=",  "rpict",   "rvu",    "rview",  "rpiece",
                                        "rxpiece", "pinterp", "rtrace", "vwrays", "icgrid"};
    if (n == 0)
        return 0;
    if (!strncmp(w[0], "-v", 2))
        return 1;
    const char *base = strrchr(w[0], '/');
    base = base ? base + 1 : w[0];
    int named = 0;
    for (size_t k = 0; k < sizeof names / sizeof names[0] && !named; k++)
        named = !strncmp(base, names[k], strlen(names[k]));
    if (!named)
        return 0;
    for (int i = 1; i < n; i++)
        if (is_view_word(w[i]))
            return 2;
    return 0;
}

/* The options of one view line onto *v. */
static icg_status apply_line(icg_view *v, char **words, int n, int kind, const char *path, int lineno,
                             icg_error *err)
{
    for (int i = kind == 1 ? 0 : 1; i < n; i++) {
        if (kind == 2 && !is_view_word(words[i]))
            continue; /* rpict's other options, the scene: Radiance skips them too */
        icg_status ost;
        if (!icg_view_option(v, n, words, &i, err, &ost))
            return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: '%s' is not a view option", path, lineno, words[i]);
        if (ost)
            return icg_error_prefix(err, "%s:%d: ", path, lineno);
    }
    return ICG_OK;
}

/* A binary file given as a view file is said to be one, not reported as a
 * line too long; a picture (#?) is let through: its header holds its view,
 * and its pixels, after the header, are never read. */
static icg_status refuse_binary(FILE *fp, const char *path, icg_error *err)
{
    unsigned char head[4096];
    size_t n = fread(head, 1, sizeof head, fp);
    rewind(fp);
    if (n >= 2 && head[0] == '#' && head[1] == '?')
        return ICG_OK;
    if (icg_input_is_binary(head, n))
        return icg_error_set(err, ICG_ERR_INPUT, "%s: not a view file (binary data)", path);
    return ICG_OK;
}

/* One pass over a view file. With all == NULL, line `frame`'s options (or
 * with ICG_VIEW_ALL_LINES every line's, in order) go onto *v; with all,
 * every view goes onto a default view of its own in a growing *all array. */
static icg_status scan_views(const char *path, int frame, icg_view *v, icg_view **all, int *frame_count,
                             icg_error *err)
{
    FILE *fp;
    icg_status st = icg_input_open(path, "r", "view file", &fp, NULL, err);
    if (st)
        return st;
    if ((st = refuse_binary(fp, path, err))) {
        fclose(fp);
        return st;
    }
    char line[8192];
    int index = 0, lineno = 0, found = 0, room = 0, header = 0;
    while (!st && fgets(line, sizeof line, fp)) {
        lineno++;
        if (lineno == 1 && !strncmp(line, "#?", 2))
            header = 1; /* a picture: its header ends at the first empty line */
        if (header && (line[0] == '\n' || (line[0] == '\r' && line[1] == '\n')))
            break;
        if (!strchr(line, '\n') && !feof(fp)) {
            st = icg_error_set(err, ICG_ERR_INPUT, "%s:%d: line longer than %zu characters", path, lineno,
                               sizeof line - 1);
            break;
        }
        char *words[256];
        int n = split(line, words, 256);
        if (n == 256) {
            st = icg_error_set(err, ICG_ERR_INPUT, "%s:%d: more than 255 words on a line", path, lineno);
            break;
        }
        int kind = view_line_kind(words, n);
        if (!kind)
            continue;
        icg_view *target = v;
        if (all) {
            if (index == room) {
                room = room ? 2 * room : 64;
                icg_view *grown = realloc(*all, (size_t)room * sizeof *grown);
                if (!grown) {
                    st = icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory for %d views", path, room);
                    break;
                }
                *all = grown;
            }
            target = &(*all)[index];
            icg_view_default(target);
        } else if (frame != ICG_VIEW_ALL_LINES && index != frame) {
            index++;
            continue;
        }
        index++;
        found = 1;
        st = apply_line(target, words, n, kind, path, lineno, err);
        if (!all && !frame_count && frame != ICG_VIEW_ALL_LINES)
            break;
    }
    if (!st && ferror(fp))
        st = icg_error_set(err, ICG_ERR_IO, "%s: read error", path);
    fclose(fp);
    if (st)
        return st;
    if (frame_count)
        *frame_count = index;
    if (!found)
        return all || frame == ICG_VIEW_ALL_LINES
                   ? icg_error_set(err, ICG_ERR_INPUT, "%s: has no views", path)
                   : icg_error_set(err, ICG_ERR_INPUT, "%s: has %d view%s, so there is no frame %d", path, index,
                                   index == 1 ? "" : "s", frame);
    return ICG_OK;
}

icg_status icg_view_file(icg_view *v, const char *path, int frame, int *frame_count, icg_error *err)
{
    return scan_views(path, frame, v, NULL, frame_count, err);
}

icg_status icg_view_file_all(const char *path, icg_view **views, int *count, icg_error *err)
{
    *views = NULL;
    *count = 0;
    icg_view *all = NULL;
    int n = 0;
    icg_status st = scan_views(path, -1, NULL, &all, &n, err);
    for (int i = 0; i < n && !st; i++)
        if ((st = icg_view_setup(&all[i], err)) != ICG_OK)
            st = icg_error_prefix(err, "%s: view %d: ", path, i + 1);
    if (st) {
        free(all);
        return st;
    }
    *views = all;
    *count = n;
    return ICG_OK;
}

static double dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross(const double *a, const double *b, double *r)
{
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}

/* Scales v to unit length and returns its old length (0: left as it was). */
static double normalize(double *v)
{
    double l = sqrt(dot(v, v));
    if (!(l > 0))
        return 0;
    v[0] /= l, v[1] /= l, v[2] /= l;
    return l;
}

static const char *type_name(icg_view_type t)
{
    switch (t) {
    case ICG_VIEW_PERSPECTIVE: return "perspective (-vtv)";
    case ICG_VIEW_PARALLEL: return "parallel (-vtl)";
    case ICG_VIEW_CYLINDRICAL: return "cylindrical (-vtc)";
    case ICG_VIEW_HEMISPHERICAL: return "hemispherical (-vth)";
    case ICG_VIEW_ANGULAR: return "angular fisheye (-vta)";
    default: return "planispheric (-vts)";
    }
}

/* Radiance's size limits of a type: -vh and -vv below (open) or up to
 * (closed) these degrees; 0: no limit. */
static icg_status check_size(const icg_view *v, const char *which, double size, double limit, int open,
                             icg_error *err)
{
    if (!(size > TINY))
        return icg_error_set(err, ICG_ERR_INPUT, "%s view: %s %g must be greater than 0", type_name(v->type), which,
                             size);
    if (limit > 0 && (open ? size >= limit - TINY : size > limit + TINY))
        return icg_error_set(err, ICG_ERR_INPUT, "%s view: %s %g must be %s %g degrees", type_name(v->type), which,
                             size, open ? "less than" : "at most", limit);
    return ICG_OK;
}

/* Every number of a view finite, and its point and clipping distances
 * within what icgrid traces (ICG_COORD_MAX). */
static icg_status check_range(const icg_view *v, icg_error *err)
{
    const struct {
        const char *name;
        const double *x;
        int n;
        double max;
    } f[] = {{"-vp", v->vp, 3, ICG_COORD_MAX}, {"-vd", v->vd, 3, ICG_REAL_MAX}, {"-vu", v->vu, 3, ICG_REAL_MAX},
             {"-vh", &v->vh, 1, ICG_COORD_MAX}, {"-vv", &v->vv, 1, ICG_COORD_MAX}, {"-vs", &v->vs, 1, ICG_REAL_MAX},
             {"-vl", &v->vl, 1, ICG_REAL_MAX}, {"-vo", &v->vo, 1, ICG_COORD_MAX}, {"-va", &v->va, 1, ICG_COORD_MAX}};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
        for (int k = 0; k < f[i].n; k++)
            if (!(fabs(f[i].x[k]) <= f[i].max))
                return icg_error_set(err, ICG_ERR_INPUT, "view %s: %g is beyond the %g icgrid can trace "
                                     "(single-precision rays)", f[i].name, f[i].x[k], f[i].max);
    return ICG_OK;
}

icg_status icg_view_setup(icg_view *v, icg_error *err)
{
    icg_status rst = check_range(v, err);
    if (rst)
        return rst;
    if (!strchr(view_types, (int)v->type) || !v->type)
        return icg_error_set(err, ICG_ERR_INPUT, "unknown view type '%c'; Radiance's are v l c h a s", (char)v->type);
    if (v->vo < -TINY || v->va < -TINY || (v->va > TINY && v->va <= v->vo))
        return icg_error_set(err, ICG_ERR_INPUT,
                             "clipping distances -vo %g -va %g: both at least 0, and -va (when set) beyond -vo", v->vo,
                             v->va);
    memcpy(v->dir, v->vd, sizeof v->dir);
    if (normalize(v->dir) == 0)
        return icg_error_set(err, ICG_ERR_INPUT, "view direction -vd must not be zero");
    double up[3], right[3];
    memcpy(up, v->vu, sizeof up);
    if (normalize(up) == 0)
        return icg_error_set(err, ICG_ERR_INPUT, "view up -vu must not be zero");
    cross(v->dir, up, right);
    if (normalize(right) == 0)
        return icg_error_set(err, ICG_ERR_INPUT, "view up -vu must not be parallel to the view direction");
    cross(right, v->dir, up);
    double limit_h = 0, limit_v = 0;
    int open_h = 0, open_v = 0;
    switch (v->type) {
    case ICG_VIEW_PARALLEL: break;
    case ICG_VIEW_PERSPECTIVE: limit_h = limit_v = 180, open_h = open_v = 1; break;
    case ICG_VIEW_CYLINDRICAL: limit_h = 360, limit_v = 180, open_v = 1; break;
    case ICG_VIEW_ANGULAR: limit_h = limit_v = 360; break;
    case ICG_VIEW_HEMISPHERICAL: limit_h = limit_v = 180; break;
    case ICG_VIEW_PLANISPHERIC: limit_h = limit_v = 360, open_h = open_v = 1; break;
    }
    icg_status st = check_size(v, "-vh", v->vh, limit_h, open_h, err);
    if (!st)
        st = check_size(v, "-vv", v->vv, limit_v, open_v, err);
    if (st)
        return st;
    /* the image's half sizes as Radiance measures them, and how far the
     * image-plane vectors are scaled by them */
    double h, vv;
    int scale_h = 1, scale_v = 1;
    switch (v->type) {
    case ICG_VIEW_PARALLEL: h = v->vh, vv = v->vv; break;
    case ICG_VIEW_PERSPECTIVE: h = 2 * tan(v->vh * M_PI / 360), vv = 2 * tan(v->vv * M_PI / 360); break;
    case ICG_VIEW_CYLINDRICAL: h = v->vh * M_PI / 180, vv = 2 * tan(v->vv * M_PI / 360), scale_h = 0; break;
    case ICG_VIEW_ANGULAR: h = v->vh * M_PI / 180, vv = v->vv * M_PI / 180, scale_h = scale_v = 0; break;
    case ICG_VIEW_HEMISPHERICAL: h = 2 * sin(v->vh * M_PI / 360), vv = 2 * sin(v->vv * M_PI / 360); break;
    default:
        h = 2 * sin(v->vh * M_PI / 360) / (1 + cos(v->vh * M_PI / 360));
        vv = 2 * sin(v->vv * M_PI / 360) / (1 + cos(v->vv * M_PI / 360));
        scale_h = scale_v = 0;
        break;
    }
    for (int k = 0; k < 3; k++) {
        v->hvec[k] = scale_h ? right[k] * h : right[k];
        v->vvec[k] = scale_v ? up[k] * vv : up[k];
    }
    v->hn2 = h * h;
    v->vn2 = vv * vv;
    return ICG_OK;
}

void icg_view_image_size(const icg_view *v, int xmax, int ymax, double pixel_aspect, int *width, int *height)
{
    /* rpict's normaspect(): the view's height/width; the dimension that
     * would make pixels too wide or tall is reduced, rounding to nearest */
    double va = sqrt(v->vn2 / v->hn2);
    int x = xmax, y = ymax;
    if (pixel_aspect > TINY) {
        if (va * x > pixel_aspect * y)
            x = (int)(y / va * pixel_aspect + 0.5);
        else
            y = (int)(x * va / pixel_aspect + 0.5);
    }
    *width = x > 0 ? x : 1;
    *height = y > 0 ? y : 1;
}

/* dir = z vdir + x hvec + y vvec */
static void combine(const icg_view *v, double z, double x, double y, double dir[3])
{
    for (int k = 0; k < 3; k++)
        dir[k] = z * v->dir[k] + x * v->hvec[k] + y * v->vvec[k];
}

bool icg_view_ray(const icg_view *v, double x, double y, double org[3], double dir[3], double *tmax)
{
    x += v->vs - 0.5;
    y += v->vl - 0.5;
    double aft = v->va > TINY ? v->va - v->vo : INFINITY, d, z;
    switch (v->type) {
    case ICG_VIEW_PARALLEL:
        /* every ray along the view direction, from its point of the image plane */
        for (int k = 0; k < 3; k++) {
            org[k] = v->vp[k] + v->vo * v->dir[k] + x * v->hvec[k] + y * v->vvec[k];
            dir[k] = v->dir[k];
        }
        *tmax = aft;
        return true;
    case ICG_VIEW_PERSPECTIVE:
    case ICG_VIEW_CYLINDRICAL:
        /* the clipping planes (cylinders) are -vo and -va along the view direction */
        if (v->type == ICG_VIEW_PERSPECTIVE) {
            combine(v, 1, x, y, dir);
        } else {
            d = x * v->vh * (M_PI / 180);
            combine(v, cos(d), sin(d), y, dir);
        }
        for (int k = 0; k < 3; k++)
            org[k] = v->vp[k] + v->vo * dir[k];
        *tmax = aft * normalize(dir);
        return true;
    case ICG_VIEW_HEMISPHERICAL:
        z = 1 - x * x * v->hn2 - y * y * v->vn2;
        if (!(z >= 0))
            goto none;
        combine(v, sqrt(z), x, y, dir);
        break;
    case ICG_VIEW_ANGULAR:
        x *= v->vh / 180;
        y *= v->vv / 180;
        d = x * x + y * y;
        if (!(d <= 1))
            goto none;
        d = sqrt(d);
        z = cos(M_PI * d);
        d = d <= TINY ? M_PI : sqrt(1 - z * z) / d;
        combine(v, z, x * d, y * d, dir);
        break;
    case ICG_VIEW_PLANISPHERIC:
        x *= sqrt(v->hn2);
        y *= sqrt(v->vn2);
        d = x * x + y * y;
        z = (1 - d) / (1 + d);
        combine(v, z, x * (1 + z), y * (1 + z), dir);
        break;
    default:
        goto none;
    }
    /* the fisheyes: unit directions, clipping spheres of radius -vo and -va */
    normalize(dir);
    for (int k = 0; k < 3; k++)
        org[k] = v->vp[k] + v->vo * dir[k];
    *tmax = aft;
    return true;
none:
    for (int k = 0; k < 3; k++)
        org[k] = dir[k] = 0;
    *tmax = 0;
    return false;
}

void icg_view_format(const icg_view *v, char *buf, int size)
{
    int n = snprintf(buf, (size_t)size,
                     "-vt%c -vp %.9g %.9g %.9g -vd %.9g %.9g %.9g -vu %.9g %.9g %.9g -vh %.9g -vv %.9g -vs %.9g -vl %.9g",
                     (char)v->type, v->vp[0], v->vp[1], v->vp[2], v->vd[0], v->vd[1], v->vd[2], v->vu[0], v->vu[1],
                     v->vu[2], v->vh, v->vv, v->vs, v->vl);
    if (n >= 0 && n < size && (v->vo != 0 || v->va != 0))
        snprintf(buf + n, (size_t)(size - n), " -vo %.9g -va %.9g", v->vo, v->va);
}
