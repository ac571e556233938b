/* path_cmd.c: `icgrid path`, camera paths from key views, and
 * `icgrid path --check`, which finds where a path passes through geometry. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/number.h"
#include "base/atomicfile.h"
#include "base/path.h"
#include "render.h"

static void usage(FILE *fp)
{
    fprintf(fp,
            "usage: icgrid path (--frames N | --speed V) [--turn-weight W] [-o PATH.vf] KEYVIEWS.vf\n"
            "       icgrid path --check PATH.vf SCENE...\n\n"
            "Makes a camera path, one view a line (frame 0 first), through the key views of\n"
            "KEYVIEWS.vf (one view a line, Radiance -v options): a centripetal Catmull-Rom\n"
            "spline through the key positions, directions, up vectors and fields of view,\n"
            "at constant speed; the first and last frames are the first and last keys.\n"
            "Key views that all stand at one point make a rotation at constant angular speed.\n\n"
            "options:\n"
            "  --frames N        frames in the path (at least 2)\n"
            "  --speed V         distance between frames (scene units); the frame count follows\n"
            "  --turn-weight W   count one radian of turning as W scene units of travel, so\n"
            "                    turning in place takes frames on a moving path (default 0)\n"
            "  -o PATH.vf        write the path there (default: standard output)\n"
            "  --check           report the first pair of frames whose connecting segment\n"
            "                    hits the scene's geometry (exit 1), or 'ok' (exit 0)\n"
            "  --max-scene-bytes N, --max-primitives N\n"
            "                    --check: the caps on reading the scene, as icgrid render's\n"
            "  -h, --help        this help\n");
}

static int fail(icg_error *err)
{
    fprintf(stderr, "icgrid path: %s\n", err->message);
    return icg_error_exit_code(err->status);
}

static icg_status write_path(const icg_view *frames, int n, const char *out, icg_error *err)
{
    icg_atomic_file af;
    FILE *fp = stdout;
    if (out) {
        icg_status st = icg_atomic_open(&af, out, err);
        if (st)
            return st;
        fp = af.fp;
    }
    char line[512];
    for (int i = 0; i < n; i++) {
        icg_view_format(&frames[i], line, sizeof line);
        fprintf(fp, "%s\n", line);
    }
    if (out)
        return icg_atomic_commit(&af, err);
    if (fflush(stdout) || ferror(stdout))
        return icg_error_set(err, ICG_ERR_IO, "cannot write the path to standard output");
    return ICG_OK;
}

/* The segment between consecutive view points must not hit anything. */
static icg_status check_path(const char *path, const char *const *scenes, int scene_count,
                             const icg_scene_options *so, int *crossings, icg_error *err)
{
    icg_view *v = NULL;
    int n = 0;
    icg_status st = icg_view_file_all(path, &v, &n, err);
    icg_scene *scene = NULL;
    if (!st)
        st = icg_scene_load_with(&scene, scenes, scene_count, so, err);
    *crossings = 0;
    for (int i = 0; !st && i + 1 < n; i++) {
        float org[3], dir[3];
        double d[3], len;
        for (int k = 0; k < 3; k++)
            d[k] = v[i + 1].vp[k] - v[i].vp[k];
        len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (len == 0)
            continue;
        for (int k = 0; k < 3; k++) {
            org[k] = (float)v[i].vp[k];
            dir[k] = (float)(d[k] / len);
        }
        icg_hit hit;
        if (icg_scene_intersect(scene, org, dir, 0, (float)len, &hit)) {
            int materials;
            const icg_material *m = icg_scene_materials(scene, &materials) + hit.material;
            fprintf(stderr, "%s: frames %d and %d: the camera passes through %s at (%.3f, %.3f, %.3f), %.3f after frame %d\n",
                    path, i, i + 1, m->name, hit.pos[0], hit.pos[1], hit.pos[2], hit.t, i);
            if (++*crossings >= 10) {
                fprintf(stderr, "%s: stopping after 10 crossings\n", path);
                break;
            }
        }
    }
    icg_scene_free(scene);
    free(v);
    return st;
}

