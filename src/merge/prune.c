/* prune.c: which merged records are redundant. A record r is pruned when an
 * earlier kept record q of another shard, at the same level, covers it
 * mutually (icg_merge_redundant). Mutual coverage implies |P_q - P_r| <
 * a/2 x R_r (R_r its longer radius), so one FLANN radius search around each record, in a k-d tree of
 * its level's positions, finds every candidate; the criterion itself is then
 * checked exactly. */
#include <float.h>
#include <math.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include <flann/flann.h>

#include "merge_internal.h"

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
    /* each inside the other's ellipse shrunk to half, their normals within
     * half the angle a lookup allows: any point either would serve, the
     * other serves nearly as well */
    double half = 0.5 * accuracy;
    float c = r->normal[0] * q->normal[0] + r->normal[1] * q->normal[1] + r->normal[2] * q->normal[2];
    double angle = c >= 1 ? 0 : c <= 0 ? M_PI : sqrt(2.0 - 2.0 * c);
    return angle < 0.5 * icg_record_max_angle(accuracy) && icg_record_distance(q, r->pos) < half &&
           icg_record_distance(r, q->pos) < half;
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
    struct FLANNParameters p = DEFAULT_FLANN_PARAMETERS;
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

/* One level: records [0, n) in canonical order, at least two shards. */
static icg_status prune_level(const icg_record *rec, const uint32_t *shard, size_t n, float accuracy,
                              unsigned char *keep, icg_progress *progress, icg_error *err)
{
    if (n > INT_MAX)
        return icg_error_set(err, ICG_ERR_NOMEM, "%zu records at one level, more than a FLANN index takes", n);
    float *pos = malloc(3 * n * sizeof *pos);
    if (!pos)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %zu positions", n);
    for (size_t i = 0; i < n; i++)
        memcpy(&pos[3 * i], rec[i].pos, sizeof rec[i].pos);
    struct FLANNParameters params = search_parameters();
    float speedup = 0;
    flann_index_t index = flann_build_index_float(pos, (int)n, 3, &speedup, &params);
    if (!index) {
        free(pos);
        return icg_error_set(err, ICG_ERR_LIB, "FLANN could not build an index of %zu positions", n);
    }
    neighbours nb = {0, NULL, NULL};
    icg_status st = grow(&nb, err);
    const float half = 0.5f * accuracy;
    for (size_t i = 0; i < n && !st; i++) {
        float reach = half * rec[i].radius[1];
        /* never 0: identical positions must still be found */
        float radius2 = reach * reach * SEARCH_SLACK;
        if (!(radius2 >= FLT_MIN))
            radius2 = FLT_MIN;
        int m;
        for (;;) {
            m = flann_radius_search_float(index, &pos[3 * i], nb.found, nb.dist, nb.capacity, radius2, &params);
            if (m < 0) {
                st = icg_error_set(err, ICG_ERR_LIB, "FLANN radius search failed at record %zu of level %u", i,
                                   (unsigned)rec[i].level);
                break;
            }
            if (m < nb.capacity || (st = grow(&nb, err)) != ICG_OK)
                break;
        }
        if (st)
            break;
        for (int k = 0; k < m; k++) {
            size_t q = (size_t)nb.found[k];
            /* only earlier records decided to stay, of another shard */
            if (q >= i || !keep[q] || shard[q] == shard[i])
                continue;
            if (icg_merge_redundant(&rec[i], &rec[q], accuracy)) {
                keep[i] = 0;
                break;
            }
        }
        if (progress && (i & 4095) == 4095) {
            icg_progress_add(progress, 4096);
            icg_progress_draw(progress);
        }
    }
    if (progress && !st)
        icg_progress_add(progress, n & 4095);
    free(nb.found);
    free(nb.dist);
    flann_free_index_float(index, &params);
    free(pos);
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
