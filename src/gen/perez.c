/* perez: the Perez all-weather sky model as Radiance's gendaylit uses it:
 * sky clearness (epsilon) and brightness (delta) from irradiances and back,
 * the luminous efficacies of Perez et al. (1990), and the relative sky
 * luminance of Perez, Seals and Michalsky (1993).  Where gendaylit keeps
 * numbers in single precision (the coefficient table, the patch luminances)
 * so does this file, so the printed sky agrees with Radiance's. */
#include "gen/gendaylit.h"

#include <math.h>

#define SOLAR_CONSTANT_E 1367.0 /* W/m2 */
#define SOLAR_CONSTANT_L 127500.0 /* lux */
#define CLEAR_MIN 1.0
#define CLEAR_MAX 12.01
#define BRIGHT_MIN 0.01
#define BRIGHT_MAX 0.6

static double rad(double deg)
{
    return deg * (ICG_GEN_PI / 180.);
}

/* The luminance model's coefficients: for each of the eight clearness
 * categories, the five parameters a..e as c0 + c1 Z + delta (c2 + c3 Z),
 * Z the solar zenith angle (category 1 has its own forms for c and d). */
static const float perez_table[8][5][4] = {
    /* category 1 */
    {{1.3525, -0.2576, -0.2690, -1.4366}, {-0.7670, 0.0007, 1.2734, -0.1233}, {2.8000, 0.6004, 1.2375, 1.000},
     {1.8734, 0.6297, 0.9738, 0.2809}, {0.0356, -0.1246, -0.5718, 0.9938}},
    /* category 2 */
    {{-1.2219, -0.7730, 1.4148, 1.1016}, {-0.2054, 0.0367, -3.9128, 0.9156}, {6.9750, 0.1774, 6.4477, -0.1239},
     {-1.5798, -0.5081, -1.7812, 0.1080}, {0.2624, 0.0672, -0.2190, -0.4285}},
    /* category 3 */
    {{-1.1000, -0.2515, 0.8952, 0.0156}, {0.2782, -0.1812, -4.5000, 1.1766}, {24.7219, -13.0812, -37.7000, 34.8438},
     {-5.0000, 1.5218, 3.9229, -2.6204}, {-0.0156, 0.1597, 0.4199, -0.5562}},
    /* category 4 */
    {{-0.5484, -0.6654, -0.2672, 0.7117}, {0.7234, -0.6219, -5.6812, 2.6297}, {33.3389, -18.3000, -62.2500, 52.0781},
     {-3.5000, 0.0016, 1.1477, 0.1062}, {0.4659, -0.3296, -0.0876, -0.0329}},
    /* category 5 */
    {{-0.6000, -0.3566, -2.5000, 2.3250}, {0.2937, 0.0496, -5.6812, 1.8415}, {21.0000, -4.7656, -21.5906, 7.2492},
     {-3.5000, -0.1554, 1.4062, 0.3988}, {0.0032, 0.0766, -0.0656, -0.1294}},
    /* category 6 */
    {{-1.0156, -0.3670, 1.0078, 1.4051}, {0.2875, -0.5328, -3.8500, 3.3750}, {14.0000, -0.9999, -7.1406, 7.5469},
     {-3.4000, -0.1078, -1.0750, 1.5702}, {-0.0672, 0.4016, 0.3017, -0.4844}},
    /* category 7 */
    {{-1.0000, 0.0211, 0.5025, -0.5119}, {-0.3000, 0.1922, 0.7023, -1.6317}, {19.0000, -5.0000, 1.2438, -1.9094},
     {-4.0000, 0.0250, 0.3844, 0.2656}, {1.0468, -0.3788, -2.4517, 1.4656}},
    /* category 8 */
    {{-1.0500, 0.0289, 0.4260, 0.3590}, {-0.3250, 0.1156, 0.7781, 0.0025}, {31.0625, -14.5000, -46.1148, 55.3750},
     {-7.2312, 0.4050, 13.3500, 0.6234}, {1.5000, -0.6426, 1.8564, 0.5636}},
};

/* Upper bounds of the clearness categories 1..8. */
static const double category_top[8] = {1.065, 1.230, 1.500, 1.950, 2.800, 4.500, 6.200, 12.01};

/* Efficacy models (lm/W) a + b W + c cos(Z) + d ln(delta), per category. */
static const double diffuse_coef[8][4] = {
    {97.24, -0.46, 12.00, -8.91},    {107.22, 1.15, 0.59, -3.95},    {104.97, 2.96, -5.53, -8.77},
    {102.39, 5.59, -13.95, -13.90},  {100.71, 5.94, -22.75, -23.74}, {106.42, 3.83, -36.15, -28.83},
    {141.88, 1.90, -53.24, -14.03},  {152.23, 0.35, -45.27, -7.98},
};
/* direct normal: a + b W + c exp(5.73 Z - 5) + d delta */
static const double direct_coef[8][4] = {
    {57.20, -4.55, -2.98, 117.12},  {98.99, -3.46, -1.21, 12.38},  {109.83, -4.90, -1.71, -8.81},
    {110.34, -5.84, -1.99, -4.56},  {106.36, -3.97, -1.75, -6.16}, {107.19, -1.25, -1.51, -26.73},
    {105.75, 0.77, -1.26, -34.44},  {101.18, 1.58, -1.10, -8.29},
};

