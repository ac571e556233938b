/* parse.c: the Radiance scene language (DESIGN.md "Scenes"): primitives of
 * `modifier type identifier`, then string, integer and real arguments, each
 * list preceded by its count; `#` comments; `!` inline commands. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "base/hash.h"
#include "base/input.h"
#include "base/path.h"
#include "scene_internal.h"

#define MAX_WORD 4096
#define BINARY_SAMPLE 65536 /* bytes looked at to tell a binary file from scene text */
#define MAX_ARGS 1000000  /* a polygon of more than 333333 vertices is surely a mistake */

typedef struct {
    const char *path;
    char dir[ICG_SCENE_PATH_MAX];
    const char *text;
    size_t len, pos;
    int line;
} lexer;

typedef struct {
    char modifier[MAX_WORD], type[MAX_WORD], name[MAX_WORD];
    int line;
    int nstr, nint, nreal;
    char **strs;
    double *reals;
} primitive;

static int skip_space(lexer *lx)
{
    while (lx->pos < lx->len) {
        char c = lx->text[lx->pos];
        if (c == '\n') {
            lx->line++;
            lx->pos++;
        } else if (isspace((unsigned char)c)) {
            lx->pos++;
        } else if (c == '#') {
            while (lx->pos < lx->len && lx->text[lx->pos] != '\n')
                lx->pos++;
        } else {
            return 1;
        }
    }
    return 0;
}

/* Next word; returns 0 at end of file. A word is separated by white space,
 * and quotes (' or ") hold white space within it and are dropped, as in
 * Radiance's fgetword: `'1 - .35*(1+fnoise3(3*Px,3*Py,3*Pz))'` is one word. */
static int next_word(lexer *lx, char *word, int *line, icg_error *err, icg_status *st)
{
    *st = ICG_OK;
    if (!skip_space(lx))
        return 0;
    *line = lx->line;
    size_t n = 0;
    char quote = 0;
    while (lx->pos < lx->len) {
        char c = lx->text[lx->pos];
        if (!quote && isspace((unsigned char)c))
            break;
        lx->pos++;
        if (c == '\n')
            lx->line++;
        if (quote && c == quote) {
            quote = 0;
            continue;
        }
        if (!quote && (c == '"' || c == '\'')) {
            quote = c;
            continue;
        }
        if (n + 1 >= MAX_WORD) {
            *st = icg_error_set(err, ICG_ERR_INPUT, "%s:%d: word longer than %d characters",
                                lx->path, lx->line, MAX_WORD - 1);
            return 0;
        }
        word[n++] = c;
    }
    if (quote) {
        *st = icg_error_set(err, ICG_ERR_INPUT, "%s:%d: the quote %c opened here is never closed", lx->path, *line,
                            quote);
        return 0;
    }
    word[n] = '\0';
    return 1;
}

/* The rest of a `!` command line, with backslash-newline continuations joined. */
static icg_status read_command(lexer *lx, char *cmd, icg_error *err)
{
    size_t n = 0;
    lx->pos++; /* the '!' */
    while (lx->pos < lx->len && lx->text[lx->pos] != '\n') {
        char c = lx->text[lx->pos++];
        if (c == '\\' && lx->pos < lx->len && lx->text[lx->pos] == '\n') {
            lx->pos++;
            lx->line++;
            c = ' ';
        }
        if (n + 1 >= MAX_WORD)
            return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: command longer than %d characters",
                                 lx->path, lx->line, MAX_WORD - 1);
        cmd[n++] = c;
    }
    cmd[n] = '\0';
    return ICG_OK;
}

static icg_status expect_word(lexer *lx, char *word, const char *what, int start_line,
                              icg_error *err)
{
    int line;
    icg_status st;
    if (!next_word(lx, word, &line, err, &st)) {
        if (st)
            return st;
        return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: file ends inside a primitive: expected %s",
                             lx->path, start_line, what);
    }
    return ICG_OK;
}

static icg_status read_count(lexer *lx, int *count, const char *what, int start_line, icg_error *err)
{
    char word[MAX_WORD];
    icg_status st = expect_word(lx, word, what, start_line, err);
    if (st)
        return st;
    char *end;
    errno = 0;
    long v = strtol(word, &end, 10);
    if (*end || end == word || errno || v < 0 || v > MAX_ARGS)
        return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: expected %s, got '%s'", lx->path,
                             lx->line, what, word);
    *count = (int)v;
    return ICG_OK;
}

static void primitive_free(primitive *p)
{
    if (p->strs)
        for (int i = 0; i < p->nstr; i++)
            free(p->strs[i]);
    free(p->strs);
    free(p->reals);
    p->strs = NULL;
    p->reals = NULL;
}

