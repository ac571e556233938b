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
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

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
    assert_int_equal(icg_scene_triangle_count(frozen), icg_scene_triangle_count(direct));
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
    for (int i = 0; i < s->instance_count; i++) /* placed: every slot is grey */
        for (int k = 0; k < s->prototypes[s->instances[i].prototype].slot_count; k++)
            assert_int_equal(s->instances[i].material[k], grey);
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
    assert_int_equal(icg_scene_triangle_count(s), 14);
    icg_scene_free(s);
    icg_error err;
    assert_int_equal(fixture_load("void plastic m 0 0 5 .5 .5 .5 0 0\nm mesh x 1 nowhere.rtm 0 0\n", &s, &err),
                     ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "cannot find 'nowhere.rtm'"));
}

/* Placements share their triangles: 100 meshes store theirs once; an
 * octree of a sphere only (inner.octf) has no triangles to share and its
 * spheres are copied. */
static void placements_share_their_triangles(void **state)
{
    (void)state;
    size_t len = 0, cap = 1 << 16;
    char *text = malloc(cap);
    assert_non_null(text);
    len += (size_t)snprintf(text + len, cap - len, "void plastic m 0 0 5 .5 .5 .5 0 0\n");
    for (int i = 0; i < 100; i++)
        len += (size_t)snprintf(text + len, cap - len,
                                "m mesh c%d 5 %s/tiny.rtm -t %d 0 0 0 0\nvoid instance o%d 5 %s/inner.octf -t %d 10 0 0 0\n",
                                i, data, 10 * i, i, data, 10 * i);
    icg_scene *s = load_ok(text);
    free(text);
    assert_int_equal(icg_scene_instance_count(s), 100);
    assert_int_equal(s->quadric_count, 100);
    size_t once = icg_scene_stored_triangle_count(s);
    assert_int_equal(icg_scene_triangle_count(s) - s->triangle_count, 100 * (once - s->triangle_count));
    icg_scene_free(s);
}

/* A ray finds a placed surface where its copy is, with the placement's
 * material and the normals turned with it, under a rotation, a mirroring
 * transform and xform -I. */
static void a_placed_surface_faces_as_its_copy_does(void **state)
{
    (void)state;
    char dir[] = "/tmp/icgrid-placed-XXXXXX", inner[sizeof dir + 16];
    assert_non_null(mkdtemp(dir));
    snprintf(inner, sizeof inner, "%s/inner.rad", dir);
    FILE *fp = fopen(inner, "w");
    assert_non_null(fp);
    fprintf(fp, "m mesh c 1 %s/tiny.rtm 0 0\n", data);
    fclose(fp);
    const char *xfs[] = {"-rx 30 -t 1 2 3", "-mz -t 0 0 1", "-I -s 2"};
    for (int k = 0; k < 3; k++) {
        char placed[sizeof inner + 128], copied[sizeof inner + 128];
        snprintf(placed, sizeof placed, "void plastic m 0 0 5 .5 .5 .5 0 0\n!xform %s %s\n", xfs[k], inner);
        /* a light material cannot be placed (the light table needs it in world space): a copy */
        snprintf(copied, sizeof copied, "void light m 0 0 3 1 1 1\n!xform %s %s\n", xfs[k], inner);
        icg_scene *a = load_ok(placed), *b = load_ok(copied);
        assert_int_equal(icg_scene_instance_count(a), 1);
        assert_int_equal(icg_scene_instance_count(b), 0);
        float lo[3], hi[3];
        icg_scene_bounds(b, lo, hi);
        int hits = 0;
        for (int i = 0; i < 64; i++) { /* rays from outside the copy's box, towards its middle */
            float th = 0.7f * (float)i, ph = 0.37f * (float)i, org[3];
            float d[3] = {cosf(th) * sinf(ph + 0.3f), sinf(th) * sinf(ph + 0.3f), cosf(ph + 0.3f)};
            for (int j = 0; j < 3; j++) {
                float mid = 0.5f * (lo[j] + hi[j]), size = hi[j] - lo[j] + 1;
                org[j] = mid - 4 * size * d[j] + 0.1f * size * sinf((float)(i + j));
            }
            icg_hit ha, hb;
            bool fa = icg_scene_intersect(a, org, d, 0, INFINITY, &ha), fb = icg_scene_intersect(b, org, d, 0, INFINITY, &hb);
            assert_int_equal(fa, fb);
            if (!fa)
                continue;
            hits++;
            assert_float_equal(ha.t, hb.t, 1e-4 * (1 + hb.t));
            for (int j = 0; j < 3; j++) {
                assert_float_equal(ha.geo_normal[j], hb.geo_normal[j], 1e-4);
                assert_float_equal(ha.shading_normal[j], hb.shading_normal[j], 1e-4);
            }
            assert_int_equal(ha.front, hb.front);
            assert_int_equal(ha.flat, hb.flat);
            assert_string_equal(a->materials[ha.material].name, "m");
        }
        assert_true(hits > 8);
        icg_scene_free(a);
        icg_scene_free(b);
    }
    remove(inner);
    rmdir(dir);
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
        cmocka_unit_test(placements_share_their_triangles),
        cmocka_unit_test(a_placed_surface_faces_as_its_copy_does),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
