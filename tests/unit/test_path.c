/* Camera paths on hand-checked cases: the ends are the key views exactly, the
 * speed is constant, directions turn without jumps, rotations turn evenly. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "render/render.h"

static icg_view key(double x, double y, double z, double dx, double dy, double dz)
{
    icg_view v;
    icg_view_default(&v);
    v.vp[0] = x, v.vp[1] = y, v.vp[2] = z;
    v.vd[0] = dx, v.vd[1] = dy, v.vd[2] = dz;
    return v;
}

static double distance(const icg_view *a, const icg_view *b)
{
    double d[3] = {b->vp[0] - a->vp[0], b->vp[1] - a->vp[1], b->vp[2] - a->vp[2]};
    return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

static double turn(const icg_view *a, const icg_view *b)
{
    double c = a->dir[0] * b->dir[0] + a->dir[1] * b->dir[1] + a->dir[2] * b->dir[2];
    return acos(c > 1 ? 1 : c);
}

static icg_view *make(const icg_view *keys, int n, int frames, double speed, int *count)
{
    icg_path_options opt = {frames, speed, 0};
    icg_view *out = NULL;
    icg_error err;
    icg_status st = icg_path_make(keys, n, &opt, &out, count, &err);
    if (st)
        fail_msg("%s", err.message);
    return out;
}

static void straight_line_is_cut_into_equal_steps_between_the_exact_ends(void **state)
{
    (void)state;
    icg_view keys[2] = {key(0, 0, 1.5, 1, 0, 0), key(10, 0, 1.5, 1, 0, 0)};
    int n;
    icg_view *f = make(keys, 2, 11, 0, &n);
    assert_int_equal(n, 11);
    for (int i = 0; i < n; i++) {
        assert_float_equal(f[i].vp[0], i, 1e-9);
        assert_float_equal(f[i].vp[1], 0, 1e-12);
        assert_float_equal(f[i].dir[0], 1, 1e-12);
    }
    free(f);
    /* --speed 0.25 on 10 m: 41 frames */
    f = make(keys, 2, 0, 0.25, &n);
    assert_int_equal(n, 41);
    assert_float_equal(f[1].vp[0], 0.25, 1e-9);
    free(f);
}

/* An L-shaped walk with a turn at the corner key, and a field of view that
 * zooms: constant speed within 1%, the ends exact, the path through the
 * corner key, and the direction's turning rate without jumps. */
static void curved_walk_has_constant_speed_and_smooth_directions(void **state)
{
    (void)state;
    icg_view keys[4] = {key(0, 0, 1.5, 1, 0, 0), key(4, 0, 1.5, 1, 1, 0), key(4, 4, 1.5, 0, 1, 0),
                        key(6, 8, 1.7, 0.3, 1, 0)};
    keys[3].vh = 30;
    int n;
    icg_view *f = make(keys, 4, 200, 0, &n);
    assert_int_equal(n, 200);
    assert_memory_equal(f[0].vp, keys[0].vp, sizeof keys[0].vp);
    assert_memory_equal(f[n - 1].vp, keys[3].vp, sizeof keys[3].vp);
    assert_float_equal(f[n - 1].vh, 30, 0);
    double lo = 1e30, hi = 0, near_corner = 1e30;
    for (int i = 0; i + 1 < n; i++) {
        double d = distance(&f[i], &f[i + 1]);
        lo = fmin(lo, d), hi = fmax(hi, d);
        near_corner = fmin(near_corner, distance(&f[i], &keys[2]));
    }
    assert_true(hi / lo < 1.01);
    assert_true(near_corner <= 0.5 * hi); /* it interpolates: the corner is on the path */
    /* the turning per frame changes gradually: no kink at the keys */
    double max_step = 0, max_jump = 0;
    for (int i = 0; i + 2 < n; i++) {
        double a = turn(&f[i], &f[i + 1]), b = turn(&f[i + 1], &f[i + 2]);
        max_step = fmax(max_step, fmax(a, b));
        max_jump = fmax(max_jump, fabs(a - b));
    }
    assert_true(max_step < 0.03);            /* radians per frame */
    assert_true(max_jump < 0.1 * max_step);
    free(f);
}

static void turning_in_place_turns_at_constant_angular_speed(void **state)
{
    (void)state;
    icg_view keys[5] = {key(1, 1, 1, 1, 0, 0), key(1, 1, 1, 0, 1, 0), key(1, 1, 1, -1, 0, 0),
                        key(1, 1, 1, 0, -1, 0), key(1, 1, 1, 1, 0, 0)};
    int n;
    icg_view *f = make(keys, 5, 121, 0, &n);
    double total = 0, lo = 1e30, hi = 0;
    for (int i = 0; i + 1 < n; i++) {
        assert_float_equal(distance(&f[i], &f[i + 1]), 0, 1e-12);
        double a = turn(&f[i], &f[i + 1]);
        total += a, lo = fmin(lo, a), hi = fmax(hi, a);
    }
    assert_float_equal(total, 2 * M_PI, 1e-3);
    assert_true(hi / lo < 1.01);
    free(f);
}

static void bad_key_views_are_refused_with_a_reason(void **state)
{
    (void)state;
    icg_view same[2] = {key(0, 0, 0, 1, 0, 0), key(0, 0, 0, 1, 0, 0)};
    icg_view back[2] = {key(0, 0, 0, 1, 0, 0), key(1, 0, 0, -1, 0, 0)};
    icg_view *out = NULL;
    int n;
    icg_error err;
    icg_path_options opt = {10, 0, 0};
    assert_int_equal(icg_path_make(same, 1, &opt, &out, &n, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "at least 2 key views"));
    assert_int_equal(icg_path_make(same, 2, &opt, &out, &n, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "same place"));
    assert_int_equal(icg_path_make(back, 2, &opt, &out, &n, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "turn by 180 degrees"));
    opt.frames = 1;
    assert_int_equal(icg_path_make(back, 2, &opt, &out, &n, &err), ICG_ERR_INPUT);
    assert_null(out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(straight_line_is_cut_into_equal_steps_between_the_exact_ends),
        cmocka_unit_test(curved_walk_has_constant_speed_and_smooth_directions),
        cmocka_unit_test(turning_in_place_turns_at_constant_angular_speed),
        cmocka_unit_test(bad_key_views_are_refused_with_a_reason),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
