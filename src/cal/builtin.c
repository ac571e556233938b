/* builtin: calcomp's library functions (if, select, min ... rand) and the renderer's (arg, erf, noise3 ...). */
#include <math.h>

#include "cal/cal_internal.h"

const icg_cal_builtin_info icg_cal_builtins[ICG_CAL_B_COUNT] = {
    [ICG_CAL_B_IF] = {"if", 3, true},         [ICG_CAL_B_SELECT] = {"select", 1, true},
    [ICG_CAL_B_MIN] = {"min", 1, true},       [ICG_CAL_B_MAX] = {"max", 1, true},
    [ICG_CAL_B_SQRT] = {"sqrt", 1, true},     [ICG_CAL_B_SIN] = {"sin", 1, true},
    [ICG_CAL_B_COS] = {"cos", 1, true},       [ICG_CAL_B_TAN] = {"tan", 1, true},
    [ICG_CAL_B_ASIN] = {"asin", 1, true},     [ICG_CAL_B_ACOS] = {"acos", 1, true},
    [ICG_CAL_B_ATAN] = {"atan", 1, true},     [ICG_CAL_B_ATAN2] = {"atan2", 2, true},
    [ICG_CAL_B_FLOOR] = {"floor", 1, true},   [ICG_CAL_B_CEIL] = {"ceil", 1, true},
    [ICG_CAL_B_EXP] = {"exp", 1, true},       [ICG_CAL_B_LOG] = {"log", 1, true},
    [ICG_CAL_B_LOG10] = {"log10", 1, true},   [ICG_CAL_B_ERF] = {"erf", 1, true},
    [ICG_CAL_B_ERFC] = {"erfc", 1, true},     [ICG_CAL_B_RAND] = {"rand", 1, true},
    /* arg depends on the primitive being shaded, never folded */
    [ICG_CAL_B_ARG] = {"arg", 1, false},      [ICG_CAL_B_NOISE3] = {"noise3", 3, true},
    [ICG_CAL_B_NOISE3X] = {"noise3x", 3, true}, [ICG_CAL_B_NOISE3Y] = {"noise3y", 3, true},
    [ICG_CAL_B_NOISE3Z] = {"noise3z", 3, true}, [ICG_CAL_B_FNOISE3] = {"fnoise3", 3, true},
};

/* calcomp's rand: a hash of x, not a generator, so a pattern is the same at
 * the same point every time and in every thread. */
double icg_cal_rand(double x)
{
    x *= 1.0 / (1.0 + x * x) + 2.71828182845904;
    x += .785398163397447 - floor(x);
    x = 1e5 / x;
    return x - floor(x);
}

static double arg_of_primitive(const icg_cal_bargs *a)
{
    const icg_cal_env *env = a->state->env;
    int count = env ? env->arg_count : 0;
    int n = (int)(icg_cal_bargs_get(a, 0) + .5);
    if (n < 1)
        return count;
    if (n > count) {
        a->state->errors++; /* Radiance: "missing real argument n" */
        return 0;
    }
    return env->args[n - 1];
}

static double noise(int id, const icg_cal_bargs *a)
{
    double x[3];
    for (int i = 0; i < 3; i++)
        x[i] = icg_cal_bargs_get(a, i);
    switch (id) {
    case ICG_CAL_B_NOISE3:
        return icg_cal_noise3(x);
    case ICG_CAL_B_NOISE3X:
        return icg_cal_noise3_partial(x, 0);
    case ICG_CAL_B_NOISE3Y:
        return icg_cal_noise3_partial(x, 1);
    case ICG_CAL_B_NOISE3Z:
        return icg_cal_noise3_partial(x, 2);
    default:
        return icg_cal_fnoise3(x);
    }
}

static double math1(int id, double x)
{
    switch (id) {
    case ICG_CAL_B_SQRT: return sqrt(x);
    case ICG_CAL_B_SIN: return sin(x);
    case ICG_CAL_B_COS: return cos(x);
    case ICG_CAL_B_TAN: return tan(x);
    case ICG_CAL_B_ASIN: return asin(x);
    case ICG_CAL_B_ACOS: return acos(x);
    case ICG_CAL_B_ATAN: return atan(x);
    case ICG_CAL_B_FLOOR: return floor(x);
    case ICG_CAL_B_CEIL: return ceil(x);
    case ICG_CAL_B_EXP: return exp(x);
    case ICG_CAL_B_LOG: return log(x);
    case ICG_CAL_B_LOG10: return log10(x);
    case ICG_CAL_B_ERF: return erf(x);
    case ICG_CAL_B_ERFC: return erfc(x);
    default: return icg_cal_rand(x);
    }
}

/* Arguments are fetched only when needed (if and select evaluate one
 * branch), each at most once. */
static double raw(int id, const icg_cal_bargs *a)
{
    switch (id) {
    case ICG_CAL_B_IF:
        return icg_cal_bargs_get(a, 0) > 0 ? icg_cal_bargs_get(a, 1) : icg_cal_bargs_get(a, 2);
    case ICG_CAL_B_SELECT: {
        double i = icg_cal_bargs_get(a, 0);
        int n = (int)(i + .5);
        if (i < -.5 || n >= a->argc) {
            a->state->errors++;
            return 0;
        }
        return n == 0 ? a->argc - 1 : icg_cal_bargs_get(a, n);
    }
    case ICG_CAL_B_MIN:
    case ICG_CAL_B_MAX: {
        double m = icg_cal_bargs_get(a, 0);
        for (int i = 1; i < a->argc; i++) {
            double v = icg_cal_bargs_get(a, i);
            if (id == ICG_CAL_B_MIN ? v < m : v > m)
                m = v;
        }
        return m;
    }
    case ICG_CAL_B_ATAN2: {
        double y = icg_cal_bargs_get(a, 0);
        return atan2(y, icg_cal_bargs_get(a, 1));
    }
    case ICG_CAL_B_ARG:
        return arg_of_primitive(a);
    case ICG_CAL_B_NOISE3:
    case ICG_CAL_B_NOISE3X:
    case ICG_CAL_B_NOISE3Y:
    case ICG_CAL_B_NOISE3Z:
    case ICG_CAL_B_FNOISE3:
        return noise(id, a);
    default:
        return math1(id, icg_cal_bargs_get(a, 0));
    }
}

double icg_cal_builtin_eval(int id, const icg_cal_bargs *a)
{
    double v = raw(id, a);
    /* as Radiance's library calls: a domain or range error gives 0 */
    if (!isfinite(v)) {
        a->state->errors++;
        return 0;
    }
    return v;
}
