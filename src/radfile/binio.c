/* binio: the file's bytes and Radiance's portable encodings, every read
 * checked against the end of the file. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/input.h"
#include "radfile_internal.h"

icg_status icg_octree_in_open(icg_octree_in *in, const char *path, const char *what,
                              icg_error *err)
{
    memset(in, 0, sizeof *in);
    in->path = path;
    in->what = what;
    FILE *f;
    icg_status opened = icg_input_open(path, "rb", what, &f, NULL, err);
    if (opened)
        return opened;
    icg_status st = ICG_OK;
    long end = -1;
    if (fseek(f, 0, SEEK_END) != 0 || (end = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        st = icg_error_set(err, ICG_ERR_IO, "%s: cannot read %s: %s", path, what, strerror(errno));
    } else if ((unsigned long)end > ICG_OCTREE_FILE_MAX) {
        st = icg_error_set(err, ICG_ERR_INPUT, "%s: %s of %ld bytes is larger than the %zu allowed",
                           path, what, end, ICG_OCTREE_FILE_MAX);
    } else {
        in->size = (size_t)end;
        in->data = malloc(in->size ? in->size : 1);
        if (!in->data)
            st = icg_error_set(err, ICG_ERR_NOMEM, "%s: no memory for the %zu bytes of the %s",
                               path, in->size, what);
        else if (fread(in->data, 1, in->size, f) != in->size)
            st = icg_error_set(err, ICG_ERR_IO, "%s: cannot read %s: %s", path, what,
                               ferror(f) ? strerror(errno) : "it became shorter");
    }
    fclose(f);
    if (st != ICG_OK)
        icg_octree_in_close(in);
    return st;
}

void icg_octree_in_close(icg_octree_in *in)
{
    free(in->data);
    in->data = NULL;
    in->size = in->pos = 0;
}

icg_status icg_octree_in_truncated(icg_octree_in *in, const char *why, icg_error *err)
{
    return icg_error_set(err, ICG_ERR_INPUT, "%s: truncated %s (reading %s at byte %zu of %zu)",
                         in->path, in->what, why, in->pos, in->size);
}

icg_status icg_octree_in_bad(icg_octree_in *in, icg_error *err, const char *fmt, ...)
{
    char msg[ICG_ERROR_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return icg_error_set(err, ICG_ERR_INPUT, "%s: damaged %s at byte %zu: %s", in->path, in->what,
                         in->pos, msg);
}

icg_status icg_octree_in_int(icg_octree_in *in, int siz, const char *why, int64_t *v,
                             icg_error *err)
{
    *v = 0;
    if (siz < 1 || siz > 8)
        return icg_octree_in_bad(in, err, "integer of %d bytes", siz);
    if (in->size - in->pos < (size_t)siz)
        return icg_octree_in_truncated(in, why, err);
    const unsigned char *p = in->data + in->pos;
    uint64_t u = (p[0] & 0x80) ? ~(uint64_t)0 : 0;   /* sign extension */
    for (int i = 0; i < siz; i++)
        u = u << 8 | p[i];
    in->pos += (size_t)siz;
    *v = (int64_t)u;
    return ICG_OK;
}

icg_status icg_octree_in_real(icg_octree_in *in, const char *why, double *v, icg_error *err)
{
    int64_t m = 0, e = 0;
    *v = 0;
    icg_status st = icg_octree_in_int(in, 4, why, &m, err);
    if (st == ICG_OK)
        st = icg_octree_in_int(in, 1, why, &e, err);
    if (st != ICG_OK)
        return st;
    /* mantissa in units of 1/(2^31-1), rounded to the middle of its step */
    *v = m == 0 ? 0.0 : ldexp(((double)m + (m < 0 ? -0.5 : 0.5)) / 2147483647.0, (int)e);
    return ICG_OK;
}

icg_status icg_octree_in_string(icg_octree_in *in, const char *why, const char **s,
                                icg_error *err)
{
    *s = "";
    const unsigned char *start = in->data + in->pos;
    const unsigned char *nul = memchr(start, '\0', in->size - in->pos);
    if (!nul)
        return icg_octree_in_truncated(in, why, err);
    *s = (const char *)start;
    in->pos += (size_t)(nul - start) + 1;
    return ICG_OK;
}

icg_status icg_octree_in_number(icg_octree_in *in, const char *why, double *v, icg_error *err)
{
    size_t at = in->pos;
    const char *s = "";
    *v = 0;
    icg_status st = icg_octree_in_string(in, why, &s, err);
    if (st != ICG_OK)
        return st;
    char *end;
    *v = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(*v)) {
        in->pos = at;
        return icg_octree_in_bad(in, err, "%s is \"%.40s\", not a number", why, s);
    }
    return ICG_OK;
}

