/* pattern_parse.c: reads Radiance's pattern and texture primitives
 * (brightfunc, colorfunc, brightdata, colordata, colorpict, texfunc, the
 * text patterns, and Radiance 6's spectra: spectrum, specfile, specfunc,
 * specdata, specpict) into
 * icg_pattern: which string arguments are expressions, which name files,
 * where the transform starts, and the world-to-pattern transform (the
 * inverse of the enclosing xforms after the pattern's own transform, which
 * is what Radiance's xform writes into the arguments). Compiling the
 * expressions waits until the whole scene is read (patterns.c), since a
 * definition may come later. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cglm/cglm.h>

#include "base/path.h"
#include "scene_internal.h"

typedef struct {
    const char *type;
    icg_pattern_type kind;
    bool mixture;       /* two modifiers (foreground, background) come first */
    int leading_exprs;  /* expressions before the files (or the function, for *data and colorpict) */
    int data_files;     /* data or picture files after them */
    bool function;      /* a function of the interpolated values comes first */
    bool coordinates;   /* expressions after the .cal file: coordinates into the data */
} pattern_syntax;

static const pattern_syntax syntaxes[] = {
    {"brightfunc", ICG_PATTERN_BRIGHTFUNC, false, 1, 0, false, false},
    {"colorfunc", ICG_PATTERN_COLORFUNC, false, 3, 0, false, false},
    {"texfunc", ICG_PATTERN_TEXFUNC, false, 3, 0, false, false},
    {"brightdata", ICG_PATTERN_BRIGHTDATA, false, 0, 1, true, true},
    {"colordata", ICG_PATTERN_COLORDATA, false, 0, 3, true, true},
    {"colorpict", ICG_PATTERN_COLORPICT, false, 0, 1, true, true},
    {"mixfunc", ICG_PATTERN_MIXFUNC, true, 1, 0, false, false},
    {"mixdata", ICG_PATTERN_MIXDATA, true, 0, 1, true, true},
    {"mixpict", ICG_PATTERN_MIXPICT, true, 0, 1, true, true},
    /* a function of wavelength (specfunc), of (value, wavelength) (specdata, specpict) */
    {"specfunc", ICG_PATTERN_SPECFUNC, false, 0, 0, true, false},
    {"specdata", ICG_PATTERN_SPECDATA, false, 0, 1, true, true},
    {"specpict", ICG_PATTERN_SPECPICT, false, 0, 1, true, true},
};
#define SYNTAX_COUNT ((int)(sizeof syntaxes / sizeof syntaxes[0]))

static const char *const text_types[] = {"brighttext", "colortext", "mixtext"};
/* constant spectra: the reals, or a data file, and nothing else */
static const char *const constant_spectra[] = {"spectrum", "specfile"};

bool icg_pattern_type_known(const char *type)
{
    for (int i = 0; i < SYNTAX_COUNT; i++)
        if (!strcmp(type, syntaxes[i].type))
            return true;
    for (int i = 0; i < 3; i++)
        if (!strcmp(type, text_types[i]))
            return true;
    for (int i = 0; i < 2; i++)
        if (!strcmp(type, constant_spectra[i]))
            return true;
    return false;
}

/* Radiance's test for the word that starts a transform (xf.c isxfopt). */
static bool starts_transform(const char *w)
{
    if (w[0] != '-')
        return false;
    if (strchr("tsi", w[1]) && w[1] && !w[2])
        return true;
    return (w[1] == 'r' || w[1] == 'm') && w[2] >= 'x' && w[2] <= 'z' && !w[3];
}


static icg_status copy_word(char *dst, size_t size, const char *src, const char *what, icg_error *err)
{
    if (strlen(src) >= size)
        return icg_error_set(err, ICG_ERR_INPUT, "%s longer than %zu characters", what, size - 1);
    memcpy(dst, src, strlen(src) + 1);
    return ICG_OK;
}

/* world -> pattern: the inverse of xf after the pattern's own transform. */
static icg_status pattern_transform(icg_pattern *p, const char *const *words, int n, const icg_xform *xf,
                                    icg_error *err)
{
    icg_xform total;
    icg_status st = icg_xform_parse(words, n, xf, &total, NULL, err);
    if (st)
        return st;
    mat4 inv;
    glm_mat4_inv(total.m, inv);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) { /* cglm's m[col][row] is the row-vector form's M[i][j] */
            p->to_pattern[i][j] = inv[i][j];
            p->from_pattern[i][j] = total.m[i][j];
        }
    p->scale = 1.0 / total.scale;
    return ICG_OK;
}

/* A mixture of two materials is a material whose coefficient is a
 * pattern; of two patterns (or a pattern and void), a pattern that mixes
 * their colours. The operands are the latest definitions of their names. */
