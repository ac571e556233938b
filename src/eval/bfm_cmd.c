/* bfm_cmd.c: `icgrid bfm`, flicker of one or more series of frames. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/atomicfile.h"
#include "base/number.h"
#include "base/path.h"
#include "eval.h"

#define MAX_SERIES 16

static void usage(FILE *fp)
{
    fprintf(fp,
            "usage: icgrid bfm [options] FRAMES...\n"
            "       icgrid bfm [options] --series NAME=DIR_OR_GLOB [--series ...]\n\n"
            "Flicker of an animation: per frame t, B_t is the mean luminance over the region\n"
            "and BFM_t = |B_t - B_{t-1}| (the Brightness Flickering Metric). Per K x K tile the\n"
            "same gives the tile BFM, and the flicker index |B_{t+1} - 2 B_t + B_{t-1}|, which\n"
            "cancels the smooth change a moving camera causes and keeps flicker. Frames are\n"
            "images of one size, OpenEXR files or Radiance pictures (rpict's .hdr or .pic),\n"
            "also mixed, sorted by the frame number in their names.\n\n"
            "options:\n"
            "  --region X0 Y0 X1 Y1   only pixels x in [X0, X1), y in [Y0, Y1), y = 0 the top row\n"
            "  --mask M.exr           only pixels where M's luminance is above 0.5 (OpenEXR or Radiance)\n"
            "  --tiles K              tile size for the tile BFM and the flicker index (default 16)\n"
            "  --heatmap F.png        the tile BFM as a heat map (F-NAME.png for each of several series)\n"
            "  --index                also print the flicker index of every frame\n"
            "  --csv F.csv            per frame: series, frame, file, B_t, BFM_t, tile BFM, flicker index\n"
            "  --plot F.png           BFM against frame, one line a series (gnuplot)\n"
            "  --index-plot F.png     the flicker index against frame (each frame's mean over its tiles)\n"
            "  --series NAME=WHERE    a series of frames: a folder (its .exr, .hdr and .pic files) or a glob\n"
            "  -h, --help             this help\n");
}

typedef struct {
    const char *name;
    char **files;
    int count;
    bool owned;            /* files came from icg_frames_expand */
    icg_flicker_series s;
    double *bfm;
    double *numbers;       /* frame number of BFM_t, t = 1..count-1, for plots */
    icg_flicker_stats st;
} series;

typedef struct {
    icg_flicker_options opt;
    const char *heatmap, *csv, *plot, *index_plot;
    bool index;
    series list[MAX_SERIES];
    int count;
} bfm_args;