int icg_path_command(int argc, char **argv)
{
    icg_error err;
    icg_error_clear(&err);
    icg_path_options opt = {0, 0, 0};
    icg_scene_options scene_options = {.allow_commands = false};
    const char *out = NULL;
    bool check = false;
    const char **files = calloc((size_t)argc, sizeof *files);
    int file_count = 0;
    icg_status st = files ? ICG_OK : icg_error_set(&err, ICG_ERR_NOMEM, "out of memory");
    for (int i = 1; !st && i < argc; i++) {
        const char *a = argv[i];
        bool has_value = i + 1 < argc;
        double v;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            free(files);
            return 0;
        } else if (!strcmp(a, "--check")) {
            check = true;
        } else if (!strcmp(a, "--max-scene-bytes") || !strcmp(a, "--max-primitives")) {
            st = has_value ? icg_scene_cap_option(a, argv[++i], &scene_options, &err)
                           : icg_error_set(&err, ICG_ERR_INPUT, "%s needs a value", a);
        } else if (!strcmp(a, "--frames") || !strcmp(a, "--speed") || !strcmp(a, "--turn-weight") || !strcmp(a, "-o")) {
            if (!has_value) {
                st = icg_error_set(&err, ICG_ERR_INPUT, "%s needs a value", a);
                break;
            }
            const char *val = argv[++i];
            if (!strcmp(a, "-o"))
                out = val;
            else if (!icg_parse_double(val, &v))
                st = icg_error_set(&err, ICG_ERR_INPUT, "%s: '%s' is not a number", a, val);
            else if (!strcmp(a, "--frames") && (v < 2 || v > 1e6 || v != floor(v)))
                st = icg_error_set(&err, ICG_ERR_INPUT, "--frames: '%s' is not a whole number from 2 to 10^6", val);
            else if (!strcmp(a, "--frames"))
                opt.frames = (int)v;
            else if (!strcmp(a, "--speed") && !(v > 0))
                st = icg_error_set(&err, ICG_ERR_INPUT, "--speed: '%s' is not greater than 0", val);
            else if (!strcmp(a, "--speed"))
                opt.speed = v;
            else if (v < 0)
                st = icg_error_set(&err, ICG_ERR_INPUT, "--turn-weight: '%s' is negative", val);
            else
                opt.turn_weight = v;
        } else if (a[0] == '-' && a[1]) {
            st = icg_error_set(&err, ICG_ERR_INPUT, "unknown option '%s' (see icgrid path --help)", a);
        } else {
            files[file_count++] = a;
        }
    }
    if (!st && check) {
        if (file_count < 2)
            st = icg_error_set(&err, ICG_ERR_INPUT, "--check needs a path and the scene files: --check PATH.vf SCENE...");
        int crossings = 0;
        if (!st)
            st = check_path(files[0], files + 1, file_count - 1, &scene_options, &crossings, &err);
        free(files);
        if (st)
            return fail(&err);
        if (crossings)
            return 1;
        printf("ok\n");
        return 0;
    }
    if (!st && file_count != 1)
        st = icg_error_set(&err, ICG_ERR_INPUT, "give exactly one key view file, got %d", file_count);
    if (!st && (opt.frames > 0) == (opt.speed > 0))
        st = icg_error_set(&err, ICG_ERR_INPUT, "give one of --frames N and --speed V");
    if (!st)
        st = icg_path_check_writable(out, "-o", &err);
    icg_view *keys = NULL, *frames = NULL;
    int key_count = 0, frame_count = 0;
    if (!st)
        st = icg_view_file_all(files[0], &keys, &key_count, &err);
    if (!st) {
        st = icg_path_make(keys, key_count, &opt, &frames, &frame_count, &err);
        if (st)
            st = icg_error_prefix(&err, "%s: ", files[0]);
    }
    if (!st)
        st = write_path(frames, frame_count, out, &err);
    free(keys);
    free(frames);
    free(files);
    return st ? fail(&err) : 0;
}
