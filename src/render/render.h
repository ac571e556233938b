/* render: views (Radiance's -v options and rpict's sizing), the integrator
 * (direct light, specular paths, -ab diffuse bounces by Monte Carlo) and the
 * threaded frame renderer behind `icgrid render`. */
#ifndef ICG_RENDER_H
#define ICG_RENDER_H

#include <stdbool.h>
#include <stdint.h>

#include "base/error.h"
#include "icache/icache.h"
#include "image/image.h"
#include "scene/scene.h"


/* Radiance's view types (-vt letter), src/common/view.h. */
typedef enum {
    ICG_VIEW_PERSPECTIVE = 'v',  /* -vtv */
    ICG_VIEW_PARALLEL = 'l',     /* -vtl: -vh, -vv are sizes in world units */
    ICG_VIEW_CYLINDRICAL = 'c',  /* -vtc: panorama, -vh up to 360 degrees */
    ICG_VIEW_HEMISPHERICAL = 'h',/* -vth: fisheye, image radius = sin(angle) */
    ICG_VIEW_ANGULAR = 'a',      /* -vta: fisheye, image radius = angle */
    ICG_VIEW_PLANISPHERIC = 's'  /* -vts: stereographic fisheye */
} icg_view_type;

typedef struct {
    icg_view_type type;    /* -vt */
    double vp[3];          /* view point, world */
    double vd[3];          /* view direction (not necessarily unit) */
    double vu[3];          /* view up */
    double vh, vv;         /* horizontal and vertical size: degrees (world units for -vtl) */
    double vs, vl;         /* view shift and lift, in image widths/heights */
    double vo, va;         /* fore and aft clipping distances (0: none) */
    /* derived by icg_view_setup, as Radiance's setview() */
    double dir[3];         /* unit view direction */
    double hvec[3], vvec[3]; /* image-plane vectors (scaled as Radiance scales them for the type) */
    double hn2, vn2;       /* squared horizontal and vertical image sizes; aspect = sqrt(vn2 / hn2) */
} icg_view;

/* Radiance's defaults: -vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 45 -vv 45. */
void icg_view_default(icg_view *v);

/* Applies the view option at argv[*i] (advancing *i past its values) and
 * returns 1, or returns 0 if argv[*i] is not a view option (-vf is not:
 * the caller reads view files). A bad view option returns 1 with *st set. */
int icg_view_option(icg_view *v, int argc, char **argv, int *i, icg_error *err, icg_status *st);

/* icg_view_file's frame for rpict's meaning: every view line, in order. */
#define ICG_VIEW_ALL_LINES (-1)

/* Applies a view file's options onto *v. frame >= 0 takes view line `frame`
 * alone (0 = first: a camera path's frame); ICG_VIEW_ALL_LINES applies every
 * view line in order, later options overriding earlier ones, as rpict -vf.
 * View lines start with -v options or a program name ("rpict", "rvu",
 * "rview", "VIEW=", ...; other options on such a line are skipped); other
 * lines are ignored. A file that starts with "#?" (a Radiance picture or
 * header) ends at its first empty line. `frame_count` receives the number
 * of view lines when non-NULL. */
icg_status icg_view_file(icg_view *v, const char *path, int frame, int *frame_count, icg_error *err);

/* Every view of a view file (each from the defaults), set up, in one pass;
 * *views is for the caller to free. */
icg_status icg_view_file_all(const char *path, icg_view **views, int *count, icg_error *err);

/* Checks the view (Radiance's limits for its type) and computes the derived
 * vectors. */
icg_status icg_view_setup(icg_view *v, icg_error *err);

/* rpict's sizing (normaspect): -x and -y are maxima; with pixel_aspect > 0
 * one of them shrinks so pixels have that aspect; with 0 both are kept. */
void icg_view_image_size(const icg_view *v, int xmax, int ymax, double pixel_aspect, int *width, int *height);

/* The ray through image position (x, y) in [0,1]^2, y up (0 = bottom), as
 * Radiance's viewray(): origin (moved forward by -vo), unit direction and
 * *tmax, the distance to the aft clipping plane (-va) or INFINITY. Returns
 * false, with a zero direction, where the view has no ray (outside a
 * fisheye's circle): such pixels are black. */
bool icg_view_ray(const icg_view *v, double x, double y, double org[3], double dir[3], double *tmax);

/* Writes the view as one line of options, e.g. for headers and view files
 * (-vo and -va only when set). */
void icg_view_format(const icg_view *v, char *buf, int size);


/* ---- rendering ---- */

enum { ICG_AOV_DEPTH = 1, ICG_AOV_NORMAL = 2, ICG_AOV_ALBEDO = 4 };

