/* Metrics on synthetic frames written by the test, with values exact in
 * half precision: B_t, BFM_t and the flicker index by hand over the whole
 * frame, a region, a mask and tiles; RMSE and PSNR of known images; frame
 * files sorted by number. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "eval/eval.h"

/* A 32x32 frame: grey `left` on x < 16, `right` on x >= 16 (R = G = B, so
 * the luminance is the value). */
static void write_frame(const char *path, float left, float right)
{
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_init(&img, 32, 32, &err), ICG_OK);
    for (int y = 0; y < 32; y++)
        for (int x = 0; x < 32; x++)
            for (int k = 0; k < 3; k++)
                img.rgb[3 * (y * 32 + x) + k] = x < 16 ? left : right;
    assert_int_equal(icg_image_write_exr(&img, path, &err), ICG_OK);
    icg_image_free(&img);
}

static char dir[64];
static char names[4][128];
static const char *files[4];
/* left half: 0.5, 0.75, 0.5, 0.25; right half: 1, 1, 1, 1 */
static const float left_values[4] = {0.5f, 0.75f, 0.5f, 0.25f};

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/icgrid-eval-%ld", (long)getpid());
    if (mkdir(dir, 0700) && access(dir, F_OK))
        return -1;
    for (int t = 0; t < 4; t++) {
        snprintf(names[t], sizeof names[t], "%s/frame_%04d.exr", dir, t);
        write_frame(names[t], left_values[t], 1.0f);
        files[t] = names[t];
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    for (int t = 0; t < 4; t++)
        unlink(names[t]);
    char mask[160];
    snprintf(mask, sizeof mask, "%s/mask.exr", dir);
    unlink(mask);
    rmdir(dir);
    return 0;
}

static void measure(const icg_flicker_options *opt, icg_flicker_series *s, double *bfm, icg_flicker_stats *st)
{
    icg_error err;
    if (icg_flicker_measure(files, 4, opt, s, &err))
        fail_msg("%s", err.message);
    assert_int_equal(icg_flicker_stats_compute(s, bfm, st, &err), ICG_OK);
}

static void whole_frame_brightness_and_bfm_by_hand(void **state)
{
    (void)state;
    icg_flicker_options opt = {false, {0, 0, 0, 0}, NULL, 16};
    icg_flicker_series s;
    double bfm[3];
    icg_flicker_stats st;
    measure(&opt, &s, bfm, &st);
    /* B_t = (left + 1) / 2: 0.75, 0.875, 0.75, 0.625 */
    const double b[4] = {0.75, 0.875, 0.75, 0.625};
    for (int t = 0; t < 4; t++)
        assert_float_equal(s.brightness[t], b[t], 1e-12);
    assert_float_equal(bfm[0], 0.125, 1e-12);
    assert_float_equal(bfm[1], 0.125, 1e-12);
    assert_float_equal(bfm[2], 0.125, 1e-12);
    assert_float_equal(st.bfm.mean, 0.125, 1e-12);
    assert_float_equal(st.mean_brightness, 0.75, 1e-12);
    /* 4 tiles of 16x16: the two left ones change 0.5 .75 .5 .25, the right
     * ones not. Second differences of the left tiles: |.5 - 1.5 + .5| = .5,
     * |.25 - 1 + .75| = 0; over 4 tiles x 2 frames: 0.5, 0, 0.5, 0, 0 x 4. */
    assert_int_equal(s.tiles_x * s.tiles_y, 4);
    assert_float_equal(st.index.mean, (0.5 + 0.5) / 8, 1e-12);
    assert_float_equal(st.index.max, 0.5, 1e-12);
    assert_float_equal(st.index_relative.mean, (1.0 / 8) / 0.75, 1e-12);
    /* tile BFM: left tiles 0.25 each step, right 0: mean 0.125 over 12 */
    assert_float_equal(st.tile_bfm.mean, 0.125, 1e-12);
    double *map;
    icg_error err;
    assert_int_equal(icg_flicker_tile_bfm(&s, &map, &err), ICG_OK);
    assert_float_equal(map[0], 0.25, 1e-12);
    assert_float_equal(map[1], 0, 1e-12);
    free(map);
    icg_flicker_series_free(&s);
}

