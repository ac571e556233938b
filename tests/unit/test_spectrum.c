/* Spectra to RGB as Radiance 6's RGB mode makes them (src/pattern/spectrum.c),
 * the values along a data file's last dimension (icg_data_vector), and
 * hyperspectral pictures (.hsr) with the messages bad ones get. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "pattern/pattern.h"

static void assert_rgb(const double rgb[3], double r, double g, double b, double tolerance)
{
    if (fabs(rgb[0] - r) > tolerance || fabs(rgb[1] - g) > tolerance || fabs(rgb[2] - b) > tolerance)
        fail_msg("got %.6f %.6f %.6f, expected %.6f %.6f %.6f within %g", rgb[0], rgb[1], rgb[2], r, g, b,
                 tolerance);
}

static void an_equal_energy_spectrum_of_one_is_white(void **state)
{
    (void)state;
    double ones[81], rgb[3];
    for (int i = 0; i < 81; i++)
        ones[i] = 1;
    /* rising (resampled onto 24 bands), falling with many bands (resampled), falling with few (as it is) */
    icg_spectrum_to_rgb(ones, 80, 380, 780, rgb);
    assert_rgb(rgb, 1, 1, 1, 1e-3);
    icg_spectrum_to_rgb(ones, 81, 780, 380, rgb);
    assert_rgb(rgb, 1, 1, 1, 1e-3);
    icg_spectrum_to_rgb(ones, 20, 780, 380, rgb);
    assert_rgb(rgb, 1, 1, 1, 1e-3);
    /* twice the energy, twice the colour */
    for (int i = 0; i < 81; i++)
        ones[i] = 2;
    icg_spectrum_to_rgb(ones, 40, 380, 780, rgb);
    assert_rgb(rgb, 2, 2, 2, 2e-3);
    double xyz[3];
    icg_spectrum_xyz(ones, 12, 780, 380, xyz);
    assert_rgb(xyz, 2, 2, 2, 2e-3);
}

static void a_narrow_band_at_450_nm_is_blue(void **state)
{
    (void)state;
    double band[3] = {1, 1, 1}, rgb[3];
    icg_spectrum_to_rgb(band, 3, 447, 453, rgb); /* rising: resampled, 3 values over 6 nm */
    assert_true(rgb[2] > 0);
    assert_true(rgb[2] > 5 * rgb[0]);
    assert_true(rgb[1] < 1e-9); /* out of gamut: clipped to 0 */
    assert_true(rgb[0] > -1e-12);
    /* and one at 600 nm is red-orange, at 530 green */
    double orange[5] = {1, 1, 1, 1, 1};
    icg_spectrum_to_rgb(orange, 5, 597, 603, rgb);
    assert_true(rgb[0] > 10 * rgb[1] && rgb[1] > rgb[2] && rgb[2] > -1e-12);
    icg_spectrum_to_rgb(orange, 5, 527, 533, rgb);
    assert_true(rgb[1] > rgb[0] && rgb[1] > rgb[2]);
}

static void resampling_keeps_the_integral(void **state)
{
    (void)state;
    double src[37], dst[24];
    double integral = 0;
    for (int i = 0; i < 37; i++) {
        src[i] = 0.3 + 0.7 * sin(0.4 * i) * sin(0.4 * i);
        integral += src[i] * 300.0 / 37;
    }
    icg_spectrum_resample(src, 37, 400, 700, dst, 24, 780, 380);
    double after = 0;
    for (int j = 0; j < 24; j++)
        after += dst[j] * 400.0 / 24;
    assert_float_equal(after, integral, 1e-9);
    assert_float_equal(dst[0], 0, 1e-12); /* 780..763 nm: nothing there */
    assert_float_equal(dst[23], 0, 1e-12);
    /* a source wider than the destination keeps what falls inside: 1 over 300..900 */
    double ones[6] = {1, 1, 1, 1, 1, 1};
    icg_spectrum_resample(ones, 6, 900, 300, dst, 24, 780, 380);
    for (int j = 0; j < 24; j++)
        assert_float_equal(dst[j], 1, 1e-12);
    /* the same bands give the same values, in either order */
    double back[37];
    icg_spectrum_resample(src, 37, 400, 700, back, 37, 700, 400);
    for (int i = 0; i < 37; i++)
        assert_float_equal(back[i], src[36 - i], 1e-12);
}

static void three_bands_are_red_green_blue(void **state)
{
    (void)state;
    double v[3] = {0.2, 0.5, 0.7}, rgb[3];
    icg_spectrum_to_rgb(v, 3, 780, 380, rgb);
    assert_rgb(rgb, 0.2, 0.5, 0.7, 0);
}

