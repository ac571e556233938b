/* The function language (src/cal) as specified by Radiance's calcomp: grammar
 * and precedence, lazy built-ins, constants, redefinition, errors with
 * places, limits, rayinit.cal, channels and the per-ray cache, RAYPATH,
 * threads. rayinit.cal and the library files come from pyradiance; the tests
 * that need them are skipped without it. */
#include <math.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <dirent.h>

#include "cal/cal.h"
#include "cal/cal_internal.h"
#include "scratch_dir.h"

/* pyradiance's lib/ (rayinit.cal and the other .cal files), or NULL. */
static const char *radiance_lib(void)
{
    static char lib[1024];
    static int done;
    if (!done) {
        done = 1;
        FILE *p = popen("python3 -c 'import os,pyradiance;print(os.path.dirname(pyradiance.__file__))' "
                        "2>/dev/null",
                        "r");
        if (p) {
            char pkg[900];
            if (fgets(pkg, sizeof pkg, p)) {
                pkg[strcspn(pkg, "\n")] = '\0';
                snprintf(lib, sizeof lib, "%s/lib", pkg);
            }
            pclose(p);
        }
    }
    return lib[0] ? lib : NULL;
}

static void use_radiance_lib(void)
{
    const char *lib = radiance_lib();
    if (!lib)
        skip();
    setenv("RAYPATH", lib, 1);
}

static icg_cal *make(const char *defs)
{
    icg_cal *cal;
    icg_error err;
    if (icg_cal_create(&cal, &err))
        fail_msg("%s", err.message);
    if (defs && icg_cal_load_string(cal, defs, "test.cal", &err))
        fail_msg("%s", err.message);
    return cal;
}

static icg_cal_expr compile(icg_cal *cal, const char *text)
{
    icg_cal_expr e;
    icg_error err;
    if (icg_cal_compile(cal, text, "expr", &e, &err))
        fail_msg("%s", err.message);
    return e;
}

static void finalize(icg_cal *cal)
{
    icg_error err;
    if (icg_cal_finalize(cal, &err))
        fail_msg("%s", err.message);
}

static icg_cal_state *state_of(const icg_cal *cal)
{
    icg_cal_state *s;
    icg_error err;
    if (icg_cal_state_create(cal, &s, &err))
        fail_msg("%s", err.message);
    return s;
}

/* Value of `expr` after `defs`, with no channels; *errors gets the count. */
static double value_with_errors(const char *defs, const char *expr, long *errors)
{
    icg_cal *cal = make(defs);
    icg_cal_expr e = compile(cal, expr);
    finalize(cal);
    icg_cal_state *s = state_of(cal);
    double v = icg_cal_eval(cal, e, s, NULL);
    *errors = icg_cal_state_errors(s);
    icg_cal_state_free(s);
    icg_cal_free(cal);
    return v;
}

static double value(const char *defs, const char *expr)
{
    long errors;
    double v = value_with_errors(defs, expr, &errors);
    assert_int_equal(errors, 0);
    return v;
}

/* The message of the first failure of loading `defs` then compiling `expr`
 * (NULL: none) then finalizing. */
static const char *failure(const char *defs, const char *origin, const char *expr, const char *expr_origin)
{
    static icg_error err;
    icg_cal *cal;
    icg_cal_expr e;
    icg_cal_create(&cal, &err);
    icg_status st = icg_cal_load_string(cal, defs, origin, &err);
    if (!st && expr)
        st = icg_cal_compile(cal, expr, expr_origin, &e, &err);
    if (!st)
        st = icg_cal_finalize(cal, &err);
    icg_cal_free(cal);
    assert_int_equal(st, ICG_ERR_INPUT);
    return err.message;
}

static void multiplication_binds_tighter_than_addition(void **state)
{
    (void)state;
    assert_float_equal(value(NULL, "2+3*4"), 14, 0);
    assert_float_equal(value(NULL, "(2+3)*4"), 20, 0);
    assert_float_equal(value(NULL, "2*3^2"), 18, 0);
}

static void power_is_right_associative(void **state)
{
    (void)state;
    assert_float_equal(value(NULL, "2^3^2"), 512, 0);
}

static void unary_minus_takes_a_primary_so_minus_two_squared_is_four(void **state)
{
    (void)state;
    assert_float_equal(value(NULL, "-2^2"), 4, 0);
    assert_float_equal(value(NULL, "2^-1"), 0.5, 0);
    assert_float_equal(value(NULL, "3*-2"), -6, 0);
    assert_float_equal(value("x = 3;", "-x^2"), 9, 0);
}

static void subtraction_and_division_are_left_associative(void **state)
{
    (void)state;
    assert_float_equal(value(NULL, "1-2-3"), -4, 0);
    assert_float_equal(value(NULL, "8/2/2"), 2, 0);
}

