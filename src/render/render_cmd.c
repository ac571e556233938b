/* render_cmd.c: `icgrid render`, the single-frame job, and `icgrid prepass`,
 * the pass-1 job: options (Radiance's names, with long aliases), scene
 * loading, output files and statistics. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "base/number.h"
#include "base/atomicfile.h"
#include "base/input.h"
#include "base/path.h"
#include "base/progress.h"
#include "base/sobol.h"
#include "render.h"

typedef struct {
    const char *name;   /* Radiance's short form, or the only form */
    const char *alias;  /* long alias or NULL */
    int values;         /* how many values follow */
    const char *args;   /* value names for --help */
    const char *help;
    int only;           /* 0: both commands, ONLY_RENDER, ONLY_PREPASS */
} option_info;

enum { ONLY_RENDER = 1, ONLY_PREPASS = 2 };

static const option_info options[] = {
    {"-vf", "--view-file", 1, "FILE", "view file (or picture): every view line applied in order, later options overriding earlier ones, as rpict -vf; with --frame K only line K (a camera path's frame)", 0},
    {"--frame", NULL, 1, "K", "take view line K (0 = first) of the -vf file alone", 0},
    {"-vt{v|l|c|h|a|s}", NULL, 0, "", "view type (Radiance -vt): v perspective (default), l parallel (-vh/-vv in world units), c cylindrical panorama, h hemispherical, a angular and s planispheric fisheye", 0},
    {"-vp", "--view-point", 3, "X Y Z", "view point (Radiance -vp)", 0},
    {"-vd", "--view-dir", 3, "X Y Z", "view direction (Radiance -vd)", 0},
    {"-vu", "--view-up", 3, "X Y Z", "view up vector (Radiance -vu)", 0},
    {"-vh", "--view-horiz", 1, "SIZE", "horizontal view size: degrees, world units for -vtl (Radiance -vh, default 45)", 0},
    {"-vv", "--view-vert", 1, "SIZE", "vertical view size: degrees, world units for -vtl (Radiance -vv, default 45)", 0},
    {"-vs", "--view-shift", 1, "F", "view shift, in image widths (Radiance -vs)", 0},
    {"-vl", "--view-lift", 1, "F", "view lift, in image heights (Radiance -vl)", 0},
    {"-vo", "--view-fore", 1, "D", "fore clipping distance: rays start D along the view direction (Radiance -vo, default 0)", 0},
    {"-va", "--view-aft", 1, "D", "aft clipping distance: nothing is seen beyond D, which is black (Radiance -va, default 0: none)", 0},
    {"-x", "--width", 1, "W", "maximum image width in pixels (rpict -x)", 0},
    {"-y", "--height", 1, "H", "maximum image height in pixels (rpict -y)", 0},
    {"-pa", "--pixel-aspect", 1, "A", "pixel aspect; 0 keeps -x and -y exactly (rpict -pa, default 1)", 0},
    {"-ab", "--ambient-bounces", 1, "N", "diffuse bounces, computed exactly, no weight cut-off (Radiance -ab, default 0)", 0},
    {"-aa", "--ambient-accuracy", 1, "A", "ambient accuracy: the irradiance cache's error limit (Radiance -aa, default 0.1); 0 = brute-force Monte Carlo", 0},
    {"-ar", "--ambient-resolution", 1, "N", "ambient resolution: minimum record radius = scene size / N (Radiance -ar, default 256; 0 = none)", 0},
    {"-ad", "--ambient-divisions", 1, "N", "hemisphere samples of a new cache record (Radiance -ad, default 1024)", 0},
    {"-as", "--ambient-supersamples", 1, "N", "extra samples in a record's divisions of highest variance (Radiance -as, default 512)", 0},
    {"-af", "--ambient-file", 1, "FILE.icc", "cache file read at the start; its new records appended at the end, under a lock, to what other renders wrote meanwhile (Radiance -af)", ONLY_RENDER},
    {"--cache-in", NULL, 1, "FILE.icc", "read-only base cache; new records stay in memory (pass 2 of the pipeline)", 0},
    {"--cache-out", NULL, 1, "FILE.icc", "write the cache (base and new records) at the end", 0},
    {"-av", "--ambient-value", 3, "R G B", "radiance added where the bounces run out (Radiance -av, default 0)", 0},
    {"-lr", "--max-reflections", 1, "N", "reflections along a path: mirror, specular and diffuse; transmissions are free (Radiance -lr, default 8); Radiance's -N (Russian roulette past N) is taken as N, and 0 (no limit) as 100: a random end of a path would be noise that changes from frame to frame, and -lw ends faint branches", 0},
    {"-lw", "--min-weight", 1, "W", "specular branches (mirror, glass, smooth plastic, trans) weighing less than W in the pixel are not traced; diffuse bounces never are (Radiance -lw; default 1e-3)", 0},
    {"-st", "--specular-threshold", 1, "F", "rough lobes of specularity at most F are not sampled: their reflection joins the diffuse part's indirect light (Radiance -st, default 0.15; 0 samples every lobe)", 0},
    {"-ss", "--specular-sampling", 1, "F", "rough lobes: above 1.5 weighted samples, else Radiance's one-sample rule (weight 1, redrawn below the horizon); below 1 the spread scaled by F (Radiance -ss, default 1)", 0},
    {"--spp", "--samples", 1, "N", "jittered samples per pixel (stratified when a square; default 1)", 0},
    {"-pj", "--pixel-jitter", 1, "F", "how far samples spread from the pixel's centre: 1 over the whole pixel, 0 all at the centre (rpict -pj; default 1, one sample at the centre)", 0},
    {"-ds", "--source-subdivision", 1, "F", "cut lights into pieces smaller than F times their distance, one shadow ray each (Radiance -ds, default 0.25; 0 = one piece)", 0},
    {"--camera-ds", NULL, 1, "F", "the same where the camera sees the point, directly or through mirrors and glass, up to 16 x 16 pieces, at positions fixed on the light (default 0.01)", 0},
    {"-dj", "--source-jitter", 1, "F", "sample offset in a piece: 0 its centre (rpict's look), 1 anywhere (Radiance -dj, default 1)", 0},
    {"-dt", "--source-threshold", 1, "F", "skip the shadow rays of lights whose potential is below F of what was found (Radiance -dt, default 0.05)", 0},
    {"-dc", "--source-certainty", 1, "F", "-dt looks count^F lights ahead (Radiance -dc, default 0.5)", 0},
    {"-dr", "--direct-relays", 1, "N", "lights seen in planar mirrors light the scene as virtual sources, through up to N mirrors (Radiance -dr, default 1 as rpict; 0: none)", 0},
    {"-dp", "--direct-pretest", 1, "N", "pretest density: virtual sources that none of about N rays per steradian reaches are dropped (Radiance -dp, default 512; 0: keep every one)", 0},
    {"--coarse-shadows", NULL, 1, "0|1", "1: a light whose first 4 x 4 pieces and corners agree is taken as wholly blocked or visible, so only penumbrae trace every piece; 0: trace every piece (references; default 1)", 0},
    {"--allow-commands", NULL, 0, "", "run inline commands of the scene that are not built in (icgrid has xform and Radiance's generators) as programs, without a shell; off by default: scene files cannot run programs", 0},
    {"--max-scene-bytes", NULL, 1, "N", "stop reading the scene past N bytes in all, each file counted every time it is read (an include loop or bomb); default 4294967296 (4 GiB)", 0},
    {"--max-primitives", NULL, 1, "N", "stop reading the scene past N primitives (generators' and octrees' counted; mesh triangles not); default 100000000", 0},
    {"--seed", NULL, 1, "S", "another set of random streams and light positions (default 0)", 0},
    {"-n", "--threads", 1, "N", "threads (default: every core). The image is the same for any N when no cache record is made: brute force (-aa 0 or -ab 0), or a frame whose every lookup a --cache-in cache answers (--stats: records_created 0). When records are made (an empty cache, -af, a pass-2 frame whose lookups miss) which ones, and so the image, depend on the threads' timing: the same run after run only with -n 1", 0},
    {"-o", "--output", 1, "FILE", "output frame: .exr OpenEXR (half RGB, --aov layers), .hdr or .pic Radiance picture (RGBE); prepass: the pixels traced, the rest black, direct light cut at -ds", 0},
    {"--stop-ratio", NULL, 1, "R", "stop when level-0 cache hits reach R x misses (default 10)", ONLY_PREPASS},
    {"--base-rays", NULL, 1, "N", "trace at least N primary rays before the stop rule applies (default 128)", ONLY_PREPASS},
    {"--preview", NULL, 1, "FILE.png", "the traced pixels (the rest dark blue), tone-mapped", ONLY_PREPASS},
    {"--aov", NULL, 1, "LIST", "extra channels: any of depth,normal,albedo", 0},
    {"--png", NULL, 1, "FILE.png", "also write a tone-mapped sRGB preview", 0},
    {"--exposure", NULL, 1, "STOPS", "preview exposure: values are scaled by 2^STOPS (default 0)", 0},
    {"--stats", NULL, 1, "FILE.json", "write the job's statistics (times, rays by kind, peak memory)", 0},
    {"-q", "--quiet", 0, "", "no progress bar (batch jobs)", 0},
    {"-h", "--help", 0, "", "this help", 0},
};
#define OPTION_COUNT ((int)(sizeof options / sizeof options[0]))

