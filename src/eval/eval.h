/* eval: how good and how steady rendered frames are. The Brightness
 * Flickering Metric (thesis Section 5.3.1) over a frame, a rectangle or a
 * mask, per tile, and a flicker index that cancels smooth changes of
 * brightness; differences between two images (RMSE, PSNR); heat maps and
 * plots of them. Behind `icgrid bfm` and `icgrid diff`. */
#ifndef ICG_EVAL_H
#define ICG_EVAL_H

#include <stdbool.h>
#include <stddef.h>

#include "base/error.h"
#include "image/image.h"

/* Pixels x in [x0, x1), y in [y0, y1), y = 0 the top row. */
typedef struct {
    int x0, y0, x1, y1;
} icg_region;

/* ---- frame lists (frames.c) ---- */

/* The frame number in a file name: the last run of digits of the name
 * (not of the folders), frame_0012.exr is 12; -1 without digits. */
long icg_frame_number(const char *path);

/* Sorts frame files by the frame number in their names (the last run of
 * digits of the file name: frame_0012.exr is 12). Refuses names without a
 * number when there are several, and two files of one number. */
icg_status icg_frames_sort(const char **files, int count, icg_error *err);

/* The frames of a series given as a folder (every *.exr, *.hdr and *.pic in
 * it) or a glob pattern, sorted by frame number. *files (each string and the
 * array) is the caller's to free with icg_frames_free. */
icg_status icg_frames_expand(const char *dir_or_glob, char ***files, int *count, icg_error *err);
void icg_frames_free(char **files, int count);

/* ---- flicker (flicker.c) ---- */

typedef struct {
    bool has_region;
    icg_region region;
    const char *mask;     /* mask image (OpenEXR or Radiance): pixels whose luminance is > 0.5 count; or NULL */
    int tile;             /* K of the K x K tiles (default 16) */
} icg_flicker_options;

typedef struct {
    int frames, width, height;
    int tiles_x, tiles_y;  /* tile grid over the whole image */
    double *brightness;    /* B_t: mean luminance over the region or mask, per frame */
    double *tile_mean;     /* [t * tiles + j]: mean luminance of tile j's counted pixels, frame t */
    int *tile_pixels;      /* pixels tile j counts (0: outside the region or mask) */
} icg_flicker_series;

/* Reads every frame (same size, in the order given) and measures B_t and
 * the tiles' means. Frames are read one at a time. */
icg_status icg_flicker_measure(const char *const *files, int count, const icg_flicker_options *opt,
                               icg_flicker_series *s, icg_error *err);
void icg_flicker_series_free(icg_flicker_series *s);

typedef struct {
    double mean, max, p95;
} icg_summary;

/* Mean, maximum and 95th percentile (linear between order statistics). */
icg_summary icg_summarize(const double *values, size_t count);

typedef struct {
    double mean_brightness;   /* mean of B_t */
    icg_summary bfm;          /* BFM_t = |B_t - B_{t-1}|, t >= 1 */
    icg_summary tile_bfm;     /* |B_jt - B_j(t-1)| over counted tiles j and t >= 1 */
    icg_summary index;        /* |B_j(t+1) - 2 B_jt + B_j(t-1)| over counted tiles, 1 <= t <= n-2 */
    icg_summary index_relative; /* the same over mean_brightness */
} icg_flicker_stats;

/* BFM_t (frames - 1 values, t = 1..frames-1) into bfm, and the summaries.
 * The flicker index needs at least 3 frames; with 2 it is 0. */
icg_status icg_flicker_stats_compute(const icg_flicker_series *s, double *bfm, icg_flicker_stats *st,
                                     icg_error *err);

/* Mean tile BFM per tile (tiles_x * tiles_y values, NaN where a tile counts
 * no pixel), for heat maps. */
icg_status icg_flicker_tile_bfm(const icg_flicker_series *s, double **map, icg_error *err);

/* ---- differences (diff.c) ---- */

typedef struct {
    double rmse;            /* of luminance */
    double relative_rmse;   /* rmse over the reference's mean luminance */
    double max_error;       /* largest absolute luminance difference */
    double psnr;            /* dB, peak = the reference's largest luminance; INFINITY when equal */
    double mean_a, mean_b;  /* mean luminances */
    size_t pixels;
} icg_diff_result;

/* Compares image a with reference b over the region (NULL: all), their
 * luminances clamped at `clamp` first when it is above 0 (what a display
 * shows: a tiny overexposed window's aliased edge would otherwise be the
 * whole error). If abs_map is not NULL it receives width*height absolute
 * luminance differences (outside the region: 0). */
icg_status icg_image_diff(const icg_image *a, const icg_image *b, const icg_region *region, double clamp,
                          icg_diff_result *r, float *abs_map, icg_error *err);

/* The four whole numbers X0 Y0 X1 Y1 of --region: words[0..3], of which
 * `count` are there. */
icg_status icg_region_parse(char *const *words, int count, icg_region *r, icg_error *err);

/* Checks a region against an image size; the message names the region. */
icg_status icg_region_check(const icg_region *r, int width, int height, icg_error *err);

/* ---- pictures (heatmap.c, plot.c) ---- */

/* Writes a grid of values as a colour-mapped PNG (dark: low, bright: high,
 * from 0 to `scale`, or to the largest value when scale <= 0), each cell
 * `cell` pixels square; NaN cells are grey. */
icg_status icg_heatmap_write(const double *values, int columns, int rows, int cell, double scale,
                             const char *path, icg_error *err);
icg_status icg_heatmap_write_to(const double *values, int columns, int rows, int cell, double scale,
                                icg_atomic_file *af, icg_error *err);

typedef struct {
    const char *name;
    const double *frames;  /* x: the frame number of each value */
    const double *values;  /* y: BFM_t, the flicker index of frame t, ... */
    int count;
} icg_plot_series;

/* A value against frame, one line a series, as a PNG through gnuplot (the
 * y axis labelled ylabel). */
icg_status icg_plot_lines(const icg_plot_series *series, int count, const char *title, const char *ylabel,
                          const char *path, icg_error *err);
/* The same into an open output (gnuplot writes to its temporary), which the
 * caller commits or aborts. */
icg_status icg_plot_lines_to(const icg_plot_series *series, int count, const char *title, const char *ylabel,
                             icg_atomic_file *af, icg_error *err);

/* `icgrid bfm` and `icgrid diff`. */
int icg_bfm_command(int argc, char **argv);
int icg_diff_command(int argc, char **argv);

#endif
