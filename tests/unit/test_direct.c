/* Direct light (src/render/direct.c): converged soft shadows, the same for a
 * point whichever view sees it, glass traced both ways, lamps seen in a
 * planar mirror (virtual sources, render/virtual.c) with their shadows. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "render/render.h"
#include "scene_fixture.h"

static double mean_luminance(const icg_image *img)
{
    double sum = 0;
    for (int i = 0; i < img->width * img->height; i++)
        sum += icg_luminance(img->rgb + 3 * i);
    return sum / (img->width * img->height);
}

/* The mean luminance of a size x size render from vp towards vd, -ab 0. */
static double render_view(icg_scene *scene, const double vp[3], const double vd[3], double fov, int size,
                          const icg_render_options *base)
{
    icg_view v;
    icg_view_default(&v);
    double vu[3] = {0, 0, 1};
    memcpy(v.vp, vp, sizeof v.vp);
    memcpy(v.vd, vd, sizeof v.vd);
    memcpy(v.vu, vu, sizeof v.vu);
    v.vh = v.vv = fov;
    icg_error err;
    assert_int_equal(icg_view_setup(&v, &err), ICG_OK);
    icg_render_options opt = *base;
    opt.quiet = true;
    icg_image img;
    assert_int_equal(icg_render_frame(scene, &v, size, size, &opt, &img, NULL, &err), ICG_OK);
    double m = mean_luminance(&img);
    icg_image_free(&img);
    return m;
}

/* Irradiance at distance c under the corner of a parallel a x b rectangle of
 * radiance L: pi L times the form factor of a differential area to it. */
static double corner_irradiance(double L, double a, double b, double c)
{
    double x = a / c, y = b / c;
    return L / 2 * (x / sqrt(1 + x * x) * atan(y / sqrt(1 + x * x)) + y / sqrt(1 + y * y) * atan(x / sqrt(1 + y * y)));
}

/* A 1 m square lamp 1 m over the floor; an opaque sheet halfway up covers
 * x < 0, so from the point under the lamp's middle it hides exactly the
 * lamp's x < 0 half: half the irradiance, in the middle of a penumbra
 * 1 m wide. With the pieces' fixed positions (multi-jittered, or their
 * centres with -dj 0) the answer is right to a fraction of a percent at one
 * sample a pixel, not a noisy estimate of it. */
static const char *half_covered =
    "void plastic ground 0 0 5 .5 .5 .5 0 0\n"
    "void plastic sheet 0 0 5 .5 .5 .5 0 0\n"
    "void light lamp 0 0 3 10 10 10\n"
    "lamp polygon panel 0 0 12 -.5 -.5 1 -.5 .5 1 .5 .5 1 .5 -.5 1\n"
    "sheet polygon cover 0 0 12 -10 -10 .5 0 -10 .5 0 10 .5 -10 10 .5\n"
    "ground polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n";

static void a_lamp_half_hidden_gives_half_its_light_at_one_sample(void **state)
{
    (void)state;
    icg_scene *scene;
    icg_error err;
    assert_int_equal(fixture_load(half_covered, &scene, &err), ICG_OK);
    double expect = 0.5 / M_PI * 4 * corner_irradiance(10, 0.5, 0.5, 1) / 2;
    /* a 0.2-degree view from under the sheet's edge: about 1 cm of floor */
    double vp[3] = {3, 0, 0.2}, vd[3] = {-3, 0, -0.2};
    icg_render_options opt;
    icg_render_options_default(&opt);
    assert_float_equal(render_view(scene, vp, vd, 0.2, 8, &opt), expect, 0.01 * expect);
    opt.source_jitter = 0; /* rpict's piece centres: 8 of 16 columns hidden */
    assert_float_equal(render_view(scene, vp, vd, 0.2, 8, &opt), expect, 0.01 * expect);
    icg_scene_free(scene);
}

/* Two cameras far apart look at the same point of a penumbra: it gets the
 * same light (a frame-to-frame change of view does not change its shading),
 * because the positions on the lamp are fixed, not drawn per pixel. */