static icg_status parse_args(bfm_args *a, int argc, char **argv, bool *help, icg_error *err)
{
    static const char *frames_name = "frames";
    memset(a, 0, sizeof *a);
    a->opt.tile = 16;
    char **positional = calloc((size_t)argc, sizeof *positional);
    if (!positional)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    int np = 0;
    icg_status st = ICG_OK;
    for (int i = 1; i < argc && !st; i++) {
        const char *o = argv[i];
        int left = argc - i - 1;
        if (!strcmp(o, "-h") || !strcmp(o, "--help")) {
            *help = true;
        } else if (!strcmp(o, "--region")) {
            st = icg_region_parse(argv + i + 1, left, &a->opt.region, err);
            a->opt.has_region = true;
            i += 4;
        } else if (!strcmp(o, "--index")) {
            a->index = true;
        } else if (left < 1 && (!strcmp(o, "--mask") || !strcmp(o, "--tiles") || !strcmp(o, "--heatmap") ||
                                !strcmp(o, "--csv") || !strcmp(o, "--plot") || !strcmp(o, "--index-plot") ||
                                !strcmp(o, "--series"))) {
            st = icg_error_set(err, ICG_ERR_INPUT, "%s needs a value", o);
        } else if (!strcmp(o, "--mask")) {
            a->opt.mask = argv[++i];
        } else if (!strcmp(o, "--tiles")) {
            long tile;
            if (!icg_parse_long(argv[++i], 1, 4096, &tile))
                st = icg_error_set(err, ICG_ERR_INPUT, "--tiles: '%s' is not a tile size from 1 to 4096", argv[i]);
            a->opt.tile = (int)tile;
        } else if (!strcmp(o, "--heatmap")) {
            a->heatmap = argv[++i];
        } else if (!strcmp(o, "--csv")) {
            a->csv = argv[++i];
        } else if (!strcmp(o, "--plot")) {
            a->plot = argv[++i];
        } else if (!strcmp(o, "--index-plot")) {
            a->index_plot = argv[++i];
        } else if (!strcmp(o, "--series")) {
            char *spec = argv[++i], *eq = strchr(spec, '=');
            if (!eq || eq == spec || !eq[1])
                st = icg_error_set(err, ICG_ERR_INPUT, "--series '%s': give NAME=FOLDER or NAME=GLOB", spec);
            else if (a->count == MAX_SERIES)
                st = icg_error_set(err, ICG_ERR_INPUT, "at most %d series", MAX_SERIES);
            else {
                *eq = '\0'; /* argv is ours to cut: NAME and WHERE */
                series *s = &a->list[a->count++];
                s->name = spec;
                s->owned = true;
                st = icg_frames_expand(eq + 1, &s->files, &s->count, err);
                if (st)
                    st = icg_error_prefix(err, "--series %s: ", spec);
            }
        } else if (o[0] == '-' && o[1]) {
            st = icg_error_set(err, ICG_ERR_INPUT, "unknown option '%s' (see icgrid bfm --help)", o);
        } else {
            positional[np++] = argv[i];
        }
    }
    if (!st && np > 0) {
        if (a->count == MAX_SERIES)
            st = icg_error_set(err, ICG_ERR_INPUT, "at most %d series", MAX_SERIES);
        else {
            series *s = &a->list[a->count++];
            s->name = frames_name;
            s->files = positional;
            s->count = np;
            positional = NULL;
            st = icg_frames_sort((const char **)s->files, s->count, err);
        }
    }
    free(positional);
    return st;
}

static void free_args(bfm_args *a)
{
    for (int i = 0; i < a->count; i++) {
        series *s = &a->list[i];
        if (s->owned)
            icg_frames_free(s->files, s->count);
        else
            free(s->files);
        icg_flicker_series_free(&s->s);
        free(s->bfm);
        free(s->numbers);
    }
}

static void print_summary(const bfm_args *a, const series *s)
{
    const icg_flicker_stats *st = &s->st;
    int counted = 0;
    for (int j = 0; j < s->s.tiles_x * s->s.tiles_y; j++)
        counted += s->s.tile_pixels[j] > 0;
    printf("series %s: %d frames (%s .. %s), %dx%d", s->name, s->count, s->files[0], s->files[s->count - 1],
           s->s.width, s->s.height);
    if (a->opt.has_region)
        printf(", region %d %d %d %d", a->opt.region.x0, a->opt.region.y0, a->opt.region.x1, a->opt.region.y1);
    if (a->opt.mask)
        printf(", mask %s", a->opt.mask);
    printf(", %d tiles of %dx%d\n", counted, a->opt.tile, a->opt.tile);
    printf("  brightness     mean %.6e\n", st->mean_brightness);
    printf("  BFM            mean %.6e  max %.6e  p95 %.6e\n", st->bfm.mean, st->bfm.max, st->bfm.p95);
    printf("  tile BFM       mean %.6e  max %.6e  p95 %.6e\n", st->tile_bfm.mean, st->tile_bfm.max, st->tile_bfm.p95);
    printf("  flicker index  mean %.6e  max %.6e  p95 %.6e\n", st->index.mean, st->index.max, st->index.p95);
    printf("  relative index mean %.6e  max %.6e  p95 %.6e  (over mean brightness)\n", st->index_relative.mean,
           st->index_relative.max, st->index_relative.p95);
}