static void numbers_may_start_with_a_dot_and_have_exponents(void **state)
{
    (void)state;
    assert_float_equal(value(NULL, ".5"), 0.5, 0);
    assert_float_equal(value(NULL, "1e-3"), 1e-3, 0);
    assert_float_equal(value(NULL, "2.5E+2"), 250, 0);
    assert_float_equal(value(NULL, "5."), 5, 0);
}

static void comments_nest_and_separate_tokens(void **state)
{
    (void)state;
    assert_float_equal(value("{ a { nested } comment } x = 1{inside}+ 2; { end }", "x"), 3, 0);
}

static void names_may_have_dots_and_context_marks(void **state)
{
    (void)state;
    assert_float_equal(value("un2`P.(t) = 2*t; crosslen`P. = un2`P.(3); a.b = 1;", "crosslen`P. + a.b"), 7, 0);
    /* one global context: a`  (explicitly global) and `a (explicitly local) are a */
    assert_float_equal(value("a = 4;", "a` + `a"), 8, 0);
}

static void last_statement_may_lack_its_semicolon(void **state)
{
    (void)state;
    assert_float_equal(value("x = 1;; y = x + 1", "y"), 2, 0);
}

static void if_evaluates_only_the_branch_it_takes(void **state)
{
    (void)state;
    long errors;
    assert_float_equal(value_with_errors("x = sqrt(-1);", "if(1, 2, x) + if(-1, x, 3)", &errors), 5, 0);
    assert_int_equal(errors, 0);
    /* zero is not true */
    assert_float_equal(value(NULL, "if(0, 1, 2)"), 2, 0);
}

static void recursion_ends_through_the_lazy_if(void **state)
{
    (void)state;
    assert_float_equal(value("sum(n) = if(n - .5, n + sum(n - 1), 0);", "sum(100)"), 5050, 0);
    assert_float_equal(value("fact(n) : if(n - 1.5, n * fact(n - 1), 1);", "fact(10)"), 3628800, 0);
}

static void select_picks_an_argument_and_zero_gives_the_count(void **state)
{
    (void)state;
    assert_float_equal(value(NULL, "select(0, 5, 6, 7)"), 3, 0);
    assert_float_equal(value(NULL, "select(2, 5, 6, 7)"), 6, 0);
    assert_float_equal(value(NULL, "select(2.6, 5, 6, 7)"), 7, 0); /* rounded */
    long errors;
    assert_float_equal(value_with_errors(NULL, "select(4, 5, 6, 7)", &errors), 0, 0);
    assert_int_equal(errors, 1);
}

static void select_evaluates_only_the_argument_it_picks(void **state)
{
    (void)state;
    long errors;
    assert_float_equal(value_with_errors("bad = sqrt(-1);", "select(1, 5, bad)", &errors), 5, 0);
    assert_int_equal(errors, 0);
}

static void min_and_max_take_any_number_of_arguments(void **state)
{
    (void)state;
    assert_float_equal(value(NULL, "max(1, 5, 3)"), 5, 0);
    assert_float_equal(value(NULL, "min(4, -2, 8, 0)"), -2, 0);
    assert_float_equal(value(NULL, "max(7)"), 7, 0);
}

static void library_functions_give_the_c_values(void **state)
{
    (void)state;
    assert_float_equal(value(NULL, "atan2(1, -2)"), atan2(1, -2), 0);
    assert_float_equal(value(NULL, "floor(-2.5) + ceil(-2.5)"), -5, 0);
    assert_float_equal(value(NULL, "log10(1000) + log(exp(2))"), 5, 1e-15);
    assert_float_equal(value(NULL, "erf(.3) + erfc(.3)"), 1, 1e-15);
    assert_float_equal(value(NULL, "sqrt(2)*sqrt(2)"), 2, 1e-15);
}

static void rand_is_radiance_hash_of_its_argument(void **state)
{
    (void)state;
    /* values printed by Radiance 6.0's rcalc */
    assert_float_equal(value(NULL, "rand(.3)"), 0.64873051979520824, 1e-15);
    assert_float_equal(value(NULL, "rand(12.7)"), 0.799903314866242, 1e-15);
    assert_float_equal(value(NULL, "rand(.3) - rand(.3)"), 0, 0);
}

static void noise_functions_give_radiance_values(void **state)
{
    (void)state;
    /* values printed by Radiance 6.0's rtrace (tests/integration/test_cal_radiance.sh) */
    assert_float_equal(value(NULL, "noise3(.3,1.7,-2.2)"), -0.47617472571228181, 1e-15);
    assert_float_equal(value(NULL, "noise3y(.3,1.7,-2.2)"), 1.1396267606482713, 1e-12);
    assert_float_equal(value(NULL, "fnoise3(.3,1.7,-2.2)"), 0.09235947696714264, 1e-15);
    assert_float_equal(value(NULL, "fnoise3(-12.25,3.5,0.125)"), -0.56358687693919507, 1e-15);
    assert_float_equal(value(NULL, "noise3(-2,-3,-4)"), 0, 1e-15);
}

