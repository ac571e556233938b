/* parse: .cal text into expression trees and definitions, with calcomp's grammar and precedence. */
#include <ctype.h>
#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cal/cal_internal.h"

#define END (-1)

typedef struct {
    icg_cal *cal;
    const char *s;
    size_t pos;
    int line;          /* line of the raw scan position */
    int c;             /* next significant character (END at the end) */
    int cline;         /* its line */
    bool adjacent;     /* c came right after the previous one: no space or comment between */
    int32_t origin;
    const char *oname;
    icg_error *err;
    bool failed;
    icg_status status;
    int nest;
    /* parameters of the function being defined */
    const char *params[64];
    size_t plen[64];
    int nparams;
    bool in_function;
} parser;

static bool isid(int c)
{
    return c != END && (isalnum(c) || c == '_' || c == '.' || c == '`');
}

static void fail(parser *p, icg_status st, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void fail(parser *p, icg_status st, const char *fmt, ...)
{
    if (p->failed)
        return;
    p->failed = true;
    p->status = st;
    char msg[ICG_ERROR_MAX - 64];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    icg_error_set(p->err, st, "%s:%d: %s", p->oname, p->cline, msg);
}

/* What was found instead, for messages. */
static const char *got(const parser *p, char buf[16])
{
    if (p->c == END)
        return "the end of the text";
    if (isprint(p->c))
        snprintf(buf, 16, "'%c'", p->c);
    else
        snprintf(buf, 16, "byte 0x%02x", (unsigned)(unsigned char)p->c);
    return buf;
}

/* Moves to the next significant character: blanks and comments ({ }, nested)
 * separate tokens as in calcomp. */
static void advance(parser *p)
{
    p->adjacent = true;
    for (;;) {
        unsigned char ch = (unsigned char)p->s[p->pos];
        if (!ch) {
            p->c = END;
            p->cline = p->line;
            return;
        }
        p->pos++;
        if (ch == '\n') {
            p->line++;
            p->adjacent = false;
            continue;
        }
        if (isspace(ch)) {
            p->adjacent = false;
            continue;
        }
        if (ch == '{') {
            int depth = 1, start = p->line;
            while (depth > 0) {
                char d = p->s[p->pos];
                if (!d) {
                    p->cline = start;
                    p->c = END;
                    fail(p, ICG_ERR_INPUT, "comment '{' is not closed (expected '}' before the end)");
                    return;
                }
                p->pos++;
                if (d == '\n')
                    p->line++;
                else if (d == '{')
                    depth++;
                else if (d == '}')
                    depth--;
            }
            p->adjacent = false;
            continue;
        }
        p->c = ch;
        p->cline = p->line;
        return;
    }
}

static int32_t node(parser *p, int op)
{
    int32_t n = icg_cal_new_node(p->cal);
    if (n < 0) {
        fail(p, ICG_ERR_NOMEM, "out of memory");
        return -1;
    }
    p->cal->nodes[n].op = (uint8_t)op;
    p->cal->nodes[n].origin = p->origin;
    p->cal->nodes[n].line = p->cline;
    return n;
}

/* Reads a name into buf (NUL-terminated); false if too long. */
static bool read_name(parser *p, char *buf, size_t size)
{
    size_t n = 0;
    bool ok = true;
    do {
        if (n + 1 < size)
            buf[n++] = (char)p->c;
        else
            ok = false;
        advance(p);
    } while (p->adjacent && isid(p->c));
    buf[n] = '\0';
    if (!ok)
        fail(p, ICG_ERR_INPUT, "name '%.40s...' is longer than %zu characters", buf, size - 1);
    return ok;
}

/* The bare name, without a leading mark (explicitly local) or trailing
 * marks (explicitly global): the resolver adds the context. */
static const char *plain_name(const char *name, size_t *len)
{
    while (*name == '`')
        name++;
    size_t n = strlen(name);
    while (n > 0 && name[n - 1] == '`')
        n--;
    *len = n;
    return name;
}

static double read_number(parser *p)
{
    char buf[128];
    size_t n = 0;
    bool digits = false;
#define TAKE() (n + 1 < sizeof buf ? (void)(buf[n++] = (char)p->c) : (void)0, advance(p))
    while (p->c != END && isdigit(p->c)) {
        TAKE();
        digits = true;
        if (!p->adjacent)
            goto done;
    }
    if (p->c == '.') {
        TAKE();
        if (!digits && (!p->adjacent || p->c == END || !isdigit(p->c))) {
            fail(p, ICG_ERR_INPUT, "badly formed number: '.' without digits");
            return 0;
        }
        while (p->adjacent && p->c != END && isdigit(p->c))
            TAKE();
        if (!p->adjacent)
            goto done;
    }
    if (p->adjacent && (p->c == 'e' || p->c == 'E')) {
        TAKE();
        if (p->adjacent && (p->c == '-' || p->c == '+'))
            TAKE();
        if (!p->adjacent || p->c == END || !isdigit(p->c)) {
            fail(p, ICG_ERR_INPUT, "badly formed number: missing exponent after 'e'");
            return 0;
        }
        while (p->adjacent && p->c != END && isdigit(p->c))
            TAKE();
    }
#undef TAKE
done:
    buf[n] = '\0';
    return strtod(buf, NULL);
}

static int32_t expr_sum(parser *p, int *h);

static int32_t binary(parser *p, int op, int32_t a, int32_t b, int line)
{
    int32_t n = node(p, op);
    if (n < 0)
        return -1;
    icg_cal_node *x = &p->cal->nodes[n];
    x->a = a, x->b = b, x->line = line;
    return n;
}

static bool check_height(parser *p, int h)
{
    if (h > ICG_CAL_MAX_HEIGHT) {
        fail(p, ICG_ERR_INPUT, "expression nested deeper than %d levels", ICG_CAL_MAX_HEIGHT);
        return false;
    }
    return true;
}

static bool push_arg(parser *p, int32_t n)
{
    icg_cal *cal = p->cal;
    if (cal->nargs >= cal->capargs) {
        int32_t c = cal->capargs ? cal->capargs * 2 : 64;
        int32_t *a = realloc(cal->args, (size_t)c * sizeof *a);
        if (!a) {
            fail(p, ICG_ERR_NOMEM, "out of memory");
            return false;
        }
        cal->args = a, cal->capargs = c;
    }
    cal->args[cal->nargs++] = n;
    return true;
}

/* name(args...): the arguments are parsed first into a scratch list, then
 * stored contiguously, since nested calls add their own arguments meanwhile. */
static int32_t call_args(parser *p, int32_t call, const char *fname, int *h)
{
    int32_t local[16], *list = local; /* small: this frame repeats per nesting level */
    int cap = 16, n = 0, line = p->cline;
    *h = 0;
    do {
        advance(p);
        int ah;
        int32_t a = expr_sum(p, &ah);
        if (a < 0)
            goto out;
        if (n == cap) {
            int32_t *bigger = malloc((size_t)cap * 2 * sizeof *bigger);
            if (!bigger) {
                fail(p, ICG_ERR_NOMEM, "out of memory");
                goto out;
            }
            memcpy(bigger, list, (size_t)n * sizeof *list);
            if (list != local)
                free(list);
            list = bigger, cap *= 2;
        }
        list[n++] = a;
        if (ah > *h)
            *h = ah;
    } while (p->c == ',');
    if (p->c != ')') {
        char b[16];
        fail(p, ICG_ERR_INPUT, "expected ')' after the arguments of '%s' (opened at line %d), got %s", fname, line,
             got(p, b));
        goto out;
    }
    advance(p);
    p->cal->nodes[call].b = p->cal->nargs;
    p->cal->nodes[call].argc = n;
    for (int i = 0; i < n; i++)
        if (!push_arg(p, list[i]))
            goto out;
    (*h)++;
out:
    if (list != local)
        free(list);
    return p->failed ? -1 : call;
}

/* E5 -> ( E1 ) | $N | name | name ( E1, ... ) | number */
static int32_t expr_primary(parser *p, int *h)
{
    char b[16];
    *h = 1;
    if (p->c == '(') {
        int line = p->cline;
        if (++p->nest > ICG_CAL_MAX_NEST) {
            fail(p, ICG_ERR_INPUT, "parentheses and calls nested deeper than %d", ICG_CAL_MAX_NEST);
            return -1;
        }
        advance(p);
        int32_t e = expr_sum(p, h);
        if (e < 0)
            return -1;
        if (p->c != ')') {
            fail(p, ICG_ERR_INPUT, "expected ')' to close the '(' of line %d, got %s", line, got(p, b));
            return -1;
        }
        p->nest--;
        advance(p);
        return e;
    }
    if (p->c == '$') {
        int32_t n = node(p, ICG_CAL_CHAN);
        advance(p);
        long k = 0;
        bool digits = false;
        while (p->c != END && isdigit(p->c) && (!digits || p->adjacent)) {
            if (k < 1000000)
                k = k * 10 + (p->c - '0');
            digits = true;
            advance(p);
        }
        if (n < 0)
            return -1;
        if (!digits || k < 1) {
            fail(p, ICG_ERR_INPUT, "expected a channel number (1, 2, ...) after '$', got %s", got(p, b));
            return -1;
        }
        p->cal->nodes[n].a = (int32_t)k;
        return n;
    }
    if (p->c != END && (isalpha(p->c) || p->c == '`')) {
        char raw[512];
        int line = p->cline;
        if (!read_name(p, raw, sizeof raw))
            return -1;
        int param = -1;
        if (p->in_function)
            for (int i = 0; i < p->nparams; i++)
                if (strlen(raw) == p->plen[i] && !memcmp(raw, p->params[i], p->plen[i])) {
                    param = i;
                    break;
                }
        int32_t sym = -1;
        size_t len;
        const char *name = plain_name(raw, &len);
        if (param < 0) {
            if (!len) {
                fail(p, ICG_ERR_INPUT, "a name cannot be only context marks (`)");
                return -1;
            }
            sym = icg_cal_intern(p->cal, name, len);
            if (sym < 0) {
                fail(p, ICG_ERR_NOMEM, "out of memory");
                return -1;
            }
        }
        bool call = p->c == '(';
        int32_t n = node(p, call ? (param >= 0 ? ICG_CAL_PCALL : ICG_CAL_CALL)
                                 : (param >= 0 ? ICG_CAL_PARAM : ICG_CAL_NAME));
        if (n < 0)
            return -1;
        p->cal->nodes[n].a = param >= 0 ? param : sym;
        p->cal->nodes[n].line = line;
        /* a name is found in the context it was written in first (the resolver walks out to the
           global name), unless it was written name` (global) */
        size_t rawlen = strlen(raw);
        p->cal->nodes[n].context = raw[rawlen - 1] == '`' && raw[0] != '`' ? -1 : p->cal->context;
        p->cal->nodes[n].local_only = raw[0] == '`' && p->cal->context >= 0;
        if (!call)
            return n;
        if (++p->nest > ICG_CAL_MAX_NEST) {
            fail(p, ICG_ERR_INPUT, "parentheses and calls nested deeper than %d", ICG_CAL_MAX_NEST);
            return -1;
        }
        n = call_args(p, n, raw, h);
        p->nest--;
        return n;
    }
    if (p->c != END && (isdigit(p->c) || p->c == '.')) {
        int32_t n = node(p, ICG_CAL_NUM);
        double v = read_number(p);
        if (n < 0 || p->failed)
            return -1;
        p->cal->nodes[n].num = v;
        return n;
    }
    fail(p, ICG_ERR_INPUT, "expected a number, a name, '$N' or '(', got %s", got(p, b));
    return -1;
}

/* E4 -> - E5 | + E5 | E5: calcomp's unary minus takes a primary, so -2^2 is (-2)^2. */
static int32_t expr_unary(parser *p, int *h)
{
    if (p->c == '-') {
        int line = p->cline;
        advance(p);
        int32_t e = expr_primary(p, h);
        if (e < 0)
            return -1;
        icg_cal_node *x = &p->cal->nodes[e];
        if (x->op == ICG_CAL_NUM) {
            x->num = -x->num;
            return e;
        }
        if (x->op == ICG_CAL_NEG)
            return x->a; /* --E is E */
        int32_t n = node(p, ICG_CAL_NEG);
        if (n < 0)
            return -1;
        p->cal->nodes[n].a = e;
        p->cal->nodes[n].line = line;
        (*h)++;
        return check_height(p, *h) ? n : -1;
    }
    if (p->c == '+')
        advance(p);
    return expr_primary(p, h);
}

/* E3 -> E4 ^ E3 | E4: right-associative, 2^3^2 is 2^9. */
static int32_t expr_power(parser *p, int *h)
{
    int32_t a = expr_unary(p, h);
    if (a < 0 || p->c != '^')
        return a;
    int line = p->cline;
    if (++p->nest > ICG_CAL_MAX_NEST) {
        fail(p, ICG_ERR_INPUT, "powers nested deeper than %d", ICG_CAL_MAX_NEST);
        return -1;
    }
    advance(p);
    int hb;
    int32_t b = expr_power(p, &hb);
    p->nest--;
    if (b < 0)
        return -1;
    *h = 1 + (*h > hb ? *h : hb);
    if (!check_height(p, *h))
        return -1;
    return binary(p, ICG_CAL_POW, a, b, line);
}

/* E2 -> E2 * E3 | E2 / E3 | E3 */
static int32_t expr_product(parser *p, int *h)
{
    int32_t a = expr_power(p, h);
    while (a >= 0 && (p->c == '*' || p->c == '/')) {
        int op = p->c == '*' ? ICG_CAL_MUL : ICG_CAL_DIV, line = p->cline;
        advance(p);
        int hb;
        int32_t b = expr_power(p, &hb);
        if (b < 0)
            return -1;
        icg_cal_node *y = &p->cal->nodes[b];
        if (op == ICG_CAL_DIV && y->op == ICG_CAL_NUM) {
            /* as calcomp: E/c is E*(1/c), which also fixes the rounding */
            if (y->num == 0) {
                p->cline = line;
                fail(p, ICG_ERR_INPUT, "division by the constant 0");
                return -1;
            }
            y->num = 1 / y->num;
            op = ICG_CAL_MUL;
        }
        *h = 1 + (*h > hb ? *h : hb);
        if (!check_height(p, *h))
            return -1;
        a = binary(p, op, a, b, line);
    }
    return a;
}

/* E1 -> E1 + E2 | E1 - E2 | E2 */
static int32_t expr_sum(parser *p, int *h)
{
    int32_t a = expr_product(p, h);
    while (a >= 0 && (p->c == '+' || p->c == '-')) {
        int op = p->c == '+' ? ICG_CAL_ADD : ICG_CAL_SUB, line = p->cline;
        advance(p);
        int hb;
        int32_t b = expr_product(p, &hb);
        if (b < 0)
            return -1;
        *h = 1 + (*h > hb ? *h : hb);
        if (!check_height(p, *h))
            return -1;
        a = binary(p, op, a, b, line);
    }
    return a;
}

static bool same_tree(const icg_cal *cal, int32_t x, int32_t y)
{
    const icg_cal_node *a = &cal->nodes[x], *b = &cal->nodes[y];
    if (a->op != b->op)
        return false;
    switch (a->op) {
    case ICG_CAL_NUM:
        return a->num == b->num;
    case ICG_CAL_CHAN:
    case ICG_CAL_PARAM:
    case ICG_CAL_NAME:
        return a->a == b->a;
    case ICG_CAL_CALL:
    case ICG_CAL_PCALL:
        if (a->a != b->a || a->argc != b->argc)
            return false;
        for (int i = 0; i < a->argc; i++)
            if (!same_tree(cal, cal->args[a->b + i], cal->args[b->b + i]))
                return false;
        return true;
    case ICG_CAL_NEG:
        return same_tree(cal, a->a, b->a);
    default:
        return same_tree(cal, a->a, b->a) && same_tree(cal, a->b, b->b);
    }
}

static void define(parser *p, int32_t sym, int nparams, bool constant, int32_t body, int height, int line)
{
    icg_cal *cal = p->cal;
    if (cal->ndefs >= cal->capdefs) {
        int32_t c = cal->capdefs ? cal->capdefs * 2 : 64;
        icg_cal_def *d = realloc(cal->defs, (size_t)c * sizeof *d);
        if (!d) {
            fail(p, ICG_ERR_NOMEM, "out of memory");
            return;
        }
        cal->defs = d, cal->capdefs = c;
    }
    icg_cal_sym *s = &cal->syms[sym];
    if (s->def >= 0) {
        const icg_cal_def *old = &cal->defs[s->def];
        if (old->nparams != nparams || old->constant != constant || !same_tree(cal, old->body, body))
            icg_cal_warn(cal, "%s:%d: '%s' redefined (was defined at %s:%d); the last definition is used",
                         p->oname, line, s->name, cal->origins[old->origin], old->line);
    } else if (s->builtin >= 0 && nparams > 0) {
        icg_cal_warn(cal, "%s:%d: definition of '%s' hides the built-in function", p->oname, line, s->name);
    }
    int32_t d = cal->ndefs++;
    cal->defs[d] = (icg_cal_def){.sym = sym, .nparams = nparams, .body = body, .height = height,
                                 .origin = p->origin, .line = line, .constant = constant};
    s->def = d;
}

/* name = E1 | name : E1 | name(p, ...) = E1 | name(p, ...) : E1, then ';' or the end */
static void statement(parser *p)
{
    char b[16];
    if (p->c == ';') {
        advance(p);
        return;
    }
    if (p->c == '$') {
        fail(p, ICG_ERR_INPUT, "channel assignments ($N = ...) belong to rcalc; a renderer's definitions "
                               "are 'name = expression;'");
        return;
    }
    if (p->c == END || !(isalpha(p->c) || p->c == '`')) {
        fail(p, ICG_ERR_INPUT, "expected the name of a definition, got %s", got(p, b));
        return;
    }
    char raw[512];
    int line = p->cline;
    if (!read_name(p, raw, sizeof raw))
        return;
    size_t len;
    (void)plain_name(raw, &len);
    if (!len) {
        fail(p, ICG_ERR_INPUT, "a name cannot be only context marks (`)");
        return;
    }
    char pbuf[64][128];
    p->nparams = 0;
    p->in_function = false;
    if (p->c == '(') {
        do {
            advance(p);
            if (p->c == END || !isalpha(p->c)) {
                fail(p, ICG_ERR_INPUT, "expected a parameter name in the definition of '%s', got %s", raw,
                     got(p, b));
                return;
            }
            if (p->nparams == 64) {
                fail(p, ICG_ERR_INPUT, "'%s' has more than 64 parameters", raw);
                return;
            }
            if (!read_name(p, pbuf[p->nparams], sizeof pbuf[0]))
                return;
            if (strchr(pbuf[p->nparams], '`')) {
                fail(p, ICG_ERR_INPUT, "parameter '%s' of '%s' cannot have a context mark (`)", pbuf[p->nparams],
                     raw);
                return;
            }
            p->params[p->nparams] = pbuf[p->nparams];
            p->plen[p->nparams] = strlen(pbuf[p->nparams]);
            p->nparams++;
        } while (p->c == ',');
        if (p->c != ')') {
            fail(p, ICG_ERR_INPUT, "expected ')' after the parameters of '%s', got %s", raw, got(p, b));
            return;
        }
        advance(p);
        p->in_function = true;
    }
    if (p->c != '=' && p->c != ':') {
        fail(p, ICG_ERR_INPUT, "expected '=' or ':' after '%s', got %s", raw, got(p, b));
        return;
    }
    bool constant = p->c == ':';
    advance(p);
    int h;
    int32_t body = expr_sum(p, &h);
    int nparams = p->in_function ? p->nparams : 0;
    p->in_function = false;
    if (body < 0)
        return;
    char qualified[768];
    if (!icg_cal_qualify(p->cal, raw, qualified, sizeof qualified)) {
        fail(p, ICG_ERR_INPUT, "name '%.40s...' with its context is too long", raw);
        return;
    }
    int32_t sym = icg_cal_intern(p->cal, qualified, strlen(qualified));
    if (sym < 0) {
        fail(p, ICG_ERR_NOMEM, "out of memory");
        return;
    }
    define(p, sym, nparams, constant, body, h, line);
    if (p->failed)
        return;
    if (p->c != END) {
        if (p->c != ';') {
            fail(p, ICG_ERR_INPUT, "expected ';' after the definition of '%s', got %s", raw, got(p, b));
            return;
        }
        advance(p);
    }
}

static void start(parser *p, icg_cal *cal, const char *text, const char *origin, icg_error *err)
{
    memset(p, 0, sizeof *p);
    p->cal = cal;
    p->s = text;
    p->line = 1;
    p->err = err;
    /* "scene.rad:12": the text starts at line 12 of scene.rad */
    char name[512];
    snprintf(name, sizeof name, "%s", origin ? origin : "(string)");
    char *colon = strrchr(name, ':');
    if (colon && colon[1] && strspn(colon + 1, "0123456789") == strlen(colon + 1) && strlen(colon + 1) < 9) {
        p->line = atoi(colon + 1);
        *colon = '\0';
    }
    p->oname = name;
    p->origin = icg_cal_origin(cal, name);
    if (p->origin < 0) {
        p->cline = 1;
        fail(p, ICG_ERR_NOMEM, "out of memory");
        return;
    }
    p->oname = cal->origins[p->origin];
    advance(p);
}

icg_status icg_cal_parse_statements(icg_cal *cal, const char *text, const char *origin, icg_error *err)
{
    parser p;
    start(&p, cal, text, origin, err);
    while (!p.failed && p.c != END)
        statement(&p);
    return p.failed ? p.status : ICG_OK;
}

icg_status icg_cal_parse_expression(icg_cal *cal, const char *text, const char *origin, int32_t *body,
                                    int32_t *height, icg_error *err)
{
    parser p;
    start(&p, cal, text, origin, err);
    int h = 0;
    int32_t e = p.failed ? -1 : expr_sum(&p, &h);
    if (!p.failed && p.c != END) {
        char b[16];
        fail(&p, ICG_ERR_INPUT, "unexpected %s after the expression", got(&p, b));
    }
    if (p.failed)
        return p.status;
    *body = e;
    *height = h;
    return ICG_OK;
}