void icg_gen_perez_clamp(icg_gen_daylit *d)
{
    /* out-of-range parameters are pulled to the model's limits, as gendaylit does */
    if (d->epsilon < CLEAR_MIN)
        d->epsilon = CLEAR_MIN;
    if (d->epsilon > CLEAR_MAX)
        d->epsilon = CLEAR_MAX - 0.001;
    if (d->delta < BRIGHT_MIN)
        d->delta = BRIGHT_MIN;
    if (d->delta > BRIGHT_MAX)
        d->delta = BRIGHT_MAX;
}

double icg_gen_perez_air_mass(icg_gen_daylit *d)
{
    if (d->sunzenith > 90) {
        /* gendaylit keeps the zenith at 90 from here on */
        d->sunzenith = 90;
    }
    return 1 / (cos(d->sunzenith * ICG_GEN_PI / 180) + 0.15 * exp(log(93.885 - d->sunzenith) * (-1.253)));
}

double icg_gen_perez_eccentricity(const icg_gen_daylit *d)
{
    double a = 2 * ICG_GEN_PI * (d->daynumber - 1) / 365;
    return 1.00011 + 0.034221 * cos(a) + 0.00128 * sin(a) + 0.000719 * cos(2 * a) + 0.000077 * sin(2 * a);
}

double icg_gen_perez_brightness(icg_gen_daylit *d)
{
    double m = icg_gen_perez_air_mass(d);
    return d->diffuse_irr * m / (SOLAR_CONSTANT_E * icg_gen_perez_eccentricity(d));
}

/* kappa Z^3 (Z in radians), the term of the clearness formula, multiplied
 * out in gendaylit's order so it rounds alike */
static double zenith_term(const icg_gen_daylit *d)
{
    double z = d->sunzenith;
    return 1.041 * z * ICG_GEN_PI / 180 * z * ICG_GEN_PI / 180 * z * ICG_GEN_PI / 180;
}

double icg_gen_perez_clearness(const icg_gen_daylit *d)
{
    return ((d->diffuse_irr + d->direct_irr) / (d->diffuse_irr) + zenith_term(d)) / (1 + zenith_term(d));
}

double icg_gen_perez_diffuse_from_brightness(icg_gen_daylit *d)
{
    double m = icg_gen_perez_air_mass(d);
    return d->delta / m * (SOLAR_CONSTANT_E * icg_gen_perez_eccentricity(d));
}

double icg_gen_perez_direct_from_clearness(icg_gen_daylit *d)
{
    double v = icg_gen_perez_diffuse_from_brightness(d);
    return v * ((d->epsilon - 1) * (1 + zenith_term(d)));
}

/* The category (0..7) epsilon falls in, the last one ending at top_last; -1
 * when none.  A NaN epsilon (zero irradiance with the sun down) counts as the
 * clearest category, as it does in Radiance 6.0's gendaylit; the efficacy
 * then only multiplies zero. */
static int category(double epsilon, double top_last)
{
    if (isnan(epsilon))
        return 7;
    int c = -1;
    double lo = 1;
    for (int i = 0; i < 8; i++) {
        double hi = i == 7 ? top_last : category_top[i];
        if (epsilon >= lo && epsilon < hi)
            c = i;
        lo = hi;
    }
    return c;
}

icg_status icg_gen_perez_diffuse_efficacy(icg_gen_daylit *d, double *v, icg_error *err)
{
    icg_gen_perez_clamp(d);
    int c = category(d->epsilon, 12.01);
    if (c < 0) {
        icg_status st = icg_gen_daylit_warn(d, err, "sky clearness (= %.3f) too high, printing error sky", d->epsilon);
        return st ? st : icg_gen_daylit_error_sky(d, err);
    }
    const double *k = diffuse_coef[c];
    *v = k[0] + k[1] * d->precipitable_water + k[2] * cos(d->sunzenith * ICG_GEN_PI / 180) + k[3] * log(d->delta);
    return ICG_OK;
}

icg_status icg_gen_perez_direct_efficacy(icg_gen_daylit *d, double *v, icg_error *err)
{
    int c = category(d->epsilon, 12.1);
    if (c < 0) /* gendaylit would read an unset category here; icgrid prints the error sky */
        return icg_gen_daylit_error_sky(d, err);
    const double *k = direct_coef[c];
    *v = k[0] + k[1] * d->precipitable_water + k[2] * exp(5.73 * d->sunzenith * ICG_GEN_PI / 180 - 5) +
         k[3] * d->delta;
    if (*v < 0)
        *v = 0;
    return ICG_OK;
}

