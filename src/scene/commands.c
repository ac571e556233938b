/* commands.c: inline `!` commands, evaluated in process as a pipeline of
 * built-ins: a source (`xform ... files`, a generator, or with
 * --allow-commands a program run without a shell) followed by `xform`
 * filters. `gen | xform A | xform B` reads the generator's primitives under
 * B after A, exactly as the text would flow through the real pipeline. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "base/input.h"
#include "base/path.h"
#include "gen/gen.h"
#include "scene_internal.h"

#define MAX_COMMAND_OUTPUT ((size_t)1 << 30) /* what a program may print: a scene, not a disk */
#define MAX_ARRAY 100000                      /* copies one xform -a makes */

typedef struct {
    icg_scene *s;
    const char *file; /* the scene file and line of the command, for messages */
    int line;
    const char *dir;  /* where relative names resolve */
    int depth;
    const icg_command *cmd;
} pipeline;

/* xform's options, read from the words of one xform stage. */
typedef struct {
    const char *modifier;   /* -m */
    char prefix[ICG_XFORM_NAME_MAX]; /* -n (several join with '.') */
    bool invert;            /* -I */
    int transform_first;    /* index of the first transform option */
    int array_at;           /* index of -a, or -1 */
    long array_count;       /* its count (1 without -a) */
    int file_first;         /* index of the first file name (word_count: none, read the pipe) */
} xform_options;

static icg_status xform_read_options(const icg_command_stage *st, const char *where, xform_options *o,
                                     icg_error *err)
{
    memset(o, 0, sizeof *o);
    o->array_at = -1;
    o->array_count = 1;
    char *const *w = st->words;
    int n = st->word_count, i = 1;
    for (; i < n; i++) { /* the naming options come before the transform, as in Radiance's xform */
        if (!strcmp(w[i], "-m") || !strcmp(w[i], "-n")) {
            if (i + 1 >= n)
                return icg_error_set(err, ICG_ERR_INPUT, "%s: xform %s needs a name", where, w[i]);
            if (w[i][1] == 'm') {
                if (!o->modifier) /* the first -m counts */
                    o->modifier = w[i + 1];
            } else {
                size_t have = strlen(o->prefix);
                if (have + strlen(w[i + 1]) + 2 > sizeof o->prefix)
                    return icg_error_set(err, ICG_ERR_INPUT, "%s: xform -n names longer than %d characters",
                                         where, ICG_XFORM_NAME_MAX - 1);
                snprintf(o->prefix + have, sizeof o->prefix - have, "%s%s", have ? "." : "", w[i + 1]);
            }
            i++;
        } else if (!strcmp(w[i], "-c") || !strcmp(w[i], "-e")) {
            /* whether xform expands commands or passes them on for later:
             * icgrid reads the same primitives either way */
        } else if (!strcmp(w[i], "-I")) {
            o->invert = !o->invert;
        } else if (!strcmp(w[i], "-f")) {
            return icg_error_set(err, ICG_ERR_INPUT, "%s: xform -f (arguments from a file) is not supported: "
                                 "write one !xform line per copy", where);
        } else {
            break;
        }
    }
    o->transform_first = i;
    for (; i < n; i++) { /* no value of a transform option and no file name is "-a" */
        if (!strcmp(w[i], "-a")) {
            char *end;
            long count = i + 1 < n ? strtol(w[i + 1], &end, 10) : 0;
            if (i + 1 >= n || *end || end == w[i + 1] || count < 1 || count > MAX_ARRAY)
                return icg_error_set(err, ICG_ERR_INPUT, "%s: xform -a needs a count from 1 to %d", where,
                                     MAX_ARRAY);
            if (o->array_at >= 0)
                return icg_error_set(err, ICG_ERR_INPUT, "%s: xform takes one -a", where);
            o->array_at = i;
            o->array_count = count;
        }
        if (!strcmp(w[i], "-m") || !strcmp(w[i], "-n") || !strcmp(w[i], "-I"))
            return icg_error_set(err, ICG_ERR_INPUT, "%s: xform %s must come before the transform options",
                                 where, w[i]);
    }
    /* the file names follow the transform; icg_xform_parse finds where it ends */
    o->file_first = n;
    return ICG_OK;
}

/* The transform of copy `copy` of an xform stage, composed after `parent`:
 * -a N becomes -i copy (Radiance's xform), and the copy's names get its number. */
