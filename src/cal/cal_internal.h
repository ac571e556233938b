/* cal_internal: the data shared by the parser, the resolver and the evaluator of src/cal. */
#ifndef ICG_CAL_INTERNAL_H
#define ICG_CAL_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "cal/cal.h"

/* Parser nesting (parentheses, calls, powers) and tree height: both keep the
 * C stack of parsing and evaluation bounded whatever the input. */
#define ICG_CAL_MAX_NEST 200
#define ICG_CAL_MAX_HEIGHT 1000
/* Expression levels on the C stack of one evaluation (sum of the heights of
 * the bodies entered); with ICG_CAL_MAX_DEPTH it bounds the stack a thread needs. */
#define ICG_CAL_MAX_FRAMES 8192
/* Arguments remembered per call (as Radiance does for its first ten; later
 * ones are evaluated again when used again, which gives the same value). */
#define ICG_CAL_ARG_CACHE 64
#define ICG_CAL_MAX_WARNINGS 32
#define ICG_CAL_MAX_FILE (64L << 20)

enum {
    ICG_CAL_NUM,   /* num */
    ICG_CAL_CHAN,  /* $a */
    ICG_CAL_PARAM, /* a-th (0-based) parameter of the function being defined */
    ICG_CAL_NAME,  /* unresolved reference to symbol a (before finalize) */
    ICG_CAL_CALL,  /* unresolved call of symbol a, argc arguments from args[b] */
    ICG_CAL_PCALL, /* call of the function passed as parameter a */
    ICG_CAL_NEG,   /* -kid a */
    ICG_CAL_ADD,   /* a + b */
    ICG_CAL_SUB,
    ICG_CAL_MUL,
    ICG_CAL_DIV,
    ICG_CAL_POW,
    /* resolved forms */
    ICG_CAL_VAR,   /* value of variable: symbol a */
    ICG_CAL_FREF,  /* a function named as an argument (dot(D,N)): symbol a */
    ICG_CAL_UCALL, /* call of a defined function: definition a */
    ICG_CAL_BCALL  /* call of built-in a */
};

typedef struct {
    uint8_t op;
    int32_t a, b;  /* kids, symbol, parameter or definition (see the ops) */
    int32_t argc;  /* calls: argument count; their nodes are args[b .. b+argc) */
    int32_t origin, line; /* where it was written, for messages */
    int32_t context;      /* names: the context it was written in (an origins entry, "`file"), -1 global */
    bool local_only;      /* names written `name: only the context's own */
    double num;
} icg_cal_node;

typedef struct {
    int32_t sym;
    int32_t nparams;   /* 0: a variable */
    int32_t body;      /* node */
    int32_t height;    /* of the body's tree */
    int32_t origin, line;
    bool constant;     /* defined with ':' */
    /* finalize */
    bool reached, pure, folding, folded;
} icg_cal_def;

typedef struct {
    char *name;
    int32_t def;       /* current (last) definition, -1 if none */
    int32_t builtin;   /* built-in id, -1 if none */
} icg_cal_sym;

typedef struct {
    int32_t body, height, origin, line;
} icg_cal_compiled;

struct icg_cal {
    icg_cal_node *nodes;
    int32_t nnodes, capnodes;
    int32_t *args;
    int32_t nargs, capargs;
    icg_cal_def *defs;
    int32_t ndefs, capdefs;
    icg_cal_sym *syms;
    int32_t nsyms, capsyms;
    int32_t *table; /* open-addressing hash of symbol names: sym index or -1 */
    int32_t tablesize;
    icg_cal_compiled *exprs;
    int32_t nexprs, capexprs;
    char **origins;
    int32_t norigins, caporigins;
    char **loaded; /* real paths of the files loaded */
    int32_t nloaded, caploaded;
    char *warnings[ICG_CAL_MAX_WARNINGS];
    int32_t nwarnings;
    bool ray_names, final;
    int32_t context;   /* the current context (Radiance's calcontext): an origins entry "`file", -1 global */
};

struct icg_cal_state {
    const icg_cal *cal;
    const icg_cal_env *env;
    double *value;       /* per symbol: cached variable value */
    uint32_t *stamp;     /* ... and the clock it was computed at */
    uint32_t clock;
    int depth, frames;
    bool aborting;       /* depth limit hit: unwind with zeros */
    long errors;
    double *argstack;    /* remembered argument values of active calls */
    int argtop, argcap;
};

