/* gendaylit: the Perez all-weather sky of Radiance's gendaylit: `gendaylit
 * month day hour [-y year] | -ang altitude azimuth`, then the sky given by
 * -P epsilon delta (Perez parameters), -W direct-normal diffuse-horizontal
 * irradiance (W/m2), -L the same as illuminances (lux), -G direct-horizontal
 * diffuse-horizontal irradiance, or -E global-horizontal irradiance (Erbs'
 * split).  Output units -O 0 (visible W/sr/m2), 1 (solar W/sr/m2), 2
 * (cd/m2); -s/+s the sun, -c/+c cloudy, -g ground reflectance, -a -o -m the
 * site, -d dew point, -i minutes of the time step (sun position near sunrise
 * and sunset), -C/-CIE/-l colour sky and its locus, -w no warnings.  A sky
 * that cannot be made (sun below the horizon, zero irradiance, ...) is
 * Radiance's all-zero "error sky", as gendaylit prints it. */
#include "gen/gendaylit.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define WHITE_EFFICACY 179.0
#define SOLAR_CONSTANT_E 1367.0
#define SOLAR_CONSTANT_L 127500.0
#define HALF_SUN_ANGLE 0.2665 /* degrees */
#define DEFAULT_DEWPOINT 10.97353115 /* gives 2 cm of precipitable water */

static const float berlin_locus[11] = {-4.843e9, 2.5568e6, 0.24282e3, 0.23258, -4.843e9, 2.5568e6,
                                       0.24282e3, 0.23258, -1.2848, 1.7519, -0.093786};
static const float cie_locus[11] = {-4.607e9, 2.9678e6, 0.09911e3, 0.244063, -2.0064e9, 1.9018e6,
                                    0.24748e3, 0.23704, -3.0, 2.87, -0.275};

icg_status icg_gen_daylit_warn(icg_gen_daylit *d, icg_error *err, const char *fmt, ...)
{
    if (d->suppress_warnings)
        return ICG_OK;
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return icg_gen_printf(d->out, err, "# gendaylit: warning: %s\n", msg);
}

icg_status icg_gen_daylit_error_sky(icg_gen_daylit *d, icg_error *err)
{
    double alt = d->altitude, azi = d->azimuth;
    d->sundir[0] = -sin(azi) * cos(alt);
    d->sundir[1] = -cos(azi) * cos(alt);
    d->sundir[2] = sin(alt);
    d->done = true;
    return icg_gen_printf(d->out, err,
                          "# Local solar time: %.2f\n# Solar altitude and azimuth: %.1f %.1f\n"
                          "\nvoid brightfunc skyfunc\n2 skybright perezlum.cal\n0\n"
                          "10 0.00 0.00  0.000 0.000 0.000 0.000 0.000  %f %f %f \n",
                          d->st, alt * 180 / ICG_GEN_PI, azi * 180 / ICG_GEN_PI, d->sundir[0], d->sundir[1],
                          d->sundir[2]);
}

/* Sunrise and sunset in solar hours, by gendaylit's formula (its single
 * precision included, which matters to the -i comparisons). */
static double sun_hours(const icg_gen_daylit *d, int sign)
{
    float W = -1 * (tan(d->site.latitude) * tan(icg_gen_declination(icg_gen_julian_day(d->month, d->day))));
    return 12 + sign * (ICG_GEN_PI / 2 - atan2(W, sqrt(1 - W * W))) * 180 / (ICG_GEN_PI * 15);
}

static const char synopsis[] = "gendaylit month day hour [-y year] | -ang altitude azimuth, then "
    "-P epsilon delta | -W direct diffuse | -L direct diffuse | -G direct diffuse | -E global, and [-O 0|1|2] [-s] "
    "[-g refl] [-a lat] [-o lon] [-m mer] ...";

static icg_status usage(const char *msg, icg_error *err)
{
    return icg_gen_usage(synopsis, msg, NULL, err);
}

