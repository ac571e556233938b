/* gensky: the CIE skies of Radiance's gensky: `gensky month day hour
 * [options]` or `gensky -ang altitude azimuth [options]`.  Clear (+s with
 * the sun, -s without), intermediate (+i/-i), overcast (-c) and uniform
 * (-u) skies as a brightfunc of skybright.cal, and the sun as a source.
 * Options: -a -o -m (site latitude, longitude west, standard meridian in
 * degrees), -y year (Michalsky's solar position), -t turbidity, -g ground
 * reflectance, -b/-B zenith radiance/horizontal diffuse irradiance, -r/-R
 * solar radiance/horizontal direct irradiance.  The hour may be "10:30",
 * "+12" (solar time) or carry a time zone ("14PDT") that sets the meridian,
 * daylight saving included. */
#include "gen/gen_internal.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { CLEAR = 1, OVERCAST = 2, UNIFORM = 3, INTERMEDIATE = 4 };

#define SKY_EFFICACY 203.0 /* Radiance's D65 efficacy, used for sky light */
#define SUN_EFFICACY 208.0 /* illuminant B, for the sun */

/* Time zones and their meridians (degrees west); daylight time is an hour east. */
static const struct {
    const char *name;
    double meridian;
} zones[] = {
    {"YST", 135}, {"YDT", 120}, {"PST", 120},  {"PDT", 105},   {"MST", 105},  {"MDT", 90},  {"CST", 90},
    {"CDT", 75},  {"EST", 75},  {"EDT", 60},   {"AST", 60},    {"ADT", 45},   {"NST", 52.5}, {"NDT", 37.5},
    {"GMT", 0},   {"BST", -15}, {"CET", -15},  {"CEST", -30},  {"EET", -30},  {"EEST", -45}, {"AST", -45},
    {"ADT", -60}, {"GST", -60}, {"GDT", -75},  {"IST", -82.5}, {"IDT", -97.5}, {"JST", -135}, {"NDT", -150},
    {"NZST", -180}, {"NZDT", -195},
};

typedef struct {
    icg_gen_site site;
    int year, month, day;
    double hour;
    bool solar_time; /* the hour is local solar time ("+12") */
    double altitude, azimuth;
    int type;
    bool sun;
    double zenith; /* zenith radiance, or with zenith_unit -1 horizontal diffuse irradiance */
    int zenith_unit;
    double turbidity, ground_refl;
    double solar;
    int solar_unit;
} sky;

static const char synopsis[] = "gensky month day hour [options], or gensky -ang altitude azimuth [options]";

static icg_status usage(const char *msg, icg_error *err)
{
    return icg_gen_usage(synopsis, msg, NULL, err);
}

/* Reads the hour as Radiance's gensky does: H, H.h, H:MM, a leading '+' for
 * solar time, and after standard time a zone name; *zoned tells whether a
 * zone set the meridian. */
static icg_status parse_hour(sky *s, const char *hs, bool *zoned, icg_error *err)
{
    const char *cp = hs;
    *zoned = false;
    s->solar_time = *cp == '+';
    if (s->solar_time)
        cp++;
    const char *digits = cp;
    while (isdigit((unsigned char)*cp))
        cp++;
    if (cp == digits && *cp != '.')
        return icg_error_set(err, ICG_ERR_INPUT, "gensky: bad time format: %s (expected an hour like 14, 14.5, "
                             "14:30, +12 or 14PDT)", hs);
    if (*cp == ':') {
        cp++;
        const char *min = cp;
        while (isdigit((unsigned char)*cp))
            cp++;
        if (cp - min > 6 || cp - digits > 9)
            return icg_error_set(err, ICG_ERR_INPUT, "gensky: bad time format: %s", hs);
        s->hour = atoi(digits) + atoi(min) / 60.0;
    } else {
        if (cp - digits > 9)
            return icg_error_set(err, ICG_ERR_INPUT, "gensky: bad time format: %s", hs);
        s->hour = strtod(digits, NULL);
        if (*cp == '.')
            cp++;
        while (isdigit((unsigned char)*cp))
            cp++;
    }
    if (!*cp)
        return ICG_OK;
    if (s->solar_time || !isalpha((unsigned char)*cp))
        return icg_error_set(err, ICG_ERR_INPUT, "gensky: bad time format: %s", hs);
    for (size_t k = 0; k < sizeof zones / sizeof zones[0]; k++) {
        const char *z = zones[k].name;
        size_t j = 0;
        while (cp[j] && z[j] && (cp[j] & ~0x20) == z[j])
            j++;
        if (!cp[j] && !z[j]) {
            s->site.meridian = zones[k].meridian * (ICG_GEN_PI / 180);
            *zoned = true;
            return ICG_OK;
        }
    }
    return icg_error_set(err, ICG_ERR_INPUT,
                         "gensky: unknown time zone: %s (known: YST YDT PST PDT MST MDT CST CDT EST EDT AST ADT NST "
                         "NDT GMT BST CET CEST EET EEST GST GDT IST IDT JST NZST NZDT)",
                         cp);
}

