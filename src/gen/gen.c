/* gen: the dispatch from a generator's name to its implementation, the
 * output buffer, and the argument readers every generator uses. */
#include "gen/gen_internal.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/number.h"

static const struct {
    const char *name;
    icg_gen_fn fn;
} generators[] = {
    {"genbox", icg_gen_genbox},       {"genprism", icg_gen_genprism}, {"genblinds", icg_gen_genblinds},
    {"gensky", icg_gen_gensky},       {"gendaylit", icg_gen_gendaylit}, {"genrev", icg_gen_genrev},
    {"genworm", icg_gen_genworm},     {"gensurf", icg_gen_gensurf},
};

/* The generator's name without a directory ("/usr/bin/genbox" -> "genbox"),
 * since a scene may name the program by its path. */
static const char *base_name(const char *name)
{
    const char *slash = strrchr(name, '/');
    return slash ? slash + 1 : name;
}

static icg_gen_fn lookup(const char *name)
{
    if (!name)
        return NULL;
    name = base_name(name);
    for (size_t k = 0; k < sizeof generators / sizeof generators[0]; k++)
        if (!strcmp(name, generators[k].name))
            return generators[k].fn;
    return NULL;
}

bool icg_gen_known(const char *name)
{
    return lookup(name) != NULL;
}

icg_status icg_gen_run(int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                       icg_error *err)
{
    if (argc < 1 || !argv || !argv[0])
        return icg_error_set(err, ICG_ERR_INPUT, "generator: no program name given");
    if (!out)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: no output buffer", argv[0]);
    for (int i = 0; i < argc; i++)
        if (!argv[i])
            return icg_error_set(err, ICG_ERR_INPUT, "%s: argument %d is missing (NULL)", argv[0], i);
    icg_gen_fn fn = lookup(argv[0]);
    if (!fn)
        return icg_error_set(err, ICG_ERR_INPUT,
                             "%s: not a generator icgrid has built in (genbox, genprism, genblinds, "
                             "gensky, gendaylit, genrev, genworm, gensurf); icgrid runs no other commands",
                             argv[0]);
    size_t before = out->len;
    icg_status st = fn(argc, argv, dir, out, err);
    if (st != ICG_OK && out->text) {
        /* an error leaves the buffer as it was, not half a box */
        out->len = before;
        out->text[before] = '\0';
    }
    return st;
}

void icg_gen_text_free(icg_gen_text *t)
{
    if (!t)
        return;
    free(t->text);
    t->text = NULL;
    t->len = t->cap = 0;
}

static icg_status reserve(icg_gen_text *out, size_t extra, icg_error *err)
{
    if (out->cap - out->len > extra)
        return ICG_OK;
    if (extra > SIZE_MAX / 2 - out->len)
        return icg_error_set(err, ICG_ERR_NOMEM, "generator output too large");
    size_t cap = out->cap ? out->cap : 256;
    while (cap - out->len <= extra)
        cap *= 2;
    char *p = realloc(out->text, cap);
    if (!p)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %zu bytes of generator output", cap);
    out->text = p;
    out->cap = cap;
    return ICG_OK;
}

icg_status icg_gen_printf(icg_gen_text *out, icg_error *err, const char *fmt, ...)
{
    char small[256];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0)
        return icg_error_set(err, ICG_ERR_INPUT, "generator: cannot format output");
    icg_status st = reserve(out, (size_t)n + 1, err);
    if (st)
        return st;
    if ((size_t)n < sizeof small) {
        memcpy(out->text + out->len, small, (size_t)n + 1);
    } else {
        va_start(ap, fmt);
        vsnprintf(out->text + out->len, (size_t)n + 1, fmt, ap);
        va_end(ap);
    }
    out->len += (size_t)n;
    return ICG_OK;
}

/* One word of the header, quoted as Radiance quotes it (an empty word or one
 * with blanks in "", one holding a " after its start in '', one holding a '
 * in ""); a line break becomes a blank, so the comment stays one line. */
static icg_status header_word(icg_gen_text *out, const char *w, icg_error *err)
{
    bool space = !*w;
    char quote = 0;
    for (const char *c = w; *c; c++) {
        if (isspace((unsigned char)*c))
            space = true;
        else if (c > w && *c == '"' && c[1])
            quote = '\'';
        else if (c > w && *c == '\'' && c[1])
            quote = '"';
    }
    if ((space || quote) && !quote)
        quote = '"';
    icg_status st = quote ? icg_gen_printf(out, err, "%c", quote) : ICG_OK;
    for (const char *c = w; *c && !st; c++) {
        size_t n = strcspn(c, "\n\r");
        if (n)
            st = icg_gen_printf(out, err, "%.*s", (int)n, c);
        c += n;
        if (!*c)
            break;
        if (!st)
            st = icg_gen_printf(out, err, " ");
    }
    return st || !quote ? st : icg_gen_printf(out, err, "%c", quote);
}

icg_status icg_gen_print_command(icg_gen_text *out, int argc, const char *const *argv, icg_error *err)
{
    icg_status st = icg_gen_printf(out, err, "#");
    for (int i = 0; i < argc && !st; i++) {
        st = icg_gen_printf(out, err, " ");
        if (!st)
            st = header_word(out, i == 0 ? base_name(argv[0]) : argv[i], err);
    }
    return st ? st : icg_gen_printf(out, err, "\n");
}

icg_status icg_gen_real(const char *prog, const char *what, const char *word, double *v, icg_error *err)
{
    if (!icg_parse_double(word, v))
        return icg_error_set(err, ICG_ERR_INPUT, "%s: %s must be a finite number, got '%s'", prog, what, word);
    return ICG_OK;
}

icg_status icg_gen_int(const char *prog, const char *what, const char *word, long lo, long hi, long *v,
                       icg_error *err)
{
    if (!icg_parse_long(word, lo, hi, v))
        return icg_error_set(err, ICG_ERR_INPUT, "%s: %s must be a whole number from %ld to %ld, got '%s'",
                             prog, what, lo, hi, word);
    return ICG_OK;
}

icg_status icg_gen_optarg(const char *prog, const char *opt, int argc, const char *const *argv, int *i,
                          const char **word, icg_error *err)
{
    if (*i + 1 >= argc)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: option %s needs a value after it", prog, opt);
    *word = argv[++*i];
    return ICG_OK;
}

icg_status icg_gen_optreal(const char *prog, const char *opt, int argc, const char *const *argv, int *i,
                           double *v, icg_error *err)
{
    const char *word = NULL;
    icg_status st = icg_gen_optarg(prog, opt, argc, argv, i, &word, err);
    if (st)
        return st;
    char what[64];
    snprintf(what, sizeof what, "the value of %.40s", opt);
    return icg_gen_real(prog, what, word, v, err);
}

icg_status icg_gen_finite(const char *prog, const double *v, int n, icg_error *err)
{
    for (int k = 0; k < n; k++)
        if (!isfinite(v[k]))
            return icg_error_set(err, ICG_ERR_INPUT,
                                 "%s: the arguments are too large: a coordinate or value overflows to %g", prog, v[k]);
    return ICG_OK;
}

icg_status icg_gen_usage(const char *synopsis, const char *msg, const char *word, icg_error *err)
{
    int prog = (int)strcspn(synopsis, " ");
    return icg_error_set(err, ICG_ERR_INPUT, "%.*s: %s%s%s%s (usage: %s)", prog, synopsis, msg, word ? " '" : "",
                         word ? word : "", word ? "'" : "", synopsis);
}