static void usage(FILE *fp, bool prepass)
{
    if (prepass)
        fprintf(fp, "usage: icgrid prepass [options] --cache-out SHARD.icc SCENE...\n\n"
                    "Pass 1 of the two-pass pipeline for one keyframe: traces the frame's pixels in\n"
                    "the order of a 2D base-2 Sobol' sequence (scrambled by --seed; 0: none) with\n"
                    "full shading, so records are made at every bounce level, and stops after\n"
                    "--base-rays primary rays as soon as level-0 cache hits reach --stop-ratio x\n"
                    "misses. Writes the records (the shard) to --cache-out. Needs -aa > 0, -ab > 0.\n\noptions:\n");
    else
        fprintf(fp, "usage: icgrid render [options] -o FRAME.exr SCENE...\n\n"
                    "Renders one frame of Radiance-format scene files (.rad; meshes .obj .ply .gltf)\n"
                    "with global illumination: an irradiance cache (-aa > 0) or brute-force Monte\n"
                    "Carlo (-aa 0, the reference).\n\noptions:\n");
    for (int i = 0; i < OPTION_COUNT; i++) {
        if (options[i].only == (prepass ? ONLY_RENDER : ONLY_PREPASS))
            continue;
        char left[64];
        snprintf(left, sizeof left, "%s%s%s %s", options[i].name, options[i].alias ? ", " : "",
                 options[i].alias ? options[i].alias : "", options[i].args);
        fprintf(fp, "  %-34s %s\n", left, options[i].help);
    }
}