static icg_status xform_copy(const icg_command_stage *st, const xform_options *o, long copy, const icg_xform *parent,
                             const char *where, icg_xform *out, int *file_first, icg_error *err)
{
    const char *args[ICG_COMMAND_MAX_WORDS];
    char count[32];
    int n = 0;
    for (int i = o->transform_first; i < st->word_count; i++) {
        if (i == o->array_at) {
            snprintf(count, sizeof count, "%ld", copy);
            args[n++] = "-i";
            args[n++] = count;
            i++;
        } else {
            args[n++] = st->words[i];
        }
    }
    int first = 0;
    if (icg_xform_parse(args, n, parent, out, &first, err))
        return icg_error_prefix(err, "%s: xform: ", where);
    *file_first = o->transform_first + first;
    char local[ICG_XFORM_NAME_MAX];
    if (o->array_at >= 0 && o->prefix[0]) {
        if (snprintf(local, sizeof local, "%s.%ld", o->prefix, copy) >= (int)sizeof local)
            return icg_error_set(err, ICG_ERR_INPUT, "%s: xform: the name '%s.%ld' is longer than %d characters",
                                 where, o->prefix, copy, ICG_XFORM_NAME_MAX - 1);
    } else if (o->array_at >= 0)
        snprintf(local, sizeof local, "a%ld", copy);
    else
        snprintf(local, sizeof local, "%s", o->prefix);
    if (local[0]) { /* an inner xform names first, the outer ones prefix its names */
        size_t have = strlen(parent->prefix);
        if (have + strlen(local) + 2 > sizeof out->prefix)
            return icg_error_set(err, ICG_ERR_INPUT, "%s: xform -n names longer than %d characters", where,
                                 ICG_XFORM_NAME_MAX - 1);
        memmove(out->prefix, parent->prefix, have); /* out->prefix may be parent->prefix's copy */
        if (have)
            out->prefix[have++] = '.';
        memcpy(out->prefix + have, local, strlen(local) + 1);
    }
    if (o->modifier && !parent->modifier[0]) { /* the outermost -m wins */
        if (strlen(o->modifier) >= sizeof out->modifier)
            return icg_error_set(err, ICG_ERR_INPUT, "%s: xform -m name longer than %d characters", where,
                                 ICG_XFORM_NAME_MAX - 1);
        snprintf(out->modifier, sizeof out->modifier, "%s", o->modifier);
    }
    out->inverted = parent->inverted != o->invert;
    return ICG_OK;
}

static icg_status run_stage(const pipeline *p, int k, const icg_xform *xf, icg_error *err);

/* The source stage `xform ... file ...`: each file under each copy's transform. */
static icg_status xform_files(const pipeline *p, const icg_command_stage *st, int first, const icg_xform *xf,
                              const char *where, icg_error *err)
{
    for (int i = first; i < st->word_count; i++) {
        if (st->words[i][0] == '-')
            return icg_error_set(err, ICG_ERR_INPUT, "%s: xform: option '%s' after the file names", where,
                                 st->words[i]);
        char path[ICG_SCENE_PATH_MAX];
        icg_status status = icg_path_join(p->dir, st->words[i], path, sizeof path, err);
        if (status)
            return icg_error_prefix(err, "%s: ", where);
        if (access(path, R_OK) != 0) /* a missing file is reported where it was named */
            return icg_error_set(err, ICG_ERR_INPUT, "%s: xform: cannot open %s: %s", where, path, strerror(errno));
        if ((status = icg_input_check(path, "scene file", err))) /* so is a folder or a device */
            return icg_error_prefix(err, "%s: xform: ", where);
        if (p->depth + 1 > ICG_SCENE_MAX_DEPTH)
            return icg_error_set(err, ICG_ERR_INPUT, "%s: xform: files included more than %d deep "
                                 "(an include loop?)", where, ICG_SCENE_MAX_DEPTH);
        if ((status = icg_parse_file(p->s, path, xf, p->depth + 1, err)))
            return status;
    }
    return ICG_OK;
}

