/* font.c: Radiance's polygon fonts (helvet.fnt and the like), for the text
 * patterns. A font file is a list of glyphs, each `code vertex-count` and
 * then that many `x y` pairs, integers in 0..255 with y up; `#` starts a
 * comment. A glyph with no vertices (the space) advances the pen without
 * drawing. A glyph is one polygon, filled by the even-odd rule, its holes
 * joined to the outline by a slit.
 *
 * The test of a point follows Radiance's decisions so that the same point
 * gets the same answer: the point's unit cell must lie within the glyph's
 * extent (which, as Radiance's, always takes in the middle of the box,
 * 128), a horizontal ray through the middle of the cell's row counts the
 * edges crossing it to the right, and an edge that passes through the
 * cell's column is decided by which side of it the point itself lies on.
 * To be quick, each glyph keeps, row by row, the few edges that cross that
 * row, so a test looks at a handful of edges, not the whole polygon. */
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/input.h"
#include "pattern_internal.h"

#define MAX_GLYPH_VERTICES 32000         /* Radiance's limit for one glyph */
#define MAX_FONT_VERTICES (1L << 20)     /* the whole font */
#define MAX_FONT_CROSSINGS (1L << 23)    /* (edge, row) pairs kept for the row lists */

typedef struct {
    int vertex_count;
    int left, right, bottom, top; /* extent, taking in 128 as Radiance's does */
    uint8_t *xy;                  /* x0 y0 x1 y1 ...; edge e runs from vertex e to e+1 (the last back to 0) */
    int *row_first;               /* edges crossing the middle of row r: row_edge[row_first[r-bottom] ..] */
    uint16_t *row_edge;
} glyph;

struct icg_font {
    glyph *glyphs[256];
    int mean_width, mean_height;
};

typedef icg_word_reader reader;

/* The next integer of a font file; *eof is set (and ICG_OK returned) when
 * the file ends before it and eof is not NULL; with eof NULL the end is an
 * error. */
static icg_status next_int(reader *r, long *v, bool *eof, const char *what, icg_error *err)
{
    char word[ICG_WORD_MAX];
    bool at_end;
    icg_status st = icg_next_word(r, word, &at_end, what, err);
    if (st)
        return st;
    if (at_end) {
        if (eof) {
            *eof = true;
            return ICG_OK;
        }
        return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: the font file ends where %s was expected", r->path,
                             r->line, what);
    }
    const char *p = word + (word[0] == '+' || word[0] == '-');
    bool digits = *p != '\0';
    for (; *p; p++)
        digits = digits && *p >= '0' && *p <= '9';
    errno = 0;
    *v = digits ? strtol(word, NULL, 10) : 0;
    if (!digits || errno)
        return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: expected %s (an integer), got '%s'", r->path, r->line, what,
                             word);
    if (eof)
        *eof = false;
    return ICG_OK;
}

static void glyph_free(glyph *g)
{
    if (g) {
        free(g->xy);
        free(g->row_first);
        free(g->row_edge);
        free(g);
    }
}

/* The row lists: edge e crosses the line y = r + 1/2 when r lies in
 * [min(y0, y1), max(y0, y1)), the integer form of Radiance's test. */
static icg_status build_rows(glyph *g, long *crossings, const char *path, int code, icg_error *err)
{
    int rows = g->top - g->bottom, n = g->vertex_count;
    if (!(g->row_first = calloc((size_t)rows + 1, sizeof *g->row_first)))
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory reading %s", path);
    long total = 0;
    for (int e = 0; e < n; e++) {
        int y0 = g->xy[2 * e + 1], y1 = g->xy[2 * ((e + 1) % n) + 1];
        int lo = y0 < y1 ? y0 : y1, hi = y0 < y1 ? y1 : y0;
        for (int r = lo; r < hi; r++)
            g->row_first[r - g->bottom + 1]++;
        total += hi - lo;
    }
    if (total > MAX_FONT_CROSSINGS - *crossings)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: glyph %d: the font is too complex (its edges cross more than "
                             "%ld rows in all)", path, code, MAX_FONT_CROSSINGS);
    *crossings += total;
    for (int r = 0; r < rows; r++)
        g->row_first[r + 1] += g->row_first[r];
    if (total && !(g->row_edge = malloc((size_t)total * sizeof *g->row_edge)))
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory reading %s", path);
    int *fill = malloc(((size_t)rows + 1) * sizeof *fill);
    if (!fill)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory reading %s", path);
    memcpy(fill, g->row_first, ((size_t)rows + 1) * sizeof *fill);
    for (int e = 0; e < n; e++) {
        int y0 = g->xy[2 * e + 1], y1 = g->xy[2 * ((e + 1) % n) + 1];
        int lo = y0 < y1 ? y0 : y1, hi = y0 < y1 ? y1 : y0;
        for (int r = lo; r < hi; r++)
            g->row_edge[fill[r - g->bottom]++] = (uint16_t)e;
    }
    free(fill);
    return ICG_OK;
}

