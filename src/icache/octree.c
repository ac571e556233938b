/* octree.c: records stored by validity radius, lock-free. A record of
 * influence radius r = a*R_i (R_i its longer radius) belongs at the deepest
 * depth whose nodes are at least r across, so from r to 2r, and it is linked
 * into every node of that depth its influence sphere meets: at most three a
 * side. A lookup then walks one path from the root to a leaf and reads each
 * node's list once: every record whose sphere holds the point is on that
 * path, and little else is, since every list holds only records of about the
 * node's size that reach into it (Radiance's ambient.c instead keeps a
 * record in one node and searches the nodes around the point). Measured on
 * scenes/checks/indirect.rad, -aa 0.2 -ad 512, one thread: nodes of 2r to
 * 4r read 12 records a lookup to use 1.5 at level 0 and 30 to use 1.9 at
 * level 1; nodes of r to 2r read 5.9 and 12, and the render took 0.74 s
 * instead of 0.78 s, its cache 3.5 MB instead of 3.3. Links that held their
 * record's sphere, so that records out of reach were passed unread, gained
 * 1% more for 15% more memory, and were dropped. An earlier rule kept
 * records in shallower leaves until a leaf held 8, which saved nodes but
 * left those records in the lists of the interior nodes once the leaves
 * split: a lookup read 74 records to use 2.
 * Children, links and lists are published with atomics: readers never lock
 * and never see a half-built node, link or record. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "icache_internal.h"

icg_status icg_octree_init(icg_octree *t, const struct icg_cache *cache, const float origin[3], float size,
                           icg_error *err)
{
    memset(t, 0, sizeof *t);
    atomic_init(&t->root.children, NULL);
    atomic_init(&t->root.links, 0);
    for (int k = 0; k < 3; k++)
        t->origin[k] = origin[k];
    t->size = size;
    t->cache = cache;
    atomic_init(&t->hits, 0);
    atomic_init(&t->misses, 0);
    atomic_init(&t->visited, 0);
    atomic_init(&t->used, 0);
    atomic_init(&t->node_blocks, 0);
    atomic_init(&t->links_reserved, 0);
    t->link_chunks = calloc(ICG_MAX_LINK_CHUNKS, sizeof *t->link_chunks);
    if (!t->link_chunks)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the irradiance cache's octree");
    return ICG_OK;
}

static void free_children(icg_node *n)
{
    icg_node *kids = atomic_load_explicit(&n->children, memory_order_relaxed);
    if (!kids)
        return;
    for (int i = 0; i < 8; i++)
        free_children(&kids[i]);
    free(kids);
}

void icg_octree_destroy(icg_octree *t)
{
    free_children(&t->root); /* entries belong to the cache's chunks */
    if (!t->link_chunks)
        return;
    for (size_t i = 0; i < ICG_MAX_LINK_CHUNKS; i++)
        free(atomic_load_explicit(&t->link_chunks[i], memory_order_relaxed));
    free(t->link_chunks);
}

size_t icg_octree_memory(const icg_octree *t)
{
    size_t chunks = (atomic_load(&((icg_octree *)t)->links_reserved) + ICG_LINK_CHUNK_SIZE - 1) / ICG_LINK_CHUNK_SIZE;
    return atomic_load(&((icg_octree *)t)->node_blocks) * 8 * sizeof(icg_node) +
           chunks * ICG_LINK_CHUNK_SIZE * sizeof(icg_link) + ICG_MAX_LINK_CHUNKS * sizeof *t->link_chunks;
}

static inline icg_link *link_at(const icg_octree *t, uint32_t index)
{
    icg_link *chunk = atomic_load_explicit(&t->link_chunks[index >> ICG_LINK_CHUNK_BITS], memory_order_acquire);
    return &chunk[index & (ICG_LINK_CHUNK_SIZE - 1)];
}

/* A new link cell; its chunk exists before the cell is counted. */
static icg_link *new_link(icg_octree *t, uint32_t *index, icg_error *err)
{
    uint32_t i = atomic_load(&t->links_reserved);
    icg_link *block;
    do {
        uint32_t chunk = i >> ICG_LINK_CHUNK_BITS;
        if (chunk >= ICG_MAX_LINK_CHUNKS || i >= UINT32_MAX - 1) {
            icg_error_set(err, ICG_ERR_NOMEM, "the irradiance cache's octree is full (%u links)", i);
            return NULL;
        }
        block = atomic_load_explicit(&t->link_chunks[chunk], memory_order_acquire);
        if (!block) {
            icg_link *fresh = calloc(ICG_LINK_CHUNK_SIZE, sizeof *fresh);
            if (!fresh) {
                icg_error_set(err, ICG_ERR_NOMEM, "out of memory growing the irradiance cache's octree");
                return NULL;
            }
            if (atomic_compare_exchange_strong_explicit(&t->link_chunks[chunk], &block, fresh,
                                                        memory_order_acq_rel, memory_order_acquire))
                block = fresh;
            else
                free(fresh); /* another thread was first; block holds its chunk */
        }
    } while (!atomic_compare_exchange_weak(&t->links_reserved, &i, i + 1));
    *index = i;
    return &block[i & (ICG_LINK_CHUNK_SIZE - 1)];
}

static int child_index(const float p[3], const float origin[3], float half)
{
    return (p[0] >= origin[0] + half) | (p[1] >= origin[1] + half) << 1 | (p[2] >= origin[2] + half) << 2;
}

static void child_origin(const float origin[3], float half, int c, float out[3])
{
    for (int k = 0; k < 3; k++)
        out[k] = origin[k] + ((c >> k) & 1 ? half : 0.0f);
}