static void domain_errors_and_division_by_zero_give_zero_and_count(void **state)
{
    (void)state;
    long errors;
    assert_float_equal(value_with_errors("z = 0;", "sqrt(-1) + log(0) + 1/z + (-8)^(1/3)", &errors), 0, 0);
    assert_int_equal(errors, 4);
}

static void division_by_a_constant_zero_is_a_syntax_error(void **state)
{
    (void)state;
    assert_non_null(strstr(failure("x = 1/0;", "a.cal", NULL, NULL), "a.cal:1: division by the constant 0"));
}

static int32_t body_op(const icg_cal *cal, icg_cal_expr e)
{
    return cal->nodes[cal->exprs[e].body].op;
}

static void constants_are_folded_at_finalize(void **state)
{
    (void)state;
    icg_cal *cal = make("PI : 3.14159265358979323846; DEG : PI/180; sq(x) : x*x;"
                        "half = .5; ray = $1 * 2;");
    icg_cal_expr a = compile(cal, "sq(DEG) * 2 + half");
    icg_cal_expr b = compile(cal, "ray + 1");
    icg_cal_expr c = compile(cal, "noise3(1.5, 2.5, .5) + rand(3)");
    finalize(cal);
    assert_int_equal(body_op(cal, a), ICG_CAL_NUM);
    assert_int_equal(body_op(cal, c), ICG_CAL_NUM);
    assert_int_not_equal(body_op(cal, b), ICG_CAL_NUM); /* depends on the ray */
    icg_cal_state *s = state_of(cal);
    double d = 3.14159265358979323846 / 180;
    assert_float_equal(icg_cal_eval(cal, a, s, NULL), d * d * 2 + .5, 1e-18);
    icg_cal_state_free(s);
    icg_cal_free(cal);
}

static void a_recursive_pure_function_is_folded_with_constant_arguments(void **state)
{
    (void)state;
    icg_cal *cal = make("sum(n) : if(n - .5, n + sum(n - 1), 0);");
    icg_cal_expr e = compile(cal, "sum(10)");
    finalize(cal);
    assert_int_equal(body_op(cal, e), ICG_CAL_NUM);
    assert_float_equal(cal->nodes[cal->exprs[e].body].num, 55, 0);
    icg_cal_free(cal);
}

static void the_last_definition_wins_everywhere_and_warns(void **state)
{
    (void)state;
    icg_cal *cal = make("a = 1; b = a * 2; a = 5;");
    icg_cal_expr e = compile(cal, "b");
    finalize(cal);
    icg_cal_state *s = state_of(cal);
    assert_float_equal(icg_cal_eval(cal, e, s, NULL), 10, 0);
    assert_int_equal(icg_cal_warning_count(cal), 1);
    assert_non_null(strstr(icg_cal_warning(cal, 0), "test.cal:1: 'a' redefined (was defined at test.cal:1)"));
    icg_cal_state_free(s);
    icg_cal_free(cal);
}

static void the_same_definition_twice_does_not_warn(void **state)
{
    (void)state;
    icg_cal *cal = make("a = 1 + b; b = 2; a = 1 + b;");
    assert_int_equal(icg_cal_warning_count(cal), 0);
    icg_cal_free(cal);
}

static void a_definition_may_replace_a_builtin(void **state)
{
    (void)state;
    assert_float_equal(value("sqrt(x) = x + 1;", "sqrt(4)"), 5, 0);
}

static void undefined_names_are_errors_that_say_where_they_are_used(void **state)
{
    (void)state;
    assert_string_equal(failure("", NULL, "foo + 1", "patterns.mat:5"), "undefined name 'foo' used at patterns.mat:5");
    assert_string_equal(failure("a = 1;\nb = a + bar;", "sky.cal", "b", "x"),
                        "undefined name 'bar' used at sky.cal:2");
    assert_string_equal(failure("", NULL, "frob(1)", "m.rad:3"), "undefined function 'frob' called at m.rad:3");
}

static void unused_definitions_may_name_undefined_things(void **state)
{
    (void)state;
    /* as rayinit.cal's Idx names NxP, which only *func materials define */
    assert_float_equal(value("unused = nothere * 2; used = 3;", "used"), 3, 0);
}

static void a_function_used_as_a_variable_is_an_error(void **state)
{
    (void)state;
    assert_non_null(strstr(failure("f(x) = x;", "a.cal", "f + 1", "e:7"), "e:7: 'f' is a function and needs"));
    assert_non_null(strstr(failure("v = 2;", "a.cal", "v(1)", "e:2"),
                           "e:2: 'v' is a variable (defined at a.cal:1), called as a function"));
    assert_non_null(strstr(failure("", NULL, "atan2(1)", "e:1"), "e:1: atan2() needs 2 arguments, got 1"));
}