static icg_status parse(icg_gen_daylit *d, int argc, const char *const *argv, icg_error *err)
{
    if (argc == 2 && !strcmp(argv[1], "-defaults"))
        return icg_error_set(err, ICG_ERR_INPUT, "gendaylit: -defaults prints settings, not a scene");
    if (argc < 4)
        return usage("needs a date and time, or -ang altitude azimuth", err);
    icg_status st;
    if (!strcmp(argv[1], "-ang")) {
        if ((st = icg_gen_real("gendaylit", "the altitude", argv[2], &d->altitude, err)) ||
            (st = icg_gen_real("gendaylit", "the azimuth", argv[3], &d->azimuth, err)))
            return st;
        d->altitude *= ICG_GEN_PI / 180;
        d->azimuth *= ICG_GEN_PI / 180;
        d->month = 0;
    } else {
        long v;
        if (icg_gen_int("gendaylit", "the month", argv[1], 1, 12, &v, NULL))
            return usage("bad month (1 to 12)", err);
        d->month = (int)v;
        if (icg_gen_int("gendaylit", "the day", argv[2], 1, 31, &v, NULL))
            return usage("bad day (1 to 31)", err);
        d->day = (int)v;
        if (icg_gen_real("gendaylit", "the hour", argv[3], &d->hour, NULL) || d->hour < 0 || d->hour >= 24)
            return usage("bad hour (0 to 24, '+' before it for solar time)", err);
        d->solar_time = argv[3][0] == '+';
    }
    bool have_sky = false;
    for (int i = 4; i < argc; i++) {
        const char *o = argv[i];
        if (o[0] != '-' && o[0] != '+')
            return usage("bad option", err);
        double v[7];
        switch (o[1]) {
        case 'd':
            if ((st = icg_gen_optreal("gendaylit", o, argc, argv, &i, &v[0], err)))
                return st;
            /* a dew point outside -40..40 C falls back to the default, as in Radiance */
            d->dewpoint = v[0] < -40 || v[0] > 40 ? DEFAULT_DEWPOINT : v[0];
            break;
        case 's':
            d->cloudy = 0;
            d->sun = o[0] == '+';
            break;
        case 'y': {
            const char *w = NULL;
            long y;
            if ((st = icg_gen_optarg("gendaylit", o, argc, argv, &i, &w, err)) ||
                (st = icg_gen_int("gendaylit", "the year (-y)", w, 0, 9999, &y, err)))
                return st;
            d->year = (int)y;
            break;
        }
        case 'R': /* read and unused, as in Radiance */
        case 'b':
        case 't':
            if ((st = icg_gen_optreal("gendaylit", o, argc, argv, &i, &v[0], err)))
                return st;
            break;
        case 'c':
            d->cloudy = o[0] == '+' ? 2 : 1;
            d->sun = false;
            break;
        case 'C':
            if (o[2] == 'I' && o[3] == 'E')
                memcpy(d->locus, cie_locus, sizeof d->locus);
            else
                d->color = true;
            break;
        case 'l':
            for (int k = 0; k < 7; k++)
                if ((st = icg_gen_optreal("gendaylit", o, argc, argv, &i, &v[k], err)))
                    return st;
            for (int k = 0; k < 4; k++)
                d->locus[k] = d->locus[k + 4] = (float)v[k];
            for (int k = 0; k < 3; k++)
                d->locus[8 + k] = (float)v[4 + k];
            break;
        case 'w':
            d->suppress_warnings = true;
            break;
        case 'g':
            if ((st = icg_gen_optreal("gendaylit", o, argc, argv, &i, &d->gprefl, err)))
                return st;
            break;
        case 'a':
        case 'o':
        case 'm':
            if ((st = icg_gen_optreal("gendaylit", o, argc, argv, &i, &v[0], err)))
                return st;
            if (fabs(v[0]) > 360)
                return icg_error_set(err, ICG_ERR_INPUT, "gendaylit: %s takes degrees from -360 to 360, got %s", o,
                                     argv[i]);
            *(o[1] == 'a' ? &d->site.latitude : o[1] == 'o' ? &d->site.longitude : &d->site.meridian) =
                v[0] * (ICG_GEN_PI / 180);
            break;
        case 'O':
            if ((st = icg_gen_optreal("gendaylit", o, argc, argv, &i, &v[0], err)))
                return st;
            if (!(v[0] > -1 && v[0] < 3))
                return icg_error_set(err, ICG_ERR_INPUT,
                                     "gendaylit: wrong output specification -O %s (0 visible W/sr/m2, 1 solar "
                                     "W/sr/m2, 2 cd/m2)",
                                     argv[i]);
            d->output = (int)v[0];
            break;
        case 'P':
        case 'W':
        case 'L':
        case 'G':
            if ((st = icg_gen_optreal("gendaylit", o, argc, argv, &i, &v[0], err)) ||
                (st = icg_gen_optreal("gendaylit", o, argc, argv, &i, &v[1], err)))
                return st;
            have_sky = true;
            d->input = o[1] == 'P' ? 0 : o[1] == 'W' ? 1 : o[1] == 'L' ? 2 : 3;
            if (o[1] == 'P') {
                d->epsilon = v[0];
                d->delta = v[1];
            } else if (o[1] == 'L') {
                d->direct_ill = v[0];
                d->diffuse_ill = v[1];
            } else {
                d->direct_irr = v[0];
                d->diffuse_irr = v[1];
            }
            break;
        case 'E':
            if ((st = icg_gen_optreal("gendaylit", o, argc, argv, &i, &d->global_irr, err)))
                return st;
            have_sky = true;
            d->input = 4;
            break;
        case 'i': {
            if ((st = icg_gen_optreal("gendaylit", o, argc, argv, &i, &v[0], err)))
                return st;
            if (v[0] < 0)
                return icg_error_set(err, ICG_ERR_INPUT, "gendaylit: time interval negative (-i %s)", argv[i]);
            d->timeinterval = (float)v[0];
            break;
        }
        default: {
            char msg[96];
            snprintf(msg, sizeof msg, "unknown option: %.60s", o);
            return usage(msg, err);
        }
        }
    }
    if (!have_sky)
        return usage("needs the sky: -P, -W, -L, -G or -E", err);
    return ICG_OK;
}