static icg_status parse(sky *s, int argc, const char *const *argv, icg_error *err)
{
    if (argc == 2 && !strcmp(argv[1], "-defaults"))
        return icg_error_set(err, ICG_ERR_INPUT, "gensky: -defaults prints settings, not a scene");
    if (argc < 4)
        return usage("needs a date and time, or -ang altitude azimuth", err);
    icg_status st;
    bool zoned = false;
    if (!strcmp(argv[1], "-ang")) {
        if ((st = icg_gen_real("gensky", "the altitude", argv[2], &s->altitude, err)) ||
            (st = icg_gen_real("gensky", "the azimuth", argv[3], &s->azimuth, err)))
            return st;
        s->altitude *= ICG_GEN_PI / 180;
        s->azimuth *= ICG_GEN_PI / 180;
        s->month = 0;
    } else {
        long v;
        if (icg_gen_int("gensky", "the month", argv[1], 1, 12, &v, NULL))
            return usage("bad month (1 to 12)", err);
        s->month = (int)v;
        if (icg_gen_int("gensky", "the day", argv[2], 1, 31, &v, NULL))
            return usage("bad day (1 to 31)", err);
        s->day = (int)v;
        if ((st = parse_hour(s, argv[3], &zoned, err)))
            return st;
        if (!(s->hour >= 0 && s->hour <= 24))
            return icg_error_set(err, ICG_ERR_INPUT, "gensky: the hour must be from 0 to 24, got %s", argv[3]);
    }
    for (int i = 4; i < argc; i++) {
        const char *o = argv[i];
        if (o[0] != '-' && o[0] != '+')
            return usage("bad option", err);
        double deg;
        switch (o[1]) {
        case 's':
            s->type = CLEAR;
            s->sun = o[0] == '+';
            break;
        case 'i':
            s->type = INTERMEDIATE;
            s->sun = o[0] == '+';
            break;
        case 'c':
            s->type = OVERCAST;
            break;
        case 'u':
            s->type = UNIFORM;
            break;
        case 'y': {
            const char *w = NULL;
            long y;
            if ((st = icg_gen_optarg("gensky", o, argc, argv, &i, &w, err)) ||
                (st = icg_gen_int("gensky", "the year (-y)", w, 0, 9999, &y, err)))
                return st;
            s->year = (int)y;
            break;
        }
        case 'r':
        case 'R':
            s->solar_unit = o[1] == 'R' ? -1 : 1;
            if ((st = icg_gen_optreal("gensky", o, argc, argv, &i, &s->solar, err)))
                return st;
            break;
        case 'b':
        case 'B':
            s->zenith_unit = o[1] == 'B' ? -1 : 1;
            if ((st = icg_gen_optreal("gensky", o, argc, argv, &i, &s->zenith, err)))
                return st;
            break;
        case 't':
            if ((st = icg_gen_optreal("gensky", o, argc, argv, &i, &s->turbidity, err)))
                return st;
            break;
        case 'g':
            if ((st = icg_gen_optreal("gensky", o, argc, argv, &i, &s->ground_refl, err)))
                return st;
            break;
        case 'a':
        case 'o':
        case 'm':
            if (o[1] == 'm' && zoned) { /* a time zone in the hour overrides -m */
                if (i + 1 >= argc)
                    return icg_error_set(err, ICG_ERR_INPUT, "gensky: option %s needs a value after it", o);
                i++;
                break;
            }
            if ((st = icg_gen_optreal("gensky", o, argc, argv, &i, &deg, err)))
                return st;
            if (fabs(deg) > 360)
                return icg_error_set(err, ICG_ERR_INPUT, "gensky: %s takes degrees from -360 to 360, got %s", o,
                                     argv[i]);
            *(o[1] == 'a' ? &s->site.latitude : o[1] == 'o' ? &s->site.longitude : &s->site.meridian) =
                deg * (ICG_GEN_PI / 180);
            break;
        default: {
            char msg[96];
            snprintf(msg, sizeof msg, "unknown option: %.60s", o);
            return usage(msg, err);
        }
        }
    }
    return ICG_OK;
}

