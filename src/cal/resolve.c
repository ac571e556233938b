/* resolve: compiling host expressions and finalizing a name space: names to definitions, checks, constant folding. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cal/cal_internal.h"

#define FOLD_CHAIN 200 /* definitions folded inside one another at most (C stack of finalize) */

icg_status icg_cal_compile(icg_cal *cal, const char *text, const char *origin, icg_cal_expr *expr, icg_error *err)
{
    *expr = -1;
    if (cal->final)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: cannot compile after the name space is finalized",
                             origin ? origin : "(expression)");
    if (cal->nexprs >= cal->capexprs) {
        int32_t c = cal->capexprs ? cal->capexprs * 2 : 16;
        icg_cal_compiled *e = realloc(cal->exprs, (size_t)c * sizeof *e);
        if (!e)
            return icg_error_set(err, ICG_ERR_NOMEM, "cal: out of memory");
        cal->exprs = e, cal->capexprs = c;
    }
    int32_t body, height;
    icg_status st = icg_cal_parse_expression(cal, text, origin ? origin : "(expression)", &body, &height, err);
    if (st)
        return st;
    icg_cal_compiled *e = &cal->exprs[cal->nexprs];
    e->body = body, e->height = height;
    e->origin = cal->nodes[body].origin, e->line = cal->nodes[body].line;
    *expr = cal->nexprs++;
    return ICG_OK;
}

typedef struct {
    icg_cal *cal;
    int32_t *work;
    int32_t nwork, capwork;
    icg_error *err;
    icg_status status;
} resolver;

static const char *where(const icg_cal *cal, const icg_cal_node *n, char *buf, size_t size)
{
    snprintf(buf, size, "%s:%d", cal->origins[n->origin], n->line);
    return buf;
}

static void reach(resolver *r, int32_t d)
{
    icg_cal_def *def = &r->cal->defs[d];
    if (def->reached || r->status)
        return;
    def->reached = true;
    if (r->nwork >= r->capwork) {
        int32_t c = r->capwork ? r->capwork * 2 : 64;
        int32_t *w = realloc(r->work, (size_t)c * sizeof *w);
        if (!w) {
            r->status = icg_error_set(r->err, ICG_ERR_NOMEM, "cal: out of memory");
            return;
        }
        r->work = w, r->capwork = c;
    }
    r->work[r->nwork++] = d;
}