static icg_status check_irradiances(icg_gen_daylit *d, icg_error *err)
{
    icg_status st = ICG_OK;
    if (d->direct_irr < 0) {
        st = icg_gen_daylit_warn(d, err, "direct irradiance < 0. Using 0.0");
        d->direct_irr = 0.0;
    }
    if (!st && d->diffuse_irr < 0) {
        st = icg_gen_daylit_warn(d, err, "diffuse irradiance < 0. Using 0.0");
        d->diffuse_irr = 0.0;
    }
    if (!st && d->direct_irr + d->diffuse_irr == 0 && d->altitude > 0) {
        st = icg_gen_daylit_warn(d, err, "zero irradiance at sun altitude > 0, printing error sky");
        return st ? st : icg_gen_daylit_error_sky(d, err);
    }
    if (!st && d->direct_irr > SOLAR_CONSTANT_E) {
        st = icg_gen_daylit_warn(d, err, "direct irradiance exceeds solar constant");
        return st ? st : icg_gen_daylit_error_sky(d, err);
    }
    return st;
}

static icg_status check_illuminances(icg_gen_daylit *d, icg_error *err)
{
    icg_status st = ICG_OK;
    if (d->direct_ill < 0) {
        st = icg_gen_daylit_warn(d, err, "direct illuminance < 0. Using 0.0");
        d->direct_ill = 0.0;
    }
    if (!st && d->diffuse_ill < 0) {
        st = icg_gen_daylit_warn(d, err, "diffuse illuminance < 0. Using 0.0");
        d->diffuse_ill = 0.0;
    }
    if (!st && d->direct_ill + d->diffuse_ill == 0 && d->altitude > 0) {
        st = icg_gen_daylit_warn(d, err, "zero illuminance at sun altitude > 0, printing error sky");
        return st ? st : icg_gen_daylit_error_sky(d, err);
    }
    if (!st && d->direct_ill > SOLAR_CONSTANT_L) {
        st = icg_gen_daylit_warn(d, err, "direct illuminance exceeds solar constant");
        return st ? st : icg_gen_daylit_error_sky(d, err);
    }
    return st;
}

