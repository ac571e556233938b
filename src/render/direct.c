/* direct.c: see direct.h. The steps, for one surface point:
 *
 * 1. With more lights than are always tested, every light's potential: its
 *    unoccluded contribution, from the closed form of its irradiance
 *    (scene/light_form.c) at camera quality, else from a look at a few
 *    points of it.
 * 2. Radiance's source test (-dt, -dc): lights in order of potential, the
 *    shadow rays of the faint tail skipped once what the next ones could add
 *    is below -dt of what has been found; the skipped ones count with the
 *    visible fraction of those tested. Radiance keeps that fraction per
 *    source over the whole render, which makes a pixel depend on the pixels
 *    before it; here it is the point's own, so every frame agrees.
 * 3. Each tested light is cut into pieces (-ds, or --camera-ds at camera
 *    quality), a point in each, one shadow ray to each, 16 to a packet. Up
 *    to 4 x 4 pieces spread over the light (2 x 2 away from the camera) are
 *    tested first; when they all agree (all blocked, or all equally
 *    visible), and at camera quality so do the light's corners, the light is
 *    taken as that, which is what makes fine cuts affordable: only penumbrae
 *    pay for every piece. A planar lamp seen straight (no pattern, cone
 *    or radius) takes a short way through each piece's geometry, and the
 *    camera-quality positions on a light are kept per cut and pattern,
 *    the same for every pixel (piece_geometry, piece_position).
 * 4. At camera quality the diffuse part is the closed form times the visible
 *    fraction of the pieces (weighted by their shares), so a wholly visible
 *    light is exact; elsewhere, and for the glossy part, the pieces' sum. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/color.h"
#include "base/hash.h"
#include "brdf.h"
#include "direct.h"

#define PI_F 3.14159265358979f
#define MAX_PIECES (ICG_MAX_PIECES_PER_SIDE * ICG_MAX_PIECES_PER_SIDE)
#define COARSE_SIDE 4       /* the first test: up to 4 x 4 pieces */
#define MIN_TESTED 2        /* Radiance's MINSHADCNT: always test this many lights */
#define OTHER_MAX_SIDE 8    /* pieces a side away from camera quality (64 in all, Radiance's MAXSPART) */

/* One piece of a light as the point sees it. */
typedef struct {
    float dir[3], dist;   /* shadow ray */
    float share;          /* |cos_i| / pdf / pieces: its part of the projected solid angle */
    float spec;           /* rspec x Ward lobe x share (behind: the transmitted lobe's weight) */
    bool back;            /* behind a surface that transmits: lights it through it */
    float tr[3];          /* transmittance found by its shadow ray */
    float tint[3];        /* the light's pattern there, seen from the point (1 without one) */
    unsigned char state;  /* 0 not looked at, 1 geometry known, 2 traced */
} piece;

/* A patterned light (a distribution) cut into many pieces is evaluated at
 * the corners of TINT_CELLS x TINT_CELLS cells over it and interpolated in
 * between, rather than at each of up to 256 pieces: a distribution is
 * smooth over the few degrees a light spans, and its function costs more
 * than a shadow ray. */
#define TINT_CELLS 4

/* One light as the point sees it. */
typedef struct {
    int slot;             /* its place in the list: a light, or after them a virtual source */
    int light, ku, kv;    /* the light sampled (a virtual source's real light) */
    const icg_virtual *virt; /* a light seen in mirrors, or NULL */
    float from[3];        /* where the light is sampled from: the point, or its image in virt's mirrors */
    float inv_pieces;     /* 1 / (ku kv) */
    uint64_t pattern;     /* camera quality: the hash the positions on this light come from */
    bool shuffled;        /* perm_u, perm_v are set */
    unsigned char perm_u[ICG_MAX_PIECES_PER_SIDE], perm_v[ICG_MAX_PIECES_PER_SIDE];
    double psa;           /* projected solid angle: closed form, or an estimate */
    const icg_material *emitter; /* the light's material: its radiance, a glow's radius, a spot's cone */
    bool exact;           /* psa is the closed form */
    bool plain;           /* a planar light seen straight, without a pattern, a cone or a radius */
    float potential[3];   /* unoccluded contribution */
    float brightness;     /* its luminance: the sort key */
    float tail;           /* brightness of this and every fainter light */
    bool lattice;         /* tints holds the light's pattern at a lattice over it (light_contribution) */
    float tints[TINT_CELLS + 1][TINT_CELLS + 1][3];
} source;

