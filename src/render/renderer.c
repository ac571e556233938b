/* renderer.c: a frame as 16x16 tiles handed out to threads through an atomic
 * counter; every pixel sample has its own random stream, so the image does
 * not depend on the number of threads or the order of the tiles, as long as
 * no cache record is made: which records a frame makes (and so what later
 * lookups interpolate) depends on the threads' timing, so with records made
 * only -n 1 is reproducible (docs/CACHE.md). Camera rays go to Embree in packets.
 * Pass 1 instead hands out chunks of a pixel order and stops when told. */
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "base/progress.h"
#include "direct.h"
#include "integrator.h"

#define TILE 16

typedef struct {
    const icg_integrator *in;
    const icg_view *view;
    int width, height, tiles_x, tile_count;
    atomic_int next_tile;
    icg_image *img;
    float *depth, *normal, *albedo;
    icg_progress progress;
    icg_ray_counts *counts;   /* one per thread */
    icg_error *errors;        /* one per thread */
    icg_direct_scratch **scratch; /* one per thread */
    icg_cal_state **cal;          /* one per thread: the patterns' evaluation (NULLs without patterns) */
    icg_level_stats **cache_counts; /* one array of -ab per thread, handed to the cache after each unit */
    atomic_int failed;        /* a thread failed: the others stop */
    const icg_pixel_schedule *schedule; /* pass 1: pixels in this order, or NULL: tiles */
    atomic_int stopped;       /* the schedule's stop rule fired */
    atomic_uint_fast64_t pixels_done;
} frame_job;

typedef struct {
    frame_job *job;
    int index;
} worker_arg;

void icg_render_options_default(icg_render_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->ambient_bounces = 0;
    opt->max_reflections = 8;
    opt->min_weight = 1e-3f;
    opt->spec_jitter = 1.0f;
    opt->spec_threshold = 0.15f;
    opt->samples_per_pixel = 1;
    opt->pixel_jitter = 1.0f;
    opt->coarse_shadows = true;
    opt->source_subdivision = 0.25f;
    opt->camera_subdivision = 0.01f;
    opt->source_jitter = 1.0f;
    opt->source_threshold = 0.05f;
    opt->source_certainty = 0.5f;
    opt->direct_relays = 1;
    opt->direct_pretest = 512;
}

/* Image-plane position of sample s of pixel (px, py): stratified when spp is
 * a square, uniformly jittered otherwise, then drawn towards the pixel's
 * centre by -pj (0: every sample at the centre, as rpict -pj 0 does). One
 * sample is at the centre. y runs up in view coordinates. */
static void sample_position(int px, int py, int s, int spp, int strata, float pj, icg_rng *rng, int w, int h,
                            double *x, double *y)
{
    double jx = icg_rng_float(rng), jy = icg_rng_float(rng);
    if (strata > 1 && strata * strata == spp) {
        jx = (s % strata + jx) / strata;
        jy = (s / strata + jy) / strata;
    }
    if (spp == 1)
        jx = jy = 0.5;
    jx = 0.5 + pj * (jx - 0.5);
    jy = 0.5 + pj * (jy - 0.5);
    *x = (px + jx) / w;
    *y = 1.0 - (py + jy) / h;
}

/* All samples of pixel (px, py): how many of them had a camera ray (a
 * fisheye has none outside its circle: those samples are black, trace
 * nothing and count no ray), or -1 when the integrator failed. */
