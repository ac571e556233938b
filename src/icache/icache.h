/* icache: a Radiance-style irradiance cache. Ward (1988) records of indirect
 * irradiance with Ward & Heckbert (1992) rotational and translational
 * gradients, in one lock-free octree per bounce level, computed through a
 * tracing callback (icache knows nothing of Embree), read from and written
 * to .icc cache files (docs/CACHE_FORMAT.md). */
#ifndef ICG_ICACHE_H
#define ICG_ICACHE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "base/atomicfile.h"
#include "base/error.h"
#include "base/rng.h"

/* One cached value of indirect irradiance, valid over an ellipse in its
 * tangent plane whose semi-axes come from the irradiance Hessian
 * (Schwarzhaupt, Jensen & Jarosz 2012, as in Radiance 5+): large where
 * irradiance is smooth, short across the direction it curves most.
 * 84 bytes; stored field by field in files (docs/CACHE_FORMAT.md). */
typedef struct {
    float pos[3];          /* world position P_i */
    float normal[3];       /* unit surface normal N_i, on the side the rays left from */
    float irradiance[3];   /* E_i, indirect irradiance RGB, W/m^2 */
    float radius[2];       /* validity radii, world units: [0] along `axis`, [1] along N_i x axis; [0] <= [1] */
    float axis[3];         /* unit tangent: the direction of the shorter radius */
    float rot_grad[3];     /* rotational gradient of E_i's luminance (per radian, world axes) */
    float trans_grad[3];   /* translational gradient of E_i's luminance (per world unit) */
    uint32_t level;        /* bounce level: 0 where camera rays land, ab-1 at the last bounce */
} icg_record;

/* The options that change irradiance, and so must match between a cache file
 * and the render that uses it (Radiance's meanings). */
typedef struct {
    int32_t bounces;          /* -ab */
    float accuracy;           /* -aa: the error limit a of Ward's weight; 0 turns the cache off */
    int32_t resolution;       /* -ar: R_min = scene size / ar (0: no minimum) */
    int32_t divisions;        /* -ad: hemisphere samples of a new record */
    int32_t supersamples;     /* -as: extra samples in the divisions of highest variance */
    float ambient_value[3];   /* -av: added where the bounces run out */
    int32_t max_reflections;  /* -lr: specular events along a path */
} icg_ambient_options;

/* The ranges `icgrid render` accepts for the options a cache keeps (its
 * option parsing uses these), and so the ranges a cache file's header is
 * held to: a header beyond them was not written by icgrid, and values such
 * as -ab 2147483647 would make a reader allocate or loop without bound.
 * A cache needs -ab of at least 1 and -aa in (0, 1); -lr is kept as the
 * count of reflections (render's -lr 0 or -N is stored as 100 or N). */
#define ICG_AMBIENT_MAX_BOUNCES 100
#define ICG_AMBIENT_MAX_RESOLUTION (1 << 24)
#define ICG_AMBIENT_MAX_DIVISIONS (1 << 20)
#define ICG_AMBIENT_MAX_SUPERSAMPLES (1 << 20)
#define ICG_AMBIENT_MAX_REFLECTIONS 1000

/* Radiance's defaults: -ab 0 -aa 0.1 -ar 256 -ad 1024 -as 512 -av 0 0 0 -lr 8. */
void icg_ambient_options_default(icg_ambient_options *opt);

/* Names the first option that differs ("-ad 1024 here, 512 in the file"), or
 * returns false when they are all equal. */
bool icg_ambient_options_differ(const icg_ambient_options *a, const icg_ambient_options *b,
                                const char *name_a, const char *name_b, char *why, size_t size);

/* Whether options are within the ranges above (and -av finite, not
 * negative): false with the first field outside, its value and its range
 * in `why` ("-ab 2147483647 is not in 1..100"). */
bool icg_ambient_options_valid(const icg_ambient_options *opt, char *why, size_t size);

/* The accuracy of a bounce level: -aa at level 0, (1 + level) x -aa deeper,
 * at most 0.5 (or -aa itself when that is larger). */
float icg_ambient_level_accuracy(const icg_ambient_options *opt, int level);

/* ---- the cache ---- */

typedef struct icg_cache icg_cache;

/* Counters of one bounce level. A hit is a lookup answered by interpolation,
 * a miss one that had to compute a new record; `visited` counts the records
 * the lookups read in the octree, `used` those they interpolated from (so
 * visited / used is what the index costs for each record it finds). */
typedef struct {
    uint64_t hits, misses, visited, used;
} icg_level_stats;