/* The camera-quality positions of one light cut ku x kv for one pattern,
 * (u, v) on the light's unit square, filled as pieces are asked for: they
 * are the same for every point (only the cut changes, with the distance),
 * so neighbouring pixels reuse them rather than hash them again. */
typedef struct {
    uint64_t pattern;     /* the source's pattern hash (its light, cut and pattern) */
    int slot, ku, kv;     /* ku 0: unused */
    float dj;
    float u[MAX_PIECES], v[MAX_PIECES];
    bool known[MAX_PIECES];
} position_set;

#define POSITION_SETS 16  /* direct-mapped by the pattern hash */

struct icg_direct_scratch {
    source *sources;
    int capacity;
    piece pieces[MAX_PIECES];
    int order[MAX_PIECES];
    position_set sets[POSITION_SETS];
};

icg_status icg_direct_scratch_create(icg_direct_scratch **scratch, int light_count, icg_error *err)
{
    icg_direct_scratch *s = calloc(1, sizeof *s);
    if (s && light_count > 0)
        s->sources = calloc((size_t)light_count, sizeof *s->sources);
    if (!s || (light_count > 0 && !s->sources)) {
        free(s);
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for direct lighting of %d lights", light_count);
    }
    s->capacity = light_count;
    *scratch = s;
    return ICG_OK;
}

void icg_direct_scratch_free(icg_direct_scratch *s)
{
    if (!s)
        return;
    free(s->sources);
    free(s);
}