/* Illuminances from the irradiances by the Perez efficacies (outputs 0 and 2). */
static icg_status illuminances(icg_gen_daylit *d, icg_error *err)
{
    if (d->output == 1)
        return ICG_OK;
    double eff;
    icg_status st = icg_gen_perez_diffuse_efficacy(d, &eff, err);
    if (st || d->done)
        return st;
    d->diffuse_ill = d->diffuse_irr * eff;
    if ((st = icg_gen_perez_direct_efficacy(d, &eff, err)) || d->done)
        return st;
    d->direct_ill = d->direct_irr * eff;
    return check_illuminances(d, err);
}

/* Epsilon and delta from the irradiances, then the illuminances. */
static icg_status from_irradiances(icg_gen_daylit *d, icg_error *err)
{
    icg_status st = check_irradiances(d, err);
    if (st || d->done)
        return st;
    d->delta = icg_gen_perez_brightness(d);
    d->epsilon = icg_gen_perez_clearness(d);
    icg_gen_perez_clamp(d);
    return illuminances(d, err);
}

/* The sun's position for a date and time; may end the run with the error
 * sky when the sun is down. */
static icg_status sun_position(icg_gen_daylit *d, icg_error *err)
{
    double sd;
    d->st = d->hour;
    if (d->year) {
        double mjd = icg_gen_michalsky_day(&d->site, d->year, d->month, d->day, d->hour);
        sd = icg_gen_michalsky_declination(&d->site, mjd, d->solar_time ? NULL : &d->st);
    } else {
        int jd = icg_gen_julian_day(d->month, d->day);
        sd = icg_gen_declination(jd);
        if (!d->solar_time)
            d->st = d->hour + icg_gen_solar_time_offset(&d->site, jd);
    }
    icg_status st = ICG_OK;
    bool down;
    if (d->timeinterval) {
        /* a time step that straddles sunrise or sunset: the sun at the
         * middle of the part of the step it is up */
        float half = d->timeinterval / 120;
        if (fabs(sun_hours(d, -1) - d->st) <= half) {
            d->st = (d->st + half + sun_hours(d, -1)) / 2;
            st = icg_gen_daylit_warn(d, err, "Solar position corrected at time step %d %d %.3f", d->month, d->day,
                                     d->hour);
        }
        if (!st && fabs(sun_hours(d, 1) - d->st) < half) {
            d->st = (d->st - half + sun_hours(d, 1)) / 2;
            st = icg_gen_daylit_warn(d, err, "Solar position corrected at time step %d %d %.3f", d->month, d->day,
                                     d->hour);
        }
        down = d->st < sun_hours(d, -1) - half || d->st > sun_hours(d, 1) + half;
        if (!st && down)
            st = icg_gen_daylit_warn(d, err, "sun position too low, printing error sky at %d %d %.3f", d->month,
                                     d->day, d->hour);
    } else {
        down = d->st < sun_hours(d, -1) || d->st > sun_hours(d, 1);
        if (down)
            st = icg_gen_daylit_warn(d, err, "sun altitude below zero at time step %i %i %.2f, printing error sky",
                                     d->month, d->day, d->hour);
    }
    d->altitude = icg_gen_altitude(&d->site, sd, d->st);
    d->azimuth = icg_gen_azimuth(&d->site, sd, d->st);
    if (!st && down)
        return icg_gen_daylit_error_sky(d, err);
    d->daynumber = (double)icg_gen_julian_day(d->month, d->day);
    return st;
}

