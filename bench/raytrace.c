/* bench/raytrace: on one scene, raw Embree throughput for random incoherent
 * rays (rtcIntersect1, and rtcIntersect8 as the renderer's camera packets),
 * and the renderer's effective rays per second in a brute-force render and
 * in a render with the irradiance cache (one that fills it, then the same
 * frame again from the filled cache, as a pass-2 frame), side by side in one
 * run with the same threads; prints their ratios to raw Embree, and the
 * pass-2 frame's speed-up from one thread to all. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <embree3/rtcore.h>

#include "base/progress.h"
#include "base/rng.h"
#include "icache/icache.h"
#include "render/render.h"
#include "scene/scene.h"

typedef struct {
    RTCScene rtc;
    float lo[3], hi[3];
    long rays;
    int packet;   /* 1 or 8 */
    int seed;
    double hits;
} raw_job;

static void random_ray(icg_rng *r, const float *lo, const float *hi, float o[3], float d[3])
{
    for (int k = 0; k < 3; k++)
        o[k] = lo[k] + (hi[k] - lo[k]) * icg_rng_float(r);
    float z = 1 - 2 * icg_rng_float(r), phi = 6.2831853f * icg_rng_float(r), s = sqrtf(fmaxf(0, 1 - z * z));
    d[0] = s * cosf(phi), d[1] = s * sinf(phi), d[2] = z;
}

static void *raw_worker(void *arg)
{
    raw_job *j = arg;
    icg_rng r;
    icg_rng_seed(&r, (uint64_t)j->seed, 7);
    struct RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    long hits = 0;
    for (long n = 0; n < j->rays; n += j->packet) {
        if (j->packet == 1) {
            struct RTCRayHit rh;
            float o[3], d[3];
            random_ray(&r, j->lo, j->hi, o, d);
            rh.ray.org_x = o[0], rh.ray.org_y = o[1], rh.ray.org_z = o[2];
            rh.ray.dir_x = d[0], rh.ray.dir_y = d[1], rh.ray.dir_z = d[2];
            rh.ray.tnear = 0, rh.ray.tfar = INFINITY, rh.ray.time = 0, rh.ray.mask = ~0u;
            rh.ray.id = 0, rh.ray.flags = 0;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(j->rtc, &ctx, &rh);
            hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        } else {
            _Alignas(32) struct RTCRayHit8 rh;
            _Alignas(32) int valid[8];
            for (int i = 0; i < 8; i++) {
                float o[3], d[3];
                random_ray(&r, j->lo, j->hi, o, d);
                valid[i] = -1;
                rh.ray.org_x[i] = o[0], rh.ray.org_y[i] = o[1], rh.ray.org_z[i] = o[2];
                rh.ray.dir_x[i] = d[0], rh.ray.dir_y[i] = d[1], rh.ray.dir_z[i] = d[2];
                rh.ray.tnear[i] = 0, rh.ray.tfar[i] = INFINITY, rh.ray.time[i] = 0, rh.ray.mask[i] = ~0u;
                rh.ray.id[i] = 0, rh.ray.flags[i] = 0;
                rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
            }
            rtcIntersect8(valid, j->rtc, &ctx, &rh);
            for (int i = 0; i < 8; i++)
                hits += rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
        }
    }
    j->hits = (double)hits;
    return NULL;
}

/* Rays per second of `threads` threads each tracing `rays` random rays. */
static double raw_throughput(const icg_scene *scene, int threads, long rays, int packet)
{
    raw_job jobs[64];
    pthread_t tid[64];
    for (int t = 0; t < threads; t++) {
        memset(&jobs[t], 0, sizeof jobs[t]);
        jobs[t].rtc = icg_scene_embree(scene);
        icg_scene_bounds(scene, jobs[t].lo, jobs[t].hi);
        jobs[t].rays = rays;
        jobs[t].packet = packet;
        jobs[t].seed = t + 1;
    }
    double t0 = icg_now();
    for (int t = 0; t < threads; t++)
        pthread_create(&tid[t], NULL, raw_worker, &jobs[t]);
    for (int t = 0; t < threads; t++)
        pthread_join(tid[t], NULL);
    return (double)rays * threads / (icg_now() - t0);
}

/* One 256 x 256 frame; false on success. */
static bool render(const icg_scene *scene, const icg_view *view, const icg_render_options *opt,
                   icg_render_stats *rs, icg_error *err)
{
    icg_image img;
    if (icg_render_frame(scene, view, 256, 256, opt, &img, rs, err)) {
        fprintf(stderr, "raytrace: %s\n", err->message);
        return true;
    }
    icg_image_free(&img);
    return false;
}