static icg_node *children_of(icg_octree *t, icg_node *n, icg_error *err)
{
    icg_node *kids = atomic_load_explicit(&n->children, memory_order_acquire);
    if (kids)
        return kids;
    icg_node *fresh = calloc(8, sizeof *fresh);
    if (!fresh) {
        icg_error_set(err, ICG_ERR_NOMEM, "out of memory growing the irradiance cache's octree");
        return NULL;
    }
    if (atomic_compare_exchange_strong_explicit(&n->children, &kids, fresh, memory_order_acq_rel,
                                                memory_order_acquire)) {
        atomic_fetch_add_explicit(&t->node_blocks, 1, memory_order_relaxed);
        return fresh;
    }
    free(fresh); /* another thread was first; kids now holds its block */
    return kids;
}

/* Whether the sphere (p, r) meets the box [origin, origin + size]^3. */
static inline bool sphere_meets_box(const float p[3], float r, const float origin[3], float size)
{
    float d2 = 0;
    for (int k = 0; k < 3; k++) {
        float lo = origin[k] - p[k], hi = p[k] - (origin[k] + size);
        float d = lo > 0 ? lo : hi > 0 ? hi : 0;
        d2 += d * d;
    }
    return d2 <= r * r;
}

static icg_status link_into(icg_octree *t, icg_node *n, uint32_t record, icg_error *err)
{
    uint32_t index;
    icg_link *l = new_link(t, &index, err);
    if (!l)
        return err ? err->status : ICG_ERR_NOMEM;
    l->record = record;
    uint32_t head = atomic_load_explicit(&n->links, memory_order_relaxed);
    do
        atomic_store_explicit(&l->next, head, memory_order_relaxed);
    while (!atomic_compare_exchange_weak_explicit(&n->links, &head, index + 1, memory_order_release,
                                                  memory_order_relaxed));
    return ICG_OK;
}

/* Links `record` into every node at `depth` below n (at `level` now) that
 * the sphere (p, r) meets, creating the nodes on the way. */
static icg_status link_at_depth(icg_octree *t, icg_node *n, const float origin[3], float size, int level, int depth,
                                const float p[3], float r, uint32_t record, icg_error *err)
{
    if (level == depth)
        return link_into(t, n, record, err);
    icg_node *kids = children_of(t, n, err);
    if (!kids)
        return err ? err->status : ICG_ERR_NOMEM;
    float half = 0.5f * size;
    for (int c = 0; c < 8; c++) {
        float o[3];
        child_origin(origin, half, c, o);
        if (!sphere_meets_box(p, r, o, half))
            continue;
        icg_status st = link_at_depth(t, &kids[c], o, half, level + 1, depth, p, r, record, err);
        if (st)
            return st;
    }
    return ICG_OK;
}

icg_status icg_octree_insert(icg_octree *t, uint32_t index, float accuracy, icg_error *err)
{
    const icg_entry *e = icg_cache_entry(t->cache, index);
    float r = accuracy * e->rec.radius[1];
    /* the depth: the deepest whose nodes are still at least r across */
    float size = t->size;
    int depth = 0;
    while (depth < ICG_OCTREE_MAX_DEPTH && size * 0.5f >= r) {
        size *= 0.5f;
        depth++;
    }
    return link_at_depth(t, &t->root, t->origin, t->size, 0, depth, e->rec.pos, r, index, err);
}

/* Visits every record of n's list; returns how many. */
static size_t visit_list(const icg_octree *t, const icg_node *n, icg_octree_visit_fn visit, void *ctx)
{
    size_t read = 0;
    for (uint32_t i = atomic_load_explicit(&n->links, memory_order_acquire); i; read++) {
        const icg_link *l = link_at(t, i - 1);
        visit(ctx, &icg_cache_entry(t->cache, l->record)->rec);
        i = atomic_load_explicit(&l->next, memory_order_acquire);
    }
    return read;
}

size_t icg_octree_visit(const icg_octree *t, const float pos[3], icg_octree_visit_fn visit, void *ctx)
{
    const icg_node *n = &t->root;
    float origin[3] = {t->origin[0], t->origin[1], t->origin[2]}, size = t->size;
    for (int k = 0; k < 3; k++)
        if (!(pos[k] >= origin[k] && pos[k] <= origin[k] + size))
            return 0; /* outside the cube: no record's influence reaches it but through its faces */
    size_t read = 0;
    for (int depth = 0; n; depth++) {
        read += visit_list(t, n, visit, ctx);
        const icg_node *kids = atomic_load_explicit(&n->children, memory_order_acquire);
        if (!kids || depth >= ICG_OCTREE_MAX_DEPTH)
            break;
        float half = size * 0.5f;
        int c = child_index(pos, origin, half);
        n = &kids[c];
        child_origin(origin, half, c, origin);
        size = half;
    }
    return read;
}

static void visit_near(const icg_octree *t, const icg_node *n, const float origin[3], float size, const float p[3],
                       float margin, icg_octree_visit_fn visit, void *ctx)
{
    visit_list(t, n, visit, ctx);
    const icg_node *kids = atomic_load_explicit(&n->children, memory_order_acquire);
    if (!kids)
        return;
    float half = 0.5f * size;
    for (int c = 0; c < 8; c++) {
        float o[3];
        child_origin(origin, half, c, o);
        if (sphere_meets_box(p, margin, o, half))
            visit_near(t, &kids[c], o, half, p, margin, visit, ctx);
    }
}

void icg_octree_visit_within(const icg_octree *t, const float pos[3], float margin, icg_octree_visit_fn visit,
                             void *ctx)
{
    if (sphere_meets_box(pos, margin, t->origin, t->size))
        visit_near(t, &t->root, t->origin, t->size, pos, margin, visit, ctx);
}
