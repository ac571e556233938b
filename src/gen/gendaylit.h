/* gendaylit: the state of one gendaylit run, shared by gendaylit.c (the
 * arguments, the solar position, the output) and perez.c (the Perez
 * all-weather model).  Private to src/gen. */
#ifndef ICG_GEN_GENDAYLIT_H
#define ICG_GEN_GENDAYLIT_H

#include "gen/gen_internal.h"

typedef struct {
    icg_gen_site site;
    int year, month, day;
    double hour;
    bool solar_time;
    double altitude, azimuth;
    double st; /* local solar time printed in the comments (0 with -ang) */
    int input;  /* 0 -P, 1 -W, 2 -L, 3 -G, 4 -E */
    int output; /* 0 W/sr/m2 visible, 1 W/sr/m2 solar, 2 cd/m2 */
    bool color, suppress_warnings, sun;
    int cloudy;
    float locus[11];
    float timeinterval; /* -i minutes; float as in Radiance, so the comparisons round alike */
    double gprefl, dewpoint;
    /* the model's quantities */
    double epsilon, delta; /* sky clearness and brightness */
    double diffuse_ill, direct_ill, diffuse_irr, direct_irr, global_irr;
    double sunzenith; /* degrees */
    double daynumber, precipitable_water;
    double sundir[3];
    double perez[5]; /* the Perez coefficients a..e of the printed sky */
    bool done;       /* an "error sky" was printed: the run is over */
    icg_gen_text *out;
} icg_gen_daylit;

/* Radiance's warnings, as comments of the output unless -w. */
icg_status icg_gen_daylit_warn(icg_gen_daylit *d, icg_error *err, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* The all-zero sky Radiance prints when the sky cannot be made; sets done. */
icg_status icg_gen_daylit_error_sky(icg_gen_daylit *d, icg_error *err);

/* perez.c */
void icg_gen_perez_clamp(icg_gen_daylit *d);
double icg_gen_perez_air_mass(icg_gen_daylit *d);
double icg_gen_perez_eccentricity(const icg_gen_daylit *d);
double icg_gen_perez_brightness(icg_gen_daylit *d);
double icg_gen_perez_clearness(const icg_gen_daylit *d);
double icg_gen_perez_diffuse_from_brightness(icg_gen_daylit *d);
double icg_gen_perez_direct_from_clearness(icg_gen_daylit *d);
/* Luminous efficacies (lm/W); diffuse may print the error sky (d->done). */
icg_status icg_gen_perez_diffuse_efficacy(icg_gen_daylit *d, double *v, icg_error *err);
icg_status icg_gen_perez_direct_efficacy(icg_gen_daylit *d, double *v, icg_error *err);
icg_status icg_gen_perez_illuminance_to_irradiance(icg_gen_daylit *d, icg_error *err);
/* The coefficients into d->perez, and the relative luminance of a sky point. */
void icg_gen_perez_coefficients(icg_gen_daylit *d, double zenith, double epsilon, double delta);
double icg_gen_perez_luminance(double dzeta, double gamma, double zenith, double epsilon, double delta);
/* The normalisation of the 145 Tregenza-like patches (Radiance's integ_lv). */
icg_status icg_gen_perez_integral(icg_gen_daylit *d, double *v, icg_error *err);

#endif