icg_status icg_octree_in_header(icg_octree_in *in, const char *format, char **header,
                                icg_error *err)
{
    *header = NULL;
    const char *p = (const char *)in->data;
    if (in->size < 2 || p[0] != '#' || p[1] != '?')
        return icg_error_set(err, ICG_ERR_INPUT,
                             "%s: not a Radiance %s (it does not start with a \"#?\" header)",
                             in->path, in->what);
    const char *first_end = memchr(p, '\n', in->size);
    if (!first_end)
        return icg_octree_in_truncated(in, "the header", err);
    size_t pos = (size_t)(first_end - p) + 1, body = pos;
    char fmt[64] = "";
    for (;;) {
        const char *line = p + pos;
        const char *nl = memchr(line, '\n', in->size - pos);
        if (!nl) {
            in->pos = in->size;
            return icg_octree_in_truncated(in, "the header", err);
        }
        size_t len = (size_t)(nl - line);
        if (len == 0 || (len == 1 && line[0] == '\r'))
            break;
        if (len > 7 && memcmp(line, "FORMAT=", 7) == 0) {
            size_t a = 7, b = len;
            while (a < b && (line[a] == ' ' || line[a] == '\t'))
                a++;
            while (b > a && (line[b - 1] == ' ' || line[b - 1] == '\t' || line[b - 1] == '\r'))
                b--;
            snprintf(fmt, sizeof fmt, "%.*s", (int)(b - a), line + a);
        }
        pos += len + 1;
    }
    if (fmt[0] && strcmp(fmt, format) != 0) {
        const char *hint = !strcmp(fmt, "Radiance_octree") ? " (an octree: read it as an instance)"
                         : !strcmp(fmt, "Radiance_tmesh") ? " (a compiled mesh: read it as a mesh)"
                         : "";
        return icg_error_set(err, ICG_ERR_INPUT, "%s: not a Radiance %s: its format is %s, not %s%s",
                             in->path, in->what, fmt, format, hint);
    }
    size_t hlen = pos - body;
    *header = malloc(hlen + 1);
    if (!*header)
        return icg_error_set(err, ICG_ERR_NOMEM, "%s: no memory for the header", in->path);
    memcpy(*header, p + body, hlen);
    (*header)[hlen] = '\0';
    in->pos = pos + 1;
    return ICG_OK;
}

#define ICG_OCTREE_MAXSET 511   /* most objects a leaf may hold (Radiance's MAXSET) */

icg_status icg_octree_in_skip_tree(icg_octree_in *in, int objsize, int64_t limit,
                                   icg_error *err)
{
    /* pre-order: each tree node replaces itself with its 8 children */
    uint64_t pending = 1;
    while (pending > 0) {
        if (in->pos >= in->size)
            return icg_octree_in_truncated(in, "the octree", err);
        unsigned char kind = in->data[in->pos];
        if (kind == 2) {            /* a tree node */
            in->pos++;
            pending += 7;
            if (pending > in->size - in->pos)   /* every node takes a byte at least */
                return icg_octree_in_truncated(in, "the octree", err);
            continue;
        }
        if (kind == 1) {            /* a full leaf: a set of ids */
            in->pos++;
            int64_t n, id;
            icg_status st = icg_octree_in_int(in, objsize, "an octree leaf", &n, err);
            if (st != ICG_OK)
                return st;
            if (n < 0 || n > ICG_OCTREE_MAXSET) {
                in->pos -= (size_t)objsize;
                return icg_octree_in_bad(in, err, "an octree leaf holds %lld objects (at most %d)",
                                         (long long)n, ICG_OCTREE_MAXSET);
            }
            if ((size_t)n * (size_t)objsize > in->size - in->pos)
                return icg_octree_in_truncated(in, "an octree leaf", err);
            for (int64_t i = 0; i < n && limit > 0; i++) {
                icg_octree_in_int(in, objsize, "an octree leaf", &id, err);
                if (id < 0 || id >= limit) {
                    in->pos -= (size_t)objsize;
                    return icg_octree_in_bad(in, err, "an octree leaf names object %lld of %lld",
                                             (long long)id, (long long)limit);
                }
            }
            if (limit <= 0)
                in->pos += (size_t)n * (size_t)objsize;
        } else if (kind == 0) {     /* empty */
            in->pos++;
        } else {
            return icg_octree_in_bad(in, err, "octree node of kind %d (0, 1 or 2 expected)", kind);
        }
        pending--;
    }
    return ICG_OK;
}
