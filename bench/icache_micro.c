/* bench/icache_micro: the cache's own costs with 10^6 records: inserts and
 * lookups per second (one thread and all threads), bytes per record, peak
 * memory. Records are spread over a 10 m cube with radii from 5 cm to 1 m (-aa 0.2). */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "base/progress.h"
#include "icache/icache.h"

#define RECORDS 1000000
#define LOOKUPS 2000000

typedef struct {
    icg_cache *cache;
    int first, count, thread;
    long hits;
} job;

static icg_record make_record(int i)
{
    icg_rng r;
    icg_rng_seed(&r, (uint64_t)i, 5);
    icg_record rec;
    memset(&rec, 0, sizeof rec);
    for (int k = 0; k < 3; k++)
        rec.pos[k] = 10 * icg_rng_float(&r);
    rec.normal[2] = 1;
    rec.irradiance[0] = rec.irradiance[1] = rec.irradiance[2] = 1;
    icg_record_make_round(&rec, 0.05f * powf(20, icg_rng_float(&r))); /* influence 0.01 to 0.2 m at -aa 0.2 */
    return rec;
}

static void *insert_worker(void *arg)
{
    job *j = arg;
    icg_error err;
    for (int i = j->first; i < j->first + j->count; i++) {
        icg_record rec = make_record(i);
        if (icg_cache_insert(j->cache, &rec, &err)) {
            fprintf(stderr, "icache_micro: %s\n", err.message);
            exit(1);
        }
    }
    return NULL;
}

static void *lookup_worker(void *arg)
{
    job *j = arg;
    icg_rng r;
    icg_rng_seed(&r, (uint64_t)j->thread + 77, 6);
    float n[3] = {0, 0, 1}, e[3];
    for (int i = 0; i < j->count; i++) {
        float p[3] = {10 * icg_rng_float(&r), 10 * icg_rng_float(&r), 10 * icg_rng_float(&r)};
        j->hits += icg_cache_lookup(j->cache, 0, p, n, e);
    }
    return NULL;
}

static double run(void *(*fn)(void *), icg_cache *c, int threads, int total, long *hits)
{
    pthread_t tid[64];
    job jobs[64];
    double t0 = icg_now();
    for (int t = 0; t < threads; t++) {
        jobs[t] = (job){c, t * (total / threads), total / threads, t, 0};
        pthread_create(&tid[t], NULL, fn, &jobs[t]);
    }
    for (int t = 0; t < threads; t++)
        pthread_join(tid[t], NULL);
    if (hits)
        for (int t = 0; t < threads; t++)
            *hits += jobs[t].hits;
    return (double)total / (icg_now() - t0);
}

static icg_cache *new_cache(void)
{
    icg_ambient_options opt;
    icg_ambient_options_default(&opt);
    opt.bounces = 1;
    opt.accuracy = 0.2f;
    float lo[3] = {0, 0, 0}, hi[3] = {10, 10, 10};
    icg_cache *c;
    icg_error err;
    if (icg_cache_create(&c, &opt, lo, hi, 0, &err)) {
        fprintf(stderr, "icache_micro: %s\n", err.message);
        exit(1);
    }
    return c;
}

int main(void)
{
    int threads = (int)sysconf(_SC_NPROCESSORS_ONLN);
    if (threads < 1 || threads > 64)
        threads = 1;
    icg_cache *one = new_cache();
    double ins1 = run(insert_worker, one, 1, RECORDS, NULL);
    long hits1 = 0;
    double look1 = run(lookup_worker, one, 1, LOOKUPS, &hits1);
    size_t bytes = icg_cache_memory(one);
    icg_cache *many = new_cache();
    double insn = run(insert_worker, many, threads, RECORDS, NULL);
    long hitsn = 0;
    double lookn = run(lookup_worker, many, threads, LOOKUPS, &hitsn);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("records                 : %d (sizeof(icg_record) = %zu bytes)\n", RECORDS, sizeof(icg_record));
    printf("inserts/s, 1 thread     : %.3g\n", ins1);
    printf("inserts/s, %d threads    : %.3g\n", threads, insn);
    printf("lookups/s, 1 thread     : %.3g (%.1f%% hits)\n", look1, 100.0 * hits1 / LOOKUPS);
    printf("lookups/s, %d threads    : %.3g (%.1f%% hits)\n", threads, lookn, 100.0 * hitsn / LOOKUPS);
    printf("bytes/record (all)      : %.1f (goal: at most 128; a record is linked into up to 27 nodes)\n", (double)bytes / RECORDS);
    printf("peak memory (process)   : %.1f MiB (two caches of 10^6 records)\n", ru.ru_maxrss / 1024.0);
    icg_cache_free(one);
    icg_cache_free(many);
    return 0;
}
