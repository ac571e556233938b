/* The renderer: views sized as rpict sizes them, and images independent of
 * the number of threads. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "render/render.h"
#include "scene_fixture.h"

static void view_from(icg_view *v, double vh, double vv)
{
    icg_view_default(v);
    v->vh = vh;
    v->vv = vv;
    icg_error err;
    assert_int_equal(icg_view_setup(v, &err), ICG_OK);
}

static void image_size_shrinks_one_side_like_rpict(void **state)
{
    (void)state;
    icg_view v;
    int w, h;
    view_from(&v, 70, 52); /* DESIGN.md's example */
    icg_view_image_size(&v, 160, 120, 1, &w, &h);
    assert_int_equal(w, 160);
    assert_int_equal(h, 111);
    view_from(&v, 45, 45);
    icg_view_image_size(&v, 512, 256, 1, &w, &h);
    assert_int_equal(w, 256);
    assert_int_equal(h, 256);
    view_from(&v, 39.3, 39.3);
    icg_view_image_size(&v, 512, 512, 1, &w, &h);
    assert_int_equal(w, 512);
    assert_int_equal(h, 512);
}

static void pixel_aspect_zero_keeps_the_requested_size(void **state)
{
    (void)state;
    icg_view v;
    int w, h;
    view_from(&v, 70, 52);
    icg_view_image_size(&v, 160, 120, 0, &w, &h);
    assert_int_equal(w, 160);
    assert_int_equal(h, 120);
}

static void view_file_gives_the_requested_frame(void **state)
{
    (void)state;
    char path[256];
    fixture_write(path, sizeof path, "path.vf",
                  "# a camera path\nrpict -vtv -vp 0 0 0 -vd 1 0 0\n-vtv -vp 1 2 3 -vd 0 1 0 -vh 60\n");
    icg_view v;
    icg_view_default(&v);
    icg_error err;
    int frames;
    assert_int_equal(icg_view_file(&v, path, 1, &frames, &err), ICG_OK);
    assert_int_equal(frames, 2);
    assert_true(v.vp[0] == 1 && v.vp[1] == 2 && v.vp[2] == 3 && v.vh == 60);
    assert_int_equal(icg_view_file(&v, path, 2, NULL, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "no frame 2"));
    unlink(path);
}

static const char *room =
    "void plastic white 0 0 5 .7 .7 .7 0 0\n"
    "void metal gold 0 0 5 .9 .7 .3 .9 .1\n"
    "void glass pane 0 0 3 .9 .9 .9\n"
    "void light lamp 0 0 3 20 20 20\n"
    "!genbox white room 4 3 4 -i\n"
    "lamp polygon l 0 0 12 1.5 2.99 1.5  2.5 2.99 1.5  2.5 2.99 2.5  1.5 2.99 2.5\n"
    "gold sphere s 0 0 4 2 1 2 0.6\n"
    "pane polygon p 0 0 12 0.5 0 1 3.5 0 1 3.5 2.5 1 0.5 2.5 1\n";

static void render_room(icg_scene *scene, int threads, int spp, icg_image *img)
{
    icg_view v;
    icg_view_default(&v);
    double vp[3] = {2, 1.5, 0.2}, vd[3] = {0, 0, 1}, vu[3] = {0, 1, 0};
    memcpy(v.vp, vp, sizeof vp);
    memcpy(v.vd, vd, sizeof vd);
    memcpy(v.vu, vu, sizeof vu);
    v.vh = 80;
    v.vv = 60;
    icg_error err;
    assert_int_equal(icg_view_setup(&v, &err), ICG_OK);
    icg_render_options opt;
    icg_render_options_default(&opt);
    opt.ambient_bounces = 2;
    opt.samples_per_pixel = spp;
    opt.threads = threads;
    opt.quiet = true;
    opt.aovs = ICG_AOV_DEPTH | ICG_AOV_NORMAL | ICG_AOV_ALBEDO;
    assert_int_equal(icg_render_frame(scene, &v, 37, 29, &opt, img, NULL, &err), ICG_OK);
}

static void image_is_byte_identical_whatever_the_thread_count(void **state)
{
    (void)state;
    icg_scene *scene;
    icg_error err;
    assert_int_equal(fixture_load(room, &scene, &err), ICG_OK);
    icg_image a, b;
    render_room(scene, 1, 5, &a);
    for (int threads = 2; threads <= 3; threads++) {
        render_room(scene, threads, 5, &b);
        assert_memory_equal(a.rgb, b.rgb, sizeof(float) * 3 * 37 * 29);
        for (int l = 0; l < a.layer_count; l++)
            assert_memory_equal(a.layers[l].data, b.layers[l].data,
                                sizeof(float) * (size_t)a.layers[l].channels * 37 * 29);
        icg_image_free(&b);
    }
    icg_image_free(&a);
    icg_scene_free(scene);
}

static void every_pixel_is_finite_and_non_negative(void **state)
{
    (void)state;
    icg_scene *scene;
    icg_error err;
    assert_int_equal(fixture_load(room, &scene, &err), ICG_OK);
    icg_image img;
    render_room(scene, 2, 9, &img);
    double sum = 0;
    for (int i = 0; i < 3 * img.width * img.height; i++) {
        assert_true(isfinite(img.rgb[i]) && img.rgb[i] >= 0);
        sum += img.rgb[i];
    }
    assert_true(sum > 0);
    icg_image_free(&img);
    icg_scene_free(scene);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(image_size_shrinks_one_side_like_rpict),
        cmocka_unit_test(pixel_aspect_zero_keeps_the_requested_size),
        cmocka_unit_test(view_file_gives_the_requested_frame),
        cmocka_unit_test(image_is_byte_identical_whatever_the_thread_count),
        cmocka_unit_test(every_pixel_is_finite_and_non_negative),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
