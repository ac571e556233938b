/* sun: the solar position as Radiance's gensky and gendaylit compute it (the
 * IES handbook formulas by day of the year, and Michalsky's 1988 almanac
 * algorithm when a year is given).  The same arithmetic in the same order,
 * so the printed directions agree with Radiance's to the last digit. */
#include "gen/gen_internal.h"

#include <math.h>

#define DEG (ICG_GEN_PI / 180.0)

icg_gen_site icg_gen_site_default(void)
{
    icg_gen_site s = {0.66, 2.13, 120.0 * DEG};
    return s;
}

int icg_gen_julian_day(int month, int day)
{
    static const short first[12] = {0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334};
    return first[month - 1] + day;
}

double icg_gen_solar_time_offset(const icg_gen_site *s, int jd)
{
    /* equation of time plus the site's distance from its standard meridian */
    return 0.170 * sin((4.0 * ICG_GEN_PI / 373.0) * (jd - 80)) - 0.129 * sin((2.0 * ICG_GEN_PI / 355.0) * (jd - 8)) +
           (12.0 / ICG_GEN_PI) * (s->meridian - s->longitude);
}

double icg_gen_declination(int jd)
{
    return 0.4093 * sin((2.0 * ICG_GEN_PI / 365.0) * (jd - 81));
}

double icg_gen_altitude(const icg_gen_site *s, double sd, double st)
{
    return asin(sin(s->latitude) * sin(sd) - cos(s->latitude) * cos(sd) * cos(st * (ICG_GEN_PI / 12.0)));
}

double icg_gen_azimuth(const icg_gen_site *s, double sd, double st)
{
    return -atan2(cos(sd) * sin(st * (ICG_GEN_PI / 12.0)),
                  -cos(s->latitude) * sin(sd) - sin(s->latitude) * cos(sd) * cos(st * (ICG_GEN_PI / 12.0)));
}

/* r brought into [0, p); fmod-free so the result is bit-identical to the
 * repeated subtraction of Radiance (the arguments stay within a few turns). */
static double wrap(double r, double p)
{
    if (!isfinite(r))
        return r;
    while (r < 0)
        r += p;
    while (r >= p)
        r -= p;
    return r;
}

double icg_gen_michalsky_day(const icg_gen_site *s, int year, int month, int day, double hour)
{
    int jd = icg_gen_julian_day(month, day);
    jd += (month > 2) & !(year & 3); /* leap day (every fourth year within 1901-2099) */
    jd += (year - 1949) * 365 + (year - 1949) / 4;
    hour += s->meridian * (12.0 / ICG_GEN_PI);
    return jd + hour * (1.0 / 24.0) + (2432916.5 - 2451545.0);
}

double icg_gen_michalsky_declination(const icg_gen_site *s, double mjd, double *solar_time)
{
    double L = wrap(280.460 * DEG + 0.9856474 * DEG * mjd, 2.0 * ICG_GEN_PI);
    double g = wrap(357.528 * DEG + 0.9856003 * DEG * mjd, 2.0 * ICG_GEN_PI);
    double l = L + 1.915 * DEG * sin(g) + 0.020 * DEG * sin(2.0 * g);
    double ep = 23.439 * DEG - 4e-7 * DEG * mjd;
    double sin_l = sin(l);
    if (solar_time) {
        double ra = atan2(sin_l * cos(ep), cos(l));
        double utime = 24.0 * (mjd - floor(mjd)) + 12.0;
        double gmst = 6.697375 + 0.0657098242 * mjd + utime;
        double lmst = gmst - s->longitude * (12.0 / ICG_GEN_PI);
        *solar_time = wrap(lmst - ra * (12.0 / ICG_GEN_PI) + 12.0, 24.0);
    }
    return asin(sin(ep) * sin_l);
}
