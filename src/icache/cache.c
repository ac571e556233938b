/* cache.c: the cache object: options, per-level octrees and counters,
 * entry storage in chunks that never move, lookup by weighted interpolation
 * and the computation of new records. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/color.h"
#include "icache_internal.h"

void icg_ambient_options_default(icg_ambient_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->bounces = 0;
    opt->accuracy = 0.1f;
    opt->resolution = 256;
    opt->divisions = 1024;
    opt->supersamples = 512;
    opt->max_reflections = 8;
}

bool icg_ambient_options_differ(const icg_ambient_options *a, const icg_ambient_options *b,
                                const char *name_a, const char *name_b, char *why, size_t size)
{
#define DIFFER_INT(field, flag)                                                                           \
    if (a->field != b->field) {                                                                           \
        snprintf(why, size, "%s %d %s, %d %s", flag, (int)a->field, name_a, (int)b->field, name_b);      \
        return true;                                                                                      \
    }
#define DIFFER_REAL(field, flag)                                                                          \
    if (a->field != b->field) {                                                                           \
        snprintf(why, size, "%s %g %s, %g %s", flag, (double)a->field, name_a, (double)b->field, name_b); \
        return true;                                                                                      \
    }
    DIFFER_INT(bounces, "-ab")
    DIFFER_REAL(accuracy, "-aa")
    DIFFER_INT(resolution, "-ar")
    DIFFER_INT(divisions, "-ad")
    DIFFER_INT(supersamples, "-as")
    DIFFER_REAL(ambient_value[0], "-av (red)")
    DIFFER_REAL(ambient_value[1], "-av (green)")
    DIFFER_REAL(ambient_value[2], "-av (blue)")
    DIFFER_INT(max_reflections, "-lr")
#undef DIFFER_INT
#undef DIFFER_REAL
    return false;
}

bool icg_ambient_options_valid(const icg_ambient_options *o, char *why, size_t size)
{
#define RANGE(field, flag, lo, hi)                                                                  \
    if (o->field < (lo) || o->field > (hi)) {                                                       \
        snprintf(why, size, "%s %ld is not in %ld..%ld", flag, (long)o->field, (long)(lo), (long)(hi)); \
        return false;                                                                               \
    }
    RANGE(bounces, "-ab", 1, ICG_AMBIENT_MAX_BOUNCES)
    /* written as a negated test so that NaN fails it */
    if (!(o->accuracy > 0 && o->accuracy < 1)) {
        snprintf(why, size, "-aa %g is not in (0, 1)", (double)o->accuracy);
        return false;
    }
    RANGE(resolution, "-ar", 0, ICG_AMBIENT_MAX_RESOLUTION)
    RANGE(divisions, "-ad", 1, ICG_AMBIENT_MAX_DIVISIONS)
    RANGE(supersamples, "-as", 0, ICG_AMBIENT_MAX_SUPERSAMPLES)
    RANGE(max_reflections, "-lr", 1, ICG_AMBIENT_MAX_REFLECTIONS)
#undef RANGE
    const float *v = o->ambient_value;
    for (int k = 0; k < 3; k++) {
        if (!(isfinite(v[k]) && v[k] >= 0)) {
            snprintf(why, size, "-av %g %g %g is not finite and non-negative", (double)v[0], (double)v[1],
                     (double)v[2]);
            return false;
        }
    }
    return true;
}

icg_status icg_cache_create(icg_cache **out, const icg_ambient_options *opt, const float lo[3],
                            const float hi[3], uint64_t scene_hash, icg_error *err)
{
    *out = NULL;
    /* the ranges its files are held to: a cache never holds what it could not write */
    char why[256];
    if (!icg_ambient_options_valid(opt, why, sizeof why))
        return icg_error_set(err, ICG_ERR_INPUT, "irradiance cache: %s", why);
    icg_cache *c = calloc(1, sizeof *c);
    if (!c)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    c->opt = *opt;
    c->scene_hash = scene_hash;
    float size = 0, centre[3];
    for (int k = 0; k < 3; k++) {
        c->lo[k] = lo[k];
        c->hi[k] = hi[k];
        size = fmaxf(size, hi[k] - lo[k]);
        centre[k] = 0.5f * (lo[k] + hi[k]);
    }
    if (!(size > 0) || !isfinite(size))
        size = 1;
    c->r_min = opt->resolution > 0 ? size / (float)opt->resolution : 0.0f;
    c->r_max = opt->resolution > 0 ? fminf(64.0f * c->r_min, 0.2f * size) : 0.2f * size;
    c->level_count = opt->bounces > 0 ? opt->bounces : 0;
    c->levels = calloc((size_t)(c->level_count ? c->level_count : 1), sizeof *c->levels);
    if (!c->levels) {
        free(c);
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    }
    float cube = size * 1.02f, origin[3]; /* a margin, so no surface lies on the cube's faces */
    for (int k = 0; k < 3; k++)
        origin[k] = centre[k] - 0.5f * cube;
    for (int l = 0; l < c->level_count; l++) {
        icg_status st = icg_octree_init(&c->levels[l], c, origin, cube, err);
        if (st) {
            c->level_count = l + 1; /* free what was made, this one too */
            icg_cache_free(c);
            return st;
        }
    }
    *out = c;
    return ICG_OK;
}

