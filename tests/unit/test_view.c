/* Views: Radiance's view types, clipping, option parsing and view files
 * (src/render/view.c). The rays themselves are checked against vwrays,
 * pixel by pixel, in tests/integration/test_view_types.sh. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "render/render.h"
#include "scene_fixture.h"

/* Applies a line of view options onto *v; returns the status of the first
 * bad option or of the set-up. */
static icg_status parse(icg_view *v, const char *options, icg_error *err)
{
    char buf[512], *argv[64];
    int argc = 0;
    snprintf(buf, sizeof buf, "%s", options);
    for (char *t = strtok(buf, " "); t && argc < 64; t = strtok(NULL, " "))
        argv[argc++] = t;
    icg_view_default(v);
    for (int i = 0; i < argc; i++) {
        icg_status st;
        if (!icg_view_option(v, argc, argv, &i, err, &st))
            return icg_error_set(err, ICG_ERR_INPUT, "not a view option: %s", argv[i]);
        if (st)
            return st;
    }
    return icg_view_setup(v, err);
}

static icg_view view_of(const char *options)
{
    icg_view v;
    icg_error err;
    icg_status st = parse(&v, options, &err);
    if (st)
        fail_msg("%s: %s", options, err.message);
    return v;
}

static void assert_vec(const double *a, double x, double y, double z, double tol)
{
    assert_float_equal(a[0], x, tol);
    assert_float_equal(a[1], y, tol);
    assert_float_equal(a[2], z, tol);
}

static void every_view_type_looks_along_vd_at_the_centre(void **state)
{
    (void)state;
    const char *types[] = {"-vtv", "-vtl", "-vtc", "-vth", "-vta", "-vts"};
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++) {
        char opts[128];
        snprintf(opts, sizeof opts, "%s -vp 1 2 3 -vd 0 3 4 -vu 0 0 1 -vh 90 -vv 60", types[i]);
        icg_view v = view_of(opts);
        double org[3], dir[3], tmax;
        assert_true(icg_view_ray(&v, 0.5, 0.5, org, dir, &tmax));
        assert_vec(org, 1, 2, 3, 1e-12);
        assert_vec(dir, 0, 0.6, 0.8, 1e-12);
        assert_true(isinf(tmax));
    }
}

static void perspective_corner_ray_spans_half_the_fields_of_view(void **state)
{
    (void)state;
    icg_view v = view_of("-vtv -vd 0 1 0 -vu 0 0 1 -vh 90 -vv 90");
    double org[3], dir[3], tmax;
    /* top right: tan 45 degrees right and up */
    assert_true(icg_view_ray(&v, 1, 1, org, dir, &tmax));
    double s = 1 / sqrt(3.0);
    assert_vec(dir, s, s, s, 1e-12);
    /* -vs 0.5 shifts the image half a width: its left edge is the old centre */
    v = view_of("-vtv -vd 0 1 0 -vu 0 0 1 -vh 90 -vv 90 -vs 0.5");
    assert_true(icg_view_ray(&v, 0, 0.5, org, dir, &tmax));
    assert_vec(dir, 0, 1, 0, 1e-12);
}

static void parallel_rays_share_the_direction_and_spread_their_origins(void **state)
{
    (void)state;
    icg_view v = view_of("-vtl -vp 0 0 10 -vd 0 0 -1 -vu 0 1 0 -vh 4 -vv 2");
    double org[3], dir[3], tmax;
    assert_true(icg_view_ray(&v, 0, 0, org, dir, &tmax));
    assert_vec(dir, 0, 0, -1, 1e-12);
    /* right = vd x vu = (1, 0, 0): the bottom left corner is 2 left, 1 down */
    assert_vec(org, -2, -1, 10, 1e-12);
}

static void cylindrical_panorama_of_360_degrees_looks_back_at_its_edges(void **state)
{
    (void)state;
    icg_view v = view_of("-vtc -vd 0 1 0 -vu 0 0 1 -vh 360 -vv 90");
    double org[3], dir[3], tmax;
    assert_true(icg_view_ray(&v, 0, 0.5, org, dir, &tmax));
    assert_vec(dir, 0, -1, 0, 1e-12);
    assert_true(icg_view_ray(&v, 0.75, 0.5, org, dir, &tmax));
    assert_vec(dir, 1, 0, 0, 1e-12);
    /* vertically as a perspective view: the top edge 45 degrees up */
    assert_true(icg_view_ray(&v, 0.5, 1, org, dir, &tmax));
    assert_vec(dir, 0, M_SQRT1_2, M_SQRT1_2, 1e-12);
}

