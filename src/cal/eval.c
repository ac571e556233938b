/* eval: evaluation of resolved trees with per-thread state: lazy arguments, per-ray variable cache, depth limit. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cal/cal_internal.h"

#define FOREVER UINT32_MAX /* stamp of a ':' variable that is not foldable: computed once per state */

/* One active call: where its arguments come from and which are computed. */
typedef struct icg_cal_frame {
    const int32_t *argn;         /* argument nodes, evaluated in prev; NULL when given */
    const double *given;         /* values from the host */
    int argc;
    double *vals;                /* remembered values of the first ncache arguments */
    uint64_t done;
    int ncache;
    struct icg_cal_frame *prev;
} frame;

static double ev(const icg_cal *c, int32_t ni, frame *f, icg_cal_state *s);

/* Entering a body of `height` levels: false (and the evaluation unwinds with
 * zeros) when the call depth or the C stack it would need is over the limit. */
static bool enter(icg_cal_state *s, int height)
{
    if (s->depth + 1 > ICG_CAL_MAX_DEPTH || s->frames + height + 1 > ICG_CAL_MAX_FRAMES) {
        s->errors++;
        s->aborting = true;
        return false;
    }
    s->depth++;
    s->frames += height + 1;
    return true;
}

static void leave(icg_cal_state *s, int height)
{
    s->depth--;
    s->frames -= height + 1;
}

double icg_cal_bargs_get(const icg_cal_bargs *a, int i)
{
    if (i >= a->argc) {
        a->state->errors++; /* Radiance: "too few arguments" */
        return 0;
    }
    if (!a->argn)
        return a->given[i];
    return ev(a->cal, a->argn[i], a->frame, a->state);
}

static double param(const icg_cal *c, frame *f, int i, icg_cal_state *s)
{
    if (!f || i >= f->argc) {
        s->errors++;
        return 0;
    }
    if (!f->argn)
        return f->given[i];
    if (i < f->ncache && (f->done >> i & 1))
        return f->vals[i];
    double v = ev(c, f->argn[i], f->prev, s);
    if (i < f->ncache && !s->aborting) {
        f->vals[i] = v;
        f->done |= (uint64_t)1 << i;
    }
    return v;
}

static double variable(const icg_cal *c, int32_t sym, icg_cal_state *s)
{
    const icg_cal_def *d = &c->defs[c->syms[sym].def];
    const icg_cal_node *b = &c->nodes[d->body];
    if (b->op == ICG_CAL_NUM)
        return b->num;
    uint32_t st = s->stamp[sym];
    if (st == s->clock || st == FOREVER)
        return s->value[sym];
    if (!enter(s, d->height))
        return 0;
    double v = ev(c, d->body, NULL, s);
    leave(s, d->height);
    if (!s->aborting) {
        s->value[sym] = v;
        s->stamp[sym] = d->constant ? FOREVER : s->clock;
    }
    return v;
}

static double call_def(const icg_cal *c, int32_t defi, const int32_t *argn, const double *given, int argc,
                       frame *caller, icg_cal_state *s)
{
    const icg_cal_def *d = &c->defs[defi];
    if (!enter(s, d->height))
        return 0;
    frame fr = {argn, given, argc, NULL, 0, 0, caller};
    int nc = 0;
    if (argn) {
        nc = argc < ICG_CAL_ARG_CACHE ? argc : ICG_CAL_ARG_CACHE;
        fr.vals = s->argstack + s->argtop; /* room: depth is bounded, see state_init */
        fr.ncache = nc;
        s->argtop += nc;
    }
    double v = ev(c, d->body, &fr, s);
    s->argtop -= nc;
    leave(s, d->height);
    return v;
}

/* Calls symbol `sym` as a function: its definition, else the built-in of that name. */
static double call_sym(const icg_cal *c, int32_t sym, const int32_t *argn, const double *given, int argc,
                       frame *caller, icg_cal_state *s)
{
    const icg_cal_sym *y = &c->syms[sym];
    if (y->def >= 0 && c->defs[y->def].nparams > 0)
        return call_def(c, y->def, argn, given, argc, caller, s);
    if (y->builtin >= 0) {
        icg_cal_bargs a = {c, s, argn, caller, given, argc};
        return icg_cal_builtin_eval(y->builtin, &a);
    }
    s->errors++;
    return 0;
}

/* v(x) where v is a parameter: follow the parameter back through the callers
 * to the function name that was passed (dot(D,N) calls D). */
static double pcall(const icg_cal *c, const icg_cal_node *n, frame *f, icg_cal_state *s)
{
    frame *g = f;
    int k = n->a;
    for (;;) {
        if (!g || !g->argn || k >= g->argc) {
            s->errors++; /* "argument not a function" */
            return 0;
        }
        const icg_cal_node *an = &c->nodes[g->argn[k]];
        if (an->op == ICG_CAL_FREF)
            return call_sym(c, an->a, c->args + n->b, NULL, n->argc, f, s);
        if (an->op != ICG_CAL_PARAM) {
            s->errors++;
            return 0;
        }
        k = an->a;
        g = g->prev;
    }
}