static int render_pixel(frame_job *job, int px, int py, int thread)
{
    icg_ray_counts *counts = &job->counts[thread];
    const icg_render_options *opt = job->in->opt;
    int spp = opt->samples_per_pixel, strata = (int)lround(sqrt((double)spp)), rays = 0;
    uint64_t pixel = (uint64_t)py * (uint64_t)job->width + (uint64_t)px;
    double sum[3] = {0, 0, 0}, depth = 0, nsum[3] = {0, 0, 0}, asum[3] = {0, 0, 0};
    for (int s0 = 0; s0 < spp; s0 += ICG_PACKET) {
        int m = spp - s0 < ICG_PACKET ? spp - s0 : ICG_PACKET, n = 0;
        icg_path paths[ICG_PACKET];
        float org[ICG_PACKET][3], dir[ICG_PACKET][3], tmax[ICG_PACKET];
        for (int j = 0; j < m; j++) {
            int i = n;
            paths[i].counts = counts;
            paths[i].err = &job->errors[thread];
            paths[i].failed = false;
            paths[i].scratch = job->scratch[thread];
            paths[i].cal = job->cal[thread];
            paths[i].cache_counts = job->cache_counts[thread];
            /* sample s of every pixel uses the same fixed light positions */
            paths[i].pattern = (uint32_t)icg_hash_mix(opt->seed * 0x9e3779b97f4a7c15ULL + (uint64_t)(s0 + j));
            icg_rng_seed_sample(&paths[i].rng, opt->seed, pixel, (uint64_t)(s0 + j));
            double x, y, o[3], d[3], t;
            sample_position(px, py, s0 + j, spp, strata, opt->pixel_jitter, &paths[i].rng, job->width, job->height, &x, &y);
            if (!icg_view_ray(job->view, x, y, o, d, &t))
                continue; /* no ray: a black sample */
            for (int k = 0; k < 3; k++) {
                org[i][k] = (float)o[k];
                dir[i][k] = (float)d[k];
            }
            tmax[i] = (float)t;
            n++;
        }
        rays += n;
        if (n == 0)
            continue;
        icg_hit hits[ICG_PACKET];
        bool found[ICG_PACKET];
        if (n > 1)
            icg_scene_intersect_packet(job->in->scene, n, (const float(*)[3])org, (const float(*)[3])dir, 0,
                                       INFINITY, hits, found);
        else
            found[0] = icg_scene_intersect(job->in->scene, org[0], dir[0], 0, tmax[0], &hits[0]);
        for (int i = 0; i < n; i++) {
            float rad[3];
            icg_first_hit first;
            /* a hit beyond the aft clipping plane (-va) is no hit */
            icg_integrator_camera(job->in, &paths[i], org[i], dir[i], found[i] ? &hits[i] : NULL, tmax[i], rad,
                                  opt->aovs ? &first : NULL);
            if (paths[i].failed) {
                atomic_store(&job->failed, 1);
                return -1;
            }
            for (int k = 0; k < 3; k++)
                sum[k] += isfinite(rad[k]) ? rad[k] : 0.0;
            if (opt->aovs) {
                depth += first.depth;
                for (int k = 0; k < 3; k++) {
                    nsum[k] += first.normal[k];
                    asum[k] += first.albedo[k];
                }
            }
        }
    }
    float *out = job->img->rgb + 3 * pixel;
    for (int k = 0; k < 3; k++)
        out[k] = (float)(sum[k] / spp);
    if (job->depth)
        job->depth[pixel] = (float)(depth / spp);
    for (int k = 0; k < 3; k++) {
        if (job->normal)
            job->normal[3 * pixel + k] = (float)(nsum[k] / spp);
        if (job->albedo)
            job->albedo[3 * pixel + k] = (float)(asum[k] / spp);
    }
    return rays;
}

/* The thread's cache hits and misses so far, into the cache's counters. */
static void hand_over_counts(frame_job *job, int thread)
{
    if (job->in->cache)
        icg_cache_add_stats(job->in->cache, job->cache_counts[thread]);
}

static void render_tile(frame_job *job, int tile, int thread)
{
    int tx = tile % job->tiles_x, ty = tile / job->tiles_x;
    int x0 = tx * TILE, y0 = ty * TILE;
    int x1 = x0 + TILE < job->width ? x0 + TILE : job->width;
    int y1 = y0 + TILE < job->height ? y0 + TILE : job->height;
    for (int py = y0; py < y1; py++)
        for (int px = x0; px < x1; px++)
            if (render_pixel(job, px, py, thread) < 0)
                return;
    hand_over_counts(job, thread);
    icg_progress_add(&job->progress, (uint64_t)(x1 - x0) * (uint64_t)(y1 - y0));
}