/* Erbs' split of the global horizontal irradiance into direct and diffuse. */
static icg_status erbs(icg_gen_daylit *d, icg_error *err)
{
    icg_status st = ICG_OK;
    if (d->altitude <= 0) {
        if (d->global_irr > 50)
            st = icg_gen_daylit_warn(d, err, "global irradiance higher than 50 W/m^2 while the sun altitude is "
                                             "lower than zero");
        d->global_irr = d->diffuse_irr = d->direct_irr = 0;
        return st;
    }
    double s0 = SOLAR_CONSTANT_E * icg_gen_perez_eccentricity(d) * sin(d->altitude);
    if (d->global_irr > s0) {
        st = icg_gen_daylit_warn(d, err, "global irradiance is higher than the time-dependent solar constant s0");
        d->global_irr = s0 * 0.999;
    }
    double kt = d->global_irr / s0, g = d->global_irr;
    if (kt <= 0.22)
        d->diffuse_irr = g * (1 - 0.09 * kt);
    else if (kt <= 0.8)
        d->diffuse_irr = g * (0.9511 - 0.1604 * kt + 4.388 * pow(kt, 2) - 16.638 * pow(kt, 3) + 12.336 * pow(kt, 4));
    else if (kt < 1)
        d->diffuse_irr = g * (0.165);
    d->direct_irr = g - d->diffuse_irr;
    if (!st)
        st = icg_gen_printf(d->out, err,
                            "# erbs_s0, erbs_kt, irr_dir_h, irr_diff: %.3f %.3f %.3f %.3f\n"
                            "# WARNING: the -E option is only recommended for a rough estimation!\n",
                            s0, kt, d->direct_irr, d->diffuse_irr);
    d->direct_irr = d->direct_irr / sin(d->altitude);
    return st;
}