static void syntax_errors_say_where_and_what_was_expected(void **state)
{
    (void)state;
    const char *m = failure("f(x) = x;\n\ng(a,b) = f(a;\n", "sky.cal", NULL, NULL);
    assert_non_null(strstr(m, "sky.cal:3: expected ')' after the arguments of 'f'"));
    assert_non_null(strstr(m, "got ';'"));
    assert_string_equal(failure("x = 1\ny = 2;", "a.cal", NULL, NULL),
                        "a.cal:2: expected ';' after the definition of 'x', got 'y'");
    assert_string_equal(failure("x 1;", "a.cal", NULL, NULL), "a.cal:1: expected '=' or ':' after 'x', got '1'");
    assert_string_equal(failure("x = (1 + 2;", "a.cal", NULL, NULL),
                        "a.cal:1: expected ')' to close the '(' of line 1, got ';'");
    assert_string_equal(failure("x = 2 * ;", "a.cal", NULL, NULL),
                        "a.cal:1: expected a number, a name, '$N' or '(', got ';'");
    assert_string_equal(failure("x = 1e;", "a.cal", NULL, NULL),
                        "a.cal:1: badly formed number: missing exponent after 'e'");
    assert_string_equal(failure("\n{ open\n comment", "a.cal", NULL, NULL),
                        "a.cal:2: comment '{' is not closed (expected '}' before the end)");
    assert_non_null(strstr(failure("$1 = 2;", "a.cal", NULL, NULL), "a.cal:1: channel assignments"));
    assert_string_equal(failure("", NULL, "1 2", "scene.rad:12"), "scene.rad:12: unexpected '2' after the expression");
}

static void deep_nesting_is_refused_not_crashed(void **state)
{
    (void)state;
    char text[4096];
    int n = 0;
    n += snprintf(text + n, sizeof text - n, "x = ");
    for (int i = 0; i < 1000; i++)
        text[n++] = '(';
    text[n] = '\0';
    assert_non_null(strstr(failure(text, "deep.cal", NULL, NULL), "nested deeper than"));
}

static void recursion_deeper_than_the_limit_gives_zero_and_counts_an_error(void **state)
{
    (void)state;
    long errors;
    assert_float_equal(value_with_errors("f(x) = f(x + 1) + 1;", "f(0)", &errors), 0, 0);
    assert_int_equal(errors, 1);
    /* variables defined in a circle */
    assert_float_equal(value_with_errors("a = b + 1; b = a + 1;", "a", &errors), 0, 0);
    assert_int_equal(errors, 1);
    /* exponential recursion stops at the limit at once */
    assert_float_equal(value_with_errors("g(x) = g(x) + g(x);", "g(1)", &errors), 0, 0);
    assert_int_equal(errors, 1);
    /* just under the limit still works */
    char defs[128];
    snprintf(defs, sizeof defs, "d(n) = if(n - .5, 1 + d(n - 1), 0);");
    char expr[32];
    snprintf(expr, sizeof expr, "d(%d)", ICG_CAL_MAX_DEPTH - 1);
    assert_float_equal(value(defs, expr), ICG_CAL_MAX_DEPTH - 1, 0);
}

static void arguments_are_evaluated_at_most_once_and_only_when_needed(void **state)
{
    (void)state;
    icg_cal *cal = make("three(x) = x + x + x; one(x, y) = 1;");
    icg_cal_expr a = compile(cal, "three(sqrt($1))");
    icg_cal_expr b = compile(cal, "one(2, sqrt($1))");
    finalize(cal);
    icg_cal_state *s = state_of(cal);
    double ch[1] = {-1};
    icg_cal_env env = {ch, 1, NULL, 0};
    icg_cal_eval(cal, a, s, &env);
    assert_int_equal(icg_cal_state_errors(s), 1); /* one domain error, not three */
    assert_float_equal(icg_cal_eval(cal, b, s, &env), 1, 0);
    assert_int_equal(icg_cal_state_errors(s), 1); /* y never evaluated */
    icg_cal_state_free(s);
    icg_cal_free(cal);
}

static void functions_may_be_passed_by_name(void **state)
{
    (void)state;
    const char *defs = "twice(f, x) = f(f(x)); inc(x) = x + 1; via(g, x) = twice(g, x);";
    assert_float_equal(value(defs, "twice(inc, 1)"), 3, 0);
    assert_float_equal(value(defs, "via(inc, 1)"), 3, 0); /* passed on through a parameter */
    assert_float_equal(value(defs, "twice(sqrt, 16)"), 2, 0);
    long errors;
    assert_float_equal(value_with_errors("v = 2; ap(f) = f(1);", "ap(v)", &errors), 0, 0);
    assert_int_equal(errors, 1); /* a variable is not a function */
}