/* Reads the argument lists after `modifier type name`. */
static icg_status read_arguments(lexer *lx, primitive *p, icg_error *err)
{
    char word[MAX_WORD];
    icg_status st = read_count(lx, &p->nstr, "the number of string arguments", p->line, err);
    if (st)
        return st;
    p->strs = calloc((size_t)p->nstr + 1, sizeof *p->strs);
    if (!p->strs)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    for (int i = 0; i < p->nstr; i++) {
        if ((st = expect_word(lx, word, "a string argument", p->line, err)))
            return st;
        if (!(p->strs[i] = strdup(word)))
            return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    }
    if ((st = read_count(lx, &p->nint, "the number of integer arguments", p->line, err)))
        return st;
    for (int i = 0; i < p->nint; i++) /* no supported type takes integers; read and check them */
        if ((st = expect_word(lx, word, "an integer argument", p->line, err)))
            return st;
    if ((st = read_count(lx, &p->nreal, "the number of real arguments", p->line, err)))
        return st;
    p->reals = calloc((size_t)p->nreal + 1, sizeof *p->reals);
    if (!p->reals)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    for (int i = 0; i < p->nreal; i++) {
        if ((st = expect_word(lx, word, "a real argument", p->line, err)))
            return st;
        char *end;
        double v = strtod(word, &end);
        if (*end || end == word)
            return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: %s %s: real argument %d is not a number: '%s'",
                                 lx->path, lx->line, p->type, p->name, i + 1, word);
        if (!isfinite(v))
            return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: %s %s: real argument %d is not finite: '%s'",
                                 lx->path, lx->line, p->type, p->name, i + 1, word);
        /* icgrid computes in single precision (up to 3.4e38): a larger value,
         * or one that products of radiances and areas would carry past it,
         * would turn into infinity and render black */
        if (fabs(v) > ICG_REAL_MAX)
            return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: %s %s: real argument %d is %s, beyond the %g icgrid "
                                 "computes with (single precision)", lx->path, lx->line, p->type, p->name, i + 1,
                                 word, ICG_REAL_MAX);
        p->reals[i] = v;
    }
    return ICG_OK;
}

/* `mod alias name target` has no argument lists: one word names the target. */
static icg_status read_alias_target(lexer *lx, primitive *p, icg_error *err)
{
    char word[MAX_WORD];
    icg_status st = expect_word(lx, word, "the material an alias stands for", p->line, err);
    if (st)
        return st;
    p->nstr = 1;
    if (!(p->strs = calloc(2, sizeof *p->strs)) || !(p->strs[0] = strdup(word)))
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    return ICG_OK;
}

static icg_status parse_text(icg_scene *s, lexer *lx, const icg_xform *xf, int depth, icg_error *err)
{
    int line;
    icg_status st = ICG_OK;
    for (;;) {
        if (!skip_space(lx))
            return ICG_OK;
        if (lx->text[lx->pos] == '!') {
            char *cmd = malloc(MAX_WORD);
            if (!cmd)
                return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
            line = lx->line;
            st = read_command(lx, cmd, err);
            if (!st)
                st = icg_command_run(s, cmd, lx->path, line, lx->dir, xf, depth, err);
            free(cmd);
            if (st)
                return st;
            continue;
        }
        primitive p;
        memset(&p, 0, sizeof p);
        if (!next_word(lx, p.modifier, &p.line, err, &st))
            return st;
        st = expect_word(lx, p.type, "a type", p.line, err);
        if (!st)
            st = expect_word(lx, p.name, "an identifier", p.line, err);
        if (!st && !strcmp(p.type, "alias"))
            st = read_alias_target(lx, &p, err);
        else if (!st)
            st = read_arguments(lx, &p, err);
        if (!st)
            st = icg_primitive_add(s, p.modifier, p.type, p.name, p.nstr, (const char *const *)p.strs,
                                   p.nint, p.nreal, p.reals, lx->path, p.line, lx->dir, xf, err);
        primitive_free(&p);
        if (st)
            return st;
    }
}

/* A scene load reads at most max_bytes in all (--max-scene-bytes): an
 * include bomb (12 levels each including the next 4 times) is small on disk
 * and endless to read. Charged before the bytes are read or parsed, each
 * file at least ICG_SCENE_READ_MIN. */
icg_status icg_scene_charge_bytes(icg_scene *s, uint64_t bytes, const char *origin, icg_error *err)
{
    if (s->max_bytes && bytes > s->max_bytes - s->bytes_read)
        return icg_error_set(err, ICG_ERR_INPUT,
                             "%s: the scene reads more than %llu bytes (--max-scene-bytes) counting every file, "
                             "at least 4 KiB, every time one is included; an include loop? if the scene is that "
                             "big, give a larger --max-scene-bytes N",
                             origin, (unsigned long long)s->max_bytes);
    s->bytes_read += bytes;
    return ICG_OK;
}