static void a_point_in_a_penumbra_is_shaded_alike_from_two_views(void **state)
{
    (void)state;
    icg_scene *scene;
    icg_error err;
    assert_int_equal(fixture_load(half_covered, &scene, &err), ICG_OK);
    icg_render_options opt;
    icg_render_options_default(&opt);
    /* the point (0.2, 0, 0): a third of the way across the penumbra */
    double a_vp[3] = {3, 0, 0.2}, a_vd[3] = {-2.8, 0, -0.2};
    double b_vp[3] = {0.2, 3, 0.25}, b_vd[3] = {0, -3, -0.25};
    double a = render_view(scene, a_vp, a_vd, 0.01, 1, &opt), b = render_view(scene, b_vp, b_vd, 0.01, 1, &opt);
    assert_true(a > 0);
    assert_float_equal(a, b, 1e-3 * a);
    icg_scene_free(scene);
}

/* A lit wall seen through a clear pane: both the transmitted and the
 * reflected ray are traced (Radiance's glass), so one sample a pixel gives
 * the same image whatever the random streams are (one branch drawn at
 * random made every glass pixel either the wall or the reflection), and the
 * wall comes through dimmed by the pane's transmittance. */
static void glass_is_traced_both_ways_so_one_sample_has_no_noise(void **state)
{
    (void)state;
    const char *without =
        "void plastic wall 0 0 5 .6 .6 .6 0 0\n"
        "void light lamp 0 0 3 5 5 5\n"
        "lamp polygon panel 0 0 12 -1 -1 2 -1 1 2 1 1 2 1 -1 2\n"
        "wall polygon back 0 0 12 -5 5 -3 5 5 -3 5 5 3 -5 5 3\n"
        "wall polygon floor 0 0 12 -5 -5 -1 -5 5 -1 5 5 -1 5 -5 -1\n";
    char with[1024];
    snprintf(with, sizeof with, "%svoid glass pane 0 0 3 .96 .96 .96\n"
                                "pane polygon p 0 0 12 -3 2 -3 3 2 -3 3 2 3 -3 2 3\n", without);
    icg_scene *clear, *glazed;
    icg_error err;
    assert_int_equal(fixture_load(without, &clear, &err), ICG_OK);
    assert_int_equal(fixture_load(with, &glazed, &err), ICG_OK);
    double vp[3] = {0, -3, 0}, vd[3] = {0, 1, 0};
    icg_render_options opt;
    icg_render_options_default(&opt);
    double seed0 = render_view(glazed, vp, vd, 20, 8, &opt);
    opt.seed = 7; /* other streams (and other light positions, which agree where the wall is lit) */
    double seed7 = render_view(glazed, vp, vd, 20, 8, &opt);
    assert_float_equal(seed0, seed7, 1e-4 * seed0);
    opt.seed = 0;
    double lit = render_view(clear, vp, vd, 20, 8, &opt);
    /* about 88% comes through at normal incidence, 8% more is reflected */
    assert_true(seed0 > 0.8 * lit && seed0 < lit);
    icg_scene_free(clear);
    icg_scene_free(glazed);
}

/* A 1 m square lamp 1 m over a mirror floor shines down only; the ceiling,
 * 2 m up, sees it only in the mirror: the lamp's image 1 m under the floor,
 * 3 m below the ceiling, through the mirror's reflectance (Radiance's
 * virtual source, -dr). The point is at x = 3, where the lamp (|x| < 0.5)
 * does not stand in the way; an opaque strip can hide half the image on
 * either leg of the way (before the mirror, or between it and the lamp). */
static const char *lamp_over_mirror =
    "void plastic paint 0 0 5 .5 .5 .5 0 0\n"
    "void mirror silver 0 0 3 .9 .9 .9\n"
    "void light lamp 0 0 3 10 10 10\n"
    "lamp polygon panel 0 0 12 -.5 -.5 1 -.5 .5 1 .5 .5 1 .5 -.5 1\n"
    "silver polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n"
    "paint polygon ceiling 0 0 12 -10 -10 2 -10 10 2 10 10 2 10 -10 2\n";

/* Irradiance at the ceiling point (3, 0, 2) from the lamp's image, for the
 * part of it at x in [x0, 0.5]: differences of corner terms 3 m away. */