static void out_of_gamut_colours_go_toward_their_grey(void **state)
{
    (void)state;
    double rgb[3];
    icg_xyz_to_rgb((double[]){1, 1, 1}, rgb);
    assert_rgb(rgb, 1, 1, 1, 1e-12);
    icg_xyz_to_rgb((double[]){0.1, 0.6, 0.1}, rgb); /* a green beyond the primaries */
    double lo = fmin(rgb[0], fmin(rgb[1], rgb[2]));
    assert_float_equal(lo, 0, 1e-12);
    assert_true(rgb[1] > 0.6);
    icg_xyz_to_rgb((double[]){0.1, -0.1, 0.1}, rgb);
    assert_rgb(rgb, 0, 0, 0, 0);
}

static void what_radiance_rgb_sees(void **state)
{
    (void)state;
    assert_true(icg_spectrum_visible(380, 780));
    assert_true(icg_spectrum_visible(900, 779));
    assert_true(icg_spectrum_visible(500, 510));
    assert_false(icg_spectrum_visible(300, 380));
    assert_false(icg_spectrum_visible(780, 1000));
    assert_false(icg_spectrum_visible(NAN, 500));
}

static void the_vector_along_the_last_dimension_is_what_values_give(void **state)
{
    (void)state;
    char path[256];
    snprintf(path, sizeof path, "/tmp/icgrid-test-spectrum-%ld.dat", (long)getpid());
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs("2\n0 1 3\n400 700 4\n1 2 3 4\n5 6 7 8\n9 10 11 14\n", fp);
    fclose(fp);
    icg_data *d = NULL;
    icg_error err;
    if (icg_data_load(path, &d, &err))
        fail_msg("%s", err.message);
    unlink(path);
    double vec[4];
    for (double x = -0.7; x < 1.8; x += 0.3) {
        icg_data_vector(d, &x, vec);
        for (int i = 0; i < 4; i++) {
            double pt[2] = {x, 400 + 100 * i};
            assert_float_equal(vec[i], icg_data_value(d, pt), 1e-9);
        }
    }
    icg_data_free(d);
}

/* ---- hyperspectral pictures ---- */

static void write_hsr(char *path, size_t size, const char *header, const unsigned char *pixels, size_t bytes)
{
    snprintf(path, size, "/tmp/icgrid-test-%ld.hsr", (long)getpid());
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    fputs(header, fp);
    fwrite(pixels, 1, bytes, fp);
    fclose(fp);
}

/* 3 columns x 2 rows of 4 bands: pixel (x, y from the top) has mantissas
 * 10x + 100y + k with exponent 136 (2^0): value m + 0.5. */
static void a_picture_of_four_bands(unsigned char px[2 * 3 * 5])
{
    for (int y = 0; y < 2; y++)
        for (int x = 0; x < 3; x++) {
            unsigned char *p = px + (y * 3 + x) * 5;
            for (int k = 0; k < 4; k++)
                p[k] = (unsigned char)(10 * x + 100 * y + k);
            p[4] = 136;
        }
    px[4] = 0; /* the top left pixel is black: exponent 0 */
}

static const char good_header[] = "#?RADIANCE\nNCOMP=4\nWAVELENGTH_SPLITS= 780 588 480 380\n"
                                  "FORMAT=Radiance_spectra\n\n-Y 2 +X 3\n";

static void a_hyperspectral_picture_is_a_grid_of_rows_columns_and_bands(void **state)
{
    (void)state;
    unsigned char px[30];
    a_picture_of_four_bands(px);
    char path[256];
    write_hsr(path, sizeof path, good_header, px, sizeof px);
    icg_data *d = NULL;
    icg_error err;
    double wl[2];
    if (icg_hyperspectral_load(path, &d, wl, &err))
        fail_msg("%s", err.message);
    unlink(path);
    assert_int_equal(d->dims, 3);
    assert_int_equal(d->dim[0].count, 2); /* rows, from the bottom */
    assert_int_equal(d->dim[1].count, 3);
    assert_int_equal(d->dim[2].count, 4);
    assert_float_equal(wl[0], 780, 0);
    assert_float_equal(wl[1], 380, 0);
    assert_float_equal(d->dim[0].size, 1, 1e-12); /* wider than high: rows span 0..1 */
    assert_float_equal(d->dim[1].size, 1.5, 1e-12);
    assert_float_equal(d->dim[2].origin, 730, 1e-12); /* band centres from the longest */
    assert_float_equal(d->dim[2].origin + d->dim[2].size, 430, 1e-12);
    /* row 0 is the file's second (bottom) row: mantissas 100 + 10x + k */
    assert_float_equal(d->values[(0 * 3 + 2) * 4 + 1], 121.5, 1e-6);
    assert_float_equal(d->values[(1 * 3 + 1) * 4 + 3], 13.5, 1e-6);
    assert_float_equal(d->values[(1 * 3 + 0) * 4 + 2], 0, 0);
    double vec[4], pt[2] = {0, 1.5};
    icg_data_vector(d, pt, vec);
    assert_float_equal(vec[0], 120.5, 1e-6);
    icg_data_free(d);
}