static const option_info *find_option(const char *arg, bool prepass)
{
    for (int i = 0; i < OPTION_COUNT; i++)
        if ((!strcmp(arg, options[i].name) || (options[i].alias && !strcmp(arg, options[i].alias))) &&
            options[i].only != (prepass ? ONLY_RENDER : ONLY_PREPASS))
            return &options[i];
    return NULL;
}

typedef struct {
    icg_view view;
    icg_render_options render;
    int xmax, ymax;
    double pixel_aspect;
    const char *output, *png, *stats;
    const char *ambient_file, *cache_in, *cache_out;
    icg_scene_options scene;    /* --allow-commands, --max-scene-bytes, --max-primitives */
    icg_ambient_options ambient;
    bool prepass;               /* icgrid prepass */
    double stop_ratio;          /* --stop-ratio */
    long base_rays;             /* --base-rays */
    const char *preview;        /* --preview */
    double exposure;
    int frame;                  /* --frame K, else 0 */
    bool frame_given;
    const char *view_file;      /* the last -vf without --frame, and its view lines */
    int view_file_lines;
    const char **scenes;
    int scene_count;
    bool help;
} render_args;

static icg_status parse_aovs(const char *list, unsigned *aovs, icg_error *err)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", list);
    *aovs = 0;
    for (char *t = strtok(buf, ","); t; t = strtok(NULL, ",")) {
        if (!strcmp(t, "depth"))
            *aovs |= ICG_AOV_DEPTH;
        else if (!strcmp(t, "normal"))
            *aovs |= ICG_AOV_NORMAL;
        else if (!strcmp(t, "albedo"))
            *aovs |= ICG_AOV_ALBEDO;
        else
            return icg_error_set(err, ICG_ERR_INPUT, "--aov: unknown channel '%s' (use depth, normal, albedo)", t);
    }
    return ICG_OK;
}

static icg_status bad_value(icg_error *err, const char *opt, const char *value, const char *want)
{
    return icg_error_set(err, ICG_ERR_INPUT, "%s: '%s' is not %s", opt, value, want);
}