static inline float dot3(const float *a, const float *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Correlated multi-jittered positions (Chiu, Shirley and Wang 1994; Kensler
 * 2013) at camera quality: besides one point in each of the ku x kv pieces,
 * their u and v are each spread over ku kv distinct strata, so an occluder's
 * edge along either side of the light uncovers the points one at a time
 * (ku kv even steps across a penumbra, not ku rows). The permutations and
 * offsets are a hash of the light and the pattern: fixed on the light. */
static void multi_jitter_setup(source *src)
{
    int n[2] = {src->kv, src->ku};
    uint64_t h = src->pattern;
    for (int axis = 0; axis < 2; axis++) {
        unsigned char *perm = axis == 0 ? src->perm_u : src->perm_v;
        for (int i = 0; i < n[axis]; i++)
            perm[i] = (unsigned char)i;
        for (int i = n[axis] - 1; i > 0; i--) { /* Fisher and Yates */
            h = icg_hash_mix(h + 0x9e3779b97f4a7c15ULL);
            int j = (int)(h % (uint64_t)(i + 1));
            unsigned char t = perm[i];
            perm[i] = perm[j], perm[j] = t;
        }
    }
    src->shuffled = true;
}

/* Where in its piece a sample lies, as (u, v) on the light: multi-jittered
 * and fixed on the light at camera quality, else from the path's stream;
 * -dj scales the offset from the piece's centre (0: the centre, Radiance's
 * -dj 0). */
static void piece_position(const icg_integrator *in, icg_path *path, const icg_direct_query *q, source *src, int iu,
                           int iv, float *u, float *v)
{
    float a, b, dj = in->opt->source_jitter;
    if (!q->fine) {
        a = icg_rng_float(&path->rng);
        b = icg_rng_float(&path->rng);
        *u = icg_light_piece_uv(iu, 0.5f + dj * (a - 0.5f), src->ku);
        *v = icg_light_piece_uv(iv, 0.5f + dj * (b - 0.5f), src->kv);
        return;
    }
    position_set *set = &path->scratch->sets[src->pattern % POSITION_SETS];
    if (set->pattern != src->pattern || set->slot != src->slot || set->ku != src->ku || set->kv != src->kv ||
        set->dj != dj) {
        *set = (position_set){.pattern = src->pattern, .slot = src->slot, .ku = src->ku, .kv = src->kv, .dj = dj};
    }
    int p = iv * src->ku + iu;
    if (!set->known[p]) {
        if (!src->shuffled)
            multi_jitter_setup(src);
        uint64_t h = icg_hash_mix(src->pattern ^ ((uint64_t)iu << 16) ^ (uint64_t)iv);
        float xa = (float)(h >> 40) * (1.0f / 16777216.0f), xb = (float)((h >> 8) & 0xffffff) * (1.0f / 16777216.0f);
        a = ((float)src->perm_u[iv] + xa) / (float)src->kv;
        b = ((float)src->perm_v[iu] + xb) / (float)src->ku;
        set->u[p] = icg_light_piece_uv(iu, 0.5f + dj * (a - 0.5f), src->ku);
        set->v[p] = icg_light_piece_uv(iv, 0.5f + dj * (b - 0.5f), src->kv);
        set->known[p] = true;
    }
    *u = set->u[p];
    *v = set->v[p];
}

/* The point at (u, v) of src, seen from the point, its direction in the
 * world; *spot the spotlight's factor, false outside the cone. */
static bool sample_piece(const icg_integrator *in, icg_path *path, const source *src, float u, float v,
                         icg_light_sample *ls, float *spot, float tint[3])
{
    *spot = 1;
    if (!icg_light_sample_at(in->scene, src->light, src->from, u, v, ls) || !(ls->solid_angle > 0))
        return false;
    if (tint && src->lattice) { /* between the lattice's corners */
        float lu = u * TINT_CELLS, lv = v * TINT_CELLS;
        int a = lu >= TINT_CELLS ? TINT_CELLS - 1 : (int)lu, b = lv >= TINT_CELLS ? TINT_CELLS - 1 : (int)lv;
        float fu = lu - (float)a, fv = lv - (float)b;
        for (int k = 0; k < 3; k++)
            tint[k] = (1 - fv) * ((1 - fu) * src->tints[b][a][k] + fu * src->tints[b][a + 1][k]) +
                      fv * ((1 - fu) * src->tints[b + 1][a][k] + fu * src->tints[b + 1][a + 1][k]);
        if (!(tint[0] > 0 || tint[1] > 0 || tint[2] > 0))
            return false;
    } else if (tint) {
        tint[0] = tint[1] = tint[2] = 1;
        if (src->emitter->pattern >= 0) { /* a distribution: as a ray from the point would find it */
            icg_pattern_ray pr = {.dist = isinf(ls->distance) ? 1e10f : ls->distance};
            memcpy(pr.pos, ls->pos, sizeof pr.pos);
            memcpy(pr.dir, ls->dir, sizeof pr.dir);
            memcpy(pr.normal, ls->normal, sizeof pr.normal);
            float pert[3] = {0, 0, 0};
            icg_scene_pattern_apply(in->scene, src->emitter->pattern, &pr, path->cal, tint, pert);
            if (!(tint[0] > 0 || tint[1] > 0 || tint[2] > 0))
                return false;
        }
    }
    if (src->emitter->spot) { /* Radiance's spotout() and its focus: as if the light stood farther back */
        const icg_material *m = src->emitter;
        if (-dot3(ls->dir, m->spot_aim) < m->spot_cos)
            return false;
        float d = ls->distance / (ls->distance + m->spot_focus);
        *spot = d * d;
    }
    if (src->virt)
        icg_virtual_unfold(in, src->virt, 0, ls->dir, ls->dir);
    return true;
}

/* The lattice of a patterned light cut into more pieces than it has cells;
 * none (each piece evaluated) when a corner cannot be seen from the point. */
static void tint_lattice(const icg_integrator *in, icg_path *path, source *src)
{
    src->lattice = false;
    if (src->emitter->pattern < 0 || src->ku * src->kv <= TINT_CELLS * TINT_CELLS)
        return;
    for (int b = 0; b <= TINT_CELLS; b++)
        for (int a = 0; a <= TINT_CELLS; a++) {
            icg_light_sample ls;
            float spot;
            /* a corner exactly: the uncut light at (a, b) / TINT_CELLS; sample_piece leaves the
               tint alone when the corner cannot send light here (the -1), sets it else (0 is black) */
            src->tints[b][a][0] = -1;
            sample_piece(in, path, src, (float)a / TINT_CELLS, (float)b / TINT_CELLS, &ls, &spot, src->tints[b][a]);
            if (src->tints[b][a][0] < 0)
                return;
        }
    src->lattice = true;
}

/* The light that gets along a shadow ray of src: through glass, or for a
 * virtual source by way of its mirrors. */
static void source_shadow(const icg_integrator *in, icg_path *path, const source *src, const float above[3],
                          const float dir[3], float dist, float tr[3])
{
    if (src->virt)
        icg_virtual_transmittance(in, path, src->virt, 0, above, dir, dist, tr);
    else
        icg_shadow_transmittance(in, path, src->light, above, dir, dist, tr);
}

/* Whether a glow's sample is beyond its radius: by the distance to the
 * sample on a planar glow, to the centre of a sphere or other quadric (where
 * Radiance's samples of a sphere lie, on the disc through its centre). */
static bool beyond_reach(const icg_integrator *in, const source *src, const icg_light_sample *ls)
{
    if (src->emitter->type != ICG_MAT_GLOW)
        return false;
    float reach = src->emitter->glow_radius;
    const icg_light *l = &in->lights[src->light];
    if (l->kind != ICG_LIGHT_QUADRIC)
        return ls->distance > reach;
    const float *p = src->from;
    float d[3] = {l->centre[0] - p[0], l->centre[1] - p[1], l->centre[2] - p[2]};
    return dot3(d, d) > reach * reach;
}

/* The point in piece (iu, iv) of source src, its share and its glossy weight. */
static void piece_geometry(const icg_integrator *in, icg_path *path, const icg_direct_query *q, source *src,
                           const icg_surface *sf, int iu, int iv, piece *pc)
{
    float u, v;
    piece_position(in, path, q, src, iu, iv, &u, &v);
    icg_light_sample ls;
    pc->state = 1;
    pc->share = pc->spec = 0;
    pc->tint[0] = pc->tint[1] = pc->tint[2] = 1;
    if (src->plain && !sf->below && !sf->glossy && !sf->fresnel_diffuse) {
        /* the same as below with what cannot happen left out: most pieces are these */
        pc->back = false;
        if (!icg_planar_light_sample(&in->lights[src->light], src->from, u, v, &ls) || !(ls.solid_angle > 0))
            return;
        float cos_i = dot3(ls.dir, sf->ns), cos_g = dot3(ls.dir, sf->ng);
        if (!(cos_i > 0 && cos_g > 0))
            return;
        pc->dist = ls.distance * (1 - 1e-4f) - icg_ray_offset(ls.pos, ls.distance);
        if (!(pc->dist > 0))
            return;
        memcpy(pc->dir, ls.dir, sizeof pc->dir);
        pc->share = cos_i * (ls.solid_angle * src->inv_pieces);
        return;
    }
    float spot;
    if (!sample_piece(in, path, src, u, v, &ls, &spot, pc->tint))
        return;
    float cos_i = dot3(ls.dir, sf->ns), cos_g = dot3(ls.dir, sf->ng);
    pc->back = cos_i < 0 && cos_g < 0 && sf->below;
    if (!(cos_i > 0 && cos_g > 0) && !pc->back)
        return;
    if (beyond_reach(in, src, &ls))
        return;
    memcpy(pc->dir, ls.dir, sizeof pc->dir);
    pc->dist = isinf(ls.distance) ? INFINITY : ls.distance * (1 - 1e-4f) - icg_ray_offset(ls.pos, ls.distance);
    if (!(pc->dist > 0))
        return;
    float omega = ls.solid_angle * src->inv_pieces * spot;
    pc->share = fabsf(cos_i) * omega;
    if (pc->back && sf->tlobe) { /* Radiance's transmitted lobe, widened by the piece's size */
        float d[3] = {-sf->wo[0], -sf->wo[1], -sf->wo[2]};
        pc->spec = icg_through_value(sf->tlobe, d, ls.dir, dot3(sf->wo, sf->ns), omega);
    } else if (!pc->back && sf->glossy) {
        pc->spec = sf->rspec * icg_lobe_value(sf->lobe, sf->wo, ls.dir) * pc->share;
    }
    if (sf->fresnel_diffuse) /* only the diffuse part uses the share from here on */
        pc->share *= 1 - icg_fresnel_estimate(fabsf(cos_i));
}

/* The shadow rays of pieces pcs[idx[0..n)] whose geometry is known, 16 at
 * a time: they leave one point for one light, so Embree traverses them
 * together. In a scene with glass a blocked ray is followed through it. */
static void trace_pieces(const icg_integrator *in, icg_path *path, const source *src, const icg_surface *sf,
                         const float above[3], piece *pcs, const int *idx, int n)
{
    if (src->virt || sf->below) { /* folded back through mirrors, or from either side: one at a time */
        for (int i = 0; i < n; i++) {
            piece *pc = &pcs[idx[i]];
            if (pc->state != 1)
                continue;
            pc->state = 2;
            if (pc->share > 0 || pc->spec > 0)
                source_shadow(in, path, src, pc->back ? sf->below : above, pc->dir, pc->dist, pc->tr);
            else
                pc->tr[0] = pc->tr[1] = pc->tr[2] = 0;
        }
        return;
    }
    int batch[ICG_SHADOW_PACKET], m = 0;
    for (int i = 0; i <= n; i++) {
        piece *pc = i < n ? &pcs[idx[i]] : NULL;
        if (pc && pc->state == 1) {
            pc->state = 2;
            if (pc->share > 0 || pc->spec > 0)
                batch[m++] = idx[i];
            else
                pc->tr[0] = pc->tr[1] = pc->tr[2] = 0;
        }
        if (m == ICG_SHADOW_PACKET || (i == n && m > 0)) {
            float dir[ICG_SHADOW_PACKET][3], dist[ICG_SHADOW_PACKET];
            bool blocked[ICG_SHADOW_PACKET];
            for (int j = 0; j < m; j++) {
                memcpy(dir[j], pcs[batch[j]].dir, sizeof dir[j]);
                dist[j] = pcs[batch[j]].dist;
            }
            if (m <= 2) /* a packet's traversal costs more than two single rays */
                for (int j = 0; j < m; j++)
                    blocked[j] = icg_scene_occluded(in->scene, above, dir[j], 0, dist[j]);
            else
                icg_scene_occluded_packet(in->scene, m, above, (const float(*)[3])dir, dist, blocked);
            path->counts->shadow += (uint64_t)m;
            for (int j = 0; j < m; j++) {
                piece *b = &pcs[batch[j]];
                if (blocked[j] && in->has_see_through)
                    icg_shadow_transmittance(in, path, src->light, above, b->dir, b->dist, b->tr);
                else
                    b->tr[0] = b->tr[1] = b->tr[2] = blocked[j] ? 0.0f : 1.0f;
            }
            m = 0;
        }
    }
}

/* The coarse test's index along a side of k pieces: m of `count` spread
 * evenly from the first piece to the last, so the light's edges are tested. */
static int coarse_index(int m, int count, int k)
{
    return count == k ? m : (m * (k - 1) + (count - 1) / 2) / (count - 1);
}

/* Whether the light's own corners agree with what the coarse pieces found:
 * a sliver of light between the outermost samples and the edge must not
 * pass for shadow, nor a sliver of shadow for light. */
static bool corners_agree(const icg_integrator *in, icg_path *path, const source *src, const float above[3],
                          const icg_surface *sf, bool blocked)
{
    static const float at[4][2] = {{0.001f, 0.001f}, {0.999f, 0.001f}, {0.001f, 0.999f}, {0.999f, 0.999f}};
    float dir[4][3], dist[4];
    int n = 0;
    for (int c = 0; c < 4; c++) {
        icg_light_sample ls; /* at a corner of the light uncut */
        float spot;
        if (!sample_piece(in, path, src, at[c][0], at[c][1], &ls, &spot, NULL) || dot3(ls.dir, sf->ns) <= 0 ||
            dot3(ls.dir, sf->ng) <= 0)
            continue;
        dist[n] = isinf(ls.distance) ? INFINITY : ls.distance * (1 - 1e-4f) - icg_ray_offset(ls.pos, ls.distance);
        if (!(dist[n] > 0))
            continue;
        memcpy(dir[n++], ls.dir, sizeof dir[0]);
    }
    bool dark[4];
    if (!src->virt && !in->has_see_through && n > 2) { /* straight rays: one packet */
        icg_scene_occluded_packet(in->scene, n, above, (const float(*)[3])dir, dist, dark);
        path->counts->shadow += (uint64_t)n;
    } else {
        for (int c = 0; c < n; c++) {
            float tr[3];
            source_shadow(in, path, src, above, dir[c], dist[c], tr);
            dark[c] = tr[0] == 0 && tr[1] == 0 && tr[2] == 0;
        }
    }
    for (int c = 0; c < n; c++)
        if (dark[c] != blocked)
            return false;
    return true;
}

/* Whether the traced coarse pieces agree; *blocked tells which way, and
 * vis their share-weighted transmittance. */
static bool coarse_agree(const piece *pcs, const int *idx, int n, bool *blocked, float vis[3])
{
    int active = 0, dark = 0;
    double sum[3] = {0, 0, 0}, weight = 0;
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {0, 0, 0};
    for (int i = 0; i < n; i++) {
        const piece *pc = &pcs[idx[i]];
        if (!(pc->share > 0))
            continue;
        active++;
        dark += pc->tr[0] == 0 && pc->tr[1] == 0 && pc->tr[2] == 0;
        for (int k = 0; k < 3; k++) { /* comparisons, not fminf and fmaxf (calls here): tr is finite */
            lo[k] = pc->tr[k] < lo[k] ? pc->tr[k] : lo[k];
            hi[k] = pc->tr[k] > hi[k] ? pc->tr[k] : hi[k];
            sum[k] += (double)pc->tr[k] * pc->share;
        }
        weight += pc->share;
    }
    /* too few pieces above the horizon to judge by */
    if (active < 2)
        return false;
    if (dark == active) {
        *blocked = true;
        return true;
    }
    if (dark > 0)
        return false;
    for (int k = 0; k < 3; k++)
        if (hi[k] - lo[k] > 0.01f * hi[k])
            return false;
    *blocked = false;
    for (int k = 0; k < 3; k++)
        vis[k] = (float)(sum[k] / weight);
    return true;
}

/* What light src sends towards wo, with its shadows. */
static void light_contribution(const icg_integrator *in, icg_path *path, const icg_direct_query *q,
                               source *src, const float above[3], const icg_surface *sf, float out[3])
{
    piece *pcs = path->scratch->pieces;
    int ku = src->ku, kv = src->kv, n = ku * kv;
    const float *radiance = src->emitter->color;
    tint_lattice(in, path, src);
    if (n == 1 && !src->exact) { /* one piece (most hits of a cache record's rays): one ray */
        piece *pc = &pcs[0];
        piece_geometry(in, path, q, src, sf, 0, 0, pc);
        if (!(pc->share > 0) && !(pc->spec > 0))
            return;
        source_shadow(in, path, src, pc->back ? sf->below : above, pc->dir, pc->dist, pc->tr);
        const float *diffuse = pc->back ? sf->tdiffuse : sf->diffuse;
        const float *spec = pc->back ? sf->tspec_color : sf->spec_color;
        for (int k = 0; k < 3; k++)
            out[k] += radiance[k] * pc->tint[k] * pc->tr[k] * (diffuse[k] / PI_F * pc->share + spec[k] * pc->spec);
        return;
    }
    for (int i = 0; i < n; i++)
        pcs[i].state = 0;
    /* away from the camera a 2 x 2 first test: a cache record averages
     * hundreds of rays, so a sliver missed costs it little */
    int side = q->fine ? COARSE_SIDE : 2;
    int cu = ku < side ? ku : side, cv = kv < side ? kv : side;
    int coarse[COARSE_SIDE * COARSE_SIDE] = {0}, nc = 0;
    for (int b = 0; b < cv; b++)
        for (int a = 0; a < cu; a++) {
            int iu = coarse_index(a, cu, ku), iv = coarse_index(b, cv, kv), p = iv * ku + iu;
            coarse[nc++] = p;
            piece_geometry(in, path, q, src, sf, iu, iv, &pcs[p]);
        }
    trace_pieces(in, path, src, sf, above, pcs, coarse, nc);
    bool blocked = false;
    float vis[3] = {1, 1, 1};
    /* the corners only at camera quality: elsewhere a missed sliver is
     * averaged away with the hundreds of rays of a cache record */
    bool agreed = !sf->below && nc < n && in->opt->coarse_shadows && coarse_agree(pcs, coarse, nc, &blocked, vis) &&
                  (!q->fine || corners_agree(in, path, src, above, sf, blocked));
    if (agreed && blocked)
        return;
    /* the rest of the pieces: geometry where it is needed, rays unless agreed */
    bool need_geometry = !agreed || !src->exact || sf->glossy;
    int *rest = path->scratch->order, nr = 0;
    for (int p = 0; p < n && need_geometry; p++)
        if (pcs[p].state == 0) {
            piece_geometry(in, path, q, src, sf, p % ku, p / ku, &pcs[p]);
            rest[nr++] = p;
        }
    if (!agreed)
        trace_pieces(in, path, src, sf, above, pcs, rest, nr);
    /* front, and behind a surface that transmits (apart: sums whose index
     * is fixed stay in registers) */
    double share = 0, seen[3] = {0, 0, 0}, spec[3] = {0, 0, 0}, seen_back[3] = {0, 0, 0}, spec_back[3] = {0, 0, 0};
    for (int p = 0; p < n; p++) {
        piece *pc = &pcs[p];
        if (pc->state == 0)
            continue;
        const float *tr = pc->state == 2 && !agreed ? pc->tr : vis;
        if (pc->back) {
            for (int k = 0; k < 3; k++) {
                seen_back[k] += (double)pc->share * tr[k] * pc->tint[k];
                spec_back[k] += (double)pc->spec * tr[k] * pc->tint[k];
            }
            continue;
        }
        share += pc->share;
        for (int k = 0; k < 3; k++) {
            seen[k] += (double)pc->share * tr[k] * pc->tint[k];
            spec[k] += (double)pc->spec * tr[k] * pc->tint[k];
        }
    }
    for (int k = 0; k < 3; k++) {
        /* the closed form times the visible fraction, or the pieces' own sum */
        double diffuse_psa = src->exact ? (agreed ? src->psa * vis[k] : (share > 0 ? src->psa * seen[k] / share : 0))
                                        : seen[k];
        out[k] += radiance[k] * (float)(sf->diffuse[k] / PI_F * diffuse_psa + sf->spec_color[k] * spec[k]);
        if (sf->below)
            out[k] += radiance[k] * (float)(sf->tdiffuse[k] / PI_F * seen_back[k] + sf->tspec_color[k] * spec_back[k]);
    }
}

/* The light's share of the projected solid angle from a look at a few
 * points: its centre, or 2 x 2 piece centres when the centre is below the
 * horizon. Glossy: also the lobe's. Enough to rank a light. */
static double probe(const icg_integrator *in, const source *src, const icg_surface *sf, double *lobe,
                    double *behind)
{
    double share = 0;
    *lobe = *behind = 0;
    for (int side = 1; side <= 2 && !(share > 0) && !(*behind > 0); side++)
        for (int i = 0; i < side * side; i++) {
            icg_light_sample ls;
            float spot;
            float u = icg_light_piece_uv(i % side, 0.5f, side), v = icg_light_piece_uv(i / side, 0.5f, side);
            if (!sample_piece(in, NULL, src, u, v, &ls, &spot, NULL))
                continue;
            float cos_i = dot3(ls.dir, sf->ns);
            if (cos_i < 0 && sf->below)
                *behind += -cos_i * ls.solid_angle * spot / (side * side);
            if (cos_i <= 0)
                continue;
            double s = cos_i * ls.solid_angle * spot / (side * side);
            share += s;
            if (sf->glossy)
                *lobe += sf->rspec * icg_lobe_value(sf->lobe, sf->wo, ls.dir) * s;
        }
    return share;
}

/* Step 1 for one light: its pieces and, when the lights must be ranked
 * (more of them than are always tested), its potential. The closed form is
 * used at camera quality only: elsewhere the hundreds of rays of a cache
 * record average the pieces' own sum as well, for less. False when the
 * light cannot light the point. */
static bool source_setup(const icg_integrator *in, const icg_direct_query *q, int slot, const float above[3],
                         const icg_surface *sf, bool ranked, source *src)
{
    const icg_render_options *opt = in->opt;
    src->slot = slot;
    src->virt = slot < in->light_count ? NULL : &in->virtuals[slot - in->light_count];
    int light = src->light = src->virt ? src->virt->light : slot;
    src->emitter = &in->materials[in->lights[light].material];
    /* a virtual source is the light seen from the point's mirror image,
     * with the surface's normal turned the same way */
    float normal[3];
    const float *ns = sf->ns;
    if (src->virt) {
        if (!icg_virtual_reaches(in, src->virt, above))
            return false;
        icg_virtual_image(in, src->virt, 0, true, above, src->from);
        icg_virtual_image(in, src->virt, 0, false, sf->ns, normal);
        ns = normal;
    } else {
        memcpy(src->from, above, sizeof src->from);
    }
    if (q->fine)
        icg_light_pieces(in->scene, light, src->from, opt->camera_subdivision, ICG_MAX_PIECES_PER_SIDE, &src->ku,
                         &src->kv);
    else
        icg_light_pieces(in->scene, light, src->from, opt->source_subdivision, OTHER_MAX_SIDE, &src->ku,
                         &src->kv);
    src->inv_pieces = 1.0f / (float)(src->ku * src->kv);
    icg_light_kind kind = in->lights[light].kind;
    src->plain = !src->virt && (kind == ICG_LIGHT_TRIANGLE || kind == ICG_LIGHT_PARALLELOGRAM) &&
                 !src->emitter->spot && src->emitter->type != ICG_MAT_GLOW && src->emitter->pattern < 0;
    src->shuffled = false;
    src->pattern = icg_hash_mix(((uint64_t)q->pattern << 32) ^ ((uint64_t)(uint32_t)slot << 8) ^
                                (uint64_t)(src->ku * 17 + src->kv));
    /* the closed form has no room for a Fresnel factor that varies over the
     * light, nor for a glow's radius (within which alone it lights, piece
     * by piece as Radiance tests each sample's distance: source.c, SPROX) or
     * a spotlight's cone cutting through it */
    src->exact = q->fine && !sf->fresnel_diffuse && !sf->below && src->emitter->type != ICG_MAT_GLOW && !src->emitter->spot &&
                 src->emitter->pattern < 0 && /* nor a distribution over it */
                 icg_light_projected_solid_angle(in->scene, light, src->from, ns, &src->psa);
    if (!ranked)
        return !src->exact || src->psa > 0 || sf->glossy;
    double lobe = 0, behind = 0, share = !src->exact || sf->glossy ? probe(in, src, sf, &lobe, &behind) : 0;
    if (!src->exact)
        src->psa = share;
    if (!(src->psa > 0) && !(lobe > 0) && !(behind > 0))
        return false;
    const float *radiance = src->emitter->color, *relayed = src->virt ? src->virt->color : NULL;
    for (int k = 0; k < 3; k++)
        src->potential[k] = radiance[k] * (relayed ? relayed[k] : 1) *
                            (float)(sf->diffuse[k] / PI_F * src->psa + sf->spec_color[k] * lobe +
                                    (sf->below ? (sf->tdiffuse[k] + sf->tspec_color[k]) / PI_F * behind : 0));
    src->brightness = icg_luminance_f(src->potential);
    return src->brightness > 0;
}

static int by_brightness(const void *a, const void *b)
{
    float x = ((const source *)a)->brightness, y = ((const source *)b)->brightness;
    if (x != y)
        return x > y ? -1 : 1;
    int i = ((const source *)a)->slot, j = ((const source *)b)->slot; /* ties: a fixed order */
    return (i > j) - (i < j);
}

void icg_direct_light(const icg_integrator *in, icg_path *path, const float above[3], const icg_surface *sf,
                      const icg_direct_query *q, float out[3])
{
    source *srcs = path->scratch->sources;
    int total = in->light_count + in->virtual_count;
    bool ranked = total > MIN_TESTED;
    int count = 0;
    for (int l = 0; l < total; l++)
        if (source_setup(in, q, l, above, sf, ranked, &srcs[count]))
            count++;
    if (count == 0)
        return;
    if (!ranked) { /* every light is tested */
        for (int i = 0; i < count; i++)
            light_contribution(in, path, q, &srcs[i], above, sf, out);
        return;
    }
    qsort(srcs, (size_t)count, sizeof *srcs, by_brightness);
    float tail = 0;
    for (int i = count - 1; i >= 0; i--)
        srcs[i].tail = tail += srcs[i].brightness;
    const icg_render_options *opt = in->opt;
    /* Radiance's nshadcheck; with no more lights than are always tested it does not matter */
    int ahead = count <= MIN_TESTED ? count : (int)(pow((double)count, opt->source_certainty) + 0.5);
    float threshold = opt->source_threshold / fmaxf(q->weight, 1e-6f);
    float found[3] = {0, 0, 0};
    double tested_potential = 0, tested_found = 0;
    int i = 0;
    for (; i < count; i++) {
        float window = i + ahead >= count ? srcs[i].tail : srcs[i].tail - srcs[i + ahead].tail;
        if (i >= MIN_TESTED && window < threshold * icg_luminance_f(found))
            break;
        float c[3] = {0, 0, 0};
        light_contribution(in, path, q, &srcs[i], above, sf, c);
        for (int k = 0; k < 3; k++)
            found[k] += c[k];
        tested_potential += srcs[i].brightness;
        tested_found += icg_luminance_f(c);
    }
    /* the untested tail: their potential times the visible fraction found */
    double rate = tested_potential > 0 ? fmin(tested_found / tested_potential, 1.0) : 0.5;
    for (; i < count; i++)
        for (int k = 0; k < 3; k++)
            found[k] += (float)rate * srcs[i].potential[k];
    for (int k = 0; k < 3; k++)
        out[k] += found[k];
}