void icg_cache_free(icg_cache *c)
{
    if (!c)
        return;
    for (int l = 0; l < c->level_count; l++)
        icg_octree_destroy(&c->levels[l]);
    for (size_t i = 0; i < ICG_MAX_CHUNKS; i++)
        free(atomic_load_explicit(&c->chunks[i], memory_order_relaxed));
    free(c->levels);
    free(c);
}

const icg_ambient_options *icg_cache_options(const icg_cache *c) { return &c->opt; }

float icg_ambient_level_accuracy(const icg_ambient_options *opt, int level)
{
    /* A deeper level's error reaches the image through the hemisphere
     * average of every record above it, which sees many of its records,
     * and damped by the reflectances on the way, so it may be coarser.
     * Radiance gets there by letting shallower records serve deeper
     * lookups, which counts some bounces twice (docs/CACHE.md, "Bounce
     * levels"); icgrid keeps levels exact and relaxes the deeper ones'
     * accuracy instead: at the same error, on scenes/checks/indirect.rad at
     * -aa 0.2 -ad 512, 0.77 s instead of 1.32 s. */
    float a = opt->accuracy * (float)(1 + level);
    return a < 0.5f ? a : (opt->accuracy > 0.5f ? opt->accuracy : 0.5f);
}

float icg_cache_level_accuracy(const icg_cache *c, int level) { return icg_ambient_level_accuracy(&c->opt, level); }
uint64_t icg_cache_scene_hash(const icg_cache *c) { return c->scene_hash; }
size_t icg_cache_count(const icg_cache *c) { return atomic_load(&((icg_cache *)c)->reserved); }
size_t icg_cache_base_count(const icg_cache *c) { return c->base_count; }

void icg_cache_mark_base(icg_cache *c) { c->base_count = icg_cache_count(c); }

void icg_cache_bounds(const icg_cache *c, float lo[3], float hi[3])
{
    memcpy(lo, c->lo, sizeof c->lo);
    memcpy(hi, c->hi, sizeof c->hi);
}

void icg_cache_radius_limits(const icg_cache *c, float *r_min, float *r_max)
{
    *r_min = c->r_min;
    *r_max = c->r_max;
}

const icg_record *icg_cache_record(const icg_cache *c, size_t index)
{
    return &icg_cache_entry(c, (uint32_t)index)->rec;
}

icg_level_stats icg_cache_level_stats(const icg_cache *c, int level)
{
    icg_level_stats s = {0, 0, 0, 0};
    if (level >= 0 && level < c->level_count) {
        s.hits = atomic_load(&c->levels[level].hits);
        s.misses = atomic_load(&c->levels[level].misses);
        s.visited = atomic_load(&c->levels[level].visited);
        s.used = atomic_load(&c->levels[level].used);
    }
    return s;
}

size_t icg_cache_memory(const icg_cache *c)
{
    size_t bytes = sizeof *c + (size_t)c->level_count * sizeof *c->levels;
    for (size_t i = 0; i < ICG_MAX_CHUNKS; i++)
        if (atomic_load_explicit(&((icg_cache *)c)->chunks[i], memory_order_relaxed))
            bytes += ICG_CHUNK_SIZE * sizeof(icg_entry);
    for (int l = 0; l < c->level_count; l++)
        bytes += icg_octree_memory(&c->levels[l]);
    return bytes;
}

/* The chunk of slot `index`, allocated on first use (lock-free). */
static icg_entry *chunk_for(icg_cache *c, size_t index, icg_error *err)
{
    size_t chunk = index >> ICG_CHUNK_BITS;
    if (chunk >= ICG_MAX_CHUNKS || index >= UINT32_MAX - 1) {
        icg_error_set(err, ICG_ERR_NOMEM, "the irradiance cache is full (%zu records)", index);
        return NULL;
    }
    icg_entry *block = atomic_load_explicit(&c->chunks[chunk], memory_order_acquire);
    if (block)
        return block;
    icg_entry *fresh = calloc(ICG_CHUNK_SIZE, sizeof *fresh);
    if (!fresh) {
        icg_error_set(err, ICG_ERR_NOMEM, "out of memory for irradiance cache records");
        return NULL;
    }
    if (atomic_compare_exchange_strong_explicit(&c->chunks[chunk], &block, fresh, memory_order_acq_rel,
                                                memory_order_acquire))
        return fresh;
    free(fresh); /* another thread was first */
    return block;
}

