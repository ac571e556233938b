/* sceneio: the binary scene block of octrees and meshes: the writer's list of
 * type names, then each object (type index, modifier index, name, string
 * arguments, real arguments), then a terminator.  Read twice: once to check
 * it and count what it holds, once to copy it into storage of exactly that
 * size, so nothing is allocated from a count the file claims. */
#include <stdlib.h>
#include <string.h>

#include "radfile_internal.h"

#define ICG_OCTREE_MAX_TYPES 128

typedef struct {
    size_t objects, strs, reals, text;
} scene_counts;

/* Copies a string into the text storage (fill pass) or counts it. */
static const char *keep(const char *s, icg_octree_block *b, scene_counts *c)
{
    size_t n = strlen(s) + 1;
    const char *at = NULL;
    if (b->text)
        at = memcpy(b->text + c->text, s, n);
    c->text += n;
    return at;
}

static icg_status scene_pass(icg_octree_in *in, int objsize, icg_octree_block *b,
                             scene_counts *c, icg_error *err)
{
    const char *types[ICG_OCTREE_MAX_TYPES];
    int ntypes = 0;
    icg_status st;
    memset(c, 0, sizeof *c);
    for (;;) {
        const char *t;
        if ((st = icg_octree_in_string(in, "the list of types", &t, err)) != ICG_OK)
            return st;
        if (!t[0])
            break;
        if (ntypes == ICG_OCTREE_MAX_TYPES)
            return icg_octree_in_bad(in, err, "more than %d types in the list of types",
                                     ICG_OCTREE_MAX_TYPES);
        const char *k = keep(t, b, c);
        types[ntypes++] = b->text ? k : t;
    }
    for (;;) {
        int64_t ti, mod, ns, nr;
        size_t at = in->pos;
        if ((st = icg_octree_in_int(in, 1, "an object's type", &ti, err)) != ICG_OK)
            return st;
        if (ti == -1)
            break;
        if (ti < 0 || ti >= ntypes) {
            in->pos = at;
            return icg_octree_in_bad(in, err, "object %zu has type %lld; the file lists %d types",
                                     c->objects, (long long)ti, ntypes);
        }
        at = in->pos;
        if ((st = icg_octree_in_int(in, objsize, "an object's modifier", &mod, err)) != ICG_OK)
            return st;
        if (mod < -1 || mod >= (int64_t)c->objects) {
            in->pos = at;
            return icg_octree_in_bad(in, err,
                                     "object %zu (a %s) has modifier %lld, not an earlier object",
                                     c->objects, types[ti], (long long)mod);
        }
        const char *name;
        if ((st = icg_octree_in_string(in, "an object's name", &name, err)) != ICG_OK)
            return st;
        icg_octree_prim *p = b->prims ? &b->prims[c->objects] : NULL;
        if (p) {
            p->type = types[ti];
            p->modifier_index = (long)mod;
            p->modifier = mod < 0 ? "void" : b->prims[mod].name;
            p->name = keep(name, b, c);
        } else {
            keep(name, b, c);
        }
        at = in->pos;
        if ((st = icg_octree_in_int(in, 2, "an object's string count", &ns, err)) != ICG_OK)
            return st;
        if (ns < 0) {
            in->pos = at;
            return icg_octree_in_bad(in, err, "object %zu (%s) has %lld string arguments",
                                     c->objects, name, (long long)ns);
        }
        if (p) {
            p->nstr = (int)ns;
            p->strs = b->strs + c->strs;
        }
        if (ns == 0 && mod >= 0 && !strcmp(types[ti], "alias")) {
            /* a pass-through alias keeps its target as its modifier; as text
             * that is `inherit alias NAME TARGET` */
            if (p) {
                p->modifier = "inherit";
                p->modifier_index = -1;
                p->nstr = 1;
                b->strs[c->strs] = b->prims[mod].name;
            }
            c->strs++;
        }
        for (int64_t i = 0; i < ns; i++) {
            const char *s;
            if ((st = icg_octree_in_string(in, "a string argument", &s, err)) != ICG_OK)
                return st;
            const char *k = keep(s, b, c);
            if (p)
                b->strs[c->strs] = k;
            c->strs++;
        }
        at = in->pos;
        if ((st = icg_octree_in_int(in, 2, "an object's real count", &nr, err)) != ICG_OK)
            return st;
        if (nr < 0) {
            in->pos = at;
            return icg_octree_in_bad(in, err, "object %zu (%s) has %lld real arguments",
                                     c->objects, name, (long long)nr);
        }
        if ((size_t)nr * 5 > in->size - in->pos)
            return icg_octree_in_truncated(in, "real arguments", err);
        if (p) {
            p->nint = 0;
            p->nreal = (int)nr;
            p->reals = b->reals + c->reals;
        }
        for (int64_t i = 0; i < nr; i++) {
            double v;
            if ((st = icg_octree_in_real(in, "a real argument", &v, err)) != ICG_OK)
                return st;
            if (p)
                b->reals[c->reals] = v;
            c->reals++;
        }
        c->objects++;
    }
    return ICG_OK;
}

icg_status icg_octree_in_scene(icg_octree_in *in, int objsize, icg_octree_block *b,
                               icg_error *err)
{
    memset(b, 0, sizeof *b);
    size_t start = in->pos;
    scene_counts c;
    icg_status st = scene_pass(in, objsize, b, &c, err);
    if (st != ICG_OK)
        return st;
    b->prims = calloc(c.objects ? c.objects : 1, sizeof *b->prims);
    b->strs = calloc(c.strs ? c.strs : 1, sizeof *b->strs);
    b->reals = calloc(c.reals ? c.reals : 1, sizeof *b->reals);
    b->text = malloc(c.text ? c.text : 1);
    if (!b->prims || !b->strs || !b->reals || !b->text) {
        icg_octree_block_free(b);
        return icg_error_set(err, ICG_ERR_NOMEM, "%s: no memory for the %zu objects of the %s",
                             in->path, c.objects, in->what);
    }
    in->pos = start;
    scene_counts again;
    st = scene_pass(in, objsize, b, &again, err);
    if (st != ICG_OK) {   /* cannot happen: the same bytes passed once */
        icg_octree_block_free(b);
        return st;
    }
    b->count = again.objects;
    return ICG_OK;
}

void icg_octree_block_free(icg_octree_block *b)
{
    free(b->prims);
    free(b->strs);
    free(b->reals);
    free(b->text);
    memset(b, 0, sizeof *b);
}