static void expect_hsr_error(const char *header, size_t bytes, const char *message)
{
    unsigned char px[30];
    a_picture_of_four_bands(px);
    char path[256];
    write_hsr(path, sizeof path, header, px, bytes);
    icg_data *d = NULL;
    icg_error err;
    double wl[2];
    assert_int_equal(icg_hyperspectral_load(path, &d, wl, &err), ICG_ERR_INPUT);
    assert_null(d);
    unlink(path);
    if (!strstr(err.message, message))
        fail_msg("expected '%s' in '%s'", message, err.message);
}

static void bad_hyperspectral_pictures_say_what_is_wrong(void **state)
{
    (void)state;
    expect_hsr_error("P6\n3 2\n255\n", 30, ".hsr:1: not a Radiance picture");
    expect_hsr_error("#?RADIANCE\nNCOMP=4\nWAVELENGTH_SPLITS= 780 588 480 380\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 3\n",
                     30, ".hsr:4: FORMAT=32-bit_rle_rgbe: a hyperspectral picture is FORMAT=Radiance_spectra");
    expect_hsr_error("#?RADIANCE\nNCOMP=3\nWAVELENGTH_SPLITS= 780 588 480 380\nFORMAT=Radiance_spectra\n\n-Y 2 +X 3\n",
                     30, ".hsr:2: NCOMP=3: a hyperspectral picture has 4 to 24 bands");
    expect_hsr_error("#?RADIANCE\nNCOMP=4\nFORMAT=Radiance_spectra\n\n-Y 2 +X 3\n", 30, "no WAVELENGTH_SPLITS=");
    expect_hsr_error("#?RADIANCE\nWAVELENGTH_SPLITS= 780 588 480 380\nFORMAT=Radiance_spectra\n\n-Y 2 +X 3\n", 30,
                     "no NCOMP=");
    expect_hsr_error("#?RADIANCE\nNCOMP=4\nWAVELENGTH_SPLITS= 380 480 588 780\nFORMAT=Radiance_spectra\n\n", 30,
                     ".hsr:3: WAVELENGTH_SPLITS= 380 480 588 780: the wavelengths run from the longest");
    expect_hsr_error("#?RADIANCE\nNCOMP=4\nWAVELENGTH_SPLITS= 780 588 480 380\nFORMAT=Radiance_spectra\n\n+X 3 -Y 2\n",
                     30, ".hsr:6: expected the resolution \"-Y rows +X columns\"");
    expect_hsr_error("#?RADIANCE\nNCOMP=4\nWAVELENGTH_SPLITS= 780 588 480 380\nFORMAT=Radiance_spectra\n\n-Y 1 +X 3\n",
                     30, "a picture for specpict has 2 x 2");
    expect_hsr_error(good_header, 29, "the file ends after 1 of its 2 rows of pixels");
    expect_hsr_error("#?RADIANCE\nNCOMP=4\n", 0, ".hsr:3: the file ends in its header");
    icg_data *d = NULL;
    icg_error err;
    double wl[2];
    assert_int_equal(icg_hyperspectral_load("/nonexistent/x.hsr", &d, wl, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "cannot open hyperspectral picture"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(an_equal_energy_spectrum_of_one_is_white),
        cmocka_unit_test(a_narrow_band_at_450_nm_is_blue),
        cmocka_unit_test(resampling_keeps_the_integral),
        cmocka_unit_test(three_bands_are_red_green_blue),
        cmocka_unit_test(out_of_gamut_colours_go_toward_their_grey),
        cmocka_unit_test(what_radiance_rgb_sees),
        cmocka_unit_test(the_vector_along_the_last_dimension_is_what_values_give),
        cmocka_unit_test(a_hyperspectral_picture_is_a_grid_of_rows_columns_and_bands),
        cmocka_unit_test(bad_hyperspectral_pictures_say_what_is_wrong),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
