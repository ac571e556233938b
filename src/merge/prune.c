/* prune.c: which merged records are redundant. A record r is pruned when an
 * earlier kept record q of another shard, at the same level, covers it
 * mutually (icg_merge_redundant). Mutual coverage implies |P_q - P_r| <
 * a/4 x R_r (R_r its longer radius), so one FLANN radius search around
 * each record, in a k-d tree of its level's positions, finds every
 * candidate; the criterion itself is then checked exactly. The searches
 * run on every core. */
#define _GNU_SOURCE /* sched_getaffinity, CPU_COUNT */
#include <float.h>
#include <limits.h>
#include <pthread.h>
#include <sched.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <flann/flann.h>

#include "base/dynlib.h"
#include "merge_internal.h"

/* FLANN, opened when the first merge needs it (base/dynlib.h) */
static struct {
    __typeof__(flann_build_index_float) *build_index;
    __typeof__(flann_radius_search_float) *radius_search;
    __typeof__(flann_free_index_float) *free_index;
    __typeof__(flann_log_verbosity) *log_verbosity;
    const struct FLANNParameters *defaults;
} flann;
static pthread_once_t flann_once = PTHREAD_ONCE_INIT;
static icg_error flann_err;

static void open_flann(void)
{
    static const char *const names[] = {"flann_build_index_float", "flann_radius_search_float",
                                        "flann_free_index_float", "flann_log_verbosity", "DEFAULT_FLANN_PARAMETERS"};
    void *f[5];
    if (icg_dynlib_open(ICG_FLANN_SONAME, "merging caches", names, f, 5, &flann_err))
        return;
    flann.build_index = (__typeof__(flann.build_index))f[0];
    flann.radius_search = (__typeof__(flann.radius_search))f[1];
    flann.free_index = (__typeof__(flann.free_index))f[2];
    flann.log_verbosity = (__typeof__(flann.log_verbosity))f[3];
    flann.defaults = f[4];
}

/* FLANN's squared distances are computed in float: search a little wider
 * and let the exact criterion decide */
#define SEARCH_SLACK 1.001f
/* neighbours asked for at first, doubled whenever a search fills them; FLANN
 * allocates and copies this many on every search, so it starts small */
#define FIRST_CAPACITY 32

bool icg_merge_redundant(const icg_record *r, const icg_record *q, float accuracy)
{
    if (r->level != q->level)
        return false;
    if (icg_merge_record_cmp(r, q) == 0) /* two copies of one estimate, at any accuracy */
        return true;
    /* each inside the other's ellipse shrunk to a quarter, their normals
     * within half the angle a lookup allows: any point either would serve,
     * the other serves nearly as well. A quarter, not a half: the kept
     * record's region misses a crescent of the pruned one's as wide as
     * their distance, where pass 2 then makes records again, on every frame
     * that sees it (docs/CACHE.md, "Merging shards") */
    double quarter = 0.25 * accuracy;
    return icg_normal_angle(r->normal, q->normal) < 0.5 * icg_record_max_angle(accuracy) &&
           icg_record_distance(q, r->pos) < quarter && icg_record_distance(r, q->pos) < quarter;
}

typedef struct {
    int capacity;
    int *found;
    float *dist;
} neighbours;

static icg_status grow(neighbours *nb, icg_error *err)
{
    if (nb->capacity > INT_MAX / 2)
        return icg_error_set(err, ICG_ERR_NOMEM, "too many records at one place for a radius search");
    int capacity = nb->capacity ? 2 * nb->capacity : FIRST_CAPACITY;
    int *found = realloc(nb->found, (size_t)capacity * sizeof *found);
    if (found)
        nb->found = found;
    float *dist = found ? realloc(nb->dist, (size_t)capacity * sizeof *dist) : NULL;
    if (dist)
        nb->dist = dist;
    if (!found || !dist)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %d neighbours", capacity);
    nb->capacity = capacity;
    return ICG_OK;
}

