/* gen_internal: what the generators of src/gen share: appending formatted
 * text to the output buffer, reading numbers from arguments with messages,
 * and the solar position (sun.c).  Not part of the public interface. */
#ifndef ICG_GEN_INTERNAL_H
#define ICG_GEN_INTERNAL_H

#include <stdbool.h>

#include "cal/cal.h"
#include "gen/gen.h"

#define ICG_GEN_PI 3.14159265358979323846

/* printf onto the buffer; ICG_ERR_NOMEM when it cannot grow. */
icg_status icg_gen_printf(icg_gen_text *out, icg_error *err, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* "# name arg1 arg2 ...\n", the header line every generator prints. */
icg_status icg_gen_print_command(icg_gen_text *out, int argc, const char *const *argv, icg_error *err);

/* A finite real number from the whole word; `what` names it in the message
 * ("genbox: xsize must be a number, got 'x'"). */
/* A generator's usage error: "PROG: MSG 'WORD' (usage: SYNOPSIS)", PROG the
 * synopsis's first word; word may be NULL. Returns ICG_ERR_INPUT. */
icg_status icg_gen_usage(const char *synopsis, const char *msg, const char *word, icg_error *err);

icg_status icg_gen_real(const char *prog, const char *what, const char *word, double *v, icg_error *err);

/* A whole number in [lo, hi] from the whole word. */
icg_status icg_gen_int(const char *prog, const char *what, const char *word, long lo, long hi, long *v,
                       icg_error *err);

/* The argument after argv[*i] (advancing *i), a value of option opt, or an
 * error naming opt when the list ends first. */
icg_status icg_gen_optarg(const char *prog, const char *opt, int argc, const char *const *argv, int *i,
                          const char **word, icg_error *err);

/* The same, read as a real number. */
icg_status icg_gen_optreal(const char *prog, const char *opt, int argc, const char *const *argv, int *i,
                           double *v, icg_error *err);

/* ICG_ERR_INPUT unless all n values are finite: arguments near the double
 * range can overflow in the arithmetic, and a scene must not get inf or NaN. */
icg_status icg_gen_finite(const char *prog, const double *v, int n, icg_error *err);

/* ---- the function language for genrev, genworm, gensurf (gencal.c) ---- */
typedef struct {
    const char *prog;
    icg_cal *cal;
    icg_cal_state *state; /* after icg_gen_cal_finalize */
} icg_gen_cal;

/* A name space with Radiance's PI, hermite, bezier and bspline. */
icg_status icg_gen_cal_open(icg_gen_cal *g, const char *prog, icg_error *err);
void icg_gen_cal_close(icg_gen_cal *g);
/* Takes -e expr (definitions) or -f file (found as cal finds it, from dir)
 * at argv[*i], advancing *i past its value; *taken says whether it was one. */
icg_status icg_gen_cal_option(icg_gen_cal *g, int argc, const char *const *argv, int *i, const char *dir,
                              bool *taken, icg_error *err);
/* Defines fname(params) = expr, as Radiance's generators do, after checking
 * that expr parses alone (`what`, "z(t)", names it in messages), and
 * compiles a reference to it into *ref. */
icg_status icg_gen_cal_function(icg_gen_cal *g, const char *fname, const char *params, const char *expr,
                                const char *what, icg_cal_expr *ref, icg_error *err);
/* An expression evaluated on its own (a segment count). */
icg_status icg_gen_cal_compile(icg_gen_cal *g, const char *text, const char *what, icg_cal_expr *e,
                               icg_error *err);
/* Resolves every name and makes the evaluation state. */
icg_status icg_gen_cal_finalize(icg_gen_cal *g, icg_error *err);
/* Value of e (a function reference at argv, or an expression): an error
 * when it is not finite or hit a domain error. */
icg_status icg_gen_cal_value(icg_gen_cal *g, icg_cal_expr e, const double *argv, int argc, const char *what,
                             double *v, icg_error *err);
/* A count, Radiance's (int)(value + .5), from 1 to max. */
icg_status icg_gen_cal_count(icg_gen_cal *g, icg_cal_expr e, const char *what, const char *word, long max,
                             long *n, icg_error *err);

/* The generators; argv[0] is the generator's name.  Each appends to out and
 * may leave partial text on error (icg_gen_run trims it). */
typedef icg_status (*icg_gen_fn)(int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                                 icg_error *err);
icg_status icg_gen_genbox(int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                          icg_error *err);
icg_status icg_gen_genprism(int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                            icg_error *err);
icg_status icg_gen_genblinds(int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                             icg_error *err);
icg_status icg_gen_gensky(int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                          icg_error *err);
icg_status icg_gen_gendaylit(int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                             icg_error *err);
icg_status icg_gen_genrev(int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                          icg_error *err);
icg_status icg_gen_genworm(int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                           icg_error *err);
icg_status icg_gen_gensurf(int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                           icg_error *err);

/* ---- solar position (sun.c), Radiance's formulas with the site passed in --- */
typedef struct {
    double latitude;  /* radians north of the equator */
    double longitude; /* radians west of Greenwich */
    double meridian;  /* standard meridian, radians west */
} icg_gen_site;

/* Radiance's default site (San Francisco: 0.66, 2.13 and 120 degrees). */
icg_gen_site icg_gen_site_default(void);
/* Day of the year from month (1..12) and day, leap years ignored. */
int icg_gen_julian_day(int month, int day);
/* Hours to add to standard time for solar time on day jd. */
double icg_gen_solar_time_offset(const icg_gen_site *s, int jd);
/* Solar declination (radians) on day jd. */
double icg_gen_declination(int jd);
/* Solar altitude and azimuth (radians) from declination and solar time (hours). */
double icg_gen_altitude(const icg_gen_site *s, double declination, double solar_time);
double icg_gen_azimuth(const icg_gen_site *s, double declination, double solar_time);
/* Michalsky's algorithm (1950-2050): days from noon UT on 1 January 2000, and
 * the declination from it; solar_time (may be NULL) gets the solar time. */
double icg_gen_michalsky_day(const icg_gen_site *s, int year, int month, int day, double hour);
double icg_gen_michalsky_declination(const icg_gen_site *s, double mjd, double *solar_time);

#endif