static icg_status compute(icg_gen_daylit *d, double *diffnorm, double *solarrad, double *groundbr, icg_error *err)
{
    icg_status st = ICG_OK;
    if (d->month && ((st = sun_position(d, err)) || d->done))
        return st;
    if (!d->cloudy && d->altitude > 87. * ICG_GEN_PI / 180.) {
        if ((st = icg_gen_daylit_warn(d, err, "sun too close to zenith, reducing altitude to 87 degrees")))
            return st;
        d->altitude = 87. * ICG_GEN_PI / 180.;
    }
    d->sundir[0] = -sin(d->azimuth) * cos(d->altitude);
    d->sundir[1] = -cos(d->azimuth) * cos(d->altitude);
    d->sundir[2] = sin(d->altitude);
    d->sunzenith = 90 - d->altitude * 180 / ICG_GEN_PI;

    switch (d->input) {
    case 0: /* -P */
        icg_gen_perez_clamp(d);
        d->diffuse_irr = icg_gen_perez_diffuse_from_brightness(d);
        d->direct_irr = icg_gen_perez_direct_from_clearness(d);
        if ((st = check_irradiances(d, err)) || d->done)
            return st;
        st = illuminances(d, err);
        break;
    case 1: /* -W */
        st = from_irradiances(d, err);
        break;
    case 2: /* -L */
        if ((st = check_illuminances(d, err)) || d->done)
            return st;
        if ((st = icg_gen_perez_illuminance_to_irradiance(d, err)) || d->done)
            return st;
        icg_gen_perez_clamp(d);
        break;
    case 3: /* -G */
        if (d->altitude <= 0) {
            if ((st = icg_gen_daylit_warn(d, err, "sun altitude < 0, proceed with irradiance values of zero")))
                return st;
            d->direct_irr = d->diffuse_irr = 0;
        } else {
            d->direct_irr = d->direct_irr / sin(d->altitude);
        }
        st = from_irradiances(d, err);
        break;
    default: /* -E */
        if ((st = erbs(d, err)))
            return st;
        st = from_irradiances(d, err);
        break;
    }
    if (st || d->done)
        return st;
    /* zero irradiance with the sun down leaves epsilon 0/0: Radiance then
     * takes the clearest category and prints a black sky, and so does this */
    bool black = isnan(d->epsilon) && d->diffuse_irr + d->direct_irr == 0;
    if (!black && !(d->epsilon >= 1.0 && d->epsilon < 12.01 && isfinite(d->delta)))
        return icg_error_set(err, ICG_ERR_INPUT,
                             "gendaylit: no sky can be made from these values (sky clearness %g, brightness %g; "
                             "zero irradiance with the sun below the horizon?)",
                             d->epsilon, d->delta);

    const double Z = d->sunzenith * (ICG_GEN_PI / 180.);
    icg_gen_perez_coefficients(d, Z, d->epsilon, d->delta);
    double integral;
    if ((st = icg_gen_perez_integral(d, &integral, err)))
        return st;
    const double sun_solid = 2 * ICG_GEN_PI * (1 - cos(HALF_SUN_ANGLE * ICG_GEN_PI / 180));
    if (d->output == 0) {
        *diffnorm = d->diffuse_ill / integral / WHITE_EFFICACY;
        *solarrad = d->direct_ill / sun_solid / WHITE_EFFICACY;
    } else if (d->output == 1) {
        *diffnorm = d->diffuse_irr / integral;
        *solarrad = d->direct_irr / sun_solid;
    } else {
        *diffnorm = d->diffuse_ill / integral;
        *solarrad = d->direct_ill / sun_solid;
    }
    /* the ground: the zenith's luminance times the CIE sky's ratio of
     * horizontal illuminance to zenith luminance, plus the sun's share */
    double zenith = icg_gen_perez_luminance(0.0, Z, Z, d->epsilon, d->delta) * *diffnorm;
    double norm = 0.777778, F2;
    if (d->epsilon >= 6 || (d->epsilon > 1 && d->epsilon < 6)) {
        bool inter = d->epsilon < 6;
        static const double coef[2][5] = {{2.766521, 0.547665, -0.369832, 0.009237, 0.059229},
                                          {3.5556, -2.7152, -1.3081, 1.0660, 0.60227}};
        const double a = d->altitude;
        if (inter)
            F2 = (2.739 + .9891 * sin(.3119 + 2.6 * a)) * exp(-(ICG_GEN_PI / 2.0 - a) * (.4441 + 1.48 * a));
        else
            F2 = 0.274 * (0.91 + 10.0 * exp(-3.0 * (ICG_GEN_PI / 2.0 - a)) + 0.45 * d->sundir[2] * d->sundir[2]);
        const double *c = coef[inter];
        double x = (a - ICG_GEN_PI / 4.0) / (ICG_GEN_PI / 4.0), n = c[4];
        for (int i = 4; i--;)
            n = n * x + c[i];
        norm = n / F2 / ICG_GEN_PI;
    }
    *groundbr = zenith * norm;
    if (d->sun && d->epsilon > 1)
        *groundbr += 6.8e-5 / ICG_GEN_PI * *solarrad * d->sundir[2];
    *groundbr *= d->gprefl;
    if (d->perez[1] > 0) {
        if ((st = icg_gen_daylit_warn(d, err, "positive Perez parameter B (= %f), printing error sky", d->perez[1])))
            return st;
        return icg_gen_daylit_error_sky(d, err);
    }
    return ICG_OK;
}