/* One option with its values at argv[i]; the view options go to the view. */
static icg_status apply_option(render_args *a, const option_info *o, char **argv, icg_error *err)
{
    const char *n = o->name, *v = argv[1];
    long iv;
    double dv;
    if (!strcmp(n, "-x") || !strcmp(n, "-y")) {
        if (!icg_parse_long(v, 1, 65536, &iv))
            return bad_value(err, n, v, "an image size from 1 to 65536");
        *(n[1] == 'x' ? &a->xmax : &a->ymax) = (int)iv;
    } else if (!strcmp(n, "-pa")) {
        if (!icg_parse_double(v, &dv) || dv < 0)
            return bad_value(err, n, v, "a pixel aspect >= 0");
        a->pixel_aspect = dv;
    } else if (!strcmp(n, "-ab")) {
        /* the limits are icache's: a cache file is held to the same ones */
        if (!icg_parse_long(v, 0, ICG_AMBIENT_MAX_BOUNCES, &iv))
            return bad_value(err, n, v, "a bounce count from 0 to 100");
        a->render.ambient_bounces = (int)iv;
    } else if (!strcmp(n, "-aa")) {
        if (!icg_parse_double(v, &dv) || dv < 0 || dv >= 1)
            return bad_value(err, n, v, "an accuracy in [0, 1) (0 = brute force)");
        a->ambient.accuracy = (float)dv;
    } else if (!strcmp(n, "-ar")) {
        if (!icg_parse_long(v, 0, ICG_AMBIENT_MAX_RESOLUTION, &iv))
            return bad_value(err, n, v, "a resolution from 0 to 2^24");
        a->ambient.resolution = (int)iv;
    } else if (!strcmp(n, "-ad")) {
        if (!icg_parse_long(v, 1, ICG_AMBIENT_MAX_DIVISIONS, &iv))
            return bad_value(err, n, v, "a division count from 1 to 2^20");
        a->ambient.divisions = (int)iv;
    } else if (!strcmp(n, "-as")) {
        if (!icg_parse_long(v, 0, ICG_AMBIENT_MAX_SUPERSAMPLES, &iv))
            return bad_value(err, n, v, "a super-sample count from 0 to 2^20");
        a->ambient.supersamples = (int)iv;
    } else if (!strcmp(n, "-af")) {
        a->ambient_file = v;
    } else if (!strcmp(n, "--cache-in")) {
        a->cache_in = v;
    } else if (!strcmp(n, "--cache-out")) {
        a->cache_out = v;
    } else if (!strcmp(n, "-av")) {
        for (int k = 0; k < 3; k++) {
            if (!icg_parse_double(argv[1 + k], &dv) || dv < 0)
                return bad_value(err, n, argv[1 + k], "a non-negative radiance");
            a->render.ambient_value[k] = (float)dv;
        }
    } else if (!strcmp(n, "-lw")) {
        if (!icg_parse_double(v, &dv) || dv < 0 || dv >= 1)
            return bad_value(err, n, v, "a weight in [0, 1)");
        a->render.min_weight = (float)dv;
    } else if (!strcmp(n, "-lr")) {
        if (!icg_parse_long(v, -ICG_AMBIENT_MAX_REFLECTIONS, ICG_AMBIENT_MAX_REFLECTIONS, &iv))
            return bad_value(err, n, v, "a reflection count from -1000 to 1000");
        a->render.max_reflections = iv == 0 ? 100 : (int)labs(iv);
    } else if (!strcmp(n, "-st")) {
        if (!icg_parse_double(v, &dv) || dv < 0 || dv > 1)
            return bad_value(err, n, v, "a fraction from 0 to 1");
        a->render.spec_threshold = (float)dv;
    } else if (!strcmp(n, "-ss")) {
        if (!icg_parse_double(v, &dv) || dv < 0 || dv > 1000)
            return bad_value(err, n, v, "a number from 0 to 1000");
        a->render.spec_jitter = (float)dv;
    } else if (!strcmp(n, "--spp")) {
        if (!icg_parse_long(v, 1, 1 << 20, &iv))
            return bad_value(err, n, v, "a sample count from 1 to 1048576");
        a->render.samples_per_pixel = (int)iv;
    } else if (!strcmp(n, "-dr")) {
        if (!icg_parse_long(v, 0, 4, &iv))
            return bad_value(err, n, v, "a relay count from 0 to 4");
        a->render.direct_relays = (int)iv;
    } else if (!strcmp(n, "-dp")) {
        if (!icg_parse_long(v, 0, 1 << 20, &iv))
            return bad_value(err, n, v, "a pretest density from 0 to 2^20");
        a->render.direct_pretest = (int)iv;
    } else if (!strcmp(n, "--coarse-shadows")) {
        if (!icg_parse_long(v, 0, 1, &iv))
            return bad_value(err, n, v, "0 or 1");
        a->render.coarse_shadows = iv == 1;
    } else if (!strcmp(n, "-pj")) {
        if (!icg_parse_double(v, &dv) || dv < 0 || dv > 1)
            return bad_value(err, n, v, "a fraction from 0 to 1");
        a->render.pixel_jitter = (float)dv;
    } else if (!strcmp(n, "-ds") || !strcmp(n, "--camera-ds") || !strcmp(n, "-dj") || !strcmp(n, "-dt") ||
               !strcmp(n, "-dc")) {
        if (!icg_parse_double(v, &dv) || dv < 0 || dv > 1)
            return bad_value(err, n, v, "a fraction from 0 to 1");
        float *f = !strcmp(n, "-ds")          ? &a->render.source_subdivision
                   : !strcmp(n, "--camera-ds") ? &a->render.camera_subdivision
                   : !strcmp(n, "-dj")         ? &a->render.source_jitter
                   : !strcmp(n, "-dt")         ? &a->render.source_threshold
                                               : &a->render.source_certainty;
        *f = (float)dv;
    } else if (!strcmp(n, "--seed")) {
        if (!icg_parse_long(v, 0, 1L << 30, &iv))
            return bad_value(err, n, v, "a seed from 0 to 2^30");
        a->render.seed = (uint64_t)iv;
    } else if (!strcmp(n, "-n")) {
        if (!icg_parse_long(v, 1, 1024, &iv))
            return bad_value(err, n, v, "a thread count from 1 to 1024");
        a->render.threads = (int)iv;
    } else if (!strcmp(n, "-o")) {
        a->output = v;
    } else if (!strcmp(n, "--png")) {
        a->png = v;
    } else if (!strcmp(n, "--stats")) {
        a->stats = v;
    } else if (!strcmp(n, "--stop-ratio")) {
        if (!icg_parse_double(v, &dv) || dv < 0 || dv > 1e9)
            return bad_value(err, n, v, "a ratio from 0 to 10^9");
        a->stop_ratio = dv;
    } else if (!strcmp(n, "--base-rays")) {
        if (!icg_parse_long(v, 0, 1L << 40, &iv))
            return bad_value(err, n, v, "a ray count from 0");
        a->base_rays = iv;
    } else if (!strcmp(n, "--preview")) {
        a->preview = v;
    } else if (!strcmp(n, "--exposure")) {
        if (!icg_parse_double(v, &dv) || fabs(dv) > 64)
            return bad_value(err, n, v, "an exposure in stops from -64 to 64");
        a->exposure = dv;
    } else if (!strcmp(n, "--aov")) {
        return parse_aovs(v, &a->render.aovs, err);
    } else if (!strcmp(n, "-q")) {
        a->render.quiet = true;
    } else if (!strcmp(n, "--allow-commands")) {
        a->scene.allow_commands = true;
    } else if (!strcmp(n, "--max-scene-bytes") || !strcmp(n, "--max-primitives")) {
        return icg_scene_cap_option(n, v, &a->scene, err);
    } else if (!strcmp(n, "-h")) {
        a->help = true;
    } else if (!strcmp(n, "-vf")) {
        if (a->frame_given)
            return icg_view_file(&a->view, v, a->frame, NULL, err);
        a->view_file = v;
        return icg_view_file(&a->view, v, ICG_VIEW_ALL_LINES, &a->view_file_lines, err);
    }
    return ICG_OK; /* --frame was read before; -v options are applied by the caller */
}

