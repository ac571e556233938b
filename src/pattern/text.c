/* text.c: Radiance's text patterns (brighttext, colortext, mixtext): lines
 * of text set in a polygon font on a plane given by a corner and two
 * motion vectors, and the test of whether a point is on a character.
 *
 * Coordinates. R and D are turned into their dual pair (r, d: r.R = 1,
 * r.D = 0, d.D = 1, d.R = 0), so for a point p, (p - A).r counts
 * characters to the right and (p - A).d lines down, whatever the angle
 * between R and D. Across, the count is scaled to font units: 255 a
 * character cell, or mean glyph width + 255 |spacing| when a spacing is
 * given. Down, line i spans [i, i+1) and its glyphs' y runs from 255 at
 * the top to 0 at the bottom.
 *
 * Layout (in font units, as Radiance lays it out): every character gets an
 * advance from the one before. Without spacing each character that has a
 * glyph takes a 255-unit cell. With a negative spacing (cis = 255 |s|
 * units) glyphs are squeezed to their own extents, cis apart and cis from
 * the line's ends, a space taking the mean width. With a positive spacing
 * the line is squeezed and then each run up to a tab (a glyph followed by
 * three or more spaces) is stretched or shrunk, evenly over its advances,
 * to mean width + cis per character. A character is looked at only while
 * no character before it on the line starts to the right of the point
 * (Radiance walks the line from the left and stops there).
 *
 * Speed: each drawn character gets the interval of line positions where it
 * can answer, and each line a row of buckets listing the characters whose
 * interval meets the bucket, so a test finds its line by index, its bucket
 * by division, and tests one or two glyphs, each through its row list of
 * edges (font.c). */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/input.h"
#include "pattern.h"

#define MIN_BUCKET 64 /* font units */

typedef struct {
    int64_t start;  /* the character's origin on the line */
    int64_t lo, hi; /* integer positions where it may be inside: [lo, hi) */
    unsigned char c;
} placed;

typedef struct {
    int64_t width;
    int64_t bucket_size;
    long bucket_base; /* this line's buckets are bucket_first[bucket_base ..] */
    long bucket_count;
    long first_char, char_count; /* its drawn characters: chars[first_char ..] */
} text_line;

struct icg_text {
    icg_font *font;
    double origin[3], right[3], down[3]; /* right, down: the dual vectors */
    double xscale;
    int line_count;
    text_line *lines;
    placed *chars;
    long *bucket_first; /* entries of bucket b: entry[bucket_first[b] .. bucket_first[b+1]) */
    long *entry;        /* indices into chars */
};

static const char *kind_name(icg_text_kind kind)
{
    return kind == ICG_TEXT_BRIGHT ? "brighttext" : kind == ICG_TEXT_COLOR ? "colortext" : "mixtext";
}

icg_status icg_text_args_parse(icg_text_kind kind, const double *reals, int count, icg_text_args *a, icg_error *err)
{
    int need = kind == ICG_TEXT_BRIGHT ? 11 : kind == ICG_TEXT_COLOR ? 15 : 9;
    memset(a, 0, sizeof *a);
    if (count < need)
        return icg_error_set(err, ICG_ERR_INPUT,
                             "%s needs %d real arguments (origin, right and down vectors%s, then an optional "
                             "spacing), got %d",
                             kind_name(kind), need,
                             kind == ICG_TEXT_BRIGHT  ? ", foreground and background brightness"
                             : kind == ICG_TEXT_COLOR ? ", foreground and background colours"
                                                      : "",
                             count);
    int used = need < count ? need + 1 : need;
    for (int i = 0; i < used; i++)
        if (!isfinite(reals[i]))
            return icg_error_set(err, ICG_ERR_INPUT, "%s: real argument %d is not a finite number", kind_name(kind),
                                 i + 1);
    for (int k = 0; k < 3; k++) {
        a->origin[k] = reals[k];
        a->right[k] = reals[3 + k];
        a->down[k] = reals[6 + k];
        if (kind == ICG_TEXT_BRIGHT) {
            a->foreground[k] = reals[9];
            a->background[k] = reals[10];
        } else if (kind == ICG_TEXT_COLOR) {
            a->foreground[k] = reals[9 + k];
            a->background[k] = reals[12 + k];
        }
    }
    a->has_spacing = count > need;
    a->spacing = a->has_spacing ? reals[need] : 0;
    if (fabs(a->spacing) > ICG_TEXT_MAX_SPACING)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: spacing %g is beyond +-%g", kind_name(kind), a->spacing,
                             ICG_TEXT_MAX_SPACING);
    return ICG_OK;
}