/* Chunk `unit` of the pixel order; then the stop rule, on the pixels done. */
static void render_chunk(frame_job *job, int unit, int thread)
{
    const icg_pixel_schedule *sc = job->schedule;
    uint32_t begin = (uint32_t)unit * sc->chunk, end = begin + sc->chunk < sc->count ? begin + sc->chunk : sc->count;
    uint64_t seen = 0; /* pixels with a camera ray: the stop rule counts those */
    for (uint32_t i = begin; i < end; i++) {
        uint32_t p = sc->order[i];
        int rays = render_pixel(job, (int)(p % (uint32_t)job->width), (int)(p / (uint32_t)job->width), thread);
        if (rays < 0)
            return;
        seen += rays > 0;
        if (sc->traced)
            sc->traced[p] = 1;
    }
    hand_over_counts(job, thread); /* the stop rule reads the cache's counters */
    uint64_t done = atomic_fetch_add(&job->pixels_done, seen) + seen;
    icg_progress_add(&job->progress, end - begin);
    if (sc->stop && sc->stop(sc->user, done))
        atomic_store(&job->stopped, 1);
}

/* The next unit of work (tile or chunk), or -1 when there is none. */
static int next_unit(frame_job *job)
{
    if (atomic_load(&job->failed) || atomic_load(&job->stopped))
        return -1;
    int unit = atomic_fetch_add(&job->next_tile, 1);
    return unit < job->tile_count ? unit : -1;
}

static void render_unit(frame_job *job, int unit, int thread)
{
    if (job->schedule)
        render_chunk(job, unit, thread);
    else
        render_tile(job, unit, thread);
}


static void *worker(void *arg)
{
    worker_arg *w = arg;
    frame_job *job = w->job;
    for (int unit; (unit = next_unit(job)) >= 0;)
        render_unit(job, unit, w->index);
    return NULL;
}

static void free_job(frame_job *job, int threads)
{
    for (int t = 0; job->scratch && t < threads; t++)
        icg_direct_scratch_free(job->scratch[t]);
    for (int t = 0; job->cache_counts && t < threads; t++)
        free(job->cache_counts[t]);
    for (int t = 0; job->cal && t < threads; t++)
        icg_cal_state_free(job->cal[t]);
    free(job->cal);
    free(job->cache_counts);
    free(job->scratch);
    free(job->counts);
    free(job->errors);
}