static icg_status parse_args(render_args *a, int argc, char **argv, bool prepass, icg_error *err)
{
    memset(a, 0, sizeof *a);
    a->prepass = prepass;
    a->stop_ratio = 10;
    a->base_rays = 128;
    icg_view_default(&a->view);
    icg_render_options_default(&a->render);
    icg_ambient_options_default(&a->ambient);
    a->xmax = a->ymax = 512; /* rpict's defaults */
    a->pixel_aspect = 1;
    a->scenes = calloc((size_t)argc + 1, sizeof *a->scenes);
    if (!a->scenes)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    /* --frame first: a -vf anywhere on the line takes that frame's view */
    for (int i = 1; i < argc - 1; i++)
        if (!strcmp(argv[i], "--frame")) {
            long iv;
            if (!icg_parse_long(argv[i + 1], 0, 100000000, &iv))
                return bad_value(err, "--frame", argv[i + 1], "a frame index >= 0");
            a->frame = (int)iv;
            a->frame_given = true;
        }
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (arg[0] != '-' || !arg[1]) {
            a->scenes[a->scene_count++] = arg;
            continue;
        }
        const option_info *o = find_option(arg, a->prepass);
        if (!o && !strncmp(arg, "-vt", 3)) {
            icg_status vst;
            int j = 0;
            icg_view_option(&a->view, 1, (char **)&argv[i], &j, err, &vst);
            if (vst)
                return vst;
            continue;
        }
        if (!o)
            return icg_error_set(err, ICG_ERR_INPUT, "unknown option %s (see icgrid %s --help)", arg,
                                 a->prepass ? "prepass" : "render");
        if (i + o->values >= argc)
            return icg_error_set(err, ICG_ERR_INPUT, "%s needs %d value%s (%s)", arg, o->values,
                                 o->values == 1 ? "" : "s", o->args);
        icg_status st;
        if (!strncmp(o->name, "-v", 2) && strcmp(o->name, "-vf")) {
            char *view_argv[5] = {(char *)o->name, NULL, NULL, NULL, NULL};
            for (int k = 0; k < o->values; k++)
                view_argv[1 + k] = argv[i + 1 + k];
            int j = 0;
            icg_view_option(&a->view, 1 + o->values, view_argv, &j, err, &st);
        } else {
            st = apply_option(a, o, argv + i, err);
        }
        if (st)
            return st;
        i += o->values;
    }
    return ICG_OK;
}

static long peak_memory_bytes(void)
{
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss * 1024L : -1;
}

static void write_cache_stats(FILE *fp, const icg_cache *cache)
{
    if (!cache) {
        fprintf(fp, "  \"cache\": null,\n");
        return;
    }
    const icg_ambient_options *o = icg_cache_options(cache);
    size_t count = icg_cache_count(cache), base = icg_cache_base_count(cache);
    fprintf(fp, "  \"cache\": {\"aa\": %g, \"ar\": %d, \"ad\": %d, \"as\": %d, \"records_base\": %zu, "
                "\"records_created\": %zu, \"bytes\": %zu, \"levels\": [",
            (double)o->accuracy, o->resolution, o->divisions, o->supersamples, base, count - base,
            icg_cache_memory(cache));
    for (int l = 0; l < o->bounces; l++) {
        icg_level_stats ls = icg_cache_level_stats(cache, l);
        uint64_t n = ls.hits + ls.misses;
        fprintf(fp,
                "%s{\"level\": %d, \"hits\": %llu, \"misses\": %llu, \"hit_ratio\": %.6f, "
                "\"visited_per_lookup\": %.3f, \"used_per_lookup\": %.3f}",
                l ? ", " : "", l, (unsigned long long)ls.hits, (unsigned long long)ls.misses,
                n ? (double)ls.hits / (double)n : 0.0, n ? (double)ls.visited / (double)n : 0.0,
                n ? (double)ls.used / (double)n : 0.0);
    }
    fprintf(fp, "]},\n");
}