static void fisheye_edges_are_at_half_their_angles(void **state)
{
    (void)state;
    const char *types[] = {"-vth", "-vta", "-vts"};
    for (size_t i = 0; i < 3; i++) {
        char opts[128];
        snprintf(opts, sizeof opts, "%s -vd 0 1 0 -vu 0 0 1 -vh 180 -vv 180", types[i]);
        icg_view v = view_of(opts);
        double org[3], dir[3], tmax;
        assert_true(icg_view_ray(&v, 1, 0.5, org, dir, &tmax)); /* right edge: 90 degrees right */
        assert_vec(dir, 1, 0, 0, 1e-9);
        assert_true(icg_view_ray(&v, 0.5, 0, org, dir, &tmax)); /* bottom edge: straight down */
        assert_vec(dir, 0, 0, -1, 1e-9);
    }
    /* the angular fisheye is linear in angle: a quarter width is 45 degrees */
    icg_view v = view_of("-vta -vd 0 1 0 -vu 0 0 1 -vh 180 -vv 180");
    double org[3], dir[3], tmax;
    assert_true(icg_view_ray(&v, 0.75, 0.5, org, dir, &tmax));
    assert_vec(dir, M_SQRT1_2, M_SQRT1_2, 0, 1e-12);
}

static void fisheye_pixels_outside_the_circle_have_no_ray(void **state)
{
    (void)state;
    double org[3], dir[3], tmax;
    icg_view v = view_of("-vth -vh 180 -vv 180");
    assert_false(icg_view_ray(&v, 0.01, 0.01, org, dir, &tmax));
    assert_vec(dir, 0, 0, 0, 0);
    assert_true(icg_view_ray(&v, 0.2, 0.2, org, dir, &tmax)); /* inside: radius 0.42 of 0.5 */
    v = view_of("-vta -vh 360 -vv 360");
    assert_false(icg_view_ray(&v, 0.05, 0.95, org, dir, &tmax));
    assert_true(icg_view_ray(&v, 0.5, 0.01, org, dir, &tmax)); /* nearly straight behind */
    assert_true(dir[1] < -0.99);
    /* a planisphere has a ray everywhere; so do an angular fisheye's corners at 180 degrees */
    v = view_of("-vts -vh 180 -vv 180");
    assert_true(icg_view_ray(&v, 0, 0, org, dir, &tmax));
    v = view_of("-vta -vh 180 -vv 180");
    assert_true(icg_view_ray(&v, 0, 0, org, dir, &tmax));
    /* a shifted fisheye moves its circle */
    v = view_of("-vth -vh 180 -vv 180 -vs 0.5");
    assert_false(icg_view_ray(&v, 0.6, 0.5, org, dir, &tmax));
    assert_true(icg_view_ray(&v, 0.1, 0.5, org, dir, &tmax));
}

static void fore_clipping_moves_origins_forward_along_the_ray(void **state)
{
    (void)state;
    double org[3], dir[3], tmax;
    /* perspective: to the plane at -vo along the view direction */
    icg_view v = view_of("-vtv -vp 1 1 1 -vd 0 1 0 -vu 0 0 1 -vh 90 -vv 90 -vo 2");
    assert_true(icg_view_ray(&v, 1, 0.5, org, dir, &tmax));
    assert_vec(org, 3, 3, 1, 1e-12); /* the direction (1, 1, 0) before normalising, times 2 */
    assert_true(isinf(tmax));
    /* fisheyes: to the sphere of radius -vo */
    v = view_of("-vta -vp 1 1 1 -vd 0 1 0 -vu 0 0 1 -vh 180 -vv 180 -vo 0.5");
    assert_true(icg_view_ray(&v, 1, 0.5, org, dir, &tmax));
    assert_vec(org, 1.5, 1, 1, 1e-12);
    /* parallel: the image plane moves forward */
    v = view_of("-vtl -vp 0 0 0 -vd 0 1 0 -vh 2 -vv 2 -vo 3");
    assert_true(icg_view_ray(&v, 0.5, 0.5, org, dir, &tmax));
    assert_vec(org, 0, 3, 0, 1e-12);
}

