/* octree: Radiance's frozen octree (oconv -f): header, format number (283
 * plus the size of an object id), the bounding cube as four number strings,
 * the names of the scene files (none when frozen), the object count, the
 * pre-order tree, then the scene block with every object. */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "radfile_internal.h"

#define ICG_OCTREE_MAGIC 283   /* 4 * 8 + 251 */

/* The octree's format number gives the size of its object ids. */
static icg_status read_objsize(icg_octree_in *in, int magic, int *objsize, icg_error *err)
{
    int64_t v;
    icg_status st = icg_octree_in_int(in, 2, "the format number", &v, err);
    if (st != ICG_OK)
        return st;
    if (v - magic < 1 || v - magic > 8) {
        in->pos -= 2;
        return icg_octree_in_bad(in, err, "format number %lld (%d to %d expected)", (long long)v,
                                 magic + 1, magic + 8);
    }
    *objsize = (int)(v - magic);
    return ICG_OK;
}

/* The scene file names of a non-frozen octree, for the message. */
static icg_status refuse_unfrozen(icg_octree_in *in, const char *first, icg_error *err)
{
    char names[512];
    size_t n = 0;
    int count = 0, cut = 0;
    for (const char *s = first; s[0];) {
        if (n + strlen(s) + 2 < sizeof names - 8)
            n += (size_t)snprintf(names + n, sizeof names - n, "%s%s", count ? " " : "", s);
        else
            cut = 1;
        count++;
        if (icg_octree_in_string(in, "the scene file names", &s, NULL) != ICG_OK)
            break;
    }
    if (cut)
        snprintf(names + n, sizeof names - n, " ...");
    return icg_error_set(err, ICG_ERR_INPUT,
                         "%s: the octree is not frozen: it refers to %d scene file%s (%s) instead of "
                         "holding them; make it with `oconv -f` (or read those files)",
                         in->path, count, count == 1 ? "" : "s", names);
}

icg_status icg_octree_read(const char *path, icg_octree_scene *out, icg_error *err)
{
    memset(out, 0, sizeof *out);
    icg_octree_in in;
    icg_status st = icg_octree_in_open(&in, path, "octree", err);
    if (st != ICG_OK)
        return st;
    char *header = NULL;
    icg_octree_block b = {0};
    int objsize = 0;
    int64_t nobj = 0;
    const char *s;
    double cube[4];
    static const char *const cube_what[4] = {"the cube's x", "the cube's y", "the cube's z",
                                             "the cube's size"};
    if ((st = icg_octree_in_header(&in, "Radiance_octree", &header, err)) != ICG_OK)
        goto done;
    if ((st = read_objsize(&in, ICG_OCTREE_MAGIC, &objsize, err)) != ICG_OK)
        goto done;
    for (int i = 0; i < 4; i++)
        if ((st = icg_octree_in_number(&in, cube_what[i], &cube[i], err)) != ICG_OK)
            goto done;
    if (!(cube[3] > 0)) {
        st = icg_octree_in_bad(&in, err, "the cube's size is %g", cube[3]);
        goto done;
    }
    if ((st = icg_octree_in_string(&in, "the scene file names", &s, err)) != ICG_OK)
        goto done;
    if (s[0]) {
        st = refuse_unfrozen(&in, s, err);
        goto done;
    }
    if ((st = icg_octree_in_int(&in, objsize, "the object count", &nobj, err)) != ICG_OK)
        goto done;
    if (nobj < 0 || (uint64_t)nobj > in.size) {   /* every object takes bytes */
        in.pos -= (size_t)objsize;
        st = icg_octree_in_bad(&in, err, "object count %lld", (long long)nobj);
        goto done;
    }
    if ((st = icg_octree_in_skip_tree(&in, objsize, nobj, err)) != ICG_OK)
        goto done;
    if (in.pos >= in.size) {
        st = icg_error_set(err, ICG_ERR_INPUT,
                           "%s: the octree holds no scene after its tree (truncated, or not "
                           "made with `oconv -f`)", path);
        goto done;
    }
    if ((st = icg_octree_in_scene(&in, objsize, &b, err)) != ICG_OK)
        goto done;
    if (b.count != (size_t)nobj) {
        st = icg_error_set(err, ICG_ERR_INPUT, "%s: damaged octree: it says %lld objects but holds %zu",
                           path, (long long)nobj, b.count);
        goto done;
    }
    for (int i = 0; i < 3; i++)
        out->origin[i] = cube[i];
    out->size = cube[3];
    out->prims = b.prims;
    out->prim_count = b.count;
    out->text_ = b.text;
    out->strs_ = b.strs;
    out->reals_ = b.reals;
    out->header = header;
    header = NULL;
    memset(&b, 0, sizeof b);
done:
    free(header);
    icg_octree_block_free(&b);
    icg_octree_in_close(&in);
    return st;
}

void icg_octree_scene_free(icg_octree_scene *s)
{
    if (!s)
        return;
    free(s->prims);
    free(s->header);
    free(s->text_);
    free(s->strs_);
    free(s->reals_);
    memset(s, 0, sizeof *s);
}

/* A word as Radiance text: quoted when it holds blanks or is empty. */
static int put_word(FILE *f, const char *w)
{
    int plain = w[0] != '\0';
    for (const char *c = w; *c; c++)
        if (isspace((unsigned char)*c) || *c == '"')
            plain = 0;
    if (plain)
        return fputs(w, f) < 0 ? EOF : 0;
    if (!strchr(w, '"'))
        return fprintf(f, "\"%s\"", w) < 0 ? EOF : 0;
    return fprintf(f, "'%s'", w) < 0 ? EOF : 0;
}

int icg_octree_prim_write(FILE *f, const icg_octree_prim *p)
{
    int bad = 0;
    bad |= put_word(f, p->modifier);
    bad |= fputc(' ', f) == EOF;
    bad |= put_word(f, p->type);
    bad |= fputc(' ', f) == EOF;
    bad |= put_word(f, p->name);
    if (!strcmp(p->type, "alias") && p->nstr == 1 && !p->nint && !p->nreal) {
        bad |= fputc(' ', f) == EOF;   /* `MOD alias NAME TARGET` */
        bad |= put_word(f, p->strs[0]);
        bad |= fputs("\n\n", f) < 0;
        return bad ? EOF : 0;
    }
    bad |= fprintf(f, "\n%d", p->nstr) < 0;
    for (int i = 0; i < p->nstr; i++) {
        bad |= fputc(' ', f) == EOF;
        bad |= put_word(f, p->strs[i]);
    }
    bad |= fprintf(f, "\n%d\n%d", p->nint, p->nreal) < 0;
    for (int i = 0; i < p->nreal; i++)
        bad |= fprintf(f, " %.17g", p->reals[i]) < 0;
    bad |= fputs("\n\n", f) < 0;
    return bad ? EOF : 0;
}