typedef struct {
    int ambient_bounces;        /* -ab: diffuse bounces computed, exactly */
    float ambient_value[3];     /* -av: added where the bounces run out */
    int max_reflections;        /* -lr: reflections along a path (mirror, specular, diffuse), as Radiance
                                   counts them: what goes through a surface is free */
    float min_weight;           /* -lw: specular branches weighing less in the pixel are not traced */
    float spec_threshold;       /* -st: a rough lobe of specularity at most this is not sampled: its
                                   reflection is taken with the diffuse part's indirect light */
    float spec_jitter;          /* -ss: Radiance's specular sampling of rough lobes: above 1.5 the
                                   samples are weighted (W-G-M-D), otherwise Radiance's one-sample
                                   rule (weight 1, redrawn below the horizon); below 1 the lobe's
                                   spread is scaled down (0: the mirror direction) */
    int samples_per_pixel;      /* --spp: jittered (stratified when a square) */
    float pixel_jitter;         /* -pj: 1 spreads samples over the pixel, 0 puts them at its centre */
    /* direct light (docs/RENDERING.md, "Direct light"), Radiance's meanings */
    float source_subdivision;   /* -ds: pieces smaller than this times their distance (0 = one) */
    float camera_subdivision;   /* --camera-ds: the same at camera quality (seen from the camera,
                                   directly or through mirrors and glass), up to 16 x 16 pieces */
    float source_jitter;        /* -dj: sample offset within a piece, 0 = its centre, 1 = anywhere */
    float source_threshold;     /* -dt: lights whose potential is below this fraction are not tested */
    float source_certainty;     /* -dc: how many lights ahead the -dt test looks (count^dc) */
    int direct_relays;          /* -dr: mirrors a light is seen through as a virtual source (rpict: 1) */
    int direct_pretest;         /* -dp: density of the pretest that drops virtual sources no ray reaches
                                   (Radiance's; 0: none) */
    bool coarse_shadows;        /* --coarse-shadows: a light whose 4 x 4 first pieces and corners
                                   agree is taken as wholly blocked or visible (default on) */
    int threads;                /* -n; 0 = every core */
    uint64_t seed;              /* --seed: another set of random streams and light positions */
    unsigned aovs;              /* ICG_AOV_* channels to add */
    icg_cache *cache;           /* irradiance cache (-aa > 0), or NULL for brute force; its
                                   -ab, -av, -lr must be the ones above */
    bool quiet;                 /* -q: no progress bar */
} icg_render_options;

void icg_render_options_default(icg_render_options *opt);

typedef struct {
    uint64_t camera_rays, shadow_rays, diffuse_rays, specular_rays; /* camera: samples with a view ray */
    double seconds;             /* wall clock of the render itself */
    int threads;
    uint64_t pixels;            /* pixels rendered (a schedule's: those with a view ray) */
    bool stopped;               /* a schedule's stop rule ended the render early */
} icg_render_stats;

/* Renders one frame into img (allocated here; the caller frees it). The
 * result depends only on the scene, view, size and options, never on the
 * thread count or scheduling. */
icg_status icg_render_frame(const icg_scene *scene, const icg_view *view, int width, int height,
                            const icg_render_options *opt, icg_image *img, icg_render_stats *stats,
                            icg_error *err);

/* Pass 1: pixels in a given order, handed to threads `chunk` at a time;
 * after each chunk, stop(user, pixels done) may end the render (the pixels
 * under way finish); pixels done counts those with a view ray (not a
 * fisheye's corners, which are black and cost nothing). Pixels not rendered stay black; `traced` (width*height
 * bytes, or NULL) gets a 1 for each pixel rendered. */
typedef struct {
    const uint32_t *order;       /* pixel indices y*width+x */
    uint32_t count, chunk;
    bool (*stop)(void *user, uint64_t pixels_done);
    void *user;
    unsigned char *traced;
} icg_pixel_schedule;

icg_status icg_render_scheduled(const icg_scene *scene, const icg_view *view, int width, int height,
                                const icg_render_options *opt, const icg_pixel_schedule *schedule, icg_image *img,
                                icg_render_stats *stats, icg_error *err);

/* `icgrid render ...` and `icgrid prepass ...`: return the exit status. */
int icg_render_command(int argc, char **argv);
int icg_prepass_command(int argc, char **argv);


/* ---- camera paths (path.c) ---- */

typedef struct {
    int frames;          /* --frames: frames in the path (>= 2), or 0 to use `speed` */
    double speed;        /* --speed: distance between frames when frames is 0 */
    double turn_weight;  /* --turn-weight: scene units one radian of turning counts as (default 0);
                            a path whose key views all stand at one point turns at constant speed */
} icg_path_options;

/* A camera path through the key views: centripetal Catmull-Rom on positions,
 * directions, ups and fields of view, at constant speed (travel plus
 * weighted turning); frame 0 and the last frame are the first and last key.
 * On success *frames (free it) holds *frame_count set-up views. */
icg_status icg_path_make(const icg_view *keys, int key_count, const icg_path_options *opt,
                         icg_view **frames, int *frame_count, icg_error *err);

/* The angle between two directions (not necessarily unit), radians. */
double icg_angle_between(const double a[3], const double b[3]);

/* ---- keyframes (keyframes.c) ---- */

/* What the γ rule saw, per frame i (0 at frame 0): the turn alpha_i
 * (radians), the travel beta_i and the cumulative change C_i. */
typedef struct {
    double *alpha, *beta, *cumulative;   /* count values each */
} icg_keyframe_table;

/* The γ rule (DESIGN.md): n keyframes of `count` frames, in frame order, into
 * picked (room for min(n, count)); *picked_count gets how many. `table` (or
 * NULL) receives the figures. n >= count picks every frame. */
icg_status icg_keyframes_select(const icg_view *frames, int count, int n, int *picked, int *picked_count,
                                icg_keyframe_table *table, icg_error *err);

/* `icgrid keyframes -n N PATH.vf`. */
int icg_keyframes_command(int argc, char **argv);

/* `icgrid path`: makes and checks camera paths. */
int icg_path_command(int argc, char **argv);

#endif