static int core_count(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

icg_status icg_render_frame(const icg_scene *scene, const icg_view *view, int width, int height,
                            const icg_render_options *opt, icg_image *img, icg_render_stats *stats,
                            icg_error *err)
{
    return icg_render_scheduled(scene, view, width, height, opt, NULL, img, stats, err);
}

icg_status icg_render_scheduled(const icg_scene *scene, const icg_view *view, int width, int height,
                                const icg_render_options *opt, const icg_pixel_schedule *schedule, icg_image *img,
                                icg_render_stats *stats, icg_error *err)
{
    double start = icg_now();
    memset(img, 0, sizeof *img);
    icg_status st = icg_image_init(img, width, height, err);
    if (st)
        return st;
    frame_job job;
    memset(&job, 0, sizeof job);
    if (!st && (opt->aovs & ICG_AOV_DEPTH))
        st = icg_image_add_layer(img, "depth", 1, &job.depth, err);
    if (!st && (opt->aovs & ICG_AOV_NORMAL))
        st = icg_image_add_layer(img, "normal", 3, &job.normal, err);
    if (!st && (opt->aovs & ICG_AOV_ALBEDO))
        st = icg_image_add_layer(img, "albedo", 3, &job.albedo, err);
    if (st) {
        icg_image_free(img);
        return st;
    }
    icg_integrator in;
    icg_integrator_init(&in, scene, opt);
    icg_virtual *virtuals = NULL;
    if ((st = icg_virtuals_build(&in, &virtuals, &in.virtual_count, err))) {
        icg_image_free(img);
        return st;
    }
    in.virtuals = virtuals;
    job.in = &in;
    job.view = view;
    job.width = width;
    job.height = height;
    job.img = img;
    job.tiles_x = (width + TILE - 1) / TILE;
    job.tile_count = job.tiles_x * ((height + TILE - 1) / TILE);
    job.schedule = schedule;
    atomic_store(&job.stopped, 0);
    atomic_store(&job.pixels_done, 0);
    if (schedule) {
        if (!(schedule->chunk > 0)) {
            free(virtuals);
            icg_image_free(img);
            return icg_error_set(err, ICG_ERR_INPUT, "a pixel schedule needs chunks of at least one pixel");
        }
        job.tile_count = (int)((schedule->count + schedule->chunk - 1) / schedule->chunk);
    }
    atomic_store(&job.next_tile, 0);
    int threads = opt->threads > 0 ? opt->threads : core_count();
    if (threads > job.tile_count)
        threads = job.tile_count;
    job.counts = aligned_alloc(64, (size_t)threads * sizeof *job.counts);
    if (job.counts)
        memset(job.counts, 0, (size_t)threads * sizeof *job.counts);
    job.errors = calloc((size_t)threads, sizeof *job.errors);
    job.scratch = calloc((size_t)threads, sizeof *job.scratch);
    job.cal = calloc((size_t)threads, sizeof *job.cal);
    job.cache_counts = calloc((size_t)threads, sizeof *job.cache_counts);
    atomic_store(&job.failed, 0);
    pthread_t *tids = calloc((size_t)threads, sizeof *tids);
    worker_arg *args = calloc((size_t)threads, sizeof *args);
    st = !job.counts || !job.errors || !job.scratch || !job.cal || !job.cache_counts || !tids || !args
             ? icg_error_set(err, ICG_ERR_NOMEM, "out of memory")
             : ICG_OK;
    for (int t = 0; t < threads && !st; t++) {
        st = icg_direct_scratch_create(&job.scratch[t], in.light_count + in.virtual_count, err);
        if (!st)
            st = icg_scene_cal_state_create(scene, &job.cal[t], err);
        /* a cache line of its own for each thread's counters */
        size_t bytes = ((size_t)(opt->ambient_bounces + 1) * sizeof(icg_level_stats) + 63) / 64 * 64;
        if (!st && !(job.cache_counts[t] = aligned_alloc(64, bytes)))
            st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
        if (!st)
            memset(job.cache_counts[t], 0, bytes);
    }
    if (st) {
        free_job(&job, threads);
        free(tids);
        free(args);
        free(virtuals);
        icg_image_free(img);
        return st;
    }
    icg_progress_start(&job.progress, schedule ? "pass 1" : "render",
                       schedule ? schedule->count : (uint64_t)width * (uint64_t)height, opt->quiet);
    int started = 0;
    for (int t = 1; t < threads; t++) {
        args[t] = (worker_arg){&job, t};
        if (pthread_create(&tids[t], NULL, worker, &args[t]) != 0)
            break; /* fewer threads: the tiles still all get done */
        started = t;
    }
    /* the calling thread works too, and draws the progress bar between tiles */
    args[0] = (worker_arg){&job, 0};
    for (int unit; (unit = next_unit(&job)) >= 0;) {
        render_unit(&job, unit, 0);
        icg_progress_draw(&job.progress);
    }
    for (int t = 1; t <= started; t++)
        pthread_join(tids[t], NULL);
    icg_progress_finish(&job.progress);
    if (stats) {
        memset(stats, 0, sizeof *stats);
        for (int t = 0; t < threads; t++) {
            stats->camera_rays += job.counts[t].camera;
            stats->shadow_rays += job.counts[t].shadow;
            stats->diffuse_rays += job.counts[t].diffuse;
            stats->specular_rays += job.counts[t].specular;
        }
        stats->threads = started + 1;
        stats->seconds = icg_now() - start;
        stats->pixels = schedule ? atomic_load(&job.pixels_done) : (uint64_t)width * (uint64_t)height;
        stats->stopped = atomic_load(&job.stopped) != 0;
    }
    icg_status st_out = ICG_OK;
    if (atomic_load(&job.failed))
        for (int t = 0; t < threads && !st_out; t++)
            if (job.errors[t].status) {
                st_out = icg_error_set(err, job.errors[t].status, "%s", job.errors[t].message);
                icg_image_free(img);
            }
    free_job(&job, threads);
    free(tids);
    free(args);
    free(virtuals);
    return st_out;
}