static icg_cal *with_ray_names(const char *defs)
{
    use_radiance_lib();
    icg_cal *cal = make(NULL);
    icg_error err;
    if (icg_cal_load_ray_names(cal, &err))
        fail_msg("%s", err.message);
    if (defs && icg_cal_load_string(cal, defs, "test.cal", &err))
        fail_msg("%s", err.message);
    return cal;
}

static void rayinit_dot_takes_the_vector_functions_d_and_n(void **state)
{
    (void)state;
    icg_cal *cal = with_ray_names(NULL);
    icg_cal_expr e = compile(cal, "dot(D, N)");
    icg_cal_expr c = compile(cal, "cross(3, D, N)");
    finalize(cal);
    icg_cal_state *s = state_of(cal);
    double ch[ICG_CAL_RAY_CHANNELS] = {1, 2, 3, 4, 5, 6};
    icg_cal_env env = {ch, ICG_CAL_RAY_CHANNELS, NULL, 0};
    assert_float_equal(icg_cal_eval(cal, e, s, &env), 32, 0);
    assert_float_equal(icg_cal_eval(cal, c, s, &env), 1 * 5 - 2 * 4, 0);
    assert_int_equal(icg_cal_state_errors(s), 0);
    icg_cal_state_free(s);
    icg_cal_free(cal);
}

static void ray_names_are_the_channels_radiance_uses(void **state)
{
    (void)state;
    icg_cal *cal = with_ray_names(NULL);
    icg_cal_expr e = compile(cal, "Dx + 10*Nx + 100*Px + 1000*T + 1e4*Rdot + 1e5*Ts + 1e6*Lv");
    finalize(cal);
    icg_cal_state *s = state_of(cal);
    double ch[ICG_CAL_RAY_CHANNELS] = {0};
    ch[0] = 1, ch[3] = 2, ch[6] = 3, ch[9] = 4, ch[10] = 5, ch[24] = 6, ch[26] = 7;
    icg_cal_env env = {ch, ICG_CAL_RAY_CHANNELS, NULL, 0};
    assert_float_equal(icg_cal_eval(cal, e, s, &env), 7654321, 0);
    icg_cal_state_free(s);
    icg_cal_free(cal);
}

static void arg_gives_the_real_arguments_and_arg_zero_their_count(void **state)
{
    (void)state;
    icg_cal *cal = with_ray_names(NULL);
    icg_cal_expr n = compile(cal, "arg(0)");
    icg_cal_expr a = compile(cal, "A1 + 10*A3 + 100*arg(2)");
    icg_cal_expr missing = compile(cal, "A4");
    finalize(cal);
    icg_cal_state *s = state_of(cal);
    double args[3] = {1, 2, 3};
    icg_cal_env env = {NULL, 0, args, 3};
    assert_float_equal(icg_cal_eval(cal, n, s, &env), 3, 0);
    assert_float_equal(icg_cal_eval(cal, a, s, &env), 231, 0);
    assert_int_equal(icg_cal_state_errors(s), 0);
    assert_float_equal(icg_cal_eval(cal, missing, s, &env), 0, 0);
    assert_int_equal(icg_cal_state_errors(s), 1);
    icg_cal_state_free(s);
    icg_cal_free(cal);
}

static void a_variable_is_computed_once_per_ray(void **state)
{
    (void)state;
    icg_cal *cal = make("x = $1 * 2;");
    icg_cal_expr e = compile(cal, "x");
    icg_cal_expr direct = compile(cal, "$1 * 2");
    finalize(cal);
    icg_cal_state *s = state_of(cal);
    double ch[1] = {1};
    icg_cal_env env = {ch, 1, NULL, 0};
    icg_cal_state_new_ray(s);
    assert_float_equal(icg_cal_eval(cal, e, s, &env), 2, 0);
    ch[0] = 5; /* same ray: the cached value */
    assert_float_equal(icg_cal_eval(cal, e, s, &env), 2, 0);
    assert_float_equal(icg_cal_eval(cal, direct, s, &env), 10, 0); /* expressions are not cached */
    icg_cal_state_new_ray(s);
    assert_float_equal(icg_cal_eval(cal, e, s, &env), 10, 0);
    icg_cal_state_free(s);
    icg_cal_free(cal);
}

static void a_missing_channel_gives_zero_and_counts(void **state)
{
    (void)state;
    icg_cal *cal = make(NULL);
    icg_cal_expr e = compile(cal, "$3 + 1");
    finalize(cal);
    icg_cal_state *s = state_of(cal);
    double ch[2] = {1, 2};
    icg_cal_env env = {ch, 2, NULL, 0};
    assert_float_equal(icg_cal_eval(cal, e, s, &env), 1, 0);
    assert_int_equal(icg_cal_state_errors(s), 1);
    icg_cal_state_free(s);
    icg_cal_free(cal);
}

