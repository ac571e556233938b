/* icache_internal: the cache's storage, shared by the files of src/icache/. */
#ifndef ICG_ICACHE_INTERNAL_H
#define ICG_ICACHE_INTERNAL_H

#include <stdatomic.h>

#include "icache.h"

/* A record as the cache holds it: immutable once published by the CAS that
 * links it into the octree, so readers need no lock. */
typedef struct icg_entry {
    icg_record rec;
} icg_entry;

/* One record in one node's list: a record is linked into every node of its
 * depth that its influence sphere meets (at most 27), so a lookup reads only
 * the nodes on its own path, and they hold little besides what is in reach. */
typedef struct {
    uint32_t record;                     /* slot index in the cache's chunks */
    _Atomic uint32_t next;               /* next link of the same node (index + 1; 0 ends) */
} icg_link;

typedef struct icg_node {
    _Atomic(struct icg_node *) children; /* block of 8, allocated once, or NULL */
    _Atomic uint32_t links;              /* first link of this node (index + 1), 0: none */
} icg_node;

struct icg_cache;

#define ICG_LINK_CHUNK_BITS 14
#define ICG_LINK_CHUNK_SIZE (1u << ICG_LINK_CHUNK_BITS)
#define ICG_MAX_LINK_CHUNKS (1u << 17)   /* 2^31 links */

/* One octree over the scene's bounding cube, for one bounce level. */
typedef struct {
    icg_node root;
    float origin[3];   /* lowest corner of the cube */
    float size;        /* edge of the cube */
    const struct icg_cache *cache; /* where the entries live */
    _Atomic uint64_t hits, misses, visited, used;
    _Atomic size_t node_blocks;
    _Atomic(icg_link *) *link_chunks;    /* ICG_MAX_LINK_CHUNKS, allocated on first use */
    _Atomic uint32_t links_reserved;
} icg_octree;

#define ICG_OCTREE_MAX_DEPTH 24

icg_status icg_octree_init(icg_octree *t, const struct icg_cache *cache, const float origin[3], float size,
                           icg_error *err);
void icg_octree_destroy(icg_octree *t);
/* Links entry `index` into the nodes that its influence sphere (accuracy x
 * its longer radius, around P) meets, at the depth that matches its size
 * (lock-free). */
icg_status icg_octree_insert(icg_octree *t, uint32_t index, float accuracy, icg_error *err);
/* Bytes the octree holds besides the records. */
size_t icg_octree_memory(const icg_octree *t);

/* Calls visit(ctx, rec) once for every record whose influence sphere may
 * contain pos: all that can be usable, and a few more. Returns how many. */
typedef void (*icg_octree_visit_fn)(void *ctx, const icg_record *rec);
size_t icg_octree_visit(const icg_octree *t, const float pos[3], icg_octree_visit_fn visit, void *ctx);
/* Calls visit for every record whose influence comes within `margin` of pos
 * (some more than once). */
void icg_octree_visit_within(const icg_octree *t, const float pos[3], float margin, icg_octree_visit_fn visit,
                             void *ctx);

/* Entries are allocated in chunks that never move: index -> entry. */
#define ICG_CHUNK_BITS 12
#define ICG_CHUNK_SIZE (1u << ICG_CHUNK_BITS)
#define ICG_MAX_CHUNKS (1u << 16)

struct icg_cache {
    icg_ambient_options opt;
    uint64_t scene_hash;
    float lo[3], hi[3];
    float r_min, r_max;
    int level_count;
    icg_octree *levels;                      /* level_count octrees */
    _Atomic(icg_entry *) chunks[ICG_MAX_CHUNKS];
    _Atomic size_t reserved;                 /* slots handed out; all written once inserts stop */
    size_t base_count;
};

/* The entry of a slot index (its chunk exists once the slot is counted). */
static inline icg_entry *icg_cache_entry(const struct icg_cache *c, uint32_t index)
{
    icg_entry *chunk = atomic_load_explicit(&((struct icg_cache *)c)->chunks[index >> ICG_CHUNK_BITS],
                                            memory_order_acquire);
    return &chunk[index & (ICG_CHUNK_SIZE - 1)];
}

/* Hemisphere sampling of a new record (hemisphere.c). */
icg_status icg_hemisphere_record(int divisions, int supersamples, int level, const float pos[3],
                                 const float normal[3], icg_trace_fn trace, void *user, icg_rng *rng,
                                 icg_record *rec, icg_error *err);

/* Radius limits (record.c), Radiance 5+'s: radius[0] the shorter (the axis
 * turned when they swap), at least R_min, radius[1] at most 2 radius[0] and
 * R_max; the translational gradient capped so that it changes the value by
 * at most the value itself across the ellipse. */
void icg_record_clamp_radius(icg_record *rec, float r_min, float r_max);

/* The translational gradient along the record's axis ([0]) and across it
 * ([1], along N x axis). */
void icg_record_tangent_gradient(const icg_record *rec, float g[2]);

/* The irradiance Hessian (hessian.c) at a point x (normal `normal`) of a
 * mesh of flat triangles, each of one radiance, over points[]: triangles
 * are added by their vertices' indices, all running the same way round,
 * then summed. The mesh gathers them by edge, so that an edge two
 * triangles share is computed once. */
typedef struct {
    uint64_t key;  /* (p << 32 | q) + 1 for the edge p < q; 0: empty */
    double value;  /* the radiances of the triangles that run it p to q, less those that run it q to p */
} icg_hessian_edge;

typedef struct {
    icg_hessian_edge *edges; /* open addressing, `capacity` a power of 2 */
    uint32_t *used;          /* the slots in use, in the order they were filled */
    size_t capacity, count;
} icg_hessian_mesh;

icg_status icg_hessian_mesh_init(icg_hessian_mesh *m, size_t triangles, icg_error *err);
void icg_hessian_mesh_free(icg_hessian_mesh *m);
void icg_hessian_mesh_triangle(icg_hessian_mesh *m, int p0, int p1, int p2, double value);
void icg_hessian_mesh_sum(const icg_hessian_mesh *m, const float (*points)[3], const float x[3],
                          const float normal[3], double h[3][3]);
/* The ellipse of a Hessian of normalised irradiance (mean 1), in the
 * tangent plane (t, b): radius[0] = (4 / |lambda_max|)^(1/4) along the
 * direction `axis` of the largest curvature, radius[1] across it (INFINITY
 * where it does not curve). False when it does not curve at all. */
bool icg_hessian_ellipse(const double h[3][3], const float t[3], const float b[3], float radius[2], float axis[3]);

/* The one .icc writer (cachefile.c), for the files of this module: a header
 * (its scene hash, options and bounds), `count` records from get(source, i),
 * the CRC-32, to a temporary file renamed to `path`. */
typedef const icg_record *(*icg_record_source)(const void *source, size_t index);
icg_status icg_cachefile_write(const char *path, const icg_cache_header *header, size_t count,
                               icg_record_source get, const void *source, icg_error *err);

#endif