/* Write errors show when the output is finished (ferror). */
static void write_stats(const render_args *a, const icg_scene *scene, const icg_cache *cache, int w, int h,
                        double load_s, double total_s, const icg_render_stats *rs, FILE *fp)
{
    fprintf(fp, "{\n  \"command\": \"%s\",\n  \"frame\": %d,\n  \"scene_files\": [", a->prepass ? "prepass" : "render",
            a->frame);
    for (int i = 0; i < a->scene_count; i++) {
        fputc('"', fp);
        for (const char *c = a->scenes[i]; *c; c++) /* JSON string escaping */
            if (*c == '"' || *c == '\\')
                fprintf(fp, "\\%c", *c);
            else if ((unsigned char)*c < 0x20)
                fprintf(fp, "\\u%04x", *c);
            else
                fputc(*c, fp);
        fprintf(fp, "\"%s", i + 1 < a->scene_count ? ", " : "");
    }
    uint64_t total = rs->camera_rays + rs->shadow_rays + rs->diffuse_rays + rs->specular_rays;
    fprintf(fp, "],\n  \"scene_hash\": \"%016llx\",\n  \"triangles\": %zu,\n  \"triangles_stored\": %zu,\n"
                "  \"instances\": %d,\n  \"quadrics\": %zu,\n",
            (unsigned long long)icg_scene_hash(scene), icg_scene_triangle_count(scene),
            icg_scene_stored_triangle_count(scene), icg_scene_instance_count(scene), icg_scene_quadric_count(scene));
    fprintf(fp, "  \"width\": %d,\n  \"height\": %d,\n  \"spp\": %d,\n  \"ambient_bounces\": %d,\n  \"threads\": %d,\n",
            w, h, a->render.samples_per_pixel, a->render.ambient_bounces, rs->threads);
    write_cache_stats(fp, cache);
    if (a->prepass) { /* pass 1: how far the Sobol order went and why it stopped */
        icg_level_stats ls = icg_cache_level_stats(cache, 0);
        fprintf(fp, "  \"pixels_traced\": %llu,\n  \"pixels\": %d,\n  \"primary_rays\": %llu,\n"
                    "  \"hits\": %llu,\n  \"misses\": %llu,\n  \"ratio\": %.6g,\n  \"records\": %zu,\n"
                    "  \"stopped\": \"%s\",\n",
                (unsigned long long)rs->pixels, w * h, (unsigned long long)rs->camera_rays,
                (unsigned long long)ls.hits, (unsigned long long)ls.misses,
                ls.misses ? (double)ls.hits / (double)ls.misses : 0.0, icg_cache_count(cache) - icg_cache_base_count(cache),
                rs->stopped ? "ratio reached" : "every pixel traced");
    }
    fprintf(fp, "  \"seconds\": {\"load\": %.6f, \"render\": %.6f, \"total\": %.6f},\n", load_s, rs->seconds, total_s);
    fprintf(fp, "  \"rays\": {\"camera\": %llu, \"shadow\": %llu, \"diffuse\": %llu, \"specular\": %llu, \"total\": %llu},\n",
            (unsigned long long)rs->camera_rays, (unsigned long long)rs->shadow_rays,
            (unsigned long long)rs->diffuse_rays, (unsigned long long)rs->specular_rays, (unsigned long long)total);
    fprintf(fp, "  \"rays_per_second\": %.1f,\n  \"peak_memory_bytes\": %ld\n}\n",
            rs->seconds > 0 ? (double)total / rs->seconds : 0.0, peak_memory_bytes());
}

/* The irradiance cache of a render with -aa > 0 and -ab > 0: empty, or
 * -af's file when it exists, or --cache-in's as the read-only base. */
static icg_status open_cache(render_args *a, const icg_scene *scene, icg_cache **cache, icg_error *err)
{
    *cache = NULL;
    if (a->ambient.accuracy == 0 || a->render.ambient_bounces == 0)
        return ICG_OK;
    a->ambient.bounces = a->render.ambient_bounces;
    a->ambient.max_reflections = a->render.max_reflections;
    memcpy(a->ambient.ambient_value, a->render.ambient_value, sizeof a->ambient.ambient_value);
    float lo[3], hi[3];
    icg_scene_bounds(scene, lo, hi);
    icg_status st = icg_cache_create(cache, &a->ambient, lo, hi, icg_scene_hash(scene), err);
    if (!st && a->cache_in)
        st = icg_cache_read(*cache, a->cache_in, true, err);
    /* -af's records count as the base: the write-back appends only the
     * records made after them (icg_cache_write_back) */
    if (!st && a->ambient_file && access(a->ambient_file, F_OK) == 0)
        st = icg_cache_read(*cache, a->ambient_file, true, err);
    if (st) {
        icg_cache_free(*cache);
        *cache = NULL;
    }
    return st;
}

/* -af at the end: other renders may share the file, so its records as they
 * are now and this render's new ones, under a lock (docs/CACHE.md). */
