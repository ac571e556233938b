/* spectrum.c: spectra to RGB as Radiance 6 makes them in its default RGB
 * mode (its spectrum, specfile, specfunc, specdata and specpict patterns).
 * A spectrum of uniform bands is either integrated as it stands (when its
 * first band is its longest wavelength and it has at most 24 bands) or
 * first resampled, conserving its integral, onto bands over 380..780 nm
 * (zero where it has nothing); the bands are integrated against the CIE
 * 1931 2-degree observer (cie1931.c, the CIE's 1 nm table) with band edges
 * at whole nanometres, rounded down, read where Radiance's own tables read
 * them (TABLE_SHIFT below); the XYZ so
 * found (an equal-energy spectrum of 1 is XYZ 1, 1, 1) becomes RGB of
 * Radiance's primaries with equal-energy white, and a negative channel is
 * desaturated toward the grey of the same Y until it is 0 (black when Y is
 * negative). Three bands are taken as R, G, B as they are, as Radiance
 * takes them. */
#include <math.h>
#include <pthread.h>
#include <string.h>

#include "cie1931.h"
#include "pattern.h"

bool icg_spectrum_visible(double wl0, double wl1)
{
    double lo = fmin(wl0, wl1), hi = fmax(wl0, wl1);
    return isfinite(wl0) && isfinite(wl1) && hi > ICG_SPECTRUM_WL_SHORT && lo < ICG_SPECTRUM_WL_LONG;
}

void icg_spectrum_resample(const double *src, int n, double swl0, double swl1, double *dst, int m, double dwl0,
                           double dwl1)
{
    double sstep = (swl1 - swl0) / n, dstep = (dwl1 - dwl0) / m;
    for (int j = 0; j < m; j++) {
        double a = dwl0 + j * dstep, b = a + dstep;
        double lo = fmin(a, b), hi = fmax(a, b), sum = 0;
        /* the source bands that can overlap [lo, hi] */
        double u0 = (lo - swl0) / sstep, u1 = (hi - swl0) / sstep;
        int i0 = (int)floor(fmin(u0, u1)), i1 = (int)ceil(fmax(u0, u1));
        if (i0 < 0)
            i0 = 0;
        if (i1 > n)
            i1 = n;
        for (int i = i0; i < i1; i++) {
            double c = swl0 + i * sstep, d = c + sstep;
            double overlap = fmin(hi, fmax(c, d)) - fmax(lo, fmin(c, d));
            if (overlap > 0)
                sum += src[i] * overlap;
        }
        dst[j] = sum / (hi - lo);
    }
}

/* Where Radiance reads its running integrals: its tables (spec_rgb.c's,
 * quantised to 1/65535) hold at whole nm w what the CIE's 1 nm functions
 * integrate to at w + 1.5 nm (a fit of the two over 370..780 nm: that shift,
 * rms difference 2e-5 of the whole integral, for each of x, y, z). Read the
 * CIE's integral there as well, so that a spectrum with sharp edges (a band
 * a few nm wide) gets Radiance's colour; 0 would give the CIE's exact
 * integral over the band edges as they are (for such spectra up to 10% from
 * Radiance's, for smooth ones 1e-3 and less). */
#define TABLE_SHIFT 1.5

/* The integrals of x, y, z from 360 to 360 + i nm by the trapezoid rule,
 * each divided by its whole (1 at 830 nm): derived once from the CIE's
 * table, for every thread. */
static double cumul[ICG_CIE_COUNT][3];
static pthread_once_t cumul_once = PTHREAD_ONCE_INIT;

static void integrate_cmf(void)
{
    for (int i = 1; i < ICG_CIE_COUNT; i++)
        for (int c = 0; c < 3; c++)
            cumul[i][c] = cumul[i - 1][c] + 0.5 * (icg_cie1931_cmf[i - 1][c] + icg_cie1931_cmf[i][c]);
    double total[3] = {cumul[ICG_CIE_COUNT - 1][0], cumul[ICG_CIE_COUNT - 1][1], cumul[ICG_CIE_COUNT - 1][2]};
    for (int i = 0; i < ICG_CIE_COUNT; i++)
        for (int c = 0; c < 3; c++)
            cumul[i][c] /= total[c];
}

/* The running integral of one colour-matching function at w nm (linear
 * between whole nm). */
static double cumulative(int channel, double w)
{
    pthread_once(&cumul_once, integrate_cmf);
    w += TABLE_SHIFT;
    if (w <= ICG_CIE_FIRST)
        return 0;
    if (w >= ICG_CIE_FIRST + ICG_CIE_COUNT - 1)
        return 1;
    int i = (int)w - ICG_CIE_FIRST;
    double f = w - floor(w);
    return cumul[i][channel] * (1 - f) + cumul[i + 1][channel] * f;
}