/* A slot in the chunks. Its chunk exists before the slot is counted, so a
 * failure never leaves a counted slot without storage. */
static icg_entry *new_entry(icg_cache *c, uint32_t *slot, icg_error *err)
{
    size_t index = atomic_load(&c->reserved);
    icg_entry *block;
    do {
        if (!(block = chunk_for(c, index, err)))
            return NULL;
    } while (!atomic_compare_exchange_weak(&c->reserved, &index, index + 1));
    *slot = (uint32_t)index;
    return &block[index & (ICG_CHUNK_SIZE - 1)];
}

static bool record_valid(const icg_record *r)
{
    const float *f = &r->pos[0];
    for (int i = 0; i < (int)(offsetof(icg_record, level) / sizeof(float)); i++)
        if (!isfinite(f[i]))
            return false;
    return r->radius[0] > 0 && r->radius[1] > 0;
}

icg_status icg_cache_insert(icg_cache *c, const icg_record *rec, icg_error *err)
{
    if ((int64_t)rec->level >= c->level_count)
        return icg_error_set(err, ICG_ERR_INPUT, "record of bounce level %u in a cache of %d levels (-ab %d)",
                             rec->level, c->level_count, c->opt.bounces);
    if (!record_valid(rec))
        return icg_error_set(err, ICG_ERR_INPUT, "record with a non-finite value or a radius <= 0");
    uint32_t slot;
    icg_entry *e = new_entry(c, &slot, err);
    if (!e)
        return err ? err->status : ICG_ERR_NOMEM;
    e->rec = *rec;
    return icg_octree_insert(&c->levels[rec->level], slot, icg_cache_level_accuracy(c, (int)rec->level), err);
}

typedef struct {
    const float *pos, *normal;
    float accuracy;
    double weight_sum, sum[3];
    uint64_t used;
} lookup_ctx;

static void weigh(void *arg, const icg_record *rec)
{
    lookup_ctx *l = arg;
    /* most visited records are simply too far: reject them before the square roots */
    float dx = l->pos[0] - rec->pos[0], dy = l->pos[1] - rec->pos[1], dz = l->pos[2] - rec->pos[2];
    float reach = l->accuracy * rec->radius[1];
    if (dx * dx + dy * dy + dz * dz >= reach * reach)
        return;
    double w = icg_record_weight(rec, l->pos, l->normal, l->accuracy);
    if (!(w > 0))
        return;
    float irr[3];
    icg_record_extrapolate(rec, l->pos, l->normal, irr);
    l->used++;
    l->weight_sum += w;
    for (int k = 0; k < 3; k++)
        l->sum[k] += w * irr[k];
}

/* The interpolated irradiance, or false when no record is usable; counts
 * the lookup into `counts`. */
static bool interpolate(icg_cache *c, int level, const float pos[3], const float normal[3], float irradiance[3],
                        icg_level_stats *counts)
{
    lookup_ctx l = {pos, normal, icg_cache_level_accuracy(c, level), 0, {0, 0, 0}, 0};
    counts->visited += icg_octree_visit(&c->levels[level], pos, weigh, &l);
    counts->used += l.used;
    bool hit = l.weight_sum > 0;
    hit ? counts->hits++ : counts->misses++;
    if (hit)
        for (int k = 0; k < 3; k++)
            irradiance[k] = (float)(l.sum[k] / l.weight_sum);
    return hit;
}

/* Adds one level's counts to the cache's shared counters and zeroes them. */
static void add_level_stats(icg_cache *c, int level, icg_level_stats *s)
{
    icg_octree *t = &c->levels[level];
    atomic_fetch_add_explicit(&t->hits, s->hits, memory_order_relaxed);
    atomic_fetch_add_explicit(&t->misses, s->misses, memory_order_relaxed);
    atomic_fetch_add_explicit(&t->visited, s->visited, memory_order_relaxed);
    atomic_fetch_add_explicit(&t->used, s->used, memory_order_relaxed);
    memset(s, 0, sizeof *s);
}

bool icg_cache_lookup(icg_cache *c, int level, const float pos[3], const float normal[3], float irradiance[3])
{
    if (level < 0 || level >= c->level_count)
        return false;
    icg_level_stats counts = {0, 0, 0, 0};
    bool hit = interpolate(c, level, pos, normal, irradiance, &counts);
    add_level_stats(c, level, &counts);
    return hit;
}