static icg_status write_back(const render_args *a, const icg_cache *cache, icg_error *err)
{
    icg_cache_append_stats s;
    icg_status st = icg_cache_write_back(cache, a->ambient_file, &s, err);
    if (!st && !a->render.quiet) {
        size_t base = icg_cache_base_count(cache);
        fprintf(stderr, "icgrid render: %s: %" PRIu64 " new records appended to %" PRIu64, a->ambient_file,
                s.appended, s.on_disk);
        if (s.on_disk > base)
            fprintf(stderr, " (%" PRIu64 " added by others since this render read %zu)", s.on_disk - base, base);
        if (s.duplicates)
            fprintf(stderr, ", %" PRIu64 " already there", s.duplicates);
        fprintf(stderr, "\n");
    }
    return st;
}

static int fail(const render_args *a, icg_error *err)
{
    fprintf(stderr, "icgrid %s: %s\n", a->prepass ? "prepass" : "render", err->message);
    return icg_error_exit_code(err->status);
}

/* Pass 1's stop rule (DESIGN.md): after at least --base-rays primary rays,
 * stop as soon as level-0 hits reach --stop-ratio x level-0 misses,
 * counted from the job's start. */
typedef struct {
    const render_args *args;
    icg_cache *cache;
} stop_rule;

static bool stop_now(void *user, uint64_t pixels_done)
{
    const stop_rule *r = user;
    uint64_t rays = pixels_done * (uint64_t)r->args->render.samples_per_pixel;
    if (rays < (uint64_t)r->args->base_rays)
        return false;
    icg_level_stats ls = icg_cache_level_stats(r->cache, 0);
    return (double)ls.hits >= r->args->stop_ratio * (double)ls.misses;
}

/* The traced pixels as rendered, the others dark blue. */
static icg_status write_preview(const render_args *a, const icg_image *img, const unsigned char *traced,
                                icg_atomic_file *af, icg_error *err)
{
    icg_image p;
    icg_status st = icg_image_init(&p, img->width, img->height, err);
    if (st)
        return st;
    double scale = pow(2.0, a->exposure);
    for (size_t i = 0; i < (size_t)img->width * img->height; i++)
        for (int k = 0; k < 3; k++)
            p.rgb[3 * i + k] = traced[i] ? img->rgb[3 * i + k] : (float)((k == 2 ? 0.05 : 0.005) / scale);
    st = icg_image_write_png_to(&p, a->exposure, af, err);
    icg_image_free(&p);
    return st;
}

/* Renders the frame: all of it, or for prepass in Sobol order until the
 * stop rule fires. */
static icg_status render(const render_args *a, const icg_scene *scene, icg_cache *cache, int w, int h,
                         icg_image *img, icg_render_stats *rs, unsigned char **traced, icg_error *err)
{
    if (!a->prepass)
        return icg_render_frame(scene, &a->view, w, h, &a->render, img, rs, err);
    uint32_t *order = NULL;
    icg_status st = icg_sobol_pixel_order(w, h, a->render.seed, &order, err);
    if (!st && !(*traced = calloc((size_t)w * (size_t)h, 1)))
        st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    stop_rule rule = {a, cache};
    /* small chunks: the rule is checked often, and threads stay busy */
    icg_pixel_schedule sc = {order, (uint32_t)w * (uint32_t)h, 16, stop_now, &rule, traced ? *traced : NULL};
    if (!st)
        st = icg_render_scheduled(scene, &a->view, w, h, &a->render, &sc, img, rs, err);
    free(order);
    return st;
}

/* Every output of the job is one group: each is written to its temporary,
 * then all are renamed into place, or none is when any failed, so a job
 * never leaves a frame without the stats or the cache that go with it. */
static icg_status write_outputs(const render_args *a, const icg_scene *scene, const icg_cache *cache, int w, int h,
                                const icg_image *img, const unsigned char *traced, double load_s, double t0,
                                const icg_render_stats *rs, icg_error *err)
{
    size_t bad = 0, n3 = (size_t)w * (size_t)h * 3;
    for (size_t i = 0; i < n3; i++) /* no output rather than a silently wrong one */
        bad += !isfinite(img->rgb[i]);
    if (bad)
        return icg_error_set(err, ICG_ERR_LIB, "the render gave %zu colour values that are not finite numbers; "
                             "nothing was written (a fault of icgrid's: please report it with the scene)", bad);
    icg_atomic_group g;
    icg_atomic_group_init(&g);
    icg_atomic_file *af = NULL;
    icg_status st = ICG_OK;
    if (a->output && !(st = icg_atomic_group_open(&g, a->output, &af, err)))
        st = icg_image_write_to(img, af, err);
    if (!st && a->preview && !(st = icg_atomic_group_open(&g, a->preview, &af, err)))
        st = write_preview(a, img, traced, af, err);
    if (!st && a->png && !(st = icg_atomic_group_open(&g, a->png, &af, err)))
        st = icg_image_write_png_to(img, a->exposure, af, err);
    if (!st && cache && a->cache_out && !(st = icg_atomic_group_open(&g, a->cache_out, &af, err)))
        st = icg_cache_write_to(cache, af, err);
    if (!st && a->stats && !(st = icg_atomic_group_open(&g, a->stats, &af, err)))
        write_stats(a, scene, cache, w, h, load_s, icg_now() - t0, rs, af->fp);
    /* -af is shared with other renders: its new records are merged into it
     * under its lock (write_back), between writing the group's temporaries
     * and renaming them, so a failed write-back leaves no output either */
    if (!st && cache && a->ambient_file)
        st = write_back(a, cache, err);
    if (st) {
        icg_atomic_group_abort(&g);
        return st;
    }
    return icg_atomic_group_commit(&g, err);
}