void icg_spectrum_xyz(const double *bands, int n, double wl0, double wl1, double xyz[3])
{
    /* from the short end up: band k (bands[n-1-k] when wl0 is the long end) */
    double shortest = fmin(wl0, wl1), step = fabs(wl1 - wl0) / n;
    xyz[0] = xyz[1] = xyz[2] = 0;
    double lo = floor(shortest);
    for (int k = 0; k < n; k++) {
        double hi = floor(shortest + (k + 1) * step);
        double v = wl0 > wl1 ? bands[n - 1 - k] : bands[k];
        for (int c = 0; c < 3; c++)
            xyz[c] += v * (cumulative(c, hi) - cumulative(c, lo));
        lo = hi;
    }
}

void icg_xyz_to_rgb(const double xyz[3], double rgb[3])
{
    /* Radiance's primaries and white (equal energy: XYZ 1, 1, 1 is RGB 1, 1, 1) */
    static const double x[3] = {0.640, 0.290, 0.150}, y[3] = {0.330, 0.600, 0.060};
    /* RGB -> XYZ has columns (x/y, 1, z/y) of each primary times its share S of
       white; solve for the S that give white, then invert the whole matrix */
    double p[3][3];
    for (int k = 0; k < 3; k++) {
        p[0][k] = x[k] / y[k];
        p[1][k] = 1;
        p[2][k] = (1 - x[k] - y[k]) / y[k];
    }
    double inv[3][3], det = p[0][0] * (p[1][1] * p[2][2] - p[1][2] * p[2][1]) -
                            p[0][1] * (p[1][0] * p[2][2] - p[1][2] * p[2][0]) +
                            p[0][2] * (p[1][0] * p[2][1] - p[1][1] * p[2][0]);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) { /* the adjugate's (i, j): cofactor (j, i) */
            int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
            inv[i][j] = (p[r0][c0] * p[r1][c1] - p[r0][c1] * p[r1][c0]) / det;
        }
    double share[3]; /* P share = (1, 1, 1) */
    for (int i = 0; i < 3; i++)
        share[i] = inv[i][0] + inv[i][1] + inv[i][2];
    for (int i = 0; i < 3; i++) /* (P diag(share))^-1 = diag(1/share) P^-1 */
        rgb[i] = (inv[i][0] * xyz[0] + inv[i][1] * xyz[1] + inv[i][2] * xyz[2]) / share[i];
    /* out of gamut below: toward the grey of the same luminance Y */
    double Y = xyz[1];
    if (Y < 0) {
        rgb[0] = rgb[1] = rgb[2] = 0;
        return;
    }
    double keep = 1;
    for (int i = 0; i < 3; i++)
        if (rgb[i] < 0)
            keep = fmin(keep, Y / (Y - rgb[i]));
    if (keep < 1)
        for (int i = 0; i < 3; i++)
            rgb[i] = keep * rgb[i] + (1 - keep) * Y;
}

void icg_spectrum_to_rgb(const double *src, int n, double wl0, double wl1, double rgb[3])
{
    double bands[ICG_SPECTRUM_MAX_BANDS];
    const double *b = src;
    int count = n;
    double b0 = wl0, b1 = wl1;
    if (!(wl0 > wl1 && n <= ICG_SPECTRUM_MAX_BANDS)) {
        /* onto bands over 380..780 nm, about as fine as the source (Radiance:
           at most 24; where it would take fewer than 3 its result is undefined,
           here it takes 3) */
        double span = ICG_SPECTRUM_WL_LONG - ICG_SPECTRUM_WL_SHORT;
        double want = n * span / fabs(wl0 - wl1) + 0.99;
        count = want > ICG_SPECTRUM_MAX_BANDS ? ICG_SPECTRUM_MAX_BANDS : want < 3 ? 3 : (int)want;
        b0 = ICG_SPECTRUM_WL_LONG;
        b1 = ICG_SPECTRUM_WL_SHORT;
        icg_spectrum_resample(src, n, wl0, wl1, bands, count, b0, b1);
        b = bands;
    }
    if (count == 3) { /* not a spectrum: Radiance takes three bands as R, G, B */
        memcpy(rgb, b, 3 * sizeof *rgb);
        return;
    }
    double xyz[3];
    icg_spectrum_xyz(b, count, b0, b1, xyz);
    icg_xyz_to_rgb(xyz, rgb);
}