/* Creates an empty cache for a scene: `lo`, `hi` are its bounds (the octree's
 * cube and R_min, R_max come from them), `scene_hash` identifies it. */
icg_status icg_cache_create(icg_cache **cache, const icg_ambient_options *opt, const float lo[3],
                            const float hi[3], uint64_t scene_hash, icg_error *err);
void icg_cache_free(icg_cache *cache);

const icg_ambient_options *icg_cache_options(const icg_cache *cache);
uint64_t icg_cache_scene_hash(const icg_cache *cache);
void icg_cache_bounds(const icg_cache *cache, float lo[3], float hi[3]);
/* The accuracy of a level: icg_ambient_level_accuracy of the cache's options. */
float icg_cache_level_accuracy(const icg_cache *cache, int level);
/* R_min and R_max (DESIGN.md: S/ar and min(64 R_min, 0.2 S), S the bounding cube). */
void icg_cache_radius_limits(const icg_cache *cache, float *r_min, float *r_max);

/* Interpolates irradiance at (pos, normal) from the usable records of
 * `level`; returns false (a miss) when there are none. Counts the lookup.
 * Thread-safe, lock-free, and safe while other threads insert. */
bool icg_cache_lookup(icg_cache *cache, int level, const float pos[3], const float normal[3],
                      float irradiance[3]);

/* Traces one hemisphere ray for a new record: radiance arriving along dir
 * and the distance to what it hit (INFINITY when it escaped). The renderer
 * computes that radiance with one bounce fewer. */
typedef void (*icg_trace_fn)(void *user, const float org[3], const float dir[3], float radiance[3],
                             float *distance);

/* Computes a new record at (pos, normal) by stratified hemisphere sampling,
 * sizes it, inserts it, and returns its irradiance. `weight` is the path's
 * weight at the point (1 for camera rays, times the diffuse reflectance at
 * every bounce before). As in Radiance, the record is made with the weight
 * 0.5^level (or 1.25 x the path's where that is below a tenth of it): it
 * takes -ad x that divisions (at least ICG_MIN_DIVISIONS) and -as x that
 * super-samples, and its radii grow by 1/sqrt of it, since its error is
 * damped by about that much in the image. `rng` jitters the samples.
 * Thread-safe. */
#define ICG_MIN_DIVISIONS 32
icg_status icg_cache_compute(icg_cache *cache, int level, const float pos[3], const float normal[3],
                             float weight, icg_trace_fn trace, void *user, icg_rng *rng,
                             float irradiance[3], icg_error *err);

/* Lookup, and compute on a miss. `counts` (one entry a level, or NULL)
 * takes the hit or miss instead of the cache's shared counters: a thread
 * that keeps its own and hands them over now and then (icg_cache_add_stats)
 * writes nothing shared on a lookup. */
icg_status icg_cache_irradiance(icg_cache *cache, int level, const float pos[3], const float normal[3],
                                float weight, icg_trace_fn trace, void *user, icg_rng *rng,
                                float irradiance[3], icg_level_stats *counts, icg_error *err);

/* Adds counts[0 .. -ab) to the cache's counters and zeroes them. */
void icg_cache_add_stats(icg_cache *cache, icg_level_stats *counts);

/* Inserts a finished record (from a file or a merge). Thread-safe. */
icg_status icg_cache_insert(icg_cache *cache, const icg_record *rec, icg_error *err);

/* Records in insertion order; indices [0, count) stay valid until free. */
size_t icg_cache_count(const icg_cache *cache);
const icg_record *icg_cache_record(const icg_cache *cache, size_t index);
/* Records loaded as the read-only base (--cache-in); the rest are new. */
size_t icg_cache_base_count(const icg_cache *cache);
/* The records inserted so far become the base. */
void icg_cache_mark_base(icg_cache *cache);

/* Counters of one level (zero beyond -ab). */
icg_level_stats icg_cache_level_stats(const icg_cache *cache, int level);

/* Bytes the cache holds (records, octree nodes, bookkeeping). */
size_t icg_cache_memory(const icg_cache *cache);

/* ---- the math of one record, exposed for tests ---- */

/* How far pos is from rec in units of its ellipse: the offset along the
 * axis over radius[0], across it over radius[1], and out of the tangent
 * plane over radius[0], combined as a Euclidean length. Usable below -aa. */
double icg_record_distance(const icg_record *rec, const float pos[3]);

/* The largest angle (radians) between normals at which a record may be
 * used with accuracy a: 10 degrees plus a radians, as Radiance. */
