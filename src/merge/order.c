/* order.c: the canonical order of merged records. It depends only on the
 * records' contents (and, for identical records, on their shards' numbers),
 * never on the order the shards were given in, which is what makes a merge
 * byte-identical for every order of its inputs. Within a level, records
 * follow the Morton (Z-order) curve through the scene's bounds: neighbours
 * in space are neighbours in the order, so the pruning's radius searches
 * walk the k-d tree and the records in memory-friendly order. */
#define _GNU_SOURCE /* qsort_r: glibc declares it only for GNU (POSIX has it since 2024) */
#include <stdlib.h>
#include <string.h>

#include "merge_internal.h"

#define MORTON_BITS 21 /* per axis: 63 bits in all */

/* A float's bits mapped so that unsigned order is numeric order (-0 just
 * below +0); a bijection, so equal keys mean equal bits. */
static uint32_t float_order(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return (u & 0x80000000u) ? ~u : u | 0x80000000u;
}

#define RECORD_FLOATS 20

static void record_floats(const icg_record *r, float f[RECORD_FLOATS])
{
    memcpy(f, r->pos, sizeof r->pos);
    memcpy(f + 3, r->normal, sizeof r->normal);
    memcpy(f + 6, r->irradiance, sizeof r->irradiance);
    memcpy(f + 9, r->radius, sizeof r->radius);
    memcpy(f + 11, r->axis, sizeof r->axis);
    memcpy(f + 14, r->rot_grad, sizeof r->rot_grad);
    memcpy(f + 17, r->trans_grad, sizeof r->trans_grad);
}

int icg_merge_record_cmp(const icg_record *a, const icg_record *b)
{
    if (a->level != b->level)
        return a->level < b->level ? -1 : 1;
    float fa[RECORD_FLOATS], fb[RECORD_FLOATS];
    record_floats(a, fa);
    record_floats(b, fb);
    for (int k = 0; k < RECORD_FLOATS; k++) {
        uint32_t ka = float_order(fa[k]), kb = float_order(fb[k]);
        if (ka != kb)
            return ka < kb ? -1 : 1;
    }
    return 0;
}

/* The low 21 bits of v, two zero bits after each. */
static uint64_t spread_bits(uint32_t v)
{
    uint64_t x = v & ((1u << MORTON_BITS) - 1);
    x = (x | x << 32) & 0x001f00000000ffffULL;
    x = (x | x << 16) & 0x001f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
}

static uint64_t morton(const float pos[3], const float lo[3], const float hi[3])
{
    uint64_t code = 0;
    const uint32_t cells = 1u << MORTON_BITS;
    for (int k = 0; k < 3; k++) {
        double extent = (double)hi[k] - (double)lo[k];
        double t = extent > 0 ? ((double)pos[k] - (double)lo[k]) / extent : 0.0;
        /* records may sit a little outside the bounds: clamp to the cube */
        uint32_t q = !(t > 0) ? 0 : t >= 1 ? cells - 1 : (uint32_t)(t * cells);
        code |= spread_bits(q) << k;
    }
    return code;
}

typedef struct {
    uint64_t morton;
    uint32_t level;
    uint32_t index; /* where the record is before sorting */
} sort_key;

/* Ties of level and Morton code (records within one cell of 2^-21 of the
 * bounds): every field, then the shard, then the index, which makes the
 * comparison total (identical records of one shard are interchangeable). */
typedef struct {
    const icg_record *records;
    const uint32_t *shard;
} tie_ctx;

static int tie_cmp(const void *pa, const void *pb, void *arg)
{
    const sort_key *a = pa, *b = pb;
    const tie_ctx *t = arg;
    int c = icg_merge_record_cmp(&t->records[a->index], &t->records[b->index]);
    if (c)
        return c;
    uint32_t sa = t->shard[a->index], sb = t->shard[b->index];
    if (sa != sb)
        return sa < sb ? -1 : 1;
    return a->index < b->index ? -1 : a->index > b->index;
}

/* LSD radix sort by (level, Morton code): 11-bit digits, six of the code
 * and three of the level; a digit that is the same for every key is
 * skipped (the level's are, but for one). 0.5 s for 10^7 keys, where
 * qsort_r took 3.2 s. */
#define DIGIT_BITS 11
#define DIGIT_VALUES (1u << DIGIT_BITS)
#define DIGITS 9

static uint32_t digit(const sort_key *k, int d)
{
    uint64_t v = d < 6 ? k->morton >> (DIGIT_BITS * d) : (uint64_t)k->level >> (DIGIT_BITS * (d - 6));
    return (uint32_t)(v & (DIGIT_VALUES - 1));
}

static icg_status radix_sort(sort_key **keys, size_t count, icg_error *err)
{
    size_t (*hist)[DIGIT_VALUES] = calloc(DIGITS, sizeof *hist);
    sort_key *other = malloc(count * sizeof *other);
    if (!hist || !other) {
        free(hist);
        free(other);
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory sorting %zu records", count);
    }
    sort_key *from = *keys;
    for (size_t i = 0; i < count; i++)
        for (int d = 0; d < DIGITS; d++)
            hist[d][digit(&from[i], d)]++;
    for (int d = 0; d < DIGITS; d++) {
        if (hist[d][digit(&from[0], d)] == count)
            continue;
        size_t offset = 0;
        for (uint32_t v = 0; v < DIGIT_VALUES; v++) {
            size_t n = hist[d][v];
            hist[d][v] = offset;
            offset += n;
        }
        for (size_t i = 0; i < count; i++)
            other[hist[d][digit(&from[i], d)]++] = from[i];
        sort_key *t = from;
        from = other;
        other = t;
    }
    free(hist);
    free(other);
    *keys = from;
    return ICG_OK;
}

icg_status icg_merge_sort(const float lo[3], const float hi[3], icg_record *records, uint32_t *shard, size_t count,
                          icg_error *err)
{
    if (count < 2)
        return ICG_OK;
    if (count > UINT32_MAX)
        return icg_error_set(err, ICG_ERR_NOMEM, "%zu records, more than a merge sorts (2^32 - 1)", count);
    sort_key *keys = malloc(count * sizeof *keys);
    if (!keys)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory sorting %zu records", count);
    for (size_t i = 0; i < count; i++)
        keys[i] = (sort_key){morton(records[i].pos, lo, hi), records[i].level, (uint32_t)i};
    icg_status st = radix_sort(&keys, count, err);
    if (st) {
        free(keys);
        return st;
    }
    tie_ctx ties = {records, shard};
    for (size_t begin = 0, end; begin < count; begin = end) {
        for (end = begin + 1;
             end < count && keys[end].morton == keys[begin].morton && keys[end].level == keys[begin].level; end++)
            ;
        if (end - begin > 1)
            qsort_r(keys + begin, end - begin, sizeof *keys, tie_cmp, &ties);
    }

    /* apply the permutation in place, cycle by cycle: position i takes the
     * record from keys[i].index; a finished position points to itself */
    for (size_t i = 0; i < count; i++) {
        if (keys[i].index == i)
            continue;
        icg_record held = records[i];
        uint32_t held_shard = shard[i];
        size_t j = i;
        for (;;) {
            size_t from = keys[j].index;
            keys[j].index = (uint32_t)j;
            if (from == i) {
                records[j] = held;
                shard[j] = held_shard;
                break;
            }
            records[j] = records[from];
            shard[j] = shard[from];
            j = from;
        }
    }
    free(keys);
    return ICG_OK;
}