/* Reads a whole regular file into a NUL-terminated buffer the caller frees:
 * no more than its size when opened (a file growing meanwhile is read as it
 * was), which the scene's byte cap has allowed first. */
static icg_status read_whole_file(icg_scene *s, const char *path, const char *what, char **text, size_t *len,
                                  icg_error *err)
{
    FILE *fp;
    uint64_t size;
    icg_status st = icg_input_open(path, "rb", what, &fp, &size, err);
    if (st)
        return st;
    /* every read costs at least ICG_SCENE_READ_MIN (opening a file is not
     * free), so a bomb of tiny files meets the byte cap too: 4^12 reads are
     * 64 GiB, while a real scene's thousands of includes cost megabytes */
    if (size >= SIZE_MAX || (st = icg_scene_charge_bytes(s, size > ICG_SCENE_READ_MIN ? size : ICG_SCENE_READ_MIN,
                                                         path, err))) {
        fclose(fp);
        return st ? st : icg_error_set(err, ICG_ERR_INPUT, "%s: too large to read", path);
    }
    char *buf = malloc((size_t)size + 1);
    if (!buf) {
        fclose(fp);
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory reading %s (%llu bytes)", path,
                             (unsigned long long)size);
    }
    size_t n = fread(buf, 1, (size_t)size, fp);
    int failed = ferror(fp);
    fclose(fp);
    if (failed) {
        free(buf);
        return icg_error_set(err, ICG_ERR_IO, "%s: read error", path);
    }
    buf[n] = '\0';
    *text = buf;
    *len = n;
    return ICG_OK;
}

icg_status icg_scene_read_file(icg_scene *s, const char *path, const char *what, char **text, size_t *len,
                               icg_error *err)
{
    icg_status st = read_whole_file(s, path, what, text, len, err);
    if (!st)
        s->hash = icg_hash_bytes(s->hash, *text, *len);
    return st;
}

icg_status icg_scene_find_file(const char *dir, const char *name, char *out, size_t size, icg_error *err)
{
    icg_status st = icg_path_join(dir, name, out, size, err);
    if (st || access(out, R_OK) == 0)
        return st;
    const char *raypath = getenv("RAYPATH");
    for (const char *p = raypath && name[0] != '/' ? raypath : ""; *p;) {
        size_t n = strcspn(p, ":");
        if (n > 0 && n + strlen(name) + 2 < size) {
            snprintf(out, size, "%.*s/%s", (int)n, p, name);
            if (access(out, R_OK) == 0)
                return ICG_OK;
        }
        p += n + (p[n] == ':');
    }
    return icg_error_set(err, ICG_ERR_INPUT, "cannot find '%s' next to the scene file or on RAYPATH", name);
}

icg_status icg_scene_hash_file(icg_scene *s, const char *path, const char *what, icg_error *err)
{
    char *text;
    size_t len;
    icg_status st = icg_scene_read_file(s, path, what, &text, &len, err);
    if (!st)
        free(text);
    return st;
}

icg_status icg_parse_buffer(icg_scene *s, const char *text, size_t len, const char *origin, const char *dir,
                            const icg_xform *xf, int depth, icg_error *err)
{
    if (depth > ICG_SCENE_MAX_DEPTH)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: files included more than %d deep (an include loop?)",
                             origin, ICG_SCENE_MAX_DEPTH);
    /* refused before parsing, so no message quotes a binary file's bytes */
    if (icg_input_is_binary((const unsigned char *)text, len < BINARY_SAMPLE ? len : BINARY_SAMPLE) ||
        memchr(text, '\0', len))
        return icg_error_set(err, ICG_ERR_INPUT, "%s: not a scene file (binary data)", origin);
    lexer lx = {.path = origin, .text = text, .len = len, .pos = 0, .line = 1};
    snprintf(lx.dir, sizeof lx.dir, "%s", dir ? dir : ".");
    return parse_text(s, &lx, xf, depth, err);
}

icg_status icg_parse_file(icg_scene *s, const char *path, const icg_xform *xf, int depth,
                          icg_error *err)
{
    if (depth > ICG_SCENE_MAX_DEPTH)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: files included more than %d deep (an include loop?)",
                             path, ICG_SCENE_MAX_DEPTH);
    char *text;
    size_t len;
    icg_status st = icg_scene_read_file(s, path, "scene file", &text, &len, err);
    if (st)
        return st;
    char dir[ICG_SCENE_PATH_MAX];
    icg_path_dirname(path, dir, sizeof dir);
    st = icg_parse_buffer(s, text, len, path, dir, xf, depth, err);
    free(text);
    return st;
}
