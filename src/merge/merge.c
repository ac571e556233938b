/* merge.c: the merge of pass-1 shards. Every shard is checked before
 * anything is written: first all headers (cheap: a mismatch among large
 * shards is found before gigabytes are read), then each file whole (sizes,
 * CRC-32, record values). The shards are then numbered by their content, not
 * by their place on the command line, the records sorted into the canonical
 * order, pruned, and written. */
#define _GNU_SOURCE /* qsort_r: glibc declares it only for GNU (POSIX has it since 2024) */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/atomicfile.h"
#include "merge_internal.h"

typedef struct {
    const char *path;
    icg_cache_header header;
    size_t first;  /* its records in the combined array: [first, first + header.record_count) */
    uint32_t rank; /* its place among the shards ordered by content */
} shard_info;

static icg_status merge_records(const icg_ambient_options *opt, const float lo[3], const float hi[3],
                                icg_record *records, uint32_t *shard, size_t count, size_t *kept,
                                icg_progress *progress, double *order_seconds, icg_error *err)
{
    *kept = 0;
    double t0 = icg_now();
    icg_status st = icg_merge_sort(lo, hi, records, shard, count, err);
    if (order_seconds)
        *order_seconds = icg_now() - t0;
    if (st)
        return st;
    unsigned char *keep = malloc(count ? count : 1);
    if (!keep)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %zu records", count);
    st = icg_merge_prune(opt, records, shard, count, keep, progress, err);
    if (!st) {
        size_t w = 0;
        for (size_t i = 0; i < count; i++) {
            if (!keep[i])
                continue;
            records[w] = records[i];
            shard[w] = shard[i];
            w++;
        }
        *kept = w;
    }
    free(keep);
    return st;
}

icg_status icg_merge_records(const icg_ambient_options *opt, const float lo[3], const float hi[3],
                             icg_record *records, uint32_t *shard, size_t count, size_t *kept, icg_error *err)
{
    return merge_records(opt, lo, hi, records, shard, count, kept, NULL, NULL, err);
}

/* ---- validation ---- */

/* The same scene, ambient options and bounds as the first shard. */
static icg_status check_same(const shard_info *first, const shard_info *s, icg_error *err)
{
    const icg_cache_header *a = &first->header, *b = &s->header;
    if (b->scene_hash != a->scene_hash)
        return icg_error_set(err, ICG_ERR_INPUT,
                             "%s: made for another scene than %s (scene hash %016" PRIx64 " in %s, %016" PRIx64
                             " in %s)",
                             s->path, first->path, b->scene_hash, s->path, a->scene_hash, first->path);
    char in_a[ICG_PATH_MAX + 8], in_b[ICG_PATH_MAX + 8], why[2 * ICG_PATH_MAX + 128];
    snprintf(in_a, sizeof in_a, "in %s", first->path);
    snprintf(in_b, sizeof in_b, "in %s", s->path);
    if (icg_ambient_options_differ(&b->options, &a->options, in_b, in_a, why, sizeof why))
        return icg_error_set(err, ICG_ERR_INPUT, "%s: made with other ambient options than %s (%s)", s->path,
                             first->path, why);
    for (int k = 0; k < 3; k++)
        if (b->lo[k] != a->lo[k] || b->hi[k] != a->hi[k])
            return icg_error_set(err, ICG_ERR_INPUT,
                                 "%s: made with other scene bounds than %s (%.9g %.9g %.9g to %.9g %.9g %.9g %s, "
                                 "%.9g %.9g %.9g to %.9g %.9g %.9g %s)",
                                 s->path, first->path, (double)b->lo[0], (double)b->lo[1], (double)b->lo[2],
                                 (double)b->hi[0], (double)b->hi[1], (double)b->hi[2], in_b, (double)a->lo[0],
                                 (double)a->lo[1], (double)a->lo[2], (double)a->hi[0], (double)a->hi[1],
                                 (double)a->hi[2], in_a);
    return ICG_OK;
}

/* Pass 1: every header, and all of them alike. Counts the records. */
static icg_status check_headers(shard_info *s, size_t count, size_t *total, icg_error *err)
{
    *total = 0;
    for (size_t i = 0; i < count; i++) {
        icg_status st = icg_cache_read_header(s[i].path, false, &s[i].header, err);
        if (!st && i > 0)
            st = check_same(&s[0], &s[i], err);
        if (st)
            return st;
        uint64_t n = s[i].header.record_count;
        if (n > SIZE_MAX / sizeof(icg_record) - *total)
            return icg_error_set(err, ICG_ERR_NOMEM, "%s: %" PRIu64 " more records do not fit in memory",
                                 s[i].path, n);
        s[i].first = *total;
        *total += (size_t)n;
    }
    return ICG_OK;
}

/* Pass 2: each file whole, into its place in `all`. */
static icg_status load_records(shard_info *s, size_t count, icg_record *all, icg_error *err)
{
    for (size_t i = 0; i < count; i++) {
        icg_cache_header h;
        icg_record *recs;
        icg_status st = icg_cache_file_load(s[i].path, &h, &recs, err);
        if (st)
            return st;
        if (h.record_count != s[i].header.record_count) {
            free(recs);
            return icg_error_set(err, ICG_ERR_INPUT, "%s: changed while being read (%" PRIu64 " records, then %" PRIu64 ")",
                                 s[i].path, s[i].header.record_count, h.record_count);
        }
        s[i].header = h;
        st = i > 0 ? check_same(&s[0], &s[i], err) : ICG_OK;
        if (!st && h.record_count > 0)
            memcpy(all + s[i].first, recs, (size_t)h.record_count * sizeof *recs);
        free(recs);
        if (st)
            return st;
    }
    return ICG_OK;
}