static icg_status add_mixture(icg_scene *s, icg_pattern *p, char operand[2][64], icg_error *err)
{
    int material[2] = {-1, -1}, pattern[2] = {-1, -1};
    for (int k = 0; k < 2; k++) {
        if (!strcmp(operand[k], "void"))
            continue;
        material[k] = icg_scene_find_material(s, operand[k]);
        pattern[k] = icg_scene_find_pattern(s, operand[k]);
        if (material[k] < 0 && pattern[k] < 0)
            return icg_error_set(err, ICG_ERR_INPUT, "undefined modifier '%s'", operand[k]);
    }
    bool of_materials = material[0] >= 0 || material[1] >= 0;
    if (of_materials && (pattern[0] >= 0 || pattern[1] >= 0))
        return icg_error_set(err, ICG_ERR_INPUT, "mixes a material with a pattern ('%s', '%s'): mix two materials "
                             "or two patterns", operand[0], operand[1]);
    if (!of_materials) { /* mixes patterns: a pattern itself */
        p->mix_pattern[0] = pattern[0];
        p->mix_pattern[1] = pattern[1];
        return icg_scene_add_pattern(s, p, err);
    }
    /* the coefficient's pattern, under a name of its own, then the material under the mixture's */
    char name[64];
    snprintf(name, sizeof name, "%s", p->name);
    snprintf(p->name, sizeof p->name, "%.50s`mix", name);
    icg_material m;
    memset(&m, 0, sizeof m);
    m.type = ICG_MAT_MIXTURE;
    snprintf(m.name, sizeof m.name, "%s", name);
    m.pattern = m.alternate = -1;
    m.mix[0] = material[0];
    m.mix[1] = material[1];
    m.mix_coef = s->pattern_count; /* the pattern added next; the material first, so a failure leaves p ours */
    icg_status st = icg_scene_add_material(s, &m, err);
    return st ? st : icg_scene_add_pattern(s, p, err);
}

/* brighttext, colortext, mixtext: `[fore back] font textfile` or `[fore
 * back] font . words...`, then the reals (origin, right, down, colours,
 * spacing), which the enclosing xforms transform as Radiance's xform does
 * (the text has no transform arguments of its own). */
static icg_status parse_text(icg_scene *s, icg_pattern *p, const char *type, int nstr, const char *const *strs,
                             const char *dir, const icg_xform *xf, icg_error *err)
{
    bool mix = !strcmp(type, "mixtext");
    p->type = mix ? ICG_PATTERN_MIXTEXT : ICG_PATTERN_TEXT;
    p->mix_pattern[0] = p->mix_pattern[1] = -1;
    int at = mix ? 2 : 0;
    if (nstr < at + 2)
        return icg_error_set(err, ICG_ERR_INPUT, "needs %sa font and a text file (or '.' and the words)",
                             mix ? "the foreground and background modifiers, " : "");
    icg_status st = icg_scene_find_file(dir, strs[at], p->files[0], sizeof p->files[0], err);
    if (st)
        return st;
    if (nstr == at + 2) {
        if ((st = icg_scene_find_file(dir, strs[at + 1], p->files[1], sizeof p->files[1], err)))
            return st;
    } else {
        size_t len = 1;
        for (int i = at + 2; i < nstr; i++)
            len += strlen(strs[i]) + 1;
        if (!(p->text = malloc(len)))
            return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
        p->text[0] = '\0';
        for (int i = at + 2; i < nstr; i++) {
            if (i > at + 2)
                strcat(p->text, " ");
            strcat(p->text, strs[i]);
        }
    }
    /* the origin is a point, right and down are vectors: all in the world from here */
    if (p->arg_count >= 9) {
        float a[3], r[3], d[3];
        for (int k = 0; k < 3; k++)
            a[k] = (float)p->args[k], r[k] = (float)p->args[3 + k], d[k] = (float)p->args[6 + k];
        float wa[3], wr[3], wd[3];
        icg_xform_point(xf, a, wa);
        icg_xform_vector(xf, r, wr);
        icg_xform_vector(xf, d, wd);
        for (int k = 0; k < 3; k++)
            p->args[k] = wa[k], p->args[3 + k] = wr[k], p->args[6 + k] = wd[k];
    }
    for (int k = 0; k < 2 && p->files[k][0]; k++) /* the font and the text file are part of the scene */
        if ((st = icg_scene_hash_file(s, p->files[k], k ? "text file" : "font file", err)))
            return st;
    icg_text_args args;
    if ((st = icg_text_args_parse(mix ? ICG_TEXT_MIX : !strcmp(type, "colortext") ? ICG_TEXT_COLOR : ICG_TEXT_BRIGHT,
                                  p->args, p->arg_count, &args, err)))
        return st;
    icg_xform identity;
    icg_xform_identity(&identity);
    if ((st = pattern_transform(p, NULL, 0, &identity, err)))
        return st;
    if (!mix)
        return icg_scene_add_pattern(s, p, err);
    char operand[2][64];
    for (int k = 0; k < 2; k++)
        if ((st = copy_word(operand[k], sizeof operand[k], strs[k], "a modifier's name", err)))
            return st;
    return add_mixture(s, p, operand, err);
}