void icg_cache_add_stats(icg_cache *c, icg_level_stats *counts)
{
    for (int l = 0; l < c->level_count; l++)
        add_level_stats(c, l, &counts[l]);
}

typedef struct {
    icg_record *rec;
} clamp_ctx;

/* Křivánek et al. 2006: a record's radii may not exceed a neighbour's
 * longer one by more than their distance, so sizes change smoothly across
 * the surface. */
static void clamp_to_neighbour(void *arg, const icg_record *other)
{
    icg_record *r = ((clamp_ctx *)arg)->rec;
    if (r->normal[0] * other->normal[0] + r->normal[1] * other->normal[1] + r->normal[2] * other->normal[2] < 0.9f)
        return;
    float d[3] = {r->pos[0] - other->pos[0], r->pos[1] - other->pos[1], r->pos[2] - other->pos[2]};
    float limit = other->radius[1] + sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int k = 0; k < 2; k++)
        if (r->radius[k] > limit)
            r->radius[k] = limit;
}

/* A new record's radii, after Radiance 5+: the Hessian's, no longer along
 * either axis than the relative gradient allows (1 / |grad Y / Y|: a
 * straight ramp has no curvature but must not be stretched), grown by
 * 1/sqrt(weight) where the record's weight damps its error, held
 * back by the neighbours, then limited (icg_record_clamp_radius). */
static void size_record(const icg_cache *c, int level, float weight, icg_record *rec)
{
    float y = icg_luminance_f(rec->irradiance), g[2];
    icg_record_tangent_gradient(rec, g);
    for (int k = 0; k < 2; k++)
        if (y > 0 && rec->radius[k] * fabsf(g[k]) > y)
            rec->radius[k] = y / fabsf(g[k]);
    if (rec->radius[0] > rec->radius[1])
        rec->radius[0] = rec->radius[1];
    float grow = 1.0f / sqrtf(weight);
    for (int k = 0; k < 2; k++) {
        rec->radius[k] *= grow;
        if (rec->radius[k] > c->r_max)
            rec->radius[k] = c->r_max; /* bounds the neighbour search below */
    }
    clamp_ctx cc = {rec};
    icg_octree_visit_within(&c->levels[level], rec->pos, icg_cache_level_accuracy(c, level) * rec->radius[1],
                            clamp_to_neighbour, &cc);
    icg_record_clamp_radius(rec, c->r_min, c->r_max);
}

/* The weight a record is made with, as Radiance's makeambient: 0.5 (its
 * assumed average reflectance) to the power of the level, or 1.25 x the
 * path's own weight where that is below a tenth of it. Not the path weight
 * itself: records serve many paths, and their error is damped by the
 * average reflectance on the way, not by the one path that made them. */
static float record_weight(int level, float path_weight)
{
    float w = ldexpf(1, -level);
    return path_weight < 0.1f * w ? 1.25f * path_weight : w;
}

icg_status icg_cache_compute(icg_cache *c, int level, const float pos[3], const float normal[3], float weight,
                             icg_trace_fn trace, void *user, icg_rng *rng, float irradiance[3], icg_error *err)
{
    if (level < 0 || level >= c->level_count)
        return icg_error_set(err, ICG_ERR_INPUT, "bounce level %d outside the cache's %d levels", level,
                             c->level_count);
    icg_record rec;
    if (!(weight > 0) || weight > 1)
        weight = 1;
    weight = record_weight(level, weight);
    int divisions = (int)(c->opt.divisions * weight + 0.5);
    if (divisions < ICG_MIN_DIVISIONS)
        divisions = c->opt.divisions < ICG_MIN_DIVISIONS ? c->opt.divisions : ICG_MIN_DIVISIONS;
    int supersamples = (int)(c->opt.supersamples * weight + 0.5);
    icg_status st = icg_hemisphere_record(divisions, supersamples, level, pos, normal, trace, user, rng, &rec, err);
    if (st)
        return st;
    size_record(c, level, weight, &rec);
    memcpy(irradiance, rec.irradiance, 3 * sizeof(float));
    return icg_cache_insert(c, &rec, err);
}

icg_status icg_cache_irradiance(icg_cache *c, int level, const float pos[3], const float normal[3], float weight,
                                icg_trace_fn trace, void *user, icg_rng *rng, float irradiance[3],
                                icg_level_stats *counts, icg_error *err)
{
    if (!counts) {
        if (icg_cache_lookup(c, level, pos, normal, irradiance))
            return ICG_OK;
    } else if (level >= 0 && level < c->level_count) {
        if (interpolate(c, level, pos, normal, irradiance, &counts[level]))
            return ICG_OK;
    }
    return icg_cache_compute(c, level, pos, normal, weight, trace, user, rng, irradiance, err);
}