static void aft_clipping_limits_the_distance_from_the_clipped_origin(void **state)
{
    (void)state;
    double org[3], dir[3], tmax;
    icg_view v = view_of("-vtv -vd 0 1 0 -vu 0 0 1 -vh 90 -vv 90 -vo 1 -va 5");
    assert_true(icg_view_ray(&v, 0.5, 0.5, org, dir, &tmax));
    assert_float_equal(tmax, 4, 1e-12);
    assert_true(icg_view_ray(&v, 1, 0.5, org, dir, &tmax)); /* a plane: farther off the axis */
    assert_float_equal(tmax, 4 * M_SQRT2, 1e-12);
    v = view_of("-vta -vh 180 -vv 180 -vo 1 -va 5");
    assert_true(icg_view_ray(&v, 1, 0.5, org, dir, &tmax)); /* a sphere */
    assert_float_equal(tmax, 4, 1e-12);
}

static void image_size_follows_the_aspect_of_each_type(void **state)
{
    (void)state;
    int w, h;
    icg_view v = view_of("-vta -vh 180 -vv 90");
    icg_view_image_size(&v, 100, 100, 1, &w, &h);
    assert_int_equal(w, 100);
    assert_int_equal(h, 50);
    v = view_of("-vtl -vh 2 -vv 6");
    icg_view_image_size(&v, 90, 90, 1, &w, &h);
    assert_int_equal(w, 30);
    assert_int_equal(h, 90);
    v = view_of("-vtc -vh 360 -vv 65"); /* 2 pi wide, 2 tan(32.5 degrees) high */
    icg_view_image_size(&v, 64, 48, 1, &w, &h);
    assert_int_equal(w, 64);
    assert_int_equal(h, 13);
    icg_view_image_size(&v, 64, 48, 0, &w, &h);
    assert_int_equal(w, 64);
    assert_int_equal(h, 48);
}