static double ev(const icg_cal *c, int32_t ni, frame *f, icg_cal_state *s)
{
    if (s->aborting)
        return 0;
    const icg_cal_node *n = &c->nodes[ni];
    double x, y;
    switch (n->op) {
    case ICG_CAL_NUM:
        return n->num;
    case ICG_CAL_CHAN: {
        const icg_cal_env *e = s->env;
        if (e && n->a <= e->channel_count && e->channels)
            return e->channels[n->a - 1];
        s->errors++;
        return 0;
    }
    case ICG_CAL_PARAM:
        return param(c, f, n->a, s);
    case ICG_CAL_VAR:
        return variable(c, n->a, s);
    case ICG_CAL_NEG:
        return -ev(c, n->a, f, s);
    case ICG_CAL_ADD:
        x = ev(c, n->a, f, s);
        return x + ev(c, n->b, f, s);
    case ICG_CAL_SUB:
        x = ev(c, n->a, f, s);
        return x - ev(c, n->b, f, s);
    case ICG_CAL_MUL:
        x = ev(c, n->a, f, s);
        return x * ev(c, n->b, f, s);
    case ICG_CAL_DIV:
        y = ev(c, n->b, f, s);
        if (y == 0) {
            s->errors++;
            return 0;
        }
        return ev(c, n->a, f, s) / y;
    case ICG_CAL_POW:
        x = ev(c, n->a, f, s);
        y = ev(c, n->b, f, s);
        x = pow(x, y);
        if (!isfinite(x)) {
            s->errors++;
            return 0;
        }
        return x;
    case ICG_CAL_UCALL:
        return call_def(c, n->a, c->args + n->b, NULL, n->argc, f, s);
    case ICG_CAL_BCALL: {
        icg_cal_bargs a = {c, s, c->args + n->b, f, NULL, n->argc};
        return icg_cal_builtin_eval(n->a, &a);
    }
    case ICG_CAL_PCALL:
        return pcall(c, n, f, s);
    default: /* a function's name used as a value */
        s->errors++;
        return 0;
    }
}

static void start(icg_cal_state *s, const icg_cal_env *env, int height)
{
    s->env = env;
    s->depth = 0;
    s->frames = height;
    s->aborting = false;
    s->argtop = 0;
}

double icg_cal_eval_node(const icg_cal *cal, int32_t node, int height, icg_cal_state *state,
                         const icg_cal_env *env)
{
    start(state, env, height);
    double v = ev(cal, node, NULL, state);
    return state->aborting ? 0 : v;
}

double icg_cal_eval_call(const icg_cal *cal, int32_t sym, const double *argv, int argc, icg_cal_state *state,
                         const icg_cal_env *env)
{
    start(state, env, 1);
    double v = call_sym(cal, sym, NULL, argv, argc, NULL, state);
    return state->aborting ? 0 : v;
}

icg_status icg_cal_state_init(const icg_cal *cal, icg_cal_state *s, icg_error *err)
{
    memset(s, 0, sizeof *s);
    s->cal = cal;
    size_t n = cal->nsyms ? (size_t)cal->nsyms : 1;
    s->value = calloc(n, sizeof *s->value);
    s->stamp = calloc(n, sizeof *s->stamp);
    s->argcap = (ICG_CAL_MAX_DEPTH + 1) * ICG_CAL_ARG_CACHE;
    s->argstack = malloc((size_t)s->argcap * sizeof *s->argstack);
    s->clock = 1;
    if (!s->value || !s->stamp || !s->argstack) {
        icg_cal_state_fini(s);
        return icg_error_set(err, ICG_ERR_NOMEM, "cal: out of memory for an evaluation state");
    }
    return ICG_OK;
}

void icg_cal_state_fini(icg_cal_state *s)
{
    free(s->value);
    free(s->stamp);
    free(s->argstack);
    s->value = NULL, s->stamp = NULL, s->argstack = NULL;
}

icg_status icg_cal_state_create(const icg_cal *cal, icg_cal_state **out, icg_error *err)
{
    *out = NULL;
    if (!cal->final)
        return icg_error_set(err, ICG_ERR_INPUT, "cal: icg_cal_finalize must come before icg_cal_state_create");
    icg_cal_state *s = malloc(sizeof *s);
    if (!s)
        return icg_error_set(err, ICG_ERR_NOMEM, "cal: out of memory for an evaluation state");
    icg_status st = icg_cal_state_init(cal, s, err);
    if (st) {
        free(s);
        return st;
    }
    *out = s;
    return ICG_OK;
}

void icg_cal_state_free(icg_cal_state *s)
{
    if (!s)
        return;
    icg_cal_state_fini(s);
    free(s);
}

void icg_cal_state_new_ray(icg_cal_state *s)
{
    if (++s->clock == FOREVER) { /* wrapped: forget all but the once-only values */
        for (int32_t i = 0; i < s->cal->nsyms; i++)
            if (s->stamp[i] != FOREVER)
                s->stamp[i] = 0;
        s->clock = 1;
    }
}

long icg_cal_state_errors(const icg_cal_state *s)
{
    return s->errors;
}

double icg_cal_eval(const icg_cal *cal, icg_cal_expr expr, icg_cal_state *state, const icg_cal_env *env)
{
    if (!cal->final || expr < 0 || expr >= cal->nexprs || state->cal != cal) {
        state->errors++;
        return 0;
    }
    const icg_cal_compiled *e = &cal->exprs[expr];
    return icg_cal_eval_node(cal, e->body, e->height, state, env);
}

double icg_cal_call(const icg_cal *cal, icg_cal_expr fn, const double *argv, int argc, icg_cal_state *state,
                    const icg_cal_env *env)
{
    if (!cal->final || fn < 0 || fn >= cal->nexprs || state->cal != cal || argc < 0) {
        state->errors++;
        return 0;
    }
    const icg_cal_compiled *e = &cal->exprs[fn];
    const icg_cal_node *n = &cal->nodes[e->body];
    if (n->op == ICG_CAL_FREF)
        return icg_cal_eval_call(cal, n->a, argv, argc, state, env);
    return icg_cal_eval_node(cal, e->body, e->height, state, env);
}