static void the_host_may_call_a_function_by_its_compiled_name(void **state)
{
    (void)state;
    icg_cal *cal = make("hyp(a, b) = sqrt(a*a + b*b); k = 7;");
    icg_cal_expr f = compile(cal, "hyp");
    icg_cal_expr k = compile(cal, "k");
    icg_cal_expr sq = compile(cal, "sqrt");
    finalize(cal);
    icg_cal_state *s = state_of(cal);
    double argv[2] = {3, 4};
    assert_float_equal(icg_cal_call(cal, f, argv, 2, s, NULL), 5, 0);
    assert_float_equal(icg_cal_call(cal, k, NULL, 0, s, NULL), 7, 0);
    assert_float_equal(icg_cal_call(cal, sq, argv + 1, 1, s, NULL), 2, 0);
    assert_int_equal(icg_cal_state_errors(s), 0);
    assert_float_equal(icg_cal_call(cal, f, argv, 1, s, NULL), 3, 0); /* b missing: 0 */
    assert_true(icg_cal_state_errors(s) >= 1);
    assert_true(icg_cal_defined(cal, "hyp") && icg_cal_defined(cal, "k") && icg_cal_defined(cal, "fnoise3"));
    assert_false(icg_cal_defined(cal, "nothing"));
    icg_cal_state_free(s);
    icg_cal_free(cal);
}

static void the_name_space_is_read_only_after_finalize(void **state)
{
    (void)state;
    icg_cal *cal = make("x = 1;");
    icg_cal_state *s;
    icg_error err;
    icg_cal_expr e;
    assert_int_equal(icg_cal_state_create(cal, &s, &err), ICG_ERR_INPUT);
    finalize(cal);
    assert_int_equal(icg_cal_load_string(cal, "y = 2;", "late.cal", &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "late.cal: cannot add definitions after"));
    assert_int_equal(icg_cal_compile(cal, "x", "e", &e, &err), ICG_ERR_INPUT);
    icg_cal_free(cal);
}

static int scratch_setup(void **state)
{
    (void)state;
    return scratch_make("cal");
}

static int scratch_teardown(void **state)
{
    (void)state;
    return scratch_remove();
}