static icg_status run_xform(const pipeline *p, int k, const icg_xform *xf, icg_error *err)
{
    const icg_command_stage *st = &p->cmd->stages[k];
    char where[ICG_SCENE_PATH_MAX + 32];
    snprintf(where, sizeof where, "%s:%d", p->file, p->line);
    xform_options o;
    icg_status status = xform_read_options(st, where, &o, err);
    for (long copy = 0; !status && copy < o.array_count; copy++) {
        icg_xform local;
        int first = 0;
        if ((status = xform_copy(st, &o, copy, xf, where, &local, &first, err)))
            break;
        if (k == 0) {
            if (first >= st->word_count)
                return icg_error_set(err, ICG_ERR_INPUT, "%s: !xform needs a file to transform "
                                     "(it reads standard input only after a '|')", where);
            status = xform_files(p, st, first, &local, where, err);
        } else {
            if (first < st->word_count)
                return icg_error_set(err, ICG_ERR_INPUT, "%s: xform after a '|' transforms what comes through "
                                     "the pipe, not the file '%s'", where, st->words[first]);
            status = run_stage(p, k - 1, &local, err);
        }
    }
    return status;
}

/* One of Radiance's generators, built in (src/gen/): its text is read as
 * the program's output would be. */
static icg_status run_generator(const pipeline *p, const icg_command_stage *st, const icg_xform *xf, icg_error *err)
{
    icg_gen_text text = {0};
    icg_status status = icg_gen_run(st->word_count, (const char *const *)st->words, p->dir, &text, err);
    if (status) {
        icg_gen_text_free(&text);
        return icg_error_prefix(err, "%s:%d: ", p->file, p->line);
    }
    char origin[ICG_SCENE_PATH_MAX + 64];
    snprintf(origin, sizeof origin, "%s:%d: output of %s", p->file, p->line, st->words[0]);
    status = icg_scene_charge_bytes(p->s, text.len, origin, err);
    if (!status)
        status = icg_parse_buffer(p->s, text.text ? text.text : "", text.len, origin, p->dir, xf, p->depth + 1, err);
    icg_gen_text_free(&text);
    return status;
}

/* A program that is not built in, when the scene allows it: run without a
 * shell, its output read as scene text. */
static icg_status run_program(const pipeline *p, const icg_command_stage *st, const icg_xform *xf, icg_error *err)
{
    char *text;
    size_t len;
    icg_status status = icg_command_capture(st->words, p->dir, MAX_COMMAND_OUTPUT, &text, &len, err);
    if (status)
        return icg_error_prefix(err, "%s:%d: ", p->file, p->line);
    char origin[ICG_SCENE_PATH_MAX + 64];
    snprintf(origin, sizeof origin, "%s:%d: output of %s", p->file, p->line, st->words[0]);
    status = icg_scene_charge_bytes(p->s, len, origin, err);
    if (!status)
        status = icg_parse_buffer(p->s, text, len, origin, p->dir, xf, p->depth + 1, err);
    free(text);
    return status;
}

static icg_status run_stage(const pipeline *p, int k, const icg_xform *xf, icg_error *err)
{
    const icg_command_stage *st = &p->cmd->stages[k];
    const char *name = st->words[0];
    if (!strcmp(name, "xform"))
        return run_xform(p, k, xf, err);
    if (k > 0)
        return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: '%s' after a '|': icgrid's pipelines are a source "
                             "followed by xform stages", p->file, p->line, name);
    if (icg_gen_known(name))
        return run_generator(p, st, xf, err);
    if (p->s->allow_commands)
        return run_program(p, st, xf, err);
    return icg_error_set(err, ICG_ERR_INPUT,
                         "%s:%d: inline command '!%s' is not built into icgrid (built in: xform, genbox, genprism, "
                         "genblinds, gensky, gendaylit, genrev, genworm, gensurf); "
                         "icgrid never runs a shell, and runs other programs only with --allow-commands",
                         p->file, p->line, name);
}

icg_status icg_command_run(icg_scene *s, const char *text, const char *file, int line,
                           const char *dir, const icg_xform *xf, int depth, icg_error *err)
{
    char where[ICG_SCENE_PATH_MAX + 32];
    snprintf(where, sizeof where, "%s:%d", file, line);
    char *buf = strdup(text);
    icg_command *cmd = malloc(sizeof *cmd);
    icg_status st = buf && cmd ? ICG_OK : icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    if (!st)
        st = icg_command_split(buf, cmd, where, err);
    if (!st) {
        pipeline p = {.s = s, .file = file, .line = line, .dir = dir, .depth = depth, .cmd = cmd};
        st = run_stage(&p, cmd->stage_count - 1, xf, err);
    }
    free(cmd);
    free(buf);
    return st;
}