/* Built-ins (builtin.c). */
enum {
    ICG_CAL_B_IF, ICG_CAL_B_SELECT, ICG_CAL_B_MIN, ICG_CAL_B_MAX, ICG_CAL_B_SQRT, ICG_CAL_B_SIN,
    ICG_CAL_B_COS, ICG_CAL_B_TAN, ICG_CAL_B_ASIN, ICG_CAL_B_ACOS, ICG_CAL_B_ATAN, ICG_CAL_B_ATAN2,
    ICG_CAL_B_FLOOR, ICG_CAL_B_CEIL, ICG_CAL_B_EXP, ICG_CAL_B_LOG, ICG_CAL_B_LOG10, ICG_CAL_B_ERF,
    ICG_CAL_B_ERFC, ICG_CAL_B_RAND, ICG_CAL_B_ARG, ICG_CAL_B_NOISE3, ICG_CAL_B_NOISE3X,
    ICG_CAL_B_NOISE3Y, ICG_CAL_B_NOISE3Z, ICG_CAL_B_FNOISE3, ICG_CAL_B_COUNT
};
typedef struct {
    const char *name;
    int min_args;
    bool pure; /* same arguments, same value: may be folded */
} icg_cal_builtin_info;
extern const icg_cal_builtin_info icg_cal_builtins[ICG_CAL_B_COUNT];

/* Where a built-in gets its arguments: lazily from argument nodes evaluated in
 * a caller's frame, or from values the host (or a passed function) gave. */
struct icg_cal_frame;
typedef struct {
    const icg_cal *cal;
    icg_cal_state *state;
    const int32_t *argn;          /* NULL: values in given */
    struct icg_cal_frame *frame;  /* where argn are evaluated */
    const double *given;
    int argc;
} icg_cal_bargs;
double icg_cal_builtin_eval(int id, const icg_cal_bargs *a);
double icg_cal_bargs_get(const icg_cal_bargs *a, int i); /* 0-based; missing: 0 and an error */
double icg_cal_rand(double x);

/* Noise (noise.c), Radiance's values. */
double icg_cal_noise3(const double x[3]);
double icg_cal_noise3_partial(const double x[3], int axis);
double icg_cal_fnoise3(const double x[3]);

/* Name space (names.c). */
int32_t icg_cal_intern(icg_cal *cal, const char *name, size_t len); /* -1 when out of memory */
int32_t icg_cal_find(const icg_cal *cal, const char *name);
/* The name a definition of `raw` in the current context makes (Radiance's
 * qualname at level 0): raw + context, a leading mark meaning the same, a
 * trailing mark the global name. False if it does not fit. */
bool icg_cal_qualify(const icg_cal *cal, const char *raw, char *out, size_t size);
int32_t icg_cal_origin(icg_cal *cal, const char *origin); /* -1 when out of memory */
int32_t icg_cal_new_node(icg_cal *cal);                   /* -1 when out of memory */
void icg_cal_warn(icg_cal *cal, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The library of names rayinit.cal defines, icgrid's own text (library.c). */
extern const char icg_cal_library[];
/* icgrid's own text of a standard function file (skybright.cal,
 * perezlum.cal) for where RAYPATH has none, or NULL. */
const char *icg_cal_builtin_file(const char *name);

/* Parser (parse.c): statements into definitions, or one expression. */
icg_status icg_cal_parse_statements(icg_cal *cal, const char *text, const char *origin, icg_error *err);
icg_status icg_cal_parse_expression(icg_cal *cal, const char *text, const char *origin, int32_t *body,
                                    int32_t *height, icg_error *err);

/* Evaluator (eval.c), also used by finalize to fold constants. */
double icg_cal_eval_node(const icg_cal *cal, int32_t node, int height, icg_cal_state *state,
                         const icg_cal_env *env);
double icg_cal_eval_call(const icg_cal *cal, int32_t sym, const double *argv, int argc, icg_cal_state *state,
                         const icg_cal_env *env);
icg_status icg_cal_state_init(const icg_cal *cal, icg_cal_state *state, icg_error *err);
void icg_cal_state_fini(icg_cal_state *state);

#endif
