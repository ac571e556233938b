/* Pass 1's choices on hand-made cases: the γ rule's keyframes (straight
 * line, pure rotation, standing still, N >= F, uneven travel) and the Sobol'
 * pixel order (every pixel once for many sizes, scrambled or not, and well
 * spread from the start). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "base/sobol.h"
#include "render/render.h"

static icg_view view_at(double x, double angle_deg)
{
    icg_view v;
    icg_view_default(&v);
    v.vp[0] = x;
    v.vd[0] = cos(angle_deg * M_PI / 180), v.vd[1] = sin(angle_deg * M_PI / 180), v.vd[2] = 0;
    return v;
}

static void expect_keyframes(const icg_view *frames, int count, int n, const int *want, int want_count)
{
    int picked[64], m = -1;
    icg_error err;
    assert_int_equal(icg_keyframes_select(frames, count, n, picked, &m, NULL, &err), ICG_OK);
    assert_int_equal(m, want_count);
    for (int i = 0; i < m; i++)
        assert_int_equal(picked[i], want[i]);
}

static void gamma_rule_on_hand_made_paths(void **state)
{
    (void)state;
    icg_view line[11], turn[11], still[11], uneven[6];
    for (int i = 0; i < 11; i++) {
        line[i] = view_at(i, 0);       /* 1 m a frame, no turning */
        turn[i] = view_at(0, 10 * i);  /* 10 degrees a frame, no travel */
        still[i] = view_at(2, 30);     /* nothing changes */
    }
    /* C_i = i/10 of T: targets 0.1, 0.3, ... 0.9 */
    const int odd[5] = {1, 3, 5, 7, 9};
    expect_keyframes(line, 11, 5, odd, 5);
    expect_keyframes(turn, 11, 5, odd, 5);
    /* all C_i = 0: every target ties, lower indices first, no frame twice */
    const int first[3] = {0, 1, 2};
    expect_keyframes(still, 11, 3, first, 3);
    /* N >= F: every frame */
    const int all[4] = {0, 1, 2, 3};
    expect_keyframes(line, 4, 4, all, 4);
    expect_keyframes(line, 4, 9, all, 4);
    /* travel 1, 1, 1, 1, 6: C = 0 .1 .2 .3 .4 1; N = 3: targets 1/6, 1/2, 5/6 */
    const double x[6] = {0, 1, 2, 3, 4, 10};
    for (int i = 0; i < 6; i++)
        uneven[i] = view_at(x[i], 0);
    const int spread[3] = {2, 4, 5};
    expect_keyframes(uneven, 6, 3, spread, 3);
    const int middle[1] = {4};
    expect_keyframes(uneven, 6, 1, middle, 1);
}

static void sobol_order_visits_every_pixel_once(void **state)
{
    (void)state;
    const int sizes[][2] = {{1, 1}, {1, 7}, {7, 5}, {16, 16}, {33, 17}, {160, 120}, {100, 1}};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++)
        for (uint64_t seed = 0; seed < 3; seed++) {
            int w = sizes[s][0], h = sizes[s][1];
            uint32_t *order;
            icg_error err;
            assert_int_equal(icg_sobol_pixel_order(w, h, seed * 12345, &order, &err), ICG_OK);
            unsigned char *seen = calloc((size_t)w * h, 1);
            for (int i = 0; i < w * h; i++) {
                assert_true(order[i] < (uint32_t)(w * h));
                assert_int_equal(seen[order[i]], 0);
                seen[order[i]] = 1;
            }
            free(seen);
            free(order);
        }
}

/* The first 16 pixels of a 16 x 16 image fall one into each 4 x 4 block,
 * scrambled or not: the net property that makes a stopped pass 1 cover the
 * whole frame evenly. Different seeds give different orders. */
static void sobol_order_is_spread_from_the_start(void **state)
{
    (void)state;
    uint32_t *a, *b;
    icg_error err;
    assert_int_equal(icg_sobol_pixel_order(16, 16, 0, &a, &err), ICG_OK);
    assert_int_equal(icg_sobol_pixel_order(16, 16, 99, &b, &err), ICG_OK);
    for (int k = 0; k < 2; k++) {
        const uint32_t *o = k ? b : a;
        int blocks[16] = {0};
        for (int i = 0; i < 16; i++)
            blocks[(o[i] / 16 / 4) * 4 + (o[i] % 16) / 4]++;
        for (int j = 0; j < 16; j++)
            assert_int_equal(blocks[j], 1);
    }
    assert_true(memcmp(a, b, 256 * sizeof *a) != 0);
    free(a);
    free(b);
    assert_int_equal(icg_sobol_pixel_order(0, 4, 0, &a, &err), ICG_ERR_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(gamma_rule_on_hand_made_paths),
        cmocka_unit_test(sobol_order_visits_every_pixel_once),
        cmocka_unit_test(sobol_order_is_spread_from_the_start),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
