/* Known answers of light transport: the furnace (every bounce of -ab) and a
 * Lambertian plane under a distant source. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "render/render.h"
#include "scene/scene_internal.h"
#include "scene_fixture.h"

static double mean_luminance(const icg_image *img)
{
    double sum = 0;
    for (int i = 0; i < img->width * img->height; i++)
        sum += icg_luminance(img->rgb + 3 * i);
    return sum / (img->width * img->height);
}

static double render_mean_ds(icg_scene *scene, const char *view_args, int bounces, int spp, float ds)
{
    icg_view view;
    icg_view_default(&view);
    char buf[512];
    snprintf(buf, sizeof buf, "%s", view_args);
    char *argv[64];
    int argc = 0;
    for (char *t = strtok(buf, " "); t; t = strtok(NULL, " "))
        argv[argc++] = t;
    icg_error err;
    icg_status st;
    for (int i = 0; i < argc; i++)
        assert_int_equal(icg_view_option(&view, argc, argv, &i, &err, &st), 1);
    assert_int_equal(icg_view_setup(&view, &err), ICG_OK);
    icg_render_options opt;
    icg_render_options_default(&opt);
    opt.ambient_bounces = bounces;
    opt.samples_per_pixel = spp;
    opt.source_subdivision = ds;
    opt.quiet = true;
    icg_image img;
    assert_int_equal(icg_render_frame(scene, &view, 16, 16, &opt, &img, NULL, &err), ICG_OK);
    double m = mean_luminance(&img);
    icg_image_free(&img);
    return m;
}

static double render_mean(icg_scene *scene, const char *view_args, int bounces, int spp)
{
    icg_render_options opt;
    icg_render_options_default(&opt);
    return render_mean_ds(scene, view_args, bounces, spp, opt.source_subdivision);
}

/* Inside a closed sphere of reflectance rho whose inner surface glows with
 * Le (not sampled as a light), every path sees Le + rho Le + ... + rho^k Le
 * after k bounces: the answer is exact, without Monte Carlo noise. */
static void furnace_gives_the_geometric_series_for_every_bounce_count(void **state)
{
    (void)state;
    icg_scene *scene;
    icg_error err;
    assert_int_equal(fixture_load("void plastic grey 0 0 5 .6 .6 .6 0 0\n"
                                  "grey bubble shell 0 0 4 0 0 0 10\n",
                                  &scene, &err),
                     ICG_OK);
    const double rho = 0.6, le = 2.0;
    for (int k = 0; k < 3; k++)
        scene->materials[0].emission[k] = (float)le;
    for (int bounces = 0; bounces <= 4; bounces++) {
        double expect = 0;
        for (int j = 0; j <= bounces; j++)
            expect += le * pow(rho, j);
        double got = render_mean(scene, "-vp 1 2 3 -vd 0.3 -1 0.2 -vu 0 0 1 -vh 90 -vv 90", bounces, 4);
        assert_float_equal(got, expect, 1e-4 * expect);
    }
    icg_scene_free(scene);
}

/* A plane of reflectance rho facing a distant source of radiance L and
 * angular radius a, its axis at angle t from the normal, has irradiance
 * E = L pi sin^2(a) cos(t) and radiance rho E / pi. */
static void lambertian_plane_under_a_distant_source_has_radiance_rho_e_over_pi(void **state)
{
    (void)state;
    const double rho = 0.5, L = 1000.0, angle_deg = 2.0;
    const double tilt[2] = {0.0, 60.0};
    for (int i = 0; i < 2; i++) {
        char text[512];
        double t = tilt[i] * M_PI / 180;
        snprintf(text, sizeof text,
                 "void plastic ground 0 0 5 %g %g %g 0 0\n"
                 "void light sun 0 0 3 %g %g %g\n"
                 "sun source s 0 0 4 %.9f 0 %.9f %g\n"
                 "ground polygon floor 0 0 12 -1000 -1000 0 1000 -1000 0 1000 1000 0 -1000 1000 0\n",
                 rho, rho, rho, L, L, L, sin(t), cos(t), angle_deg);
        icg_scene *scene;
        icg_error err;
        assert_int_equal(fixture_load(text, &scene, &err), ICG_OK);
        double a = angle_deg / 2 * M_PI / 180;
        double expect = rho * L * sin(a) * sin(a) * cos(t);
        double got = render_mean(scene, "-vp 0 0 5 -vd 0 0 -1 -vu 0 1 0 -vh 30 -vv 30", 0, 16);
        assert_float_equal(got, expect, 2e-3 * expect);
        icg_scene_free(scene);
    }
}

/* Irradiance at distance c under the corner of a parallel a x b rectangle of
 * radiance L: pi L times the form factor of a differential area to it. */
static double corner_irradiance(double L, double a, double b, double c)
{
    double x = a / c, y = b / c;
    return L / 2 * (x / sqrt(1 + x * x) * atan(y / sqrt(1 + x * x)) + y / sqrt(1 + y * y) * atan(x / sqrt(1 + y * y)));
}

/* A floor 0.25 m under the middle of a 1 m square lamp: the lamp fills most
 * of the sky, so it is cut into the most pieces. With and without source
 * subdivision the radiance is rho E / pi (E from the form factor of four
 * corner rectangles); subdivision only takes noise out. */
static void floor_under_a_near_lamp_is_right_with_and_without_source_subdivision(void **state)
{
    (void)state;
    const double rho = 0.5, L = 10.0, h = 0.25;
    char text[512];
    snprintf(text, sizeof text,
             "void plastic ground 0 0 5 %g %g %g 0 0\n"
             "void light lamp 0 0 3 %g %g %g\n"
             "lamp polygon panel 0 0 12 -.5 -.5 %g -.5 .5 %g .5 .5 %g .5 -.5 %g\n"
             "ground polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n",
             rho, rho, rho, L, L, L, h, h, h, h);
    icg_scene *scene;
    icg_error err;
    assert_int_equal(fixture_load(text, &scene, &err), ICG_OK);
    double expect = rho / M_PI * 4 * corner_irradiance(L, 0.5, 0.5, h);
    /* a 0.4-degree view from the side: about 2 mm of floor around the middle */
    const char *view = "-vp 2 0 0.2 -vd -1 0 -0.1 -vu 0 0 1 -vh 0.4 -vv 0.4";
    double plain = render_mean_ds(scene, view, 0, 64, 0);
    double cut = render_mean_ds(scene, view, 0, 16, 0.2f);
    assert_float_equal(plain, expect, 0.01 * expect);
    assert_float_equal(cut, expect, 0.01 * expect);
    icg_scene_free(scene);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(furnace_gives_the_geometric_series_for_every_bounce_count),
        cmocka_unit_test(lambertian_plane_under_a_distant_source_has_radiance_rho_e_over_pi),
        cmocka_unit_test(floor_under_a_near_lamp_is_right_with_and_without_source_subdivision),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