static int run(int argc, char **argv, bool prepass)
{
    double t0 = icg_now();
    icg_error err;
    icg_error_clear(&err);
    render_args a;
    icg_status st = parse_args(&a, argc, argv, prepass, &err);
    if (!st && a.help) {
        usage(stdout, prepass);
        free(a.scenes);
        return 0;
    }
    if (!st && a.view_file && a.view_file_lines > 1 && !a.render.quiet)
        fprintf(stderr,
                "icgrid %s: %s has %d view lines: all applied in order, as rpict -vf does, so later lines override "
                "earlier ones; --frame K takes line K alone\n",
                prepass ? "prepass" : "render", a.view_file, a.view_file_lines);
    if (!st && !a.output && !prepass)
        st = icg_error_set(&err, ICG_ERR_INPUT, "no output file: give -o FRAME.exr");
    if (!st && prepass && !a.cache_out)
        st = icg_error_set(&err, ICG_ERR_INPUT, "no shard file: give --cache-out SHARD.icc");
    if (!st && prepass && (a.ambient.accuracy == 0 || a.render.ambient_bounces == 0))
        st = icg_error_set(&err, ICG_ERR_INPUT, "pass 1 fills an irradiance cache: it needs -aa > 0 and -ab > 0");
    /* pass 1 keeps the cache, not the picture (a preview): the light the
     * camera sees directly is cut at -ds, not at the frames' finer
     * --camera-ds, which took a tenth of a keyframe for nothing the cache
     * holds (the records are the same) */
    if (prepass)
        a.render.camera_subdivision = a.render.source_subdivision;
    /* Every output is checked before the render (no folder, a writable
     * folder), so a typo costs seconds, not hours. */
    if (!st)
        st = icg_path_check_writable(a.preview, "--preview", &err);
    if (!st && a.scene_count == 0)
        st = icg_error_set(&err, ICG_ERR_INPUT, "no scene files given");
    if (!st)
        st = icg_view_setup(&a.view, &err);
    if (!st)
        st = icg_path_check_writable(a.output, "output", &err);
    if (!st)
        st = icg_image_check_output(a.output, a.render.aovs != 0, &err);
    if (!st)
        st = icg_path_check_writable(a.png, "--png", &err);
    if (!st)
        st = icg_path_check_writable(a.stats, "--stats", &err);
    if (!st)
        st = icg_path_check_writable(a.cache_out, "--cache-out", &err);
    if (!st)
        st = icg_path_check_writable(a.ambient_file, "-af", &err);
    if (!st) /* read after the scene is loaded: a folder or device there is refused now */
        st = icg_input_check(a.cache_in, "cache file", &err);
    if (!st)
        st = icg_input_check(a.ambient_file, "cache file", &err);
    if (!st && a.ambient.accuracy == 0 && (a.cache_in || a.cache_out || a.ambient_file))
        st = icg_error_set(&err, ICG_ERR_INPUT, "-aa 0 renders brute force: it uses no cache (-af, --cache-in, --cache-out)");
    if (!st && a.cache_in && a.ambient_file)
        st = icg_error_set(&err, ICG_ERR_INPUT, "--cache-in (read-only) and -af (read and append) exclude each other");
    if (st) {
        free(a.scenes);
        return fail(&a, &err);
    }
    icg_scene *scene = NULL;
    st = icg_scene_load_with(&scene, a.scenes, a.scene_count, &a.scene, &err);
    double load_s = icg_now() - t0;
    int w = 0, h = 0;
    icg_image img;
    memset(&img, 0, sizeof img);
    icg_render_stats rs;
    memset(&rs, 0, sizeof rs);
    icg_cache *cache = NULL;
    if (!st)
        st = open_cache(&a, scene, &cache, &err);
    a.render.cache = cache;
    unsigned char *traced = NULL;
    if (!st) {
        icg_view_image_size(&a.view, a.xmax, a.ymax, a.pixel_aspect, &w, &h);
        st = render(&a, scene, cache, w, h, &img, &rs, &traced, &err);
    }
    if (!st)
        st = write_outputs(&a, scene, cache, w, h, &img, traced, load_s, t0, &rs, &err);
    free(traced);
    icg_image_free(&img);
    icg_cache_free(cache);
    icg_scene_free(scene);
    free(a.scenes);
    return st ? fail(&a, &err) : 0;
}

int icg_render_command(int argc, char **argv)
{
    return run(argc, argv, false);
}

int icg_prepass_command(int argc, char **argv)
{
    return run(argc, argv, true);
}