/* The render's effective rays per second: every ray it traced over its wall clock. */
static void report(const char *what, const icg_render_stats *rs, double raw)
{
    uint64_t total = rs->camera_rays + rs->shadow_rays + rs->diffuse_rays + rs->specular_rays;
    double eff = (double)total / rs->seconds;
    printf("%s: %8.2f Mrays/s, ratio to raw rtcIntersect1 %.2f (%llu rays: %llu camera, %llu shadow, "
           "%llu diffuse, %llu specular, %.2f s)\n",
           what, eff / 1e6, eff / raw, (unsigned long long)total, (unsigned long long)rs->camera_rays,
           (unsigned long long)rs->shadow_rays, (unsigned long long)rs->diffuse_rays,
           (unsigned long long)rs->specular_rays, rs->seconds);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: raytrace VIEW.vf SCENE... (run from the repository root by make bench)\n");
        return 2;
    }
    icg_error err;
    icg_view view;
    icg_view_default(&view);
    if (icg_view_file(&view, argv[1], 0, NULL, &err) || icg_view_setup(&view, &err)) {
        fprintf(stderr, "raytrace: %s\n", err.message);
        return 2;
    }
    icg_scene *scene;
    if (icg_scene_load(&scene, (const char *const *)argv + 2, argc - 2, &err)) {
        fprintf(stderr, "raytrace: %s\n", err.message);
        return 2;
    }
    int threads = (int)sysconf(_SC_NPROCESSORS_ONLN);
    if (threads < 1 || threads > 64)
        threads = threads < 1 ? 1 : 64;
    printf("scene: %s ... (%zu triangles, %zu quadrics), %d threads\n", argv[2],
           icg_scene_triangle_count(scene), icg_scene_quadric_count(scene), threads);

    icg_render_options opt;
    icg_render_options_default(&opt);
    opt.ambient_bounces = 2;
    opt.samples_per_pixel = 16;
    opt.quiet = true;
    opt.threads = threads;
    const long rays = 4000000;
    raw_throughput(scene, threads, rays / 10, 1); /* warm up caches and threads */
    double raw1 = raw_throughput(scene, threads, rays, 1);
    double raw8 = raw_throughput(scene, threads, rays, 8);
    icg_render_stats rs;
    if (render(scene, &view, &opt, &rs, &err))
        return 1;
    double raw1b = raw_throughput(scene, threads, rays, 1); /* again, to see the machine's drift */
    double raw = 0.5 * (raw1 + raw1b);
    printf("raw Embree rtcIntersect1, random rays : %8.2f Mrays/s (before %.2f, after %.2f)\n", raw / 1e6,
           raw1 / 1e6, raw1b / 1e6);
    printf("raw Embree rtcIntersect8, random rays : %8.2f Mrays/s\n", raw8 / 1e6);
    report("renderer, 256x256 -ab 2 --spp 16     ", &rs, raw);

    /* the cache: -ab 2 -aa 0.2 -ad 512 -as 128, Radiance's -ar 64 */
    icg_ambient_options amb;
    icg_ambient_options_default(&amb);
    amb.bounces = 2;
    amb.accuracy = 0.2f;
    amb.divisions = 512;
    amb.supersamples = 128;
    amb.resolution = 64;
    amb.max_reflections = opt.max_reflections;
    float lo[3], hi[3];
    icg_scene_bounds(scene, lo, hi);
    if (icg_cache_create(&opt.cache, &amb, lo, hi, icg_scene_hash(scene), &err)) {
        fprintf(stderr, "raytrace: %s\n", err.message);
        return 1;
    }
    icg_render_stats fill, again, one;
    if (render(scene, &view, &opt, &fill, &err) || render(scene, &view, &opt, &again, &err))
        return 1;
    opt.threads = 1;
    if (render(scene, &view, &opt, &one, &err))
        return 1;
    report("cache, filling it (-aa 0.2 -ad 512)  ", &fill, raw);
    report("cache, the same frame from it        ", &again, raw);
    printf("records: %zu; the frame from the cache, 1 thread %.2f s, %d threads %.2f s: %.2fx\n",
           icg_cache_count(opt.cache), one.seconds, threads, again.seconds, one.seconds / again.seconds);
    icg_cache_free(opt.cache);
    icg_scene_free(scene);
    return 0;
}