static struct FLANNParameters search_parameters(void)
{
    struct FLANNParameters p = *flann.defaults;
    p.algorithm = FLANN_INDEX_KDTREE_SINGLE; /* one exact k-d tree: the search misses nothing */
    p.leaf_max_size = 10;
    p.checks = FLANN_CHECKS_UNLIMITED;
    p.eps = 0;
    p.sorted = 0;
    p.max_neighbors = -1;
    p.cores = 1;
    p.log_level = FLANN_LOG_NONE;
    p.random_seed = 0; /* 0: FLANN leaves its random state alone */
    return p;
}

/* Phase 1 of a level, one thread's share: for every record of [begin, end),
 * the earlier records of other shards that cover it (icg_merge_redundant),
 * whether or not they will be kept; that is decided in order afterwards. */
typedef struct {
    const icg_record *rec;
    const uint32_t *shard;
    const float *pos;
    flann_index_t index;
    size_t begin, end;
    float accuracy;
    uint32_t *covers;     /* covers[i]: how many earlier records cover record i */
    uint32_t *cover;      /* the covering records, record by record, in order */
    size_t cover_count, cover_capacity;
    icg_progress *progress;
    bool draws;           /* the first thread draws the progress bar */
    icg_status status;
    icg_error err;
} search_job;

static bool add_cover(search_job *j, uint32_t q)
{
    if (j->cover_count == j->cover_capacity) {
        size_t capacity = j->cover_capacity ? 2 * j->cover_capacity : 1024;
        uint32_t *grown = realloc(j->cover, capacity * sizeof *grown);
        if (!grown)
            return false;
        j->cover = grown;
        j->cover_capacity = capacity;
    }
    j->cover[j->cover_count++] = q;
    return true;
}

static void *search_range(void *arg)
{
    search_job *j = arg;
    struct FLANNParameters params = search_parameters();
    neighbours nb = {0, NULL, NULL};
    icg_status st = grow(&nb, &j->err);
    const float quarter = 0.25f * j->accuracy;
    size_t since = 0; /* records since the last progress report */
    for (size_t i = j->begin; i < j->end && !st; i++) {
        float reach = quarter * j->rec[i].radius[1];
        /* never 0: identical positions must still be found */
        float radius2 = reach * reach * SEARCH_SLACK;
        if (!(radius2 >= FLT_MIN))
            radius2 = FLT_MIN;
        int m;
        for (;;) {
            m = flann.radius_search(j->index, (float *)&j->pos[3 * i], nb.found, nb.dist, nb.capacity,
                                          radius2, &params);
            if (m < 0) {
                st = icg_error_set(&j->err, ICG_ERR_LIB, "FLANN radius search failed at record %zu of level %u", i,
                                   (unsigned)j->rec[i].level);
                break;
            }
            if (m < nb.capacity || (st = grow(&nb, &j->err)) != ICG_OK)
                break;
        }
        if (st)
            break;
        uint32_t covers = 0;
        for (int k = 0; k < m && !st; k++) {
            size_t q = (size_t)nb.found[k];
            /* only earlier records, of another shard */
            if (q >= i || j->shard[q] == j->shard[i] || !icg_merge_redundant(&j->rec[i], &j->rec[q], j->accuracy))
                continue;
            if (!add_cover(j, (uint32_t)q))
                st = icg_error_set(&j->err, ICG_ERR_NOMEM, "out of memory for the records that cover others");
            covers++;
        }
        j->covers[i] = covers;
        if (j->progress && ++since == 4096) {
            icg_progress_add(j->progress, since);
            since = 0;
            if (j->draws)
                icg_progress_draw(j->progress);
        }
    }
    if (j->progress && !st)
        icg_progress_add(j->progress, since);
    free(nb.found);
    free(nb.dist);
    j->status = st;
    return NULL;
}

/* Threads for n records: every core this process may run on (its affinity:
 * what taskset or a batch system's cpuset gives it), but no thread with
 * fewer than 4096 records. */
static int search_threads(size_t n)
{
    cpu_set_t set;
    long cores = sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : sysconf(_SC_NPROCESSORS_ONLN);
    size_t t = cores < 1 ? 1 : cores > 64 ? 64 : (size_t)cores;
    if (t > n / 4096 + 1)
        t = n / 4096 + 1;
    return (int)t;
}