double icg_record_max_angle(float a);

/* The angle between unit normals as lookups measure it: the chord
 * sqrt(2 - 2 a.b), as Radiance; pi when they face apart. */
double icg_normal_angle(const float a[3], const float b[3]);

/* Radiance 5+'s interpolation weight of rec at (pos, normal) with accuracy
 * a: (1 - distance / a) (1 - angle / max angle), a tent that reaches 0 at
 * the ellipse's rim; 0 when the record is unusable (beyond either limit,
 * facing away, or in front of the point). */
double icg_record_weight(const icg_record *rec, const float pos[3], const float normal[3], float a);

/* Whether rec may be used at (pos, normal) with accuracy a: its weight above 0. */
bool icg_record_usable(const icg_record *rec, const float pos[3], const float normal[3], float a);

/* Makes rec round, of radius r: both radii r, the axis a tangent of its
 * normal (which must be set). For records made by hand: tests, benchmarks. */
void icg_record_make_round(icg_record *rec, float r);

/* rec's irradiance extrapolated to (pos, normal) with both gradients. */
void icg_record_extrapolate(const icg_record *rec, const float pos[3], const float normal[3],
                            float irradiance[3]);

/* ---- cache files (.icc) ---- */

typedef struct {
    uint32_t version;
    uint32_t record_size;
    uint64_t record_count;
    uint64_t scene_hash;
    icg_ambient_options options;
    float lo[3], hi[3];
} icg_cache_header;

/* Reads and checks a whole file (magic, version, sizes, CRC-32) into an
 * existing cache, refusing a file made for another scene or other ambient
 * options with a message naming what differs. As the read-only base when
 * `as_base`. Nothing is inserted unless the whole file is valid. */
icg_status icg_cache_read(icg_cache *cache, const char *path, bool as_base, icg_error *err);

/* Reads and checks a whole file into a new array of records (the caller
 * frees it), without a cache: for `icgrid cache` and the merge. */
icg_status icg_cache_file_load(const char *path, icg_cache_header *header, icg_record **records,
                               icg_error *err);

/* Reads only the header (and checks the CRC-32 when `verify`). */
icg_status icg_cache_read_header(const char *path, bool verify, icg_cache_header *header, icg_error *err);

/* Writes every record (base and new) to a temporary file renamed to `path`. */
icg_status icg_cache_write(const icg_cache *cache, const char *path, icg_error *err);
/* The same into an open output (one of a group), which the caller commits
 * or aborts. */
icg_status icg_cache_write_to(const icg_cache *cache, icg_atomic_file *af, icg_error *err);

/* Writes `count` records in array order under a header's scene hash,
 * options and bounds (its version, sizes and count are ignored: the file
 * gets this icgrid's version and `count`), to a temporary file renamed to
 * `path`. A header or record that reading would refuse is not written. */
icg_status icg_cache_file_save(const char *path, const icg_cache_header *header, const icg_record *records,
                               size_t count, icg_error *err);
icg_status icg_cache_file_save_to(icg_atomic_file *af, const icg_cache_header *header, const icg_record *records,
                                  size_t count, icg_error *err);

/* What a write-back (below) found and did. */
typedef struct {
    uint64_t on_disk;    /* records in the file when it was locked (0: no file) */
    uint64_t appended;   /* records added to them */
    uint64_t duplicates; /* new records left out: bit for bit in the file already */
} icg_cache_append_stats;

/* -af's write-back, safe with other processes writing the same file (as
 * Radiance's ambsync): under an exclusive lock on `path`.lock, re-reads
 * `path` as it is now (others may have added records since this process
 * read it), appends records[first_new, count) to its records — those at
 * [0, first_new) were read from the file at the start and are not added
 * again, unless the file is gone, when all are written — leaving out new
 * ones already in the file bit for bit, writes the result to a temporary
 * file renamed onto `path`, and unlocks. A file now made for another scene
 * or with other options than `header`, or damaged, is refused and left as
 * it is. `stats` may be NULL. */
icg_status icg_cache_file_append(const char *path, const icg_cache_header *header, const icg_record *records,
                                 size_t count, size_t first_new, icg_cache_append_stats *stats, icg_error *err);

/* The same for a cache whose first icg_cache_base_count records were read
 * from `path` at the start. */
icg_status icg_cache_write_back(const icg_cache *cache, const char *path, icg_cache_append_stats *stats,
                                icg_error *err);

/* `icgrid cache info|dump|verify FILE`: returns the exit status. */
int icg_cache_command(int argc, char **argv);

#endif