/* E0*F2/L0 from a polynomial in the solar altitude (clear or intermediate). */
static double norm_scale(const sky *s)
{
    static const double coef[2][5] = {{2.766521, 0.547665, -0.369832, 0.009237, 0.059229},
                                      {3.5556, -2.7152, -1.3081, 1.0660, 0.60227}};
    const double *c = coef[s->type == INTERMEDIATE];
    double x = (s->altitude - ICG_GEN_PI / 4.0) / (ICG_GEN_PI / 4.0);
    int i = 4;
    double n = c[i];
    while (i--)
        n = n * x + c[i];
    return n;
}

static icg_status generate(sky *s, int argc, const char *const *argv, icg_gen_text *out, icg_error *err)
{
    const bool overcast = s->type == OVERCAST || s->type == UNIFORM;
    icg_status st = icg_gen_print_command(out, argc, argv, err);
    if (st)
        return st;
    /* Radiance's warnings, kept as comments since a scene has no other channel */
    if (s->year && (s->year < 1950 || s->year > 2050))
        st = icg_gen_printf(out, err, "# gensky: warning - year should be in range 1950-2050\n");
    if (!st && s->month && !s->solar_time && fabs(s->site.meridian - s->site.longitude) > 45 * ICG_GEN_PI / 180)
        st = icg_gen_printf(out, err, "# gensky: warning - %.1f hours btwn. standard meridian and longitude\n",
                            (s->site.longitude - s->site.meridian) * 12 / ICG_GEN_PI);
    if (st)
        return st;
    if (s->month) {
        double sd, t = s->hour;
        if (s->year) {
            double mjd = icg_gen_michalsky_day(&s->site, s->year, s->month, s->day, s->hour);
            sd = icg_gen_michalsky_declination(&s->site, mjd, s->solar_time ? NULL : &t);
        } else {
            int jd = icg_gen_julian_day(s->month, s->day);
            sd = icg_gen_declination(jd);
            if (!s->solar_time)
                t = s->hour + icg_gen_solar_time_offset(&s->site, jd);
        }
        s->altitude = icg_gen_altitude(&s->site, sd, t);
        s->azimuth = icg_gen_azimuth(&s->site, sd, t);
        if ((st = icg_gen_printf(out, err, "# Local solar time: %.2f\n# Solar altitude and azimuth: %.1f %.1f\n", t,
                                 180. / ICG_GEN_PI * s->altitude, 180. / ICG_GEN_PI * s->azimuth)))
            return st;
    }
    if (!overcast && s->altitude > 87. * ICG_GEN_PI / 180.) {
        if ((st = icg_gen_printf(out, err, "# warning - sun too close to zenith, reducing altitude to 87 degrees\n")))
            return st;
        s->altitude = 87. * ICG_GEN_PI / 180.;
    }
    double dir[3] = {-sin(s->azimuth) * cos(s->altitude), -cos(s->azimuth) * cos(s->altitude), sin(s->altitude)};
    double norm = 1.0, F2 = 0.0;
    switch (s->type) {
    case UNIFORM:
        norm = 1.0;
        break;
    case OVERCAST:
        norm = 0.777778;
        break;
    case CLEAR:
        F2 = 0.274 * (0.91 + 10.0 * exp(-3.0 * (ICG_GEN_PI / 2.0 - s->altitude)) + 0.45 * dir[2] * dir[2]);
        norm = norm_scale(s) / F2 / ICG_GEN_PI;
        break;
    case INTERMEDIATE:
        F2 = (2.739 + .9891 * sin(.3119 + 2.6 * s->altitude)) *
             exp(-(ICG_GEN_PI / 2.0 - s->altitude) * (.4441 + 1.48 * s->altitude));
        norm = norm_scale(s) / F2 / ICG_GEN_PI;
        break;
    }
    double zenith = s->zenith;
    if (s->zenith_unit == -1) {
        zenith /= norm * ICG_GEN_PI;
    } else if (s->zenith_unit == 0) {
        if (overcast)
            zenith = 8.6 * dir[2] + .123;
        else
            zenith = (1.376 * s->turbidity - 1.81) * tan(s->altitude) + 0.38;
        if (s->type == INTERMEDIATE)
            zenith = (zenith + 8.6 * dir[2] + .123) / 2.0;
        if (zenith < 0.0)
            zenith = 0.0;
        else
            zenith *= 1000.0 / SKY_EFFICACY;
    }
    double ground = zenith * norm, solar = s->solar;
    if ((st = icg_gen_printf(out, err, "# Ground ambient level: %.1f\n", ground)))
        return st;
    bool sun = s->sun;
    if (!overcast && dir[2] > 0.0 && (!s->solar_unit || solar > 0.0)) {
        if (s->solar_unit == -1) {
            solar /= 5.98e-5 * dir[2];
        } else if (s->solar_unit == 0) {
            solar = 1.5e9 / SUN_EFFICACY * (1.147 - .147 / (dir[2] > .16 ? dir[2] : .16));
            if (s->type == INTERMEDIATE)
                solar *= 0.15; /* Radiance's fudge factor for the intermediate sky's sun */
        }
        ground += 6e-5 / ICG_GEN_PI * solar * dir[2];
    } else {
        sun = false;
    }
    ground *= s->ground_refl;
    if (!(isfinite(zenith) && isfinite(ground) && isfinite(solar)))
        return icg_error_set(err, ICG_ERR_INPUT, "gensky: these settings give a sky of no finite brightness");
    if (sun && (st = icg_gen_printf(out, err,
                                    "\nvoid light solar\n0\n0\n3 %.3e %.3e %.3e\n\nsolar source sun\n0\n0\n"
                                    "4 %f %f %f 0.5\n",
                                    solar, solar, solar, dir[0], dir[1], dir[2])))
        return st;
    st = icg_gen_printf(out, err, "\nvoid brightfunc skyfunc\n2 skybr skybright.cal\n0\n");
    if (!st && overcast)
        st = icg_gen_printf(out, err, "3 %d %.3e %.3e\n", s->type, zenith, ground);
    else if (!st)
        st = icg_gen_printf(out, err, "7 %d %.3e %.3e %.3e %f %f %f\n", s->type, zenith, ground, F2, dir[0], dir[1],
                            dir[2]);
    return st;
}

icg_status icg_gen_gensky(int argc, const char *const *argv, const char *dir, icg_gen_text *out, icg_error *err)
{
    (void)dir;
    sky s;
    memset(&s, 0, sizeof s);
    s.site = icg_gen_site_default();
    s.type = CLEAR;
    s.sun = true;
    s.turbidity = 2.45;
    s.ground_refl = 0.2;
    icg_status st = parse(&s, argc, argv, err);
    return st ? st : generate(&s, argc, argv, out, err);
}