/* Means over the counted tiles at frame t: of |first| and |second| differences. */
static void tile_means_at(const icg_flicker_series *s, int t, double *first, double *second)
{
    int tiles = s->tiles_x * s->tiles_y, n = 0;
    *first = *second = 0;
    for (int j = 0; j < tiles; j++) {
        if (!s->tile_pixels[j])
            continue;
        const double *m = s->tile_mean + j;
        double now = m[(size_t)t * tiles], before = m[(size_t)(t - 1) * tiles];
        *first += fabs(now - before);
        if (t + 1 < s->frames)
            *second += fabs(m[(size_t)(t + 1) * tiles] - 2 * now + before);
        n++;
    }
    *first /= n;
    *second /= n;
}

static void print_index(const series *s)
{
    printf("flicker index of series %s, per frame (mean over tiles):\n", s->name);
    for (int t = 1; t + 1 < s->count; t++) {
        double first, second;
        tile_means_at(&s->s, t, &first, &second);
        long number = icg_frame_number(s->files[t]);
        printf("  %ld %s %.6e\n", number >= 0 ? number : t, s->files[t], second);
    }
}

static icg_status write_csv(const bfm_args *a, icg_atomic_group *outputs, icg_error *err)
{
    icg_atomic_file *out;
    icg_status st = icg_atomic_group_open(outputs, a->csv, &out, err);
    if (st)
        return st;
    FILE *fp = out->fp; /* write errors show when the group is committed */
    fprintf(fp, "series,frame,file,brightness,bfm,tile_bfm,flicker_index\n");
    for (int i = 0; i < a->count; i++) {
        const series *s = &a->list[i];
        for (int t = 0; t < s->count; t++) {
            long number = icg_frame_number(s->files[t]);
            fprintf(fp, "%s,%ld,%s,%.9g,", s->name, number >= 0 ? number : t, s->files[t], s->s.brightness[t]);
            if (t == 0) {
                fprintf(fp, ",,\n");
                continue;
            }
            double first, second;
            tile_means_at(&s->s, t, &first, &second);
            fprintf(fp, "%.9g,%.9g,", s->bfm[t - 1], first);
            if (t + 1 < s->count)
                fprintf(fp, "%.9g", second);
            fprintf(fp, "\n");
        }
    }
    return ICG_OK;
}

/* Each frame's flicker index (the mean over its tiles) against frame. */
static icg_status plot_index(const bfm_args *a, icg_atomic_group *outputs, icg_error *err)
{
    icg_plot_series ps[MAX_SERIES];
    double *values[MAX_SERIES] = {0};
    icg_status st = ICG_OK;
    for (int i = 0; i < a->count && !st; i++) {
        const series *s = &a->list[i];
        int n = s->count > 2 ? s->count - 2 : 0;
        values[i] = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
        if (!values[i]) {
            st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the index plot");
            break;
        }
        for (int t = 1; t <= n; t++) {
            double first;
            tile_means_at(&s->s, t, &first, &values[i][t - 1]);
        }
        ps[i] = (icg_plot_series){s->name, s->numbers, values[i], n}; /* numbers[t - 1]: frame t */
    }
    icg_atomic_file *out = NULL;
    if (!st)
        st = icg_atomic_group_open(outputs, a->index_plot, &out, err);
    if (!st)
        st = icg_plot_lines_to(ps, a->count, "Flicker index", "|B_j(t+1) - 2 B_jt + B_j(t-1)|, mean over tiles j",
                               out, err);
    for (int i = 0; i < a->count; i++)
        free(values[i]);
    return st;
}

static icg_status write_heatmaps(const bfm_args *a, icg_atomic_group *outputs, icg_error *err)
{
    icg_status st = ICG_OK;
    for (int i = 0; i < a->count && !st; i++) {
        const series *s = &a->list[i];
        char path[ICG_PATH_MAX];
        size_t len = strlen(a->heatmap);
        if (a->count == 1)
            snprintf(path, sizeof path, "%s", a->heatmap);
        else if (len > 4 && !strcmp(a->heatmap + len - 4, ".png"))
            snprintf(path, sizeof path, "%.*s-%s.png", (int)(len - 4), a->heatmap, s->name);
        else
            snprintf(path, sizeof path, "%s-%s.png", a->heatmap, s->name);
        double *map = NULL;
        st = icg_flicker_tile_bfm(&s->s, &map, err);
        int cell = a->opt.tile; /* small images get larger cells, so the map can be read */
        while (s->s.tiles_x * cell < 480 && cell < 256)
            cell *= 2;
        double top = 0;
        for (int j = 0; map && j < s->s.tiles_x * s->s.tiles_y; j++)
            top = isnan(map[j]) ? top : fmax(top, map[j]);
        icg_atomic_file *out = NULL;
        if (!st)
            st = icg_atomic_group_open(outputs, path, &out, err);
        if (!st)
            st = icg_heatmap_write_to(map, s->s.tiles_x, s->s.tiles_y, cell, 0, out, err);
        free(map);
        if (!st)
            fprintf(stderr, "icgrid bfm: tile BFM heat map of %s in %s (brightest: %.3e)\n", s->name, path, top);
    }
    return st;
}