static void bad_view_options_say_what_is_wrong(void **state)
{
    (void)state;
    struct {
        const char *options, *message;
    } cases[] = {
        {"-vtq", "-vt: unknown view type 'q'; Radiance's are v l c h a s"},
        {"-vtp", "unknown view type 'p'"},
        {"-vtvv", "unknown view type 'vv'"},
        {"-vt", "-vt needs a view type letter"},
        {"-vp 1 2", "-vp needs 3 numbers"},
        {"-vo", "-vo needs 1 number"},
        {"-va far", "-va: 'far' is not a finite number"},
        {"-vx 1", "view option -vx is not supported"},
        {"-vtv -vh 180", "-vh 180 must be less than 180 degrees"},
        {"-vta -vh 400", "-vh 400 must be at most 360 degrees"},
        {"-vth -vv 181", "-vv 181 must be at most 180 degrees"},
        {"-vts -vh 360", "-vh 360 must be less than 360 degrees"},
        {"-vtc -vh 361", "-vh 361 must be at most 360 degrees"},
        {"-vtc -vv 180", "-vv 180 must be less than 180 degrees"},
        {"-vtl -vh 0", "-vh 0 must be greater than 0"},
        {"-vo -1", "clipping distances"},
        {"-vo 3 -va 2", "clipping distances"},
        {"-vd 0 0 0", "view direction -vd must not be zero"},
        {"-vu 0 1 0", "parallel to the view direction"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        icg_view v;
        icg_error err;
        icg_error_clear(&err);
        assert_int_equal(parse(&v, cases[i].options, &err), ICG_ERR_INPUT);
        if (!strstr(err.message, cases[i].message))
            fail_msg("%s: '%s' lacks '%s'", cases[i].options, err.message, cases[i].message);
    }
}

static void view_file_applies_every_line_in_order_like_rpict(void **state)
{
    (void)state;
    char path[256];
    fixture_write(path, sizeof path, "views.vf",
                  "# views\n"
                  "rpict -x 512 -vtv -vp 1 2 3 -vd 1 0 0 -ab 2 scene.oct\n"
                  "\n"
                  "/usr/local/bin/rvu -vh 60 -vf other.vf -vo 0.5\n"
                  "VIEW= -vta -vv 170\n"
                  "not a view -vp 9 9 9\n");
    icg_view v;
    icg_view_default(&v);
    icg_error err;
    int lines = 0;
    assert_int_equal(icg_view_file(&v, path, ICG_VIEW_ALL_LINES, &lines, &err), ICG_OK);
    assert_int_equal(lines, 3);
    assert_int_equal(v.type, ICG_VIEW_ANGULAR);
    assert_vec(v.vp, 1, 2, 3, 0);
    assert_vec(v.vd, 1, 0, 0, 0);
    assert_true(v.vh == 60 && v.vv == 170 && v.vo == 0.5);
    /* --frame: one line alone, on what was there */
    icg_view_default(&v);
    assert_int_equal(icg_view_file(&v, path, 1, NULL, &err), ICG_OK);
    assert_true(v.type == ICG_VIEW_PERSPECTIVE && v.vh == 60 && v.vp[0] == 0);
    assert_int_equal(icg_view_file(&v, path, 3, NULL, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "has 3 views, so there is no frame 3"));
    unlink(path);
}

static void view_file_of_a_picture_ends_with_its_header(void **state)
{
    (void)state;
    char path[256];
    fixture_write(path, sizeof path, "pic.hdr",
                  "#?RADIANCE\nrpict -vth -vp 0 0 1 -vh 180 -vv 180\nVIEW= -vs 0.1\nFORMAT=32-bit_rle_rgbe\n\n"
                  "-Y 2 +X 2\n\x02\x02\xff\xff binary -vp 5 5 5 \x01\n");
    icg_view v;
    icg_view_default(&v);
    icg_error err;
    assert_int_equal(icg_view_file(&v, path, ICG_VIEW_ALL_LINES, NULL, &err), ICG_OK);
    assert_int_equal(v.type, ICG_VIEW_HEMISPHERICAL);
    assert_true(v.vp[2] == 1 && v.vs == 0.1);
    unlink(path);
}

static void view_file_errors_name_the_line(void **state)
{
    (void)state;
    char path[256];
    icg_view v;
    icg_error err;
    fixture_write(path, sizeof path, "bad.vf", "-vtv -vp 0 0 0\n-vtq -vh 3\n");
    icg_view_default(&v);
    assert_int_equal(icg_view_file(&v, path, ICG_VIEW_ALL_LINES, NULL, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "bad.vf:2: -vt: unknown view type 'q'"));
    fixture_write(path, sizeof path, "bad.vf", "# nothing\nrpict -x 5\n");
    assert_int_equal(icg_view_file(&v, path, ICG_VIEW_ALL_LINES, NULL, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "has no views"));
    fixture_write(path, sizeof path, "bad.vf", "-vp 1 2 3 -x 5\n");
    assert_int_equal(icg_view_file(&v, path, ICG_VIEW_ALL_LINES, NULL, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "bad.vf:1: '-x' is not a view option"));
    unlink(path);
}

static void formatted_view_reads_back_the_same(void **state)
{
    (void)state;
    icg_view a = view_of("-vtc -vp 1 2 3 -vd 0 1 0.5 -vu 0 0 1 -vh 300 -vv 70 -vs 0.1 -vl -0.2 -vo 0.5 -va 20");
    char line[512];
    icg_view_format(&a, line, sizeof line);
    icg_view b;
    icg_error err;
    assert_int_equal(parse(&b, line, &err), ICG_OK);
    assert_int_equal(b.type, ICG_VIEW_CYLINDRICAL);
    assert_true(b.vh == 300 && b.vv == 70 && b.vs == 0.1 && b.vl == -0.2 && b.vo == 0.5 && b.va == 20);
    icg_view c = view_of("-vtv");
    icg_view_format(&c, line, sizeof line);
    assert_null(strstr(line, "-vo")); /* unclipped views write no clipping */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_view_type_looks_along_vd_at_the_centre),
        cmocka_unit_test(perspective_corner_ray_spans_half_the_fields_of_view),
        cmocka_unit_test(parallel_rays_share_the_direction_and_spread_their_origins),
        cmocka_unit_test(cylindrical_panorama_of_360_degrees_looks_back_at_its_edges),
        cmocka_unit_test(fisheye_edges_are_at_half_their_angles),
        cmocka_unit_test(fisheye_pixels_outside_the_circle_have_no_ray),
        cmocka_unit_test(fore_clipping_moves_origins_forward_along_the_ray),
        cmocka_unit_test(aft_clipping_limits_the_distance_from_the_clipped_origin),
        cmocka_unit_test(image_size_follows_the_aspect_of_each_type),
        cmocka_unit_test(bad_view_options_say_what_is_wrong),
        cmocka_unit_test(view_file_applies_every_line_in_order_like_rpict),
        cmocka_unit_test(view_file_of_a_picture_ends_with_its_header),
        cmocka_unit_test(view_file_errors_name_the_line),
        cmocka_unit_test(formatted_view_reads_back_the_same),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