static double image_irradiance(double x0)
{
    return 2 * (corner_irradiance(10, 3 - x0, 0.5, 3) - corner_irradiance(10, 2.5, 0.5, 3));
}

static double ceiling_point(const char *extra, int relays, int *status)
{
    char text[2048];
    snprintf(text, sizeof text, "%s%s", lamp_over_mirror, extra);
    icg_scene *scene;
    icg_error err;
    if ((*status = fixture_load(text, &scene, &err)) != ICG_OK)
        return 0;
    icg_render_options opt;
    icg_render_options_default(&opt);
    opt.direct_relays = relays;
    double vp[3] = {3, -0.2, 1.8}, vd[3] = {0, 1, 1}; /* at 45 degrees onto (3, 0, 2) */
    double m = render_view(scene, vp, vd, 0.2, 4, &opt);
    icg_scene_free(scene);
    return m;
}

static void a_lamp_in_a_planar_mirror_lights_as_a_virtual_source(void **state)
{
    (void)state;
    int st;
    double expect = 0.9 * 0.5 / M_PI * image_irradiance(-0.5);
    assert_float_equal(ceiling_point("", 1, &st), expect, 0.01 * expect);
    assert_int_equal(st, ICG_OK);
    assert_float_equal(ceiling_point("", 0, &st), 0, 1e-9); /* -dr 0: no virtual sources, as in Radiance */
    /* the mirror turned over: its back does not relay */
    const char *flipped = "void plastic paint 0 0 5 .5 .5 .5 0 0\n"
                          "void mirror silver 0 0 3 .9 .9 .9\n"
                          "void light lamp 0 0 3 10 10 10\n"
                          "lamp polygon panel 0 0 12 -.5 -.5 1 -.5 .5 1 .5 .5 1 .5 -.5 1\n"
                          "silver polygon floor 0 0 12 -10 -10 0 -10 10 0 10 10 0 10 -10 0\n"
                          "paint polygon ceiling 0 0 12 -10 -10 2 -10 10 2 10 10 2 10 -10 2\n";
    icg_scene *scene;
    icg_error err;
    assert_int_equal(fixture_load(flipped, &scene, &err), ICG_OK);
    icg_render_options opt;
    icg_render_options_default(&opt);
    double vp[3] = {3, -0.2, 1.8}, vd[3] = {0, 1, 1}; /* at 45 degrees onto (3, 0, 2) */
    assert_float_equal(render_view(scene, vp, vd, 0.2, 4, &opt), 0, 1e-9);
    icg_scene_free(scene);
}

static void a_virtual_source_is_shadowed_on_both_legs_of_its_way(void **state)
{
    (void)state;
    int st;
    double expect = 0.9 * 0.5 / M_PI * image_irradiance(0);
    /* on the way down to the mirror: z = 1.5 at x 2.5 for the image's x = 0 */
    double down = ceiling_point("void plastic strip 0 0 5 .5 .5 .5 0 0\n"
                                "strip polygon s 0 0 12 2 -10 1.5 2 10 1.5 2.5 10 1.5 2.5 -10 1.5\n",
                                1, &st);
    assert_int_equal(st, ICG_OK);
    assert_float_equal(down, expect, 0.01 * expect);
    /* on the way up from the mirror to the lamp: z = 0.5 at x 0.5 */
    double up = ceiling_point("void plastic strip 0 0 5 .5 .5 .5 0 0\n"
                              "strip polygon s 0 0 12 -9 -10 .5 -9 10 .5 .5 10 .5 .5 -10 .5\n",
                              1, &st);
    assert_int_equal(st, ICG_OK);
    assert_float_equal(up, expect, 0.01 * expect);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_lamp_half_hidden_gives_half_its_light_at_one_sample),
        cmocka_unit_test(a_point_in_a_penumbra_is_shaded_alike_from_two_views),
        cmocka_unit_test(glass_is_traced_both_ways_so_one_sample_has_no_noise),
        cmocka_unit_test(a_lamp_in_a_planar_mirror_lights_as_a_virtual_source),
        cmocka_unit_test(a_virtual_source_is_shadowed_on_both_legs_of_its_way),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