/* One level: records [0, n) in canonical order, at least two shards. The
 * radius searches and the criterion run on every core (phase 1); a record
 * is then pruned, in order, when one of its covering records was kept
 * (phase 2), which is what deciding record by record in order gives, so the
 * output does not depend on the threads. */
static icg_status prune_level(const icg_record *rec, const uint32_t *shard, size_t n, float accuracy,
                              unsigned char *keep, icg_progress *progress, icg_error *err)
{
    if (n > INT_MAX)
        return icg_error_set(err, ICG_ERR_NOMEM, "%zu records at one level, more than a FLANN index takes", n);
    pthread_once(&flann_once, open_flann);
    if (flann_err.status) {
        *err = flann_err;
        return flann_err.status;
    }
    float *pos = malloc(3 * n * sizeof *pos);
    uint32_t *covers = malloc(n * sizeof *covers);
    if (!pos || !covers) {
        free(pos);
        free(covers);
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %zu positions", n);
    }
    for (size_t i = 0; i < n; i++)
        memcpy(&pos[3 * i], rec[i].pos, sizeof rec[i].pos);
    struct FLANNParameters params = search_parameters();
    /* FLANN's C API sets its global log level from the parameters in every
     * call: set here, once, before the threads start, every search then
     * writes the value it already has */
    flann.log_verbosity(FLANN_LOG_NONE);
    float speedup = 0;
    flann_index_t index = flann.build_index(pos, (int)n, 3, &speedup, &params);
    if (!index) {
        free(pos);
        free(covers);
        return icg_error_set(err, ICG_ERR_LIB, "FLANN could not build an index of %zu positions", n);
    }
    int threads = search_threads(n);
    search_job jobs[64];
    pthread_t tids[64];
    int started = 0;
    icg_status st = ICG_OK;
    for (int t = 0; t < threads; t++) {
        jobs[t] = (search_job){rec, shard, pos, index, n * (size_t)t / (size_t)threads,
                               n * (size_t)(t + 1) / (size_t)threads, accuracy, covers, NULL, 0, 0, progress,
                               t == 0, ICG_OK, {0}};
    }
    for (int t = 1; t < threads; t++, started++)
        if (pthread_create(&tids[t], NULL, search_range, &jobs[t])) {
            st = icg_error_set(err, ICG_ERR_NOMEM, "cannot start a search thread");
            break;
        }
    if (!st)
        search_range(&jobs[0]);
    for (int t = 1; t <= started; t++)
        pthread_join(tids[t], NULL);
    for (int t = 0; t < threads && !st; t++)
        if (jobs[t].status) {
            *err = jobs[t].err;
            st = jobs[t].status;
        }
    /* phase 2: in order; every covering record is earlier, so decided */
    for (int t = 0; t < threads && !st; t++) {
        const uint32_t *c = jobs[t].cover;
        for (size_t i = jobs[t].begin; i < jobs[t].end; c += covers[i], i++)
            for (uint32_t k = 0; k < covers[i]; k++)
                if (keep[c[k]]) {
                    keep[i] = 0;
                    break;
                }
    }
    for (int t = 0; t < threads; t++)
        free(jobs[t].cover);
    flann.free_index(index, &params);
    free(pos);
    free(covers);
    return st;
}

icg_status icg_merge_prune(const icg_ambient_options *opt, const icg_record *records, const uint32_t *shard,
                           size_t count, unsigned char *keep, icg_progress *progress, icg_error *err)
{
    memset(keep, 1, count);
    for (size_t begin = 0, end; begin < count; begin = end) {
        uint32_t level = records[begin].level;
        bool several_shards = false;
        for (end = begin; end < count && records[end].level == level; end++)
            several_shards |= shard[end] != shard[begin];
        if (!several_shards) { /* nothing to prune within one shard */
            if (progress)
                icg_progress_add(progress, end - begin);
            continue;
        }
        float accuracy = icg_ambient_level_accuracy(opt, (int)level);
        icg_status st = prune_level(records + begin, shard + begin, end - begin, accuracy, keep + begin,
                                    progress, err);
        if (st)
            return st;
    }
    return ICG_OK;
}