/* ---- shards ordered by content ---- */

typedef struct {
    const shard_info *shards;
    const icg_record *all;
} shard_order_ctx;

/* Records first; the headers only tell apart shards whose records are
 * equal but whose options or bounds differ in bits alone (-0 and +0). */
static int records_cmp(const shard_info *a, const shard_info *b, const icg_record *all)
{
    if (a->header.record_count != b->header.record_count)
        return a->header.record_count < b->header.record_count ? -1 : 1;
    for (uint64_t j = 0; j < a->header.record_count; j++) {
        int c = icg_merge_record_cmp(&all[a->first + j], &all[b->first + j]);
        if (c)
            return c;
    }
    return 0;
}

static int shard_cmp(const void *pa, const void *pb, void *arg)
{
    const shard_order_ctx *ctx = arg;
    const shard_info *a = &ctx->shards[*(const size_t *)pa], *b = &ctx->shards[*(const size_t *)pb];
    int c = records_cmp(a, b, ctx->all);
    if (!c)
        c = memcmp(&a->header.options, &b->header.options, sizeof a->header.options);
    if (!c)
        c = memcmp(a->header.lo, b->header.lo, sizeof a->header.lo);
    if (!c)
        c = memcmp(a->header.hi, b->header.hi, sizeof a->header.hi);
    return c;
}

/* Numbers the shards by content; returns the first in that order. Notes a
 * shard whose records another shard holds too: it adds nothing. */
static icg_status rank_shards(shard_info *s, size_t count, const icg_record *all, bool quiet, size_t *first,
                              icg_error *err)
{
    size_t *order = malloc(count * sizeof *order);
    if (!order)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %zu shards", count);
    for (size_t i = 0; i < count; i++)
        order[i] = i;
    shard_order_ctx ctx = {s, all};
    qsort_r(order, count, sizeof *order, shard_cmp, &ctx);
    for (size_t r = 0; r < count; r++) {
        s[order[r]].rank = (uint32_t)r;
        if (!quiet && r > 0 && records_cmp(&s[order[r - 1]], &s[order[r]], all) == 0 &&
            s[order[r]].header.record_count > 0)
            fprintf(stderr, "icgrid merge: note: %s holds the same records as %s: it adds nothing\n",
                    s[order[r]].path, s[order[r - 1]].path);
    }
    *first = order[0];
    free(order);
    return ICG_OK;
}

/* ---- the merge ---- */

icg_status icg_merge_files_to(icg_atomic_file *out, const char *const *paths, size_t count, bool quiet,
                              icg_merge_stats *stats, icg_error *err)
{
    double t0 = icg_now();
    if (count == 0)
        return icg_error_set(err, ICG_ERR_INPUT, "no shards given");
    if (count > UINT32_MAX)
        return icg_error_set(err, ICG_ERR_INPUT, "%zu shards, more than a merge takes", count);
    shard_info *s = calloc(count, sizeof *s);
    if (!s)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %zu shards", count);
    for (size_t i = 0; i < count; i++)
        s[i].path = paths[i];
    icg_record *all = NULL;
    uint32_t *shard = NULL;
    size_t total = 0, kept = 0, first = 0;
    double order_s = 0;
    icg_status st = check_headers(s, count, &total, err);
    if (!st) {
        all = malloc(total ? total * sizeof *all : 1);
        shard = malloc(total ? total * sizeof *shard : 1);
        if (!all || !shard)
            st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %zu records", total);
    }
    if (!st)
        st = load_records(s, count, all, err);
    if (!st)
        st = rank_shards(s, count, all, quiet, &first, err);
    double t1 = icg_now();
    if (!st) {
        for (size_t i = 0; i < count; i++)
            for (uint64_t j = 0; j < s[i].header.record_count; j++)
                shard[s[i].first + j] = s[i].rank;
        icg_progress progress;
        icg_progress_start(&progress, "merge", total, quiet);
        st = merge_records(&s[first].header.options, s[first].header.lo, s[first].header.hi, all, shard, total,
                           &kept, &progress, &order_s, err);
        if (!st)
            icg_progress_finish(&progress);
    }
    double t2 = icg_now();
    if (!st)
        st = icg_cache_file_save_to(out, &s[first].header, all, kept, err);
    double t3 = icg_now();
    if (!st && stats)
        *stats = (icg_merge_stats){.shards = count,
                                   .records_in = total,
                                   .pruned = total - kept,
                                   .records_out = kept,
                                   .seconds_read = t1 - t0,
                                   .seconds_prune = t2 - t1,
                                   .seconds_order = order_s,
                                   .seconds_write = t3 - t2};
    free(shard);
    free(all);
    free(s);
    return st;
}

icg_status icg_merge_files(const char *out, const char *const *paths, size_t count, bool quiet,
                           icg_merge_stats *stats, icg_error *err)
{
    icg_atomic_file af;
    icg_status st = icg_atomic_open(&af, out, err);
    if (!st)
        st = icg_merge_files_to(&af, paths, count, quiet, stats, err);
    if (st) {
        icg_atomic_abort(&af);
        return st;
    }
    return icg_atomic_commit(&af, err);
}