static icg_status print_sky(icg_gen_daylit *d, double diffnorm, double solarrad, double groundbr, icg_error *err)
{
    const double *dir = d->sundir, *c = d->perez;
    const double values[3] = {diffnorm, solarrad, groundbr};
    icg_status st = icg_gen_finite("gendaylit", values, 3, err);
    if (!st)
        st = icg_gen_finite("gendaylit", c, 5, err);
    if (st)
        return st;
    st = icg_gen_printf(
        d->out, err,
        "# Local solar time: %.2f\n# Solar altitude and azimuth: %.1f %.1f\n"
        "# epsilon, delta, atmospheric precipitable water content : %.4f %.4f %.4f \n",
        d->st, d->altitude * 180 / ICG_GEN_PI, d->azimuth * 180 / ICG_GEN_PI, d->epsilon, d->delta,
        d->precipitable_water);
    if (!st && d->sun) {
        if (d->epsilon > 1)
            st = icg_gen_printf(d->out, err, "\nvoid light solar\n0\n0\n3 %.3e %.3e %.3e\n", solarrad, solarrad,
                                solarrad);
        else
            st = icg_gen_printf(d->out, err, "\nvoid light solar\n0\n0\n3 0.0 0.0 0.0\n");
        if (!st)
            st = icg_gen_printf(d->out, err, "\nsolar source sun\n0\n0\n4 %f %f %f %f\n", dir[0], dir[1], dir[2],
                                2 * HALF_SUN_ANGLE);
    }
    bool color = d->color;
    if (!st && color && d->epsilon < 4.5 && d->epsilon > 1.065) {
        /* Radiance has no colour model for intermediate skies */
        st = icg_gen_printf(d->out, err,
                            "# gendaylit: warning: sky clearness (epsilon) %f is an intermediate sky, which has no "
                            "colour model: no colour output\n",
                            d->epsilon);
        color = false;
    }
    if (st)
        return st;
    if (color) {
        const float *l = d->locus;
        return icg_gen_printf(d->out, err,
                              "\nvoid colorfunc skyfunc\n4 skybright_r skybright_g skybright_b perezlum_c.cal\n0\n"
                              "22 %.3e %.3e %f %f %f %f %f %f %f %f %f %f %f %f %f %f %f %f %f %f %f %f\n",
                              diffnorm, groundbr, c[0], c[1], c[2], c[3], c[4], dir[0], dir[1], dir[2], d->epsilon,
                              l[0], l[1], l[2], l[3], l[4], l[5], l[6], l[7], l[8], l[9], l[10]);
    }
    return icg_gen_printf(d->out, err,
                          "\nvoid brightfunc skyfunc\n2 skybright perezlum.cal\n0\n"
                          "10 %.3e %.3e %f %f %f %f %f %f %f %f \n",
                          diffnorm, groundbr, c[0], c[1], c[2], c[3], c[4], dir[0], dir[1], dir[2]);
}

icg_status icg_gen_gendaylit(int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                             icg_error *err)
{
    (void)dir;
    icg_gen_daylit d;
    memset(&d, 0, sizeof d);
    d.site = icg_gen_site_default();
    d.sun = true;
    d.gprefl = 0.2;
    d.dewpoint = DEFAULT_DEWPOINT;
    memcpy(d.locus, berlin_locus, sizeof d.locus);
    d.out = out;
    icg_status st = parse(&d, argc, argv, err);
    if (st)
        return st;
    d.precipitable_water = exp(0.07 * d.dewpoint - 0.075);
    if ((st = icg_gen_print_command(out, argc, argv, err)))
        return st;
    if (d.month && !d.solar_time && fabs(d.site.meridian - d.site.longitude) > 45 * ICG_GEN_PI / 180)
        st = icg_gen_printf(out, err, "# gendaylit: warning: %.1f hours btwn. standard meridian and longitude\n",
                            (d.site.longitude - d.site.meridian) * 12 / ICG_GEN_PI);
    double diffnorm = 0, solarrad = 0, groundbr = 0;
    if (!st)
        st = compute(&d, &diffnorm, &solarrad, &groundbr, err);
    if (st || d.done)
        return st;
    return print_sky(&d, diffnorm, solarrad, groundbr, err);
}