int icg_bfm_command(int argc, char **argv)
{
    icg_error err;
    icg_error_clear(&err);
    bfm_args a;
    bool help = false;
    icg_status st = parse_args(&a, argc, argv, &help, &err);
    if (!st && help) {
        usage(stdout);
        free_args(&a);
        return 0;
    }
    if (!st && a.count == 0)
        st = icg_error_set(&err, ICG_ERR_INPUT, "no frames given (FRAMES... or --series NAME=WHERE)");
    if (!st)
        st = icg_path_check_writable(a.csv, "--csv", &err);
    if (!st)
        st = icg_path_check_writable(a.plot, "--plot", &err);
    if (!st && a.index_plot)
        st = icg_path_check_writable(a.index_plot, "--index-plot", &err);
    if (!st)
        st = icg_path_check_writable(a.heatmap, "--heatmap", &err);
    for (int i = 0; i < a.count && !st; i++) {
        series *s = &a.list[i];
        if (s->count < 2)
            st = icg_error_set(&err, ICG_ERR_INPUT, "series %s has %d frame%s: BFM needs at least 2", s->name,
                               s->count, s->count == 1 ? "" : "s");
        if (!st)
            st = icg_flicker_measure((const char *const *)s->files, s->count, &a.opt, &s->s, &err);
        if (!st && (!(s->bfm = malloc((size_t)s->count * sizeof *s->bfm)) ||
                    !(s->numbers = malloc((size_t)s->count * sizeof *s->numbers))))
            st = icg_error_set(&err, ICG_ERR_NOMEM, "out of memory");
        for (int t = 1; !st && t < s->count; t++) {
            long number = icg_frame_number(s->files[t]);
            s->numbers[t - 1] = number >= 0 ? (double)number : t;
        }
        if (!st)
            st = icg_flicker_stats_compute(&s->s, s->bfm, &s->st, &err);
    }
    for (int i = 0; i < a.count && !st; i++) {
        print_summary(&a, &a.list[i]);
        if (a.index)
            print_index(&a.list[i]);
    }
    /* --csv, the heat maps and the plots are one group: all reach their
     * names or none does. */
    icg_atomic_group outputs;
    icg_atomic_group_init(&outputs);
    if (!st && a.csv)
        st = write_csv(&a, &outputs, &err);
    if (!st && a.heatmap)
        st = write_heatmaps(&a, &outputs, &err);
    if (!st && a.plot) {
        icg_plot_series ps[MAX_SERIES];
        for (int i = 0; i < a.count; i++)
            ps[i] = (icg_plot_series){a.list[i].name, a.list[i].numbers, a.list[i].bfm, a.list[i].count - 1};
        icg_atomic_file *out = NULL;
        st = icg_atomic_group_open(&outputs, a.plot, &out, &err);
        if (!st)
            st = icg_plot_lines_to(ps, a.count, "Brightness Flickering Metric", "BFM_t = |B_t - B_{t-1}|", out,
                                   &err);
    }
    if (!st && a.index_plot)
        st = plot_index(&a, &outputs, &err);
    if (!st)
        st = icg_atomic_group_commit(&outputs, &err);
    else
        icg_atomic_group_abort(&outputs);
    free_args(&a);
    if (st) {
        fprintf(stderr, "icgrid bfm: %s\n", err.message);
        return icg_error_exit_code(st);
    }
    return 0;
}
