/* cal: Radiance's function language (.cal files and the expressions of
 * patterns, textures, mixtures and generators), compiled once and evaluated
 * many times from many threads.
 *
 * Life of a name space: icg_cal_create, then any number of
 * icg_cal_load_file / icg_cal_load_string (definitions, in order; a later
 * definition of a name replaces an earlier one, as in Radiance), and
 * icg_cal_compile for every expression the host will evaluate; then
 * icg_cal_finalize resolves every name once (an undefined name is an error
 * that names it and where it was used) and folds constants. After that the
 * icg_cal is read-only and may be shared by threads; each thread evaluates
 * with its own icg_cal_state.
 *
 * The host gives values through channels ($1, $2, ...: Radiance binds Dx to
 * $1, Px to $7 and so on, see icg_cal_load_ray_names) and through the real
 * arguments of the current primitive (arg(0) is their count, arg(n) the n-th).
 * Evaluation never fails: a domain error, a division by zero or recursion
 * deeper than ICG_CAL_MAX_DEPTH gives 0 and is counted in the state, so the
 * host can report it once. */
#ifndef ICG_CAL_H
#define ICG_CAL_H

#include <stdbool.h>

#include "base/error.h"

#define ICG_CAL_MAX_DEPTH 256 /* nested calls of one evaluation */

typedef struct icg_cal icg_cal;
typedef struct icg_cal_state icg_cal_state;

/* A compiled expression or a named definition, valid for the icg_cal that made it. */
typedef int icg_cal_expr;

/* What one evaluation sees besides the definitions. */
typedef struct {
    const double *channels; /* channels[k] is $(k+1) */
    int channel_count;
    const double *args;     /* the primitive's real arguments: args[k] is arg(k+1) */
    int arg_count;
} icg_cal_env;

/* A name space holding Radiance's built-in functions (if, select, min, max,
 * sqrt, sin ... atan2, floor, ceil, exp, log, log10, erf, erfc, rand, arg,
 * noise3, noise3x/y/z, fnoise3). */
icg_status icg_cal_create(icg_cal **cal, icg_error *err);
void icg_cal_free(icg_cal *cal);

/* The context later definitions and expressions are read in (Radiance's
 * calcontext): Radiance reads each pattern's .cal file in the context of
 * its name, so `red` of one file and of another stay apart. A definition
 * `x = ...` made in context "sky" defines x`sky; a name used there is
 * found as x`sky, else as the global x. "" is the global context (the
 * ray's names and rayinit.cal live there). */
icg_status icg_cal_set_context(icg_cal *cal, const char *name, icg_error *err);

/* Definitions from text; `origin` names it in messages ("scene.rad:12"). */
icg_status icg_cal_load_string(icg_cal *cal, const char *text, const char *origin, icg_error *err);

/* Definitions from a file, found as Radiance finds it: an absolute or ./ name
 * as given, else relative to `dir` (may be NULL), else in each folder of
 * RAYPATH (colon-separated; "." when unset). A file is loaded once per name
 * space however often it is named. */
icg_status icg_cal_load_file(icg_cal *cal, const char *name, const char *dir, icg_error *err);

/* The ray's names as Radiance's renderer defines them: Dx Dy Dz = $1..$3,
 * Nx Ny Nz = $4..$6, Px Py Pz = $7..$9, T = $10, Rdot = $11, S = $12,
 * Tx Ty Tz = $13..$15, Ix..Kz = $16..$24, Ts = $25, Lu Lv = $26 $27, and
 * then rayinit.cal when RAYPATH has it, else icgrid's library of the same
 * names (src/cal/library.c). */
#define ICG_CAL_RAY_CHANNELS 27
icg_status icg_cal_load_ray_names(icg_cal *cal, icg_error *err);

/* Compiles an expression ("1 - .35*fnoise3(3*Px,3*Py,3*Pz)", or just a
 * name such as "skybright") for evaluation after icg_cal_finalize. */
icg_status icg_cal_compile(icg_cal *cal, const char *text, const char *origin, icg_cal_expr *expr,
                           icg_error *err);

/* Resolves every name; after this the name space is read-only. */
icg_status icg_cal_finalize(icg_cal *cal, icg_error *err);

/* Whether `name` is defined (as a variable, a function or a built-in). */
bool icg_cal_defined(const icg_cal *cal, const char *name);

/* The parameter count of the last definition of `name` (0 for a variable),
 * or -1 when the name has no definition (a built-in alone counts as none):
 * Radiance's fundefined, which gensurf asks of its optional valid(s,t). */
int icg_cal_params(const icg_cal *cal, const char *name);

/* Per-thread evaluation state (a stack and the per-ray variable cache). */
icg_status icg_cal_state_create(const icg_cal *cal, icg_cal_state **state, icg_error *err);
void icg_cal_state_free(icg_cal_state *state);

/* Forgets the variables computed for the previous ray (Radiance's eclock):
 * call once per new set of channel values or of real arguments (a variable
 * such as A1 = arg(1) is cached like any other). */
void icg_cal_state_new_ray(icg_cal_state *state);

/* Value of a compiled expression. */
double icg_cal_eval(const icg_cal *cal, icg_cal_expr expr, icg_cal_state *state, const icg_cal_env *env);

/* Value of the function `fn` (a compiled name of a function) at `argv`;
 * for a name that is a variable, its value (argv ignored). */
double icg_cal_call(const icg_cal *cal, icg_cal_expr fn, const double *argv, int argc, icg_cal_state *state,
                    const icg_cal_env *env);

/* Warnings of loading and finalizing (a redefinition, a definition hiding a
 * built-in, a ':' constant that depends on ray values), in order, at most 32;
 * the host may print them once. icg_cal_warning gives NULL for i out of range. */
int icg_cal_warning_count(const icg_cal *cal);
const char *icg_cal_warning(const icg_cal *cal, int i);

/* Evaluations that hit a domain error, a division by zero or the depth
 * limit since the state was created. */
long icg_cal_state_errors(const icg_cal_state *state);

#endif