static void cross(double out[3], const double a[3], const double b[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static double dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* ---- layout: the advance before each character, advance[0 .. n] ---- */

#define has_glyph icg_font_glyph_info

/* Each character with a glyph takes a whole cell. */
static void layout_uniform(const icg_font *f, const unsigned char *s, int n, int64_t *adv)
{
    adv[0] = 0;
    for (int k = 0; k < n; k++)
        adv[k + 1] = has_glyph(f, s[k], NULL) ? 255 : 0;
}

/* Glyphs at their own widths, gap apart (gap rounded down to even, half of
 * it on each side of each glyph, and as much again at the line's ends). */
static void layout_squeezed(const icg_font *f, const unsigned char *s, int n, int gap, int64_t *adv)
{
    int half = gap / 2, k = 0;
    icg_font_glyph g;
    for (; k < n && !has_glyph(f, s[k], NULL); k++) /* leading characters without glyph */
        adv[k] = 0;
    int64_t pending = half; /* what the next character adds to the position */
    for (; k < n; k++) {
        if (!has_glyph(f, s[k], &g)) {
            adv[k] = pending;
            pending = 0;
        } else if (g.vertex_count) {
            adv[k] = pending + half - g.left;
            pending = g.right + half;
        } else { /* a space */
            adv[k] = pending;
            pending = icg_font_mean_width(f);
        }
    }
    adv[n] = pending + half;
}

/* Squeezed, then each run up to a tab set to mean width + gap a character:
 * a run's characters own the advances after them (advance[k+1] for
 * character k); a glyph followed by spaces counts as one unit with them,
 * and a unit of four or more characters (a tab) ends the run. */
static void layout_proportional(const icg_font *f, const unsigned char *s, int n, int gap, int64_t *adv)
{
    layout_squeezed(f, s, n, gap, adv);
    int64_t pitch = icg_font_mean_width(f) + gap;
    icg_font_glyph g;
    int k = 0;
    while (k < n) {
        int64_t target = 0, actual = 0;
        int end = k, next;
        for (;; end = next) {
            next = end + 1;
            actual += adv[end + 1];
            if (has_glyph(f, s[end], NULL)) {
                while (next < n && has_glyph(f, s[next], &g) && g.vertex_count == 0)
                    actual += adv[++next];
                target += next - end;
            }
            if (next - end > 3 || next >= n)
                break;
        }
        int64_t adjust = target * pitch - actual;
        for (int j = k; j < next; j++) { /* spread evenly, the remainder going to the later ones */
            int64_t part = adjust / (next - j);
            adv[j + 1] += part;
            adjust -= part;
        }
        k = next;
    }
}

/* ---- building ---- */

typedef struct {
    char **lines;
    int count, capacity;
    long chars;
} line_list;

static void lines_free(line_list *l)
{
    for (int i = 0; i < l->count; i++)
        free(l->lines[i]);
    free(l->lines);
}

static icg_status lines_add(line_list *l, const char *s, size_t n, const char *where, icg_error *err)
{
    if (n > ICG_TEXT_MAX_LINE)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: a line of text is longer than %d characters", where,
                             ICG_TEXT_MAX_LINE);
    if ((long)n + 1 > ICG_TEXT_MAX_CHARS - l->chars) /* each line's end counts too, bounding empty lines */
        return icg_error_set(err, ICG_ERR_INPUT, "%s: the text has more than %ld characters", where,
                             ICG_TEXT_MAX_CHARS);
    if (l->count == l->capacity) {
        int cap = l->capacity ? 2 * l->capacity : 8;
        char **p = realloc(l->lines, (size_t)cap * sizeof *p);
        if (!p)
            return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the text");
        l->lines = p;
        l->capacity = cap;
    }
    char *copy = malloc(n + 1);
    if (!copy)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the text");
    memcpy(copy, s, n);
    copy[n] = '\0';
    l->lines[l->count++] = copy;
    l->chars += (long)n + 1;
    return ICG_OK;
}

void icg_text_free(icg_text *t)
{
    if (!t)
        return;
    icg_font_free(t->font);
    free(t->lines);
    free(t->chars);
    free(t->bucket_first);
    free(t->entry);
    free(t);
}

static icg_status set_vectors(icg_text *t, const icg_text_args *a, icg_error *err)
{
    double dxr[3];
    cross(dxr, a->down, a->right);
    cross(t->right, dxr, a->down);
    double d = dot(t->right, t->right);
    if (!(d > 1e-24))
        return icg_error_set(err, ICG_ERR_INPUT,
                             "text pattern: the right and down vectors are parallel or zero (illegal motion vector)");
    d = dot(a->down, a->down) / d;
    for (int k = 0; k < 3; k++)
        t->right[k] *= d;
    cross(t->down, a->right, dxr);
    d = dot(a->right, a->right) / dot(t->down, t->down);
    for (int k = 0; k < 3; k++) {
        t->down[k] *= d;
        t->origin[k] = a->origin[k];
    }
    t->xscale = a->has_spacing ? icg_font_mean_width(t->font) + 255.0 * fabs(a->spacing) : 255.0;
    return ICG_OK;
}

/* Lays out every line, places the drawn characters, fills the buckets. */
static icg_status build(icg_text *t, const line_list *l, const icg_text_args *a, icg_error *err)
{
    int gap = (int)(a->spacing * 255.0);
    long n_chars = l->chars + 1;
    int64_t *adv = malloc((ICG_TEXT_MAX_LINE + 1) * sizeof *adv);
    t->lines = calloc((size_t)l->count + 1, sizeof *t->lines);
    t->chars = malloc((size_t)n_chars * sizeof *t->chars);
    if (!adv || !t->lines || !t->chars) {
        free(adv);
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the text");
    }
    t->line_count = l->count;
    /* first pass: positions, widths, drawn characters and bucket counts */
    long placed_count = 0, buckets = 0;
    for (int i = 0; i < l->count; i++) {
        const unsigned char *s = (const unsigned char *)l->lines[i];
        int n = (int)strlen(l->lines[i]);
        if (gap < 0)
            layout_squeezed(t->font, s, n, -gap, adv);
        else if (gap > 0)
            layout_proportional(t->font, s, n, gap, adv);
        else
            layout_uniform(t->font, s, n, adv);
        int64_t width = 0;
        for (int k = 0; k <= n; k++)
            width += adv[k];
        if (width > INT_MAX / 2) {
            free(adv);
            return icg_error_set(err, ICG_ERR_INPUT, "text pattern: line %d is too wide to lay out", i + 1);
        }
        if (width < 0) /* proportional spacing can pull a line of tiny glyphs below nothing: none shows */
            width = 0;
        text_line *ln = &t->lines[i];
        ln->width = width;
        ln->bucket_size = width / (n > 0 ? n : 1) + 1;
        if (ln->bucket_size < MIN_BUCKET)
            ln->bucket_size = MIN_BUCKET;
        ln->bucket_base = buckets;
        ln->first_char = placed_count;
        ln->bucket_count = (long)(width / ln->bucket_size) + 1;
        buckets += ln->bucket_count;
        int64_t pos = 0, reached = INT64_MIN; /* the rightmost start so far */
        for (int k = 0; k < n; k++) {
            pos += adv[k];
            if (pos > reached)
                reached = pos;
            icg_font_glyph g;
            if (!has_glyph(t->font, s[k], &g) || !g.vertex_count)
                continue;
            int64_t lo = pos + g.left, hi = pos + g.right;
            if (lo < reached)
                lo = reached;
            if (lo < 0)
                lo = 0;
            if (hi > width)
                hi = width;
            if (lo < hi)
                t->chars[placed_count++] = (placed){pos, lo, hi, s[k]};
        }
        ln->char_count = placed_count - ln->first_char;
    }
    free(adv);
    /* second pass: the buckets, counted then filled */
    t->bucket_first = calloc((size_t)buckets + 1, sizeof *t->bucket_first);
    if (!t->bucket_first)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the text");
    for (int i = 0; i < l->count; i++) {
        const text_line *ln = &t->lines[i];
        for (long c = ln->first_char; c < ln->first_char + ln->char_count; c++)
            for (int64_t b = t->chars[c].lo / ln->bucket_size; b <= (t->chars[c].hi - 1) / ln->bucket_size; b++)
                t->bucket_first[ln->bucket_base + b + 1]++;
    }
    for (long b = 0; b < buckets; b++)
        t->bucket_first[b + 1] += t->bucket_first[b];
    long total = t->bucket_first[buckets];
    long *fill = malloc((size_t)(buckets ? buckets : 1) * sizeof *fill);
    t->entry = malloc((size_t)(total ? total : 1) * sizeof *t->entry);
    if (!t->entry || !fill) {
        free(fill);
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the text");
    }
    memcpy(fill, t->bucket_first, (size_t)buckets * sizeof *fill);
    for (int i = 0; i < l->count; i++) {
        const text_line *ln = &t->lines[i];
        for (long c = ln->first_char; c < ln->first_char + ln->char_count; c++)
            for (int64_t b = t->chars[c].lo / ln->bucket_size; b <= (t->chars[c].hi - 1) / ln->bucket_size; b++)
                t->entry[fill[ln->bucket_base + b]++] = c;
    }
    free(fill);
    return ICG_OK;
}

icg_status icg_text_from_lines(const char *font_path, const char *const *lines, int line_count,
                               const icg_text_args *args, icg_text **out, icg_error *err)
{
    *out = NULL;
    line_list l = {0};
    icg_status st = line_count < 0 ? icg_error_set(err, ICG_ERR_INPUT, "text pattern: %d lines", line_count)
                                   : ICG_OK;
    for (int i = 0; !st && i < line_count; i++)
        st = lines_add(&l, lines[i], strlen(lines[i]), "text pattern", err);
    icg_text *t = NULL;
    if (!st && !(t = calloc(1, sizeof *t)))
        st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the text");
    if (!st)
        st = icg_font_load(font_path, &t->font, err);
    if (!st)
        st = set_vectors(t, args, err);
    if (!st)
        st = build(t, &l, args, err);
    lines_free(&l);
    if (st) {
        icg_text_free(t);
        return st;
    }
    *out = t;
    return ICG_OK;
}

icg_status icg_text_from_words(const char *font_path, const char *const *words, int word_count,
                               const icg_text_args *args, icg_text **out, icg_error *err)
{
    *out = NULL;
    if (word_count < 1)
        return icg_error_set(err, ICG_ERR_INPUT, "text pattern: no words of text");
    char *line = malloc(ICG_TEXT_MAX_LINE + 1);
    if (!line)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the text");
    size_t n = 0;
    for (int i = 0; i < word_count; i++) {
        size_t w = strlen(words[i]);
        if (n + w + (i > 0) > ICG_TEXT_MAX_LINE) {
            free(line);
            return icg_error_set(err, ICG_ERR_INPUT, "text pattern: the words make a line longer than %d characters",
                                 ICG_TEXT_MAX_LINE);
        }
        if (i > 0)
            line[n++] = ' ';
        memcpy(line + n, words[i], w);
        n += w;
    }
    line[n] = '\0';
    const char *one = line;
    icg_status st = icg_text_from_lines(font_path, &one, 1, args, out, err);
    free(line);
    return st;
}

/* The lines of a text file, without their newlines (a carriage return
 * stays, as in Radiance; a NUL byte ends a line's text). */
static icg_status read_text_file(const char *path, line_list *l, icg_error *err)
{
    FILE *fp;
    icg_status opened = icg_input_open(path, "rb", "text file", &fp, NULL, err);
    if (opened)
        return opened;
    char *buf = malloc(ICG_TEXT_MAX_LINE + 1);
    if (!buf) {
        fclose(fp);
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the text");
    }
    icg_status st = ICG_OK;
    size_t n = 0;
    bool cut = false, any = false;
    int c, line = 1;
    while (!st && (c = getc(fp)) != EOF) {
        any = true;
        if (c == '\n') {
            st = lines_add(l, buf, n, path, err);
            n = 0;
            cut = false;
            any = false;
            line++;
        } else if (c == '\0') {
            cut = true;
        } else if (!cut) {
            if (n >= ICG_TEXT_MAX_LINE)
                st = icg_error_set(err, ICG_ERR_INPUT, "%s:%d: the line is longer than %d characters", path, line,
                                   ICG_TEXT_MAX_LINE);
            else
                buf[n++] = (char)c;
        }
    }
    if (!st && ferror(fp))
        st = icg_error_set(err, ICG_ERR_IO, "%s: read error: %s", path, strerror(errno));
    if (!st && any) /* a last line without newline */
        st = lines_add(l, buf, n, path, err);
    free(buf);
    fclose(fp);
    return st;
}

icg_status icg_text_from_file(const char *font_path, const char *text_path, const icg_text_args *args,
                              icg_text **out, icg_error *err)
{
    *out = NULL;
    line_list l = {0};
    icg_status st = read_text_file(text_path, &l, err);
    if (!st)
        st = icg_text_from_lines(font_path, (const char *const *)l.lines, l.count, args, out, err);
    lines_free(&l);
    return st;
}

int icg_text_line_count(const icg_text *t)
{
    return t->line_count;
}

int icg_text_line_width(const icg_text *t, int line)
{
    return line >= 0 && line < t->line_count ? (int)t->lines[line].width : 0;
}

bool icg_text_inside(const icg_text *t, const double p[3])
{
    double v[3] = {p[0] - t->origin[0], p[1] - t->origin[1], p[2] - t->origin[2]};
    double x = dot(v, t->right) * t->xscale;
    double y = dot(v, t->down);
    if (!(x >= 0 && y >= 0 && y < t->line_count)) /* also refuses NaN */
        return false;
    int li = (int)y;
    const text_line *ln = &t->lines[li];
    if (!(x < (double)ln->width))
        return false;
    int h = (int)x;
    double frac = x - h;
    double gy = ((li + 1) - y) * 255.0; /* up from the line's bottom */
    long b = ln->bucket_base + h / ln->bucket_size;
    for (long k = t->bucket_first[b]; k < t->bucket_first[b + 1]; k++) {
        const placed *c = &t->chars[t->entry[k]];
        if (h >= c->lo && h < c->hi && icg_font_inside(t->font, c->c, (double)(h - c->start) + frac, gy))
            return true;
    }
    return false;
}
