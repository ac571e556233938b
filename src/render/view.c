/* view.c: Radiance view options and rpict's image sizing (see render.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/number.h"
#include "render.h"

void icg_view_default(icg_view *v)
{
    memset(v, 0, sizeof *v);
    v->vd[1] = 1;
    v->vu[2] = 1;
    v->vh = v->vv = 45;
}

int icg_view_option(icg_view *v, int argc, char **argv, int *i, icg_error *err, icg_status *st)
{
    const char *a = argv[*i];
    *st = ICG_OK;
    if (strncmp(a, "-v", 2) != 0 || !a[2])
        return 0;
    if (a[2] == 't') {
        if (strcmp(a, "-vtv") != 0) {
            *st = icg_error_set(err, ICG_ERR_INPUT, "view type %s is not supported: only perspective (-vtv)", a);
            return 1;
        }
        return 1;
    }
    double *target = NULL;
    int n = 0;
    if (!strcmp(a, "-vp"))
        target = v->vp, n = 3;
    else if (!strcmp(a, "-vd"))
        target = v->vd, n = 3;
    else if (!strcmp(a, "-vu"))
        target = v->vu, n = 3;
    else if (!strcmp(a, "-vh"))
        target = &v->vh, n = 1;
    else if (!strcmp(a, "-vv"))
        target = &v->vv, n = 1;
    else if (!strcmp(a, "-vs"))
        target = &v->vs, n = 1;
    else if (!strcmp(a, "-vl"))
        target = &v->vl, n = 1;
    else if (!strcmp(a, "-vf"))
        return 0; /* view files are handled by the caller, which knows the frame */
    else {
        *st = icg_error_set(err, ICG_ERR_INPUT, "view option %s is not supported (use -vtv -vp -vd -vu -vh -vv -vs -vl -vf)", a);
        return 1;
    }
    if (*i + n >= argc) {
        *st = icg_error_set(err, ICG_ERR_INPUT, "%s needs %d number%s", a, n, n > 1 ? "s" : "");
        return 1;
    }
    for (int k = 0; k < n; k++) {
        double x;
        if (!icg_parse_double(argv[*i + 1 + k], &x)) {
            *st = icg_error_set(err, ICG_ERR_INPUT, "%s: '%s' is not a finite number", a, argv[*i + 1 + k]);
            return 1;
        }
        target[k] = x;
    }
    *i += n;
    return 1;
}

/* Splits a line into words in place. */
static int split(char *line, char **words, int max)
{
    int n = 0;
    for (char *t = strtok(line, " \t\r\n"); t && n < max; t = strtok(NULL, " \t\r\n"))
        words[n++] = t;
    return n;
}

static int is_view_line(char **w, int n)
{
    return n > 0 && (!strncmp(w[0], "-v", 2) || !strcmp(w[0], "rpict") || !strcmp(w[0], "rvu") ||
                     !strcmp(w[0], "rview") || !strcmp(w[0], "rtrace") || !strcmp(w[0], "VIEW="));
}

/* One pass over a view file. With all == NULL, line `frame`'s options go
 * onto *v (and, with frame_count, the rest is only counted); with all, every
 * view goes onto a default view of its own in a growing *all array. */
static icg_status scan_views(const char *path, int frame, icg_view *v, icg_view **all, int *frame_count,
                             icg_error *err)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: cannot open view file: %s", path, strerror(errno));
    char line[8192];
    int index = 0, lineno = 0, found = 0, room = 0;
    icg_status st = ICG_OK;
    while (!st && fgets(line, sizeof line, fp)) {
        lineno++;
        if (!strchr(line, '\n') && !feof(fp)) {
            st = icg_error_set(err, ICG_ERR_INPUT, "%s:%d: line longer than %zu characters", path, lineno,
                               sizeof line - 1);
            break;
        }
        char *words[256];
        int n = split(line, words, 256);
        if (n > 0 && words[0][0] == '#')
            continue;
        if (!is_view_line(words, n))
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
        } else if (index != frame) {
            index++;
            continue;
        }
        index++;
        found = 1;
        for (int i = words[0][0] == '-' ? 0 : 1; i < n && !st; i++) {
            icg_status ost;
            if (!icg_view_option(target, n, words, &i, err, &ost) && !ost)
                st = icg_error_set(err, ICG_ERR_INPUT, "%s:%d: '%s' is not a view option", path, lineno, words[i]);
            else if (ost)
                st = icg_error_prefix(err, "%s:%d: ", path, lineno);
        }
        if (!all && !frame_count)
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
        return all ? icg_error_set(err, ICG_ERR_INPUT, "%s: has no views", path)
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

static int normalize(double *v)
{
    double l = sqrt(dot(v, v));
    if (!(l > 0))
        return 0;
    v[0] /= l, v[1] /= l, v[2] /= l;
    return 1;
}

icg_status icg_view_setup(icg_view *v, icg_error *err)
{
    memcpy(v->dir, v->vd, sizeof v->dir);
    if (!normalize(v->dir))
        return icg_error_set(err, ICG_ERR_INPUT, "view direction -vd must not be zero");
    if (!(v->vh > 0 && v->vh < 180) || !(v->vv > 0 && v->vv < 180))
        return icg_error_set(err, ICG_ERR_INPUT, "perspective fields of view must be in (0, 180) degrees, got -vh %g -vv %g",
                             v->vh, v->vv);
    double right[3], up[3];
    cross(v->dir, v->vu, right);
    if (!normalize(right))
        return icg_error_set(err, ICG_ERR_INPUT, "view up -vu must not be parallel to the view direction");
    cross(right, v->dir, up);
    normalize(up);
    double h = 2.0 * tan(v->vh * M_PI / 360.0), vv = 2.0 * tan(v->vv * M_PI / 360.0);
    for (int k = 0; k < 3; k++) {
        v->hvec[k] = right[k] * h;
        v->vvec[k] = up[k] * vv;
    }
    return ICG_OK;
}

void icg_view_image_size(const icg_view *v, int xmax, int ymax, double pixel_aspect, int *width, int *height)
{
    /* rpict's normaspect(): va is the view's height/width; the dimension that
     * would make pixels too wide or tall is reduced, rounding to nearest */
    double va = sqrt(dot(v->vvec, v->vvec) / dot(v->hvec, v->hvec));
    int x = xmax, y = ymax;
    if (pixel_aspect > 0) {
        if (va * x > pixel_aspect * y)
            x = (int)(y / va * pixel_aspect + 0.5);
        else
            y = (int)(x * va / pixel_aspect + 0.5);
    }
    *width = x > 0 ? x : 1;
    *height = y > 0 ? y : 1;
}

void icg_view_ray(const icg_view *v, double x, double y, float org[3], float dir[3])
{
    double d[3];
    for (int k = 0; k < 3; k++)
        d[k] = v->dir[k] + (x - 0.5 + v->vs) * v->hvec[k] + (y - 0.5 + v->vl) * v->vvec[k];
    normalize(d);
    for (int k = 0; k < 3; k++) {
        org[k] = (float)v->vp[k];
        dir[k] = (float)d[k];
    }
}

void icg_view_format(const icg_view *v, char *buf, int size)
{
    snprintf(buf, (size_t)size, "-vtv -vp %.9g %.9g %.9g -vd %.9g %.9g %.9g -vu %.9g %.9g %.9g -vh %.9g -vv %.9g -vs %.9g -vl %.9g",
             v->vp[0], v->vp[1], v->vp[2], v->vd[0], v->vd[1], v->vd[2], v->vu[0], v->vu[1], v->vu[2], v->vh,
             v->vv, v->vs, v->vl);
}