icg_status icg_gen_perez_illuminance_to_irradiance(icg_gen_daylit *d, icg_error *err)
{
    double prev_diffuse = 0.1, prev_direct = 0.1;
    d->diffuse_irr = d->diffuse_ill * SOLAR_CONSTANT_E / SOLAR_CONSTANT_L;
    d->direct_irr = d->direct_ill * SOLAR_CONSTANT_E / SOLAR_CONSTANT_L;
    d->epsilon = icg_gen_perez_clearness(d);
    d->delta = icg_gen_perez_brightness(d);
    icg_gen_perez_clamp(d);
    /* gendaylit's iteration: its condition holds once the parameters are
     * clamped, so it always runs the nine rounds */
    for (int round = 0; round < 9; round++) {
        bool moving = fabs(d->diffuse_irr - prev_diffuse) > 10 || fabs(d->direct_irr - prev_direct) > 10 ||
                      !(d->epsilon < CLEAR_MIN || d->epsilon > CLEAR_MAX) ||
                      !(d->delta < BRIGHT_MIN || d->delta > BRIGHT_MAX);
        if (!moving)
            break;
        prev_diffuse = d->diffuse_irr;
        prev_direct = d->direct_irr;
        double eff;
        icg_status st = icg_gen_perez_diffuse_efficacy(d, &eff, err);
        if (st || d->done)
            return st;
        d->diffuse_irr = d->diffuse_ill / eff;
        if ((st = icg_gen_perez_direct_efficacy(d, &eff, err)) || d->done)
            return st;
        d->direct_irr = eff < 0.1 ? 0 : d->direct_ill / eff;
        d->delta = icg_gen_perez_brightness(d);
        d->epsilon = icg_gen_perez_clearness(d);
        icg_gen_perez_clamp(d);
    }
    return ICG_OK;
}

static int luminance_category(double epsilon)
{
    for (int i = 0; i < 7; i++)
        if (epsilon < category_top[i])
            return i;
    return 7;
}

/* The five coefficients for zenith angle Z (radians). */
static void coefficients(double Z, double epsilon, double delta, double c[5])
{
    if (epsilon > 1.065 && epsilon < 2.8 && delta < 0.2)
        delta = 0.2; /* the model's correction for these categories */
    const float(*x)[4] = perez_table[luminance_category(epsilon)];
    if (luminance_category(epsilon)) {
        for (int i = 0; i < 5; i++)
            c[i] = x[i][0] + x[i][1] * Z + delta * (x[i][2] + x[i][3] * Z);
    } else {
        c[0] = x[0][0] + x[0][1] * Z + delta * (x[0][2] + x[0][3] * Z);
        c[1] = x[1][0] + x[1][1] * Z + delta * (x[1][2] + x[1][3] * Z);
        c[4] = x[4][0] + x[4][1] * Z + delta * (x[4][2] + x[4][3] * Z);
        c[2] = exp(pow(delta * (x[2][0] + x[2][1] * Z), x[2][2])) - x[2][3];
        c[3] = -exp(delta * (x[3][0] + x[3][1] * Z)) + x[3][2] + delta * x[3][3];
    }
}

void icg_gen_perez_coefficients(icg_gen_daylit *d, double zenith, double epsilon, double delta)
{
    coefficients(zenith, epsilon, delta, d->perez);
}

double icg_gen_perez_luminance(double dzeta, double gamma, double zenith, double epsilon, double delta)
{
    double c[5];
    coefficients(zenith, epsilon, delta, c);
    return (1 + c[0] * exp(c[1] / cos(dzeta))) * (1 + c[2] * exp(c[3] * gamma) + c[4] * cos(gamma) * cos(gamma));
}

icg_status icg_gen_perez_integral(icg_gen_daylit *d, double *v, icg_error *err)
{
    /* 145 sky patches: rings of 30, 30, 24, 24, 18, 12, 6 and the zenith at
     * altitudes 6, 18, ..., 90 degrees (angles from the zenith below) */
    static const struct {
        int theta, count;
    } rings[8] = {{84, 30}, {72, 30}, {60, 24}, {48, 24}, {36, 18}, {24, 12}, {12, 6}, {0, 1}};
    const double Z = rad(d->sunzenith);
    double sum = 0.0;
    for (int r = 0; r < 8; r++)
        for (int k = 0; k < rings[r].count; k++) {
            double theta = rad(rings[r].theta), phi = rad((float)(360 / rings[r].count * k));
            double cg = cos(Z) * cos(theta) + sin(Z) * sin(theta) * cos(phi), gamma;
            if (cg > 1 && cg < 1.1)
                gamma = 0;
            else if (cg > 1.1)
                return icg_error_set(err, ICG_ERR_INPUT, "gendaylit: error in calculation of gamma (angle between "
                                                         "point and sun)");
            else
                gamma = acos(cg);
            float lv = (float)icg_gen_perez_luminance(theta, gamma, Z, d->epsilon, d->delta);
            sum += lv * cos(rad(rings[r].theta));
        }
    *v = sum * (2. * ICG_GEN_PI / 145.);
    return ICG_OK;
}