static void region_and_mask_select_pixels(void **state)
{
    (void)state;
    /* the region x in [0, 8): only the left value */
    icg_flicker_options opt = {true, {0, 0, 8, 32}, NULL, 16};
    icg_flicker_series s;
    double bfm[3];
    icg_flicker_stats st;
    measure(&opt, &s, bfm, &st);
    for (int t = 0; t < 4; t++)
        assert_float_equal(s.brightness[t], left_values[t], 1e-12);
    assert_float_equal(bfm[0], 0.25, 1e-12);
    assert_int_equal(s.tile_pixels[0], 8 * 16);
    assert_int_equal(s.tile_pixels[1], 0);
    icg_flicker_series_free(&s);
    /* a mask that is white on the right half: constant brightness 1 */
    char mask[160];
    snprintf(mask, sizeof mask, "%s/mask.exr", dir);
    write_frame(mask, 0, 1);
    icg_flicker_options masked = {false, {0, 0, 0, 0}, mask, 8};
    measure(&masked, &s, bfm, &st);
    for (int t = 0; t < 4; t++)
        assert_float_equal(s.brightness[t], 1.0, 1e-12);
    assert_float_equal(st.bfm.max, 0, 0);
    assert_float_equal(st.index.max, 0, 0);
    assert_int_equal(s.tiles_x, 4);
    icg_flicker_series_free(&s);
    unlink(mask);
    /* a region outside the image */
    icg_flicker_options outside = {true, {0, 0, 33, 32}, NULL, 16};
    icg_error err;
    assert_int_equal(icg_flicker_measure(files, 4, &outside, &s, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "is not inside the 32x32 image"));
}

static void percentiles_interpolate_between_order_statistics(void **state)
{
    (void)state;
    double v[5] = {4, 1, 3, 0, 2};
    icg_summary s = icg_summarize(v, 5);
    assert_float_equal(s.mean, 2, 1e-12);
    assert_float_equal(s.max, 4, 0);
    assert_float_equal(s.p95, 3.8, 1e-12); /* position 0.95 * 4 = 3.8 */
}

static void frames_sort_by_the_number_in_their_names(void **state)
{
    (void)state;
    const char *list[4] = {"run2/frame_0010.exr", "run2/frame_0002.exr", "run2/frame_0100.exr", "run2/frame_0009.exr"};
    icg_error err;
    assert_int_equal(icg_frames_sort(list, 4, &err), ICG_OK);
    assert_string_equal(list[0], "run2/frame_0002.exr");
    assert_string_equal(list[1], "run2/frame_0009.exr");
    assert_string_equal(list[3], "run2/frame_0100.exr");
    const char *twice[2] = {"a/f1.exr", "b/f001.exr"};
    assert_int_equal(icg_frames_sort(twice, 2, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "are both frame 1"));
    /* a folder expands to its frames in order */
    char **found;
    int count;
    assert_int_equal(icg_frames_expand(dir, &found, &count, &err), ICG_OK);
    assert_int_equal(count, 4);
    assert_string_equal(found[2], names[2]);
    icg_frames_free(found, count);
}

static void differences_of_known_images(void **state)
{
    (void)state;
    icg_image a, b;
    icg_error err;
    assert_int_equal(icg_image_init(&a, 4, 1, &err), ICG_OK);
    assert_int_equal(icg_image_init(&b, 4, 1, &err), ICG_OK);
    const float va[4] = {1, 1, 1, 1}, vb[4] = {1, 1, 1, 3}; /* one pixel off by 2 */
    for (int i = 0; i < 4; i++)
        for (int k = 0; k < 3; k++)
            a.rgb[3 * i + k] = va[i], b.rgb[3 * i + k] = vb[i];
    icg_diff_result r;
    float map[4];
    assert_int_equal(icg_image_diff(&a, &b, NULL, 0, &r, map, &err), ICG_OK);
    assert_float_equal(r.rmse, 1.0, 1e-6);               /* sqrt(4 / 4) */
    assert_float_equal(r.relative_rmse, 1.0 / 1.5, 1e-6); /* mean of b: 1.5 */
    assert_float_equal(r.max_error, 2.0, 1e-6);
    assert_float_equal(r.psnr, 20 * log10(3.0), 1e-5);   /* peak 3 */
    assert_float_equal(map[3], 2.0f, 1e-6);
    icg_region left = {0, 0, 3, 1};
    assert_int_equal(icg_image_diff(&a, &b, &left, 0, &r, NULL, &err), ICG_OK);
    assert_float_equal(r.rmse, 0, 0);
    assert_true(isinf(r.psnr));
    icg_region bad = {2, 0, 2, 1};
    assert_int_equal(icg_image_diff(&a, &b, &bad, 0, &r, NULL, &err), ICG_ERR_INPUT);
    /* clamped at 1, the overexposed pixel agrees: what a display shows */
    assert_int_equal(icg_image_diff(&a, &b, NULL, 1, &r, NULL, &err), ICG_OK);
    assert_float_equal(r.rmse, 0, 0);
    assert_float_equal(r.mean_b, 1, 1e-6);
    icg_image_free(&a);
    icg_image_free(&b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(whole_frame_brightness_and_bfm_by_hand),
        cmocka_unit_test(region_and_mask_select_pixels),
        cmocka_unit_test(percentiles_interpolate_between_order_statistics),
        cmocka_unit_test(frames_sort_by_the_number_in_their_names),
        cmocka_unit_test(differences_of_known_images),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