/* One glyph, after its code: the vertex count and the vertices. */
static icg_status read_glyph(reader *r, icg_font *f, int code, long *vertices, long *crossings, icg_error *err)
{
    long count;
    int line = r->line;
    icg_status st = next_int(r, &count, NULL, "the number of vertices of a glyph", err);
    if (st)
        return st;
    if (count < 0 || count > MAX_GLYPH_VERTICES)
        return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: glyph %d: bad number of vertices %ld (0 to %d)", r->path,
                             r->line, code, count, MAX_GLYPH_VERTICES);
    if (count > MAX_FONT_VERTICES - *vertices)
        return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: the font has more than %ld vertices", r->path, line,
                             MAX_FONT_VERTICES);
    *vertices += count;
    glyph *g = calloc(1, sizeof *g);
    if (!g || (count && !(g->xy = malloc((size_t)count * 2)))) {
        glyph_free(g);
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory reading %s", r->path);
    }
    g->vertex_count = (int)count;
    g->left = g->right = g->bottom = g->top = 128;
    for (long k = 0; k < 2 * count; k++) {
        long v;
        bool is_x = k % 2 == 0;
        if ((st = next_int(r, &v, NULL, is_x ? "a vertex's x" : "a vertex's y", err))) {
            glyph_free(g);
            return st;
        }
        if (v < 0 || v > 255) {
            glyph_free(g);
            return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: glyph %d: vertex coordinate %ld is not in 0..255",
                                 r->path, r->line, code, v);
        }
        g->xy[k] = (uint8_t)v;
        int *lo = is_x ? &g->left : &g->bottom, *hi = is_x ? &g->right : &g->top;
        if (v < *lo)
            *lo = (int)v;
        if (v > *hi)
            *hi = (int)v;
    }
    f->glyphs[code] = g;
    return count ? build_rows(g, crossings, r->path, code, err) : ICG_OK;
}

icg_status icg_font_load(const char *path, icg_font **out, icg_error *err)
{
    *out = NULL;
    reader r = {.path = path, .line = 1, .hash_ends_word = true};
    icg_status opened = icg_input_open(path, "r", "font file", &r.fp, NULL, err);
    if (opened)
        return opened;
    icg_font *f = calloc(1, sizeof *f);
    icg_status st = f ? ICG_OK : icg_error_set(err, ICG_ERR_NOMEM, "out of memory reading %s", path);
    long vertices = 0, crossings = 0;
    while (!st) {
        long code;
        bool eof;
        if ((st = next_int(&r, &code, &eof, "a glyph's character code", err)) || eof)
            break;
        if (code < 1 || code > 255)
            st = icg_error_set(err, ICG_ERR_INPUT, "%s:%d: illegal character code %ld (1 to 255)", path, r.line,
                               code);
        else if (f->glyphs[code])
            st = icg_error_set(err, ICG_ERR_INPUT, "%s:%d: duplicate glyph for character %ld", path, r.line, code);
        else
            st = read_glyph(&r, f, (int)code, &vertices, &crossings, err);
    }
    fclose(r.fp);
    if (st) {
        icg_font_free(f);
        return st;
    }
    /* the mean extent over the glyphs that have both a width and a height */
    unsigned width_sum = 0, height_sum = 0, counted = 0;
    for (int c = 0; c < 256; c++) {
        const glyph *g = f->glyphs[c];
        if (g && g->right > g->left && g->top > g->bottom) {
            width_sum += (unsigned)(g->right - g->left);
            height_sum += (unsigned)(g->top - g->bottom);
            counted++;
        }
    }
    if (counted) {
        f->mean_width = (int)(width_sum / counted);
        f->mean_height = (int)(height_sum / counted);
    }
    *out = f;
    return ICG_OK;
}

void icg_font_free(icg_font *f)
{
    if (!f)
        return;
    for (int c = 0; c < 256; c++)
        glyph_free(f->glyphs[c]);
    free(f);
}

int icg_font_mean_width(const icg_font *f)
{
    return f->mean_width;
}

bool icg_font_glyph_info(const icg_font *f, unsigned char c, icg_font_glyph *info)
{
    const glyph *g = f->glyphs[c];
    if (!g)
        return false;
    if (info)
        *info = (icg_font_glyph){g->vertex_count, g->left, g->right, g->bottom, g->top};
    return true;
}

bool icg_font_inside(const icg_font *f, unsigned char c, double x, double y)
{
    const glyph *g = f->glyphs[c];
    if (!g || !g->vertex_count || !(x >= 0 && x < 256 && y >= 0 && y < 256))
        return false;
    int col = (int)x, row = (int)y;
    if (col < g->left || col >= g->right || row < g->bottom || row >= g->top)
        return false;
    int n = g->vertex_count, crossings = 0;
    const int *first = g->row_first + (row - g->bottom);
    for (int k = first[0]; k < first[1]; k++) {
        int e = g->row_edge[k];
        const uint8_t *p0 = g->xy + 2 * e, *p1 = g->xy + 2 * ((e + 1) % n);
        bool right0 = p0[0] > col, right1 = p1[0] > col; /* past the middle of the cell */
        if (right0 && right1)
            crossings++;
        else if (right0 || right1) /* the edge passes through the column: which side is the point on? */
            crossings += (p1[1] > p0[1]) ^ ((p0[1] - y) * (p1[0] - x) > (p0[0] - x) * (p1[1] - y));
    }
    return crossings & 1;
}
