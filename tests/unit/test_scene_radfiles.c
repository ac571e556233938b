/* Radiance's binary scene files in a scene: an instance of a frozen octree
 * holds the same surfaces as the scene it was frozen from, moved by its
 * transform, with its materials kept apart from the scene's; a mesh (.rtm)
 * brings its triangles and (u, v). The files are tests/data/radfile/ (made
 * with Radiance 6.0: docs/RADFILE.md). */
#include <limits.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "scene/scene_internal.h"
#include "scene_fixture.h"

static char data[PATH_MAX];

static icg_scene *load_ok(const char *text)
{
    icg_scene *s = NULL;
    icg_error err;
    if (fixture_load(text, &s, &err))
        fail_msg("%s", err.message);
    return s;
}

static icg_scene *load_file(const char *path)
{
    icg_scene *s = NULL;
    icg_error err;
    const char *files[1] = {path};
    if (icg_scene_load(&s, files, 1, &err))
        fail_msg("%s", err.message);
    return s;
}

static void an_instance_holds_the_frozen_scene(void **state)
{
    (void)state;
    char path[PATH_MAX + 32], text[3 * PATH_MAX];
    snprintf(path, sizeof path, "%s/tiny.rad", data);
    icg_scene *direct = load_file(path);
    snprintf(text, sizeof text, "void instance copy 1 %s/tiny.octf 0 0\n", data);
    icg_scene *frozen = load_ok(text);
    assert_int_equal(frozen->triangle_count, direct->triangle_count);
    assert_int_equal(frozen->quadric_count, direct->quadric_count);
    assert_int_equal(frozen->distant_count, direct->distant_count);
    int lights_direct, lights_frozen;
    icg_scene_lights(direct, &lights_direct);
    icg_scene_lights(frozen, &lights_frozen);
    assert_int_equal(lights_frozen, lights_direct);
    icg_scene_free(direct);
    icg_scene_free(frozen);
}

static void an_instance_is_moved_by_its_transform_and_its_names_stay_its_own(void **state)
{
    (void)state;
    char text[3 * PATH_MAX];
    /* the scene's own `red` must not be the octree's red, nor the octree's the scene's */
    snprintf(text, sizeof text,
             "void plastic red 0 0 5 .1 .1 .9 0 0\n"
             "void instance here 1 %s/tiny.octf 0 0\n"
             "void instance there 5 %s/tiny.octf -t 100 0 0 0 0\n"
             "red sphere mine 0 0 4 0 0 -50 1\n",
             data, data);
    icg_scene *s = load_ok(text);
    float lo[3], hi[3];
    icg_scene_bounds(s, lo, hi);
    assert_true(hi[0] > 100);
    const icg_quadric *mine = &s->quadrics[s->quadric_count - 1];
    assert_float_equal(s->materials[mine->material].color[2], 0.9, 1e-6);
    icg_scene_free(s);
}

static void a_material_of_its_own_replaces_every_material_of_an_instance(void **state)
{
    (void)state;
    char text[3 * PATH_MAX];
    snprintf(text, sizeof text, "void plastic grey 0 0 5 .5 .5 .5 0 0\ngrey instance all_grey 1 %s/inner.octf 0 0\n",
             data);
    icg_scene *s = load_ok(text);
    int grey = icg_scene_find_material(s, "grey");
    for (size_t t = 0; t < s->triangle_count; t++)
        assert_int_equal(s->triangle_material[t], grey);
    for (size_t q = 0; q < s->quadric_count; q++)
        assert_int_equal(s->quadrics[q].material, grey);
    icg_scene_free(s);
}

static void a_mesh_brings_its_triangles_and_refuses_a_missing_file(void **state)
{
    (void)state;
    char text[3 * PATH_MAX];
    snprintf(text, sizeof text, "void plastic m 0 0 5 .5 .5 .5 0 0\nm mesh cube 1 %s/tiny.rtm 0 0\n", data);
    icg_scene *s = load_ok(text);
    assert_int_equal(s->triangle_count, 14);
    icg_scene_free(s);
    icg_error err;
    assert_int_equal(fixture_load("void plastic m 0 0 5 .5 .5 .5 0 0\nm mesh x 1 nowhere.rtm 0 0\n", &s, &err),
                     ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "cannot find 'nowhere.rtm'"));
}

int main(void)
{
    if (!realpath("tests/data/radfile", data)) {
        fprintf(stderr, "test_scene_radfiles: run from the repository's root (tests/data/radfile)\n");
        return 1;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(an_instance_holds_the_frozen_scene),
        cmocka_unit_test(an_instance_is_moved_by_its_transform_and_its_names_stay_its_own),
        cmocka_unit_test(a_material_of_its_own_replaces_every_material_of_an_instance),
        cmocka_unit_test(a_mesh_brings_its_triangles_and_refuses_a_missing_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