/* spectrum (no strings; reals nmA nmB and 3 or more values, the first at
 * nmA) and specfile (one string, the data file of one dimension over
 * wavelength; no reals needed): a colour that does not change, computed
 * when the scene is compiled (patterns.c). Neither has a transform. */
static icg_status parse_constant_spectrum(icg_scene *s, icg_pattern *p, const char *type, int nstr,
                                          const char *const *strs, const char *dir, icg_error *err)
{
    icg_status st;
    if (!strcmp(type, "spectrum")) {
        p->type = ICG_PATTERN_SPECTRUM;
        if (nstr)
            return icg_error_set(err, ICG_ERR_INPUT, "takes no string arguments, got %d", nstr);
        if (p->arg_count < 5)
            return icg_error_set(err, ICG_ERR_INPUT, "needs at least 5 real arguments (nmA nmB and 3 or more "
                                 "values), got %d", p->arg_count);
        double a = p->args[0], b = p->args[1];
        double half = 0.5 * (b - a) / (p->arg_count - 3); /* the values are at their bands' centres */
        if (!(a != b) || !isfinite(a) || !isfinite(b))
            return icg_error_set(err, ICG_ERR_INPUT, "its wavelengths nmA %g and nmB %g must differ", a, b);
        if (!icg_spectrum_visible(a - half, b + half))
            return icg_error_set(err, ICG_ERR_INPUT, "its wavelengths %g to %g nm miss 380 to 780 nm, all that "
                                 "Radiance's RGB sees", fmin(a, b) - fabs(half), fmax(a, b) + fabs(half));
    } else {
        p->type = ICG_PATTERN_SPECFILE;
        if (nstr != 1)
            return icg_error_set(err, ICG_ERR_INPUT, "needs exactly one string argument, its data file, got %d",
                                 nstr);
        if ((st = icg_scene_find_file(dir, strs[0], p->files[0], sizeof p->files[0], err)) ||
            (st = icg_scene_hash_file(s, p->files[0], "data file", err)))
            return st;
    }
    icg_xform identity;
    icg_xform_identity(&identity);
    if ((st = pattern_transform(p, NULL, 0, &identity, err)))
        return st;
    return icg_scene_add_pattern(s, p, err);
}

