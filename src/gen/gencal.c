/* gencal: the function language as genrev, genworm and gensurf use it: a
 * name space with Radiance's PI and its hermite, bezier and bspline
 * functions, the -e and -f options, the generator's own functions of t (or
 * s and t) defined from command-line expressions, and evaluation that turns
 * a domain error or a value that is not finite into a message. */
#include "gen/gen_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* What Radiance's three generators define before reading their options
 * (with the same arithmetic as their C versions: arguments p0 p1 r0 r1 and t). */
static const char prelude[] =
    "PI : 3.14159265358979323846;\n"
    "hermite(a1, a2, a3, a4, t) : a1*((2*t-3)*t*t+1) + a2*(-2*t+3)*t*t + a3*((t-2)*t+1)*t + a4*(t-1)*t*t;\n"
    "bezier(a1, a2, a3, a4, t) : a1*(1+t*(-3+t*(3-t))) + a2*3*t*(1+t*(-2+t)) + a3*3*t*t*(1-t) + a4*t*t*t;\n"
    "bspline(a1, a2, a3, a4, t) : a1*(1/6+t*(-1/2+t*(1/2-1/6*t))) + a2*(2/3+t*t*(-1+1/2*t))"
    " + a3*(1/6+t*(1/2+t*(1/2-1/2*t))) + a4*(1/6*t*t*t);\n";

/* cal's message, prefixed with the generator's name; returns st. */
static icg_status cal_error(const icg_gen_cal *g, icg_status st, icg_error *err)
{
    icg_error_prefix(err, "%s: ", g->prog);
    return st;
}

icg_status icg_gen_cal_open(icg_gen_cal *g, const char *prog, icg_error *err)
{
    memset(g, 0, sizeof *g);
    g->prog = prog;
    icg_status st = icg_cal_create(&g->cal, err);
    if (!st)
        st = icg_cal_load_string(g->cal, prelude, "(built-in definitions)", err);
    if (st) {
        cal_error(g, st, err);
        icg_gen_cal_close(g);
    }
    return st;
}

void icg_gen_cal_close(icg_gen_cal *g)
{
    icg_cal_state_free(g->state);
    icg_cal_free(g->cal);
    g->state = NULL;
    g->cal = NULL;
}

icg_status icg_gen_cal_option(icg_gen_cal *g, int argc, const char *const *argv, int *i, const char *dir,
                              bool *taken, icg_error *err)
{
    const char *opt = argv[*i];
    *taken = !strcmp(opt, "-e") || !strcmp(opt, "-f");
    if (!*taken)
        return ICG_OK;
    const char *word = NULL;
    icg_status st = icg_gen_optarg(g->prog, opt, argc, argv, i, &word, err);
    if (st)
        return st;
    if (opt[1] == 'e') {
        char origin[64];
        snprintf(origin, sizeof origin, "-e (argument %d)", *i);
        st = icg_cal_load_string(g->cal, word, origin, err);
    } else {
        st = icg_cal_load_file(g->cal, word, dir, err);
    }
    if (st == ICG_ERR_IO)
        st = ICG_ERR_INPUT; /* the file could not be read: the scene's argument is wrong */
    if (st && err)
        err->status = st;
    return st ? cal_error(g, st, err) : ICG_OK;
}

icg_status icg_gen_cal_function(icg_gen_cal *g, const char *fname, const char *params, const char *expr,
                                const char *what, icg_cal_expr *ref, icg_error *err)
{
    /* the expression alone first, so that a syntax error is told about the
       expression as written and not about the definition made of it */
    icg_cal *scratch = NULL;
    icg_status st = icg_cal_create(&scratch, err);
    icg_cal_expr unused;
    if (!st)
        st = icg_cal_compile(scratch, expr, what, &unused, err);
    icg_cal_free(scratch);
    if (st)
        return cal_error(g, st, err);
    size_t n = strlen(fname) + strlen(params) + strlen(expr) + 8;
    char *text = malloc(n);
    if (!text)
        return icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory", g->prog);
    snprintf(text, n, "%s(%s)=%s\n;", fname, params, expr);
    st = icg_cal_load_string(g->cal, text, what, err);
    free(text);
    if (!st)
        st = icg_cal_compile(g->cal, fname, what, ref, err);
    return st ? cal_error(g, st, err) : ICG_OK;
}

icg_status icg_gen_cal_compile(icg_gen_cal *g, const char *text, const char *what, icg_cal_expr *e,
                               icg_error *err)
{
    icg_status st = icg_cal_compile(g->cal, text, what, e, err);
    return st ? cal_error(g, st, err) : ICG_OK;
}

icg_status icg_gen_cal_finalize(icg_gen_cal *g, icg_error *err)
{
    icg_status st = icg_cal_finalize(g->cal, err);
    if (!st)
        st = icg_cal_state_create(g->cal, &g->state, err);
    if (st)
        return cal_error(g, st, err);
    /* one clock for the whole run, as Radiance's generators tick it once */
    icg_cal_state_new_ray(g->state);
    return ICG_OK;
}

icg_status icg_gen_cal_value(icg_gen_cal *g, icg_cal_expr e, const double *argv, int argc, const char *what,
                             double *v, icg_error *err)
{
    static const icg_cal_env env = {NULL, 0, NULL, 0};
    long before = icg_cal_state_errors(g->state);
    *v = icg_cal_call(g->cal, e, argv, argc, g->state, &env);
    if (icg_cal_state_errors(g->state) != before || !isfinite(*v)) {
        char at[96] = "";
        if (argc == 1)
            snprintf(at, sizeof at, " at t = %.9g", argv[0]);
        else if (argc == 2)
            snprintf(at, sizeof at, " at s = %.9g, t = %.9g", argv[0], argv[1]);
        if (!isfinite(*v))
            return icg_error_set(err, ICG_ERR_INPUT, "%s: %s is %g%s, not a finite number", g->prog, what, *v, at);
        return icg_error_set(err, ICG_ERR_INPUT,
                             "%s: evaluating %s%s hit a domain or range error, a division by zero, a missing argument "
                             "or too deep a recursion",
                             g->prog, what, at);
    }
    return ICG_OK;
}

icg_status icg_gen_cal_count(icg_gen_cal *g, icg_cal_expr e, const char *what, const char *word, long max,
                             long *n, icg_error *err)
{
    double v;
    icg_status st = icg_gen_cal_value(g, e, NULL, 0, what, &v, err);
    if (st)
        return st;
    /* Radiance rounds the value to the nearest whole number */
    double x = v + .5;
    if (!(x >= 1) || x >= (double)max + 1)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: %s '%s' is %.9g; it must round to a whole number from 1 to %ld",
                             g->prog, what, word, v, max);
    *n = (long)x;
    return ICG_OK;
}