static void write_file(const char *name, const char *text)
{
    char path[600];
    path_in_dir(path, sizeof path, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void files_are_found_on_raypath_and_loaded_once(void **state)
{
    (void)state;
    write_file("lamp.cal", "watts = 60;\nhalf = watts / 2;\n");
    char raypath[700];
    snprintf(raypath, sizeof raypath, "/nonexistent:%s", dir);
    setenv("RAYPATH", raypath, 1);
    icg_cal *cal = make(NULL);
    icg_error err;
    assert_int_equal(icg_cal_load_file(cal, "lamp.cal", NULL, &err), ICG_OK);
    assert_int_equal(icg_cal_load_file(cal, "lamp.cal", NULL, &err), ICG_OK);
    char full[600];
    path_in_dir(full, sizeof full, "lamp.cal");
    assert_int_equal(icg_cal_load_file(cal, full, NULL, &err), ICG_OK); /* same file by another name */
    assert_int_equal(icg_cal_warning_count(cal), 0);                     /* loaded once: no redefinitions */
    icg_cal_expr e = compile(cal, "half");
    finalize(cal);
    icg_cal_state *s = state_of(cal);
    assert_float_equal(icg_cal_eval(cal, e, s, NULL), 30, 0);
    icg_cal_state_free(s);
    icg_cal_free(cal);
}

static void a_file_next_to_the_scene_comes_before_raypath(void **state)
{
    (void)state;
    write_file("near.cal", "where = 1;");
    setenv("RAYPATH", "/nonexistent", 1);
    icg_cal *cal = make(NULL);
    icg_error err;
    assert_int_equal(icg_cal_load_file(cal, "near.cal", dir, &err), ICG_OK);
    assert_true(icg_cal_defined(cal, "where"));
    icg_cal_free(cal);
}

static void a_missing_file_is_an_error_naming_it_and_raypath(void **state)
{
    (void)state;
    setenv("RAYPATH", "/nowhere:/neither", 1);
    icg_cal *cal = make(NULL);
    icg_error err;
    assert_int_equal(icg_cal_load_file(cal, "sky.cal", NULL, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "cannot find function file 'sky.cal'"));
    assert_non_null(strstr(err.message, "RAYPATH=/nowhere:/neither"));
    icg_cal_free(cal);
}

static void without_radiance_the_library_and_the_sky_files_are_icgrids_own(void **state)
{
    (void)state;
    setenv("RAYPATH", "/nonexistent", 1);
    icg_cal *cal = make(NULL);
    icg_error err;
    assert_int_equal(icg_cal_load_ray_names(cal, &err), ICG_OK);
    assert_true(icg_cal_defined(cal, "DEGREE"));
    assert_int_equal(icg_cal_load_file(cal, "skybright.cal", NULL, &err), ICG_OK);
    assert_int_equal(icg_cal_load_file(cal, "perezlum.cal", NULL, &err), ICG_OK);
    assert_true(icg_cal_defined(cal, "skybr"));
    assert_true(icg_cal_defined(cal, "skybright"));
    /* a uniform sky (A1 = 3) of zenith brightness 2 is 2 overhead */
    icg_cal_expr e;
    assert_int_equal(icg_cal_compile(cal, "skybr", "test", &e, &err), ICG_OK);
    assert_int_equal(icg_cal_finalize(cal, &err), ICG_OK);
    icg_cal_state *st;
    assert_int_equal(icg_cal_state_create(cal, &st, &err), ICG_OK);
    double ch[ICG_CAL_RAY_CHANNELS] = {0, 0, 1}, args[7] = {3, 2, 0.5, 1, 0, 0, 1};
    icg_cal_env env = {ch, ICG_CAL_RAY_CHANNELS, args, 7};
    assert_float_equal(icg_cal_eval(cal, e, st, &env), 2, 1e-4); /* the ground weighs (2.01)^-20 */
    icg_cal_state_free(st);
    icg_cal_free(cal);
}

static void errors_in_a_file_name_the_file_and_line(void **state)
{
    (void)state;
    write_file("bad.cal", "{ comment }\nok = 1;\nbad = ok +;\n");
    char full[600];
    path_in_dir(full, sizeof full, "bad.cal");
    icg_cal *cal = make(NULL);
    icg_error err;
    assert_int_equal(icg_cal_load_file(cal, full, NULL, &err), ICG_ERR_INPUT);
    char want[700];
    snprintf(want, sizeof want, "%s:3: expected a number", full);
    assert_non_null(strstr(err.message, want));
    icg_cal_free(cal);
}

/* Files of pyradiance's lib/ that are definitions for rcalc rather than for
 * the renderer, with why they do not load; every other .cal must load. */
static const char *const not_renderer_files[][2] = {
    {"conv1.cal", "rcalc script: assigns output channels ($1 = ...)"},
    {"fitSH.cal", "rcalc script: assigns output channels ($1 = ...)"},
    {"view360stereo.cal", "rcalc script: assigns output channels ($1 = ...)"},
    {NULL, NULL},
};

static void every_library_file_of_plain_definitions_loads(void **state)
{
    (void)state;
    use_radiance_lib();
    const char *lib = radiance_lib();
    DIR *d = opendir(lib);
    assert_non_null(d);
    struct dirent *e;
    int loaded = 0, failed = 0;
    while ((e = readdir(d))) {
        size_t n = strlen(e->d_name);
        if (n < 5 || strcmp(e->d_name + n - 4, ".cal"))
            continue;
        bool expected_failure = false;
        for (size_t i = 0; not_renderer_files[i][0]; i++)
            if (!strcmp(not_renderer_files[i][0], e->d_name))
                expected_failure = true;
        char path[1400];
        snprintf(path, sizeof path, "%s/%s", lib, e->d_name);
        icg_cal *cal = with_ray_names(NULL);
        icg_error err;
        icg_status st = icg_cal_load_file(cal, path, NULL, &err);
        if (st == ICG_OK)
            st = icg_cal_finalize(cal, &err);
        if (st && !expected_failure) {
            print_message("%s: %s\n", e->d_name, err.message);
            failed++;
        } else if (!st) {
            loaded++;
        }
        icg_cal_free(cal);
    }
    closedir(d);
    print_message("loaded %d library files\n", loaded);
    assert_int_equal(failed, 0);
    assert_true(loaded > 50);
}

typedef struct {
    const icg_cal *cal;
    icg_cal_expr expr;
    double sum;
    long errors;
} worker;

static void *work(void *arg)
{
    worker *w = arg;
    icg_cal_state *s;
    icg_error err;
    if (icg_cal_state_create(w->cal, &s, &err))
        return NULL;
    double ch[ICG_CAL_RAY_CHANNELS] = {0};
    icg_cal_env env = {ch, ICG_CAL_RAY_CHANNELS, NULL, 0};
    w->sum = 0;
    for (int i = 0; i < 20000; i++) {
        ch[6] = 0.01 * i, ch[7] = 0.003 * i, ch[8] = 1 - 0.002 * i;
        icg_cal_state_new_ray(s);
        w->sum += icg_cal_eval(w->cal, w->expr, s, &env);
    }
    w->errors = icg_cal_state_errors(s);
    icg_cal_state_free(s);
    return NULL;
}

static void two_threads_evaluate_one_name_space_with_the_same_results(void **state)
{
    (void)state;
    icg_cal *cal = with_ray_names("pat = 1 - .35*(1 + fnoise3(3*Px, 3*Py, 3*Pz)) + turbulence(Px, Py, Pz, .05);");
    icg_cal_expr e = compile(cal, "pat * noise3(Px, Py, Pz)");
    finalize(cal);
    worker alone = {cal, e, 0, 0}, w[2] = {{cal, e, 0, 0}, {cal, e, 0, 0}};
    work(&alone);
    pthread_t t[2];
    for (int i = 0; i < 2; i++)
        assert_int_equal(pthread_create(&t[i], NULL, work, &w[i]), 0);
    for (int i = 0; i < 2; i++)
        pthread_join(t[i], NULL);
    for (int i = 0; i < 2; i++) {
        assert_true(w[i].sum == alone.sum);
        assert_int_equal(w[i].errors, 0);
    }
    assert_true(alone.sum != 0);
    icg_cal_free(cal);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(multiplication_binds_tighter_than_addition),
        cmocka_unit_test(power_is_right_associative),
        cmocka_unit_test(unary_minus_takes_a_primary_so_minus_two_squared_is_four),
        cmocka_unit_test(subtraction_and_division_are_left_associative),
        cmocka_unit_test(numbers_may_start_with_a_dot_and_have_exponents),
        cmocka_unit_test(comments_nest_and_separate_tokens),
        cmocka_unit_test(names_may_have_dots_and_context_marks),
        cmocka_unit_test(last_statement_may_lack_its_semicolon),
        cmocka_unit_test(if_evaluates_only_the_branch_it_takes),
        cmocka_unit_test(recursion_ends_through_the_lazy_if),
        cmocka_unit_test(select_picks_an_argument_and_zero_gives_the_count),
        cmocka_unit_test(select_evaluates_only_the_argument_it_picks),
        cmocka_unit_test(min_and_max_take_any_number_of_arguments),
        cmocka_unit_test(library_functions_give_the_c_values),
        cmocka_unit_test(rand_is_radiance_hash_of_its_argument),
        cmocka_unit_test(noise_functions_give_radiance_values),
        cmocka_unit_test(domain_errors_and_division_by_zero_give_zero_and_count),
        cmocka_unit_test(division_by_a_constant_zero_is_a_syntax_error),
        cmocka_unit_test(constants_are_folded_at_finalize),
        cmocka_unit_test(a_recursive_pure_function_is_folded_with_constant_arguments),
        cmocka_unit_test(the_last_definition_wins_everywhere_and_warns),
        cmocka_unit_test(the_same_definition_twice_does_not_warn),
        cmocka_unit_test(a_definition_may_replace_a_builtin),
        cmocka_unit_test(undefined_names_are_errors_that_say_where_they_are_used),
        cmocka_unit_test(unused_definitions_may_name_undefined_things),
        cmocka_unit_test(a_function_used_as_a_variable_is_an_error),
        cmocka_unit_test(syntax_errors_say_where_and_what_was_expected),
        cmocka_unit_test(deep_nesting_is_refused_not_crashed),
        cmocka_unit_test(recursion_deeper_than_the_limit_gives_zero_and_counts_an_error),
        cmocka_unit_test(arguments_are_evaluated_at_most_once_and_only_when_needed),
        cmocka_unit_test(functions_may_be_passed_by_name),
        cmocka_unit_test(rayinit_dot_takes_the_vector_functions_d_and_n),
        cmocka_unit_test(ray_names_are_the_channels_radiance_uses),
        cmocka_unit_test(arg_gives_the_real_arguments_and_arg_zero_their_count),
        cmocka_unit_test(a_variable_is_computed_once_per_ray),
        cmocka_unit_test(a_missing_channel_gives_zero_and_counts),
        cmocka_unit_test(the_host_may_call_a_function_by_its_compiled_name),
        cmocka_unit_test(the_name_space_is_read_only_after_finalize),
        cmocka_unit_test_setup_teardown(files_are_found_on_raypath_and_loaded_once, scratch_setup, scratch_teardown),
        cmocka_unit_test_setup_teardown(a_file_next_to_the_scene_comes_before_raypath, scratch_setup,
                                        scratch_teardown),
        cmocka_unit_test(a_missing_file_is_an_error_naming_it_and_raypath),
        cmocka_unit_test(without_radiance_the_library_and_the_sky_files_are_icgrids_own),
        cmocka_unit_test_setup_teardown(errors_in_a_file_name_the_file_and_line, scratch_setup, scratch_teardown),
        cmocka_unit_test(every_library_file_of_plain_definitions_loads),
        cmocka_unit_test(two_threads_evaluate_one_name_space_with_the_same_results),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