icg_status icg_pattern_parse(icg_scene *s, const char *type, const char *name, int modifier, int nstr,
                             const char *const *strs, int nreal, const double *reals, const char *file, int line,
                             const char *dir, const icg_xform *xf, icg_error *err)
{
    const pattern_syntax *syn = NULL;
    for (int i = 0; i < SYNTAX_COUNT; i++)
        if (!strcmp(type, syntaxes[i].type))
            syn = &syntaxes[i];
    icg_pattern *p = calloc(1, sizeof *p);
    if (!p)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    p->modifier = modifier;
    snprintf(p->origin, sizeof p->origin, "%s:%d", file, line);
    snprintf(p->dir, sizeof p->dir, "%s", dir ? dir : ".");
    icg_status st = copy_word(p->name, sizeof p->name, name, "a pattern's name", err);
    if (!st && nreal > 0) {
        if (!(p->args = malloc((size_t)nreal * sizeof *p->args)))
            st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
        else
            memcpy(p->args, reals, (size_t)nreal * sizeof *p->args);
        p->arg_count = nreal;
    }
    if (!syn && !st && (!strcmp(type, "spectrum") || !strcmp(type, "specfile"))) {
        st = parse_constant_spectrum(s, p, type, nstr, strs, dir, err);
        goto done;
    }
    if (!syn) { /* a text */
        if (!st && !strcmp(type, "mixtext") && modifier >= 0)
            st = icg_error_set(err, ICG_ERR_INPUT, "a mixture takes no modifier (Radiance: inappropriate modifier)");
        if (!st)
            st = parse_text(s, p, type, nstr, strs, dir, xf, err);
        goto done;
    }
    p->type = syn->kind;
    int at = 0;
    char operand[2][64] = {"", ""};
    p->mix_pattern[0] = p->mix_pattern[1] = -1;
    for (int k = 0; !st && syn->mixture && k < 2; k++)
        st = at < nstr ? copy_word(operand[k], sizeof operand[k], strs[at++], "a modifier's name", err)
                       : icg_error_set(err, ICG_ERR_INPUT, "needs the foreground and background modifiers first");
    /* colordata and colorpict: a function for each of r, g, b; the others one */
    p->func_count = !syn->function ? 0 : syn->kind == ICG_PATTERN_COLORDATA || syn->kind == ICG_PATTERN_COLORPICT ? 3 : 1;
    for (int k = 0; !st && k < p->func_count; k++)
        st = at < nstr ? copy_word(p->funcs[k], sizeof p->funcs[k], strs[at++], "a function name", err)
                       : icg_error_set(err, ICG_ERR_INPUT, "needs %d function name%s first", p->func_count,
                                       p->func_count > 1 ? "s" : "");
    if (!st && syn->mixture && modifier >= 0)
        st = icg_error_set(err, ICG_ERR_INPUT, "a mixture takes no modifier (Radiance: inappropriate modifier)");
    for (int k = 0; !st && k < syn->leading_exprs; k++) {
        if (at >= nstr)
            st = icg_error_set(err, ICG_ERR_INPUT, "needs %d expressions before the .cal file", syn->leading_exprs);
        else if (!(p->expr[p->expr_count++] = strdup(strs[at++])))
            st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    }
    for (int k = 0; !st && k < syn->data_files; k++)
        st = at < nstr ? icg_scene_find_file(dir, strs[at++], p->files[k], sizeof p->files[k], err)
                       : icg_error_set(err, ICG_ERR_INPUT, "needs %d file name%s", syn->data_files,
                                       syn->data_files > 1 ? "s" : "");
    if (!st && at >= nstr)
        st = icg_error_set(err, ICG_ERR_INPUT, "needs the .cal file (or '.') after %s",
                           syn->leading_exprs ? "its expressions" : syn->data_files ? "its files" : "its function");
    if (!st && strcmp(strs[at], ".") != 0) {
        /* found now, as data files are, so its bytes join the scene's hash */
        char found[sizeof p->calfile];
        if (icg_scene_find_file(dir, strs[at], found, sizeof found, NULL) == ICG_OK && access(found, R_OK) == 0)
            st = icg_scene_hash_file(s, found, "function file", err);
        if (!st)
            st = copy_word(p->calfile, sizeof p->calfile, strs[at], "a .cal file name", err);
    }
    at++;
    while (!st && syn->coordinates && at < nstr && !starts_transform(strs[at])) {
        if (p->expr_count == ICG_PATTERN_MAX_EXPR)
            st = icg_error_set(err, ICG_ERR_INPUT, "more than %d coordinate expressions", ICG_PATTERN_MAX_EXPR);
        else if (!(p->expr[p->expr_count++] = strdup(strs[at++])))
            st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    }
    if (!st && (syn->kind == ICG_PATTERN_COLORPICT || syn->kind == ICG_PATTERN_MIXPICT ||
                syn->kind == ICG_PATTERN_SPECPICT) && p->expr_count != 2)
        st = icg_error_set(err, ICG_ERR_INPUT, "%s needs two coordinate expressions (u and v), got %d", type,
                           p->expr_count);
    if (!st && at < nstr && !starts_transform(strs[at]))
        st = icg_error_set(err, ICG_ERR_INPUT, "unexpected argument '%s' where a transform may start", strs[at]);
    if (!st)
        st = pattern_transform(p, strs + at, nstr - at, xf, err);
    if (!st && syn->kind == ICG_PATTERN_SPECFUNC) { /* wlmin wlmax, in either order, then the function's own */
        if (p->arg_count < 2)
            st = icg_error_set(err, ICG_ERR_INPUT, "needs at least 2 real arguments (its wavelength range), got %d",
                               p->arg_count);
        else if (!icg_spectrum_visible(p->args[0], p->args[1]) || p->args[0] == p->args[1])
            st = icg_error_set(err, ICG_ERR_INPUT, "its wavelengths %g to %g nm miss 380 to 780 nm, all that "
                               "Radiance's RGB sees", p->args[0], p->args[1]);
    }
    for (int k = 0; !st && k < 3 && p->files[k][0]; k++) /* what it reads is part of the scene */
        st = icg_scene_hash_file(s, p->files[k], "data or picture file", err);
    if (!st && syn->mixture)
        st = add_mixture(s, p, operand, err);
    else if (!st)
        st = icg_scene_add_pattern(s, p, err);
done:
    if (st) {
        for (int k = 0; k < p->expr_count; k++)
            free(p->expr[k]);
        free(p->args);
        free(p->text);
        free(p);
        return icg_error_prefix(err, "%s:%d: %s %s: ", file, line, type, name);
    }
    free(p); /* the scene holds its copy, and now owns expr and args */
    return ICG_OK;
}