static void fail(resolver *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void fail(resolver *r, const char *fmt, ...)
{
    if (r->status)
        return;
    va_list ap;
    va_start(ap, fmt);
    r->status = icg_error_vset(r->err, ICG_ERR_INPUT, fmt, ap);
    va_end(ap);
}

/* `as_arg`: the node is a whole argument of a call (or a whole host
 * expression), where a bare function name passes the function itself. */
/* The symbol a name written in a context stands for: name`a`b, then
 * name`b, then the global name, the first that is defined (Radiance's
 * varlookup over qualname's levels). */
static void find_in_context(icg_cal *cal, icg_cal_node *n)
{
    if (n->context < 0)
        return;
    const char *base = cal->syms[n->a].name, *ctx = cal->origins[n->context];
    char name[1024];
    for (const char *level = ctx; level; level = strchr(level + 1, '`')) {
        size_t nb = strlen(base), nl = strlen(level);
        if (nb + nl + 1 > sizeof name)
            return;
        memcpy(name, base, nb);
        memcpy(name + nb, level, nl + 1);
        int32_t sym = icg_cal_find(cal, name);
        if (sym >= 0 && (cal->syms[sym].def >= 0 || cal->syms[sym].builtin >= 0)) {
            n->a = sym;
            return;
        }
        if (n->local_only) { /* `name: its own context or nothing */
            if (sym >= 0)
                n->a = sym;
            return;
        }
    }
}

static void resolve_node(resolver *r, int32_t ni, bool as_arg)
{
    icg_cal *cal = r->cal;
    if (r->status)
        return;
    icg_cal_node *n = &cal->nodes[ni];
    if (n->op == ICG_CAL_NAME || n->op == ICG_CAL_CALL)
        find_in_context(cal, n);
    char at[600], def_at[600];
    switch (n->op) {
    case ICG_CAL_NAME: {
        const icg_cal_sym *s = &cal->syms[n->a];
        bool fn = (s->def >= 0 && cal->defs[s->def].nparams > 0) || (s->def < 0 && s->builtin >= 0);
        if (s->def >= 0 && !fn) {
            n->op = ICG_CAL_VAR;
            reach(r, s->def);
        } else if (fn && as_arg) {
            n->op = ICG_CAL_FREF;
            if (s->def >= 0)
                reach(r, s->def);
        } else if (fn) {
            fail(r, "%s: '%s' is a function and needs arguments, as in %s(...)", where(cal, n, at, sizeof at),
                 s->name, s->name);
        } else {
            fail(r, "undefined name '%s' used at %s", s->name, where(cal, n, at, sizeof at));
        }
        return;
    }
    case ICG_CAL_CALL: {
        const icg_cal_sym *s = &cal->syms[n->a];
        if (s->def >= 0 && cal->defs[s->def].nparams > 0) {
            n->op = ICG_CAL_UCALL;
            n->a = s->def;
            reach(r, s->def);
        } else if (s->builtin >= 0) {
            const icg_cal_builtin_info *b = &icg_cal_builtins[s->builtin];
            if (n->argc < b->min_args) {
                fail(r, "%s: %s() needs %d argument%s, got %d", where(cal, n, at, sizeof at), b->name, b->min_args,
                     b->min_args > 1 ? "s" : "", n->argc);
                return;
            }
            n->op = ICG_CAL_BCALL;
            n->a = s->builtin;
        } else if (s->def >= 0) {
            const icg_cal_def *d = &cal->defs[s->def];
            snprintf(def_at, sizeof def_at, "%s:%d", cal->origins[d->origin], d->line);
            fail(r, "%s: '%s' is a variable (defined at %s), called as a function", where(cal, n, at, sizeof at),
                 s->name, def_at);
            return;
        } else {
            fail(r, "undefined function '%s' called at %s", s->name, where(cal, n, at, sizeof at));
            return;
        }
        for (int i = 0; i < n->argc; i++)
            resolve_node(r, cal->args[n->b + i], true);
        return;
    }
    case ICG_CAL_PCALL: {
        int32_t b = n->b, argc = n->argc;
        for (int i = 0; i < argc; i++)
            resolve_node(r, cal->args[b + i], true);
        return;
    }
    case ICG_CAL_NEG:
        resolve_node(r, n->a, false);
        return;
    case ICG_CAL_ADD:
    case ICG_CAL_SUB:
    case ICG_CAL_MUL:
    case ICG_CAL_DIV:
    case ICG_CAL_POW: {
        int32_t a = n->a, b = n->b;
        resolve_node(r, a, false);
        resolve_node(r, b, false);
        return;
    }
    default:
        return;
    }
}

/* Whether a tree may give different values for the same arguments: ray
 * channels, arg(n), a passed function, or a definition that does. */
static bool impure(const icg_cal *cal, int32_t ni)
{
    const icg_cal_node *n = &cal->nodes[ni];
    switch (n->op) {
    case ICG_CAL_CHAN:
    case ICG_CAL_PCALL:
        return true;
    case ICG_CAL_VAR:
        return !cal->defs[cal->syms[n->a].def].pure;
    case ICG_CAL_UCALL:
    case ICG_CAL_BCALL:
        if (n->op == ICG_CAL_UCALL ? !cal->defs[n->a].pure : !icg_cal_builtins[n->a].pure)
            return true;
        for (int i = 0; i < n->argc; i++)
            if (impure(cal, cal->args[n->b + i]))
                return true;
        return false;
    case ICG_CAL_NEG:
        return impure(cal, n->a);
    case ICG_CAL_ADD:
    case ICG_CAL_SUB:
    case ICG_CAL_MUL:
    case ICG_CAL_DIV:
    case ICG_CAL_POW:
        return impure(cal, n->a) || impure(cal, n->b);
    default:
        return false;
    }
}

typedef struct {
    icg_cal *cal;
    icg_cal_state state;
    int chain;
} folder;

static void fold_def(folder *f, int32_t d);

/* Evaluates node ni now and makes it a number, unless that counts an error
 * (which then stays for the evaluation to count, as the host expects). */
static void fold_to_number(folder *f, int32_t ni)
{
    long before = f->state.errors;
    double v = icg_cal_eval_node(f->cal, ni, 1, &f->state, NULL);
    if (f->state.errors != before)
        return;
    icg_cal_node *n = &f->cal->nodes[ni];
    n->op = ICG_CAL_NUM;
    n->num = v;
}

static bool is_num(const icg_cal *cal, int32_t ni)
{
    return cal->nodes[ni].op == ICG_CAL_NUM;
}

static void fold_node(folder *f, int32_t ni)
{
    icg_cal *cal = f->cal;
    icg_cal_node *n = &cal->nodes[ni];
    switch (n->op) {
    case ICG_CAL_VAR: {
        int32_t d = cal->syms[n->a].def;
        if (!cal->defs[d].pure)
            return;
        fold_def(f, d);
        const icg_cal_node *b = &cal->nodes[cal->defs[d].body];
        if (b->op == ICG_CAL_NUM) {
            n->op = ICG_CAL_NUM;
            n->num = b->num;
        }
        return;
    }
    case ICG_CAL_UCALL:
    case ICG_CAL_BCALL:
    case ICG_CAL_PCALL: {
        bool all = true;
        for (int i = 0; i < n->argc; i++) {
            fold_node(f, cal->args[n->b + i]);
            n = &cal->nodes[ni];
            all = all && is_num(cal, cal->args[n->b + i]);
        }
        if (n->op == ICG_CAL_UCALL) {
            if (!cal->defs[n->a].pure)
                return;
            fold_def(f, n->a);
        } else if (n->op != ICG_CAL_BCALL || !icg_cal_builtins[n->a].pure) {
            return;
        }
        if (all)
            fold_to_number(f, ni);
        return;
    }
    case ICG_CAL_NEG:
        fold_node(f, n->a);
        if (is_num(cal, cal->nodes[ni].a))
            fold_to_number(f, ni);
        return;
    case ICG_CAL_ADD:
    case ICG_CAL_SUB:
    case ICG_CAL_MUL:
    case ICG_CAL_DIV:
    case ICG_CAL_POW: {
        int32_t a = n->a, b = n->b;
        fold_node(f, a);
        fold_node(f, b);
        if (is_num(cal, a) && is_num(cal, b))
            fold_to_number(f, ni);
        return;
    }
    default:
        return;
    }
}

static void fold_def(folder *f, int32_t d)
{
    icg_cal_def *def = &f->cal->defs[d];
    if (def->folded || def->folding || f->chain >= FOLD_CHAIN)
        return; /* a cycle (left to the depth limit) or a long chain (left to evaluation) */
    def->folding = true;
    f->chain++;
    fold_node(f, def->body);
    f->chain--;
    def = &f->cal->defs[d];
    def->folding = false;
    def->folded = true;
}

icg_status icg_cal_finalize(icg_cal *cal, icg_error *err)
{
    if (cal->final)
        return ICG_OK;
    resolver r = {cal, NULL, 0, 0, err, ICG_OK};
    for (int32_t e = 0; e < cal->nexprs && !r.status; e++)
        resolve_node(&r, cal->exprs[e].body, true);
    for (int32_t i = 0; i < r.nwork && !r.status; i++)
        resolve_node(&r, cal->defs[r.work[i]].body, false);
    if (r.status) {
        free(r.work);
        return r.status;
    }
    /* purity: the greatest fixed point, so recursive functions (turbulence)
     * stay pure unless something in them is not */
    for (int32_t i = 0; i < r.nwork; i++)
        cal->defs[r.work[i]].pure = true;
    for (bool changed = true; changed;) {
        changed = false;
        for (int32_t i = 0; i < r.nwork; i++) {
            icg_cal_def *d = &cal->defs[r.work[i]];
            if (d->pure && impure(cal, d->body)) {
                d->pure = false;
                changed = true;
            }
        }
    }
    for (int32_t i = 0; i < r.nwork; i++) {
        const icg_cal_def *d = &cal->defs[r.work[i]];
        if (d->constant && !d->pure && d->nparams == 0)
            icg_cal_warn(cal, "%s:%d: constant '%s' depends on values that change; it is computed once per "
                              "evaluation state",
                         cal->origins[d->origin], d->line, cal->syms[d->sym].name);
    }
    folder f = {cal, {0}, 0};
    icg_status st = icg_cal_state_init(cal, &f.state, err);
    if (st) {
        free(r.work);
        return st;
    }
    for (int32_t i = 0; i < r.nwork; i++)
        fold_def(&f, r.work[i]);
    for (int32_t e = 0; e < cal->nexprs; e++)
        fold_node(&f, cal->exprs[e].body);
    icg_cal_state_fini(&f.state);
    free(r.work);
    cal->final = true;
    return ICG_OK;
}
