/* The scene subset: polygons (concave too), quadrics, !xform and !genbox,
 * lights, and the messages bad input gets. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "scene/scene_internal.h"
#include "scene_fixture.h"

static double triangle_area_sum(const icg_scene *s)
{
    double sum = 0;
    for (size_t t = 0; t < s->triangle_count; t++) {
        const float *a = s->vertices + 3 * s->triangles[3 * t], *b = s->vertices + 3 * s->triangles[3 * t + 1],
                    *c = s->vertices + 3 * s->triangles[3 * t + 2];
        double e1[3], e2[3];
        for (int k = 0; k < 3; k++)
            e1[k] = b[k] - a[k], e2[k] = c[k] - a[k];
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        sum += 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) * (n[2] >= 0 ? 1 : -1);
    }
    return sum;
}

static icg_scene *load_ok(const char *text)
{
    icg_scene *s = NULL;
    icg_error err;
    icg_status st = fixture_load(text, &s, &err);
    if (st)
        fail_msg("%s", err.message);
    return s;
}

static void concave_polygon_is_triangulated_without_changing_its_area_or_facing(void **state)
{
    (void)state;
    /* an L shape of area 3 and a U shape of area 7, both facing +z */
    icg_scene *s = load_ok("void plastic m 0 0 5 .5 .5 .5 0 0\n"
                           "m polygon L 0 0 18 0 0 0 2 0 0 2 1 0 1 1 0 1 2 0 0 2 0\n"
                           "m polygon U 0 0 24 10 0 0 13 0 0 13 3 0 12 3 0 12 1 0 11 1 0 11 3 0 10 3 0\n");
    assert_int_equal(s->triangle_count, 4 + 6);
    assert_float_equal(triangle_area_sum(s), 3.0 + 7.0, 1e-5);
    icg_scene_free(s);
}

static void ray_hits_each_quadric_at_its_surface(void **state)
{
    (void)state;
    icg_scene *s = load_ok("void plastic m 0 0 5 .5 .5 .5 0 0\n"
                           "m sphere ball 0 0 4 0 0 0 1\n"
                           "m cylinder can 0 0 7 10 0 -1 10 0 1 0.5\n"
                           "m cone hat 0 0 8 20 0 -1 20 0 1 1 0\n"
                           "m ring disc 0 0 8 30 0 0 0 -1 0 0.5 1\n");
    float dir[3] = {0, 1, 0};
    icg_hit hit;
    struct { float x, t; unsigned prim; } cases[] = {{0, 9, 0}, {10, 9.5f, 1}, {20, 9.5f, 2}, {30.75f, 10, 3}};
    for (int i = 0; i < 4; i++) {
        float org[3] = {cases[i].x, -10, 0};
        assert_true(icg_scene_intersect(s, org, dir, 0, INFINITY, &hit));
        assert_int_equal(hit.prim_id, cases[i].prim);
        assert_float_equal(hit.t, cases[i].t, 1e-4);
        assert_true(hit.front);
    }
    float hole[3] = {30, -10, 0}; /* through the ring's hole */
    assert_false(icg_scene_intersect(s, hole, dir, 0, INFINITY, &hit));
    icg_scene_free(s);
}

static void bubble_normals_point_inwards(void **state)
{
    (void)state;
    icg_scene *s = load_ok("void plastic m 0 0 5 .5 .5 .5 0 0\nm bubble b 0 0 4 0 0 0 2\n");
    float org[3] = {0, 0, 0}, dir[3] = {1, 0, 0};
    icg_hit hit;
    assert_true(icg_scene_intersect(s, org, dir, 0, INFINITY, &hit));
    assert_float_equal(hit.t, 2, 1e-5);
    assert_true(hit.front);
    assert_float_equal(hit.geo_normal[0], -1, 1e-5);
    icg_scene_free(s);
}

static void xform_moves_rotates_and_mirrors_included_files(void **state)
{
    (void)state;
    char inner[256];
    fixture_write(inner, sizeof inner, "inner.rad", "m polygon p 0 0 9 0 0 0 1 0 0 0 1 0\n");
    char text[1024];
    /* rotate 90 about z then translate: the triangle lands at x in [4, 5]; mirroring keeps it facing +z */
    snprintf(text, sizeof text,
             "void plastic m 0 0 5 .5 .5 .5 0 0\n"
             "!xform -rz 90 -t 5 0 0 %s\n"
             "!xform -mx -t 0 10 0 %s\n",
             strrchr(inner, '/') + 1, strrchr(inner, '/') + 1);
    icg_scene *s = load_ok(text);
    assert_int_equal(s->triangle_count, 2);
    float lo[3], hi[3];
    icg_scene_bounds(s, lo, hi);
    assert_float_equal(lo[0], -1, 1e-5);
    assert_float_equal(hi[0], 5, 1e-5);
    assert_float_equal(hi[1], 11, 1e-5);
    assert_float_equal(triangle_area_sum(s), 1.0, 1e-5); /* both face +z */
    icg_scene_free(s);
    unlink(inner);
}

static void genbox_makes_a_closed_box_facing_out_or_in(void **state)
{
    (void)state;
    icg_scene *s = load_ok("void plastic m 0 0 5 .5 .5 .5 0 0\n!genbox m box 1 2 3\n!genbox m room 1 2 3 -i\n");
    assert_int_equal(s->triangle_count, 24);
    float org[3] = {0.5f, 1, 1.5f}, dir[3] = {0, 0, 1};
    icg_hit hit;
    assert_true(icg_scene_intersect(s, org, dir, 0, INFINITY, &hit));
    assert_float_equal(hit.t, 1.5, 1e-5);
    assert_true(hit.geo_normal[2] * hit.geo_normal[2] > 0.99f);
    icg_scene_free(s);
}

static void light_polygons_and_sources_become_sampled_lights_glow_skies_do_not(void **state)
{
    (void)state;
    icg_scene *s = load_ok("void light lamp 0 0 3 1 1 1\nvoid glow sky 0 0 4 1 1 1 0\n"
                           "lamp polygon l 0 0 12 0 0 0 1 0 0 1 1 0 0 1 0\n"
                           "lamp source sun 0 0 4 0 0 1 0.5\nsky source dome 0 0 4 0 0 1 180\n");
    int lights;
    const icg_light *l = icg_scene_lights(s, &lights);
    assert_int_equal(lights, 2); /* the square (its two triangles as one) and the sun */
    assert_int_equal(l[0].kind, ICG_LIGHT_PARALLELOGRAM);
    assert_float_equal(l[0].area, 1, 1e-6);
    /* off the sun, rays see the sky's glow; towards it, the sun hides the sky
     * and is counted only where light sampling does not count it */
    float up[3] = {0, 0, 1}, off[3] = {0.6f, 0, 0.8f}, rgb[3];
    icg_scene_background(s, off, false, NULL, rgb);
    assert_float_equal(rgb[0], 1, 0);
    icg_scene_background(s, up, false, NULL, rgb);
    assert_float_equal(rgb[0], 0, 0);
    icg_scene_background(s, up, true, NULL, rgb);
    assert_float_equal(rgb[0], 1, 0);
    icg_scene_free(s);
}

/* A triangle that is not half of a parallelogram stays a triangle light,
 * cornered opposite its longest edge, and its pieces cover it uniformly. */
static void a_lone_triangle_is_a_light_cornered_opposite_its_longest_edge(void **state)
{
    (void)state;
    icg_scene *s = load_ok("void light lamp 0 0 3 1 1 1\n"
                           "lamp polygon t 0 0 9 0 0 1 2 0 1 0 1 1\n");
    int lights;
    const icg_light *l = icg_scene_lights(s, &lights);
    assert_int_equal(lights, 1);
    assert_int_equal(l[0].kind, ICG_LIGHT_TRIANGLE);
    assert_float_equal(l[0].corner[0], 0, 1e-6); /* opposite the 2.24 m edge from (2,0) to (0,1) */
    assert_float_equal(l[0].corner[1], 0, 1e-6);
    /* 8 x 8 pieces seen from its emitting side: every point inside, their mean the centroid */
    float above[3] = {0.5f, 0.3f, 2}, mean[3] = {0, 0, 0};
    for (int iv = 0; iv < 8; iv++)
        for (int iu = 0; iu < 8; iu++)
            for (int j = 0; j < 16; j++) { /* 4 x 4 offsets in each piece */
                icg_light_sample ls;
                float ju = (j % 4 + 0.5f) / 4, jv = (j / 4 + 0.5f) / 4;
                float u = icg_light_piece_uv(iu, ju, 8), v = icg_light_piece_uv(iv, jv, 8);
                assert_true(icg_light_sample_at(s, 0, above, u, v, &ls));
                assert_true(ls.pos[0] >= -1e-6f && ls.pos[1] >= -1e-6f && ls.pos[0] / 2 + ls.pos[1] <= 1 + 1e-6f);
                for (int k = 0; k < 3; k++)
                    mean[k] += ls.pos[k] / 1024;
            }
    assert_float_equal(mean[0], 2.0 / 3, 2e-3);
    assert_float_equal(mean[1], 1.0 / 3, 2e-3);
    icg_scene_free(s);
}

/* -ds: a light is cut so each piece's size over its distance is below ds,
 * side by side for planar lights (sides over the distance to the nearest
 * point); distant sources by their angle. */
static void source_subdivision_counts_pieces_by_size_over_distance(void **state)
{
    (void)state;
    icg_scene *s = load_ok("void light lamp 0 0 3 1 1 1\n"
                           "lamp polygon l 0 0 12 -.5 -.1 0 .5 -.1 0 .5 .1 0 -.5 .1 0\n"
                           "lamp source sun 0 0 4 0 0 1 0.5\n");
    int lights, ku, kv;
    icg_scene_lights(s, &lights);
    assert_int_equal(lights, 2);
    float far[3] = {0, 0, -10}, near[3] = {0, 0, -0.01f};
    icg_light_pieces(s, 0, far, 0.2f, 16, &ku, &kv); /* 1 m and 0.2 m sides at 10 m */
    assert_int_equal(ku * kv, 1);
    icg_light_pieces(s, 0, far, 0.02f, 16, &ku, &kv); /* 0.1 / 0.02, 0.02 / 0.02 */
    assert_int_equal(ku > kv ? ku : kv, 5);
    assert_int_equal(ku > kv ? kv : ku, 1);
    icg_light_pieces(s, 0, far, 0, 16, &ku, &kv); /* off */
    assert_int_equal(ku * kv, 1);
    icg_light_pieces(s, 0, near, 0.2f, 16, &ku, &kv); /* at 1 cm: as fine as allowed */
    assert_int_equal(ku, 16);
    assert_int_equal(kv, 16);
    icg_light_pieces(s, 1, far, 0.2f, 16, &ku, &kv); /* the sun: 0.0087 rad */
    assert_int_equal(ku * kv, 1);
    icg_light_pieces(s, 1, far, 0.001f, 8, &ku, &kv);
    assert_int_equal(ku, 8);
    icg_scene_free(s);
}

/* Lambert's formula against the known form factor of a square seen from
 * under its middle, and the horizon: a lamp half below the surface's plane
 * gives half of it. */
static void closed_form_irradiance_matches_the_form_factor_and_clips_at_the_horizon(void **state)
{
    (void)state;
    icg_scene *s = load_ok("void light lamp 0 0 3 1 1 1\n"
                           "lamp polygon l 0 0 12 -.5 -.5 1 -.5 .5 1 .5 .5 1 .5 -.5 1\n");
    float p[3] = {0, 0, 0}, up[3] = {0, 0, 1}, side[3] = {1, 0, 0};
    double psa;
    assert_true(icg_light_projected_solid_angle(s, 0, p, up, &psa));
    /* four corner rectangles of 0.5 x 0.5 at height 1 */
    double x = 0.5, y = 0.5;
    double corner = 0.5 * (x / sqrt(1 + x * x) * atan(y / sqrt(1 + x * x)) + y / sqrt(1 + y * y) * atan(x / sqrt(1 + y * y)));
    assert_float_equal(psa, 4 * corner, 1e-6);
    /* facing sideways, the lamp straddles the horizon: the +x half counts */
    double half;
    assert_true(icg_light_projected_solid_angle(s, 0, p, side, &half));
    assert_true(half > 0 && half < 4 * corner);
    float above[3] = {0, 0, 2}; /* behind the emitting side */
    assert_true(icg_light_projected_solid_angle(s, 0, above, up, &psa));
    assert_float_equal(psa, 0, 0);
    icg_scene_free(s);
}

static void several_files_share_one_name_space(void **state)
{
    (void)state;
    char a[256], b[256];
    fixture_write(a, sizeof a, "materials.rad", "void plastic m 0 0 5 .5 .5 .5 0 0\n");
    fixture_write(b, sizeof b, "geometry.rad", "m sphere s 0 0 4 0 0 0 1\n");
    const char *files[2] = {a, b};
    icg_scene *s;
    icg_error err;
    assert_int_equal(icg_scene_load(&s, files, 2, &err), ICG_OK);
    assert_int_equal(icg_scene_quadric_count(s), 1);
    icg_scene_free(s);
    unlink(a);
    unlink(b);
}

static void meshes_load_through_the_mesh_primitive_and_from_the_command_line(void **state)
{
    (void)state;
    char cwd[1024], text[2048];
    assert_non_null(getcwd(cwd, sizeof cwd));
    snprintf(text, sizeof text,
             "void plastic clay 0 0 5 .6 .5 .4 0 0\n"
             "clay mesh pot 5 %s/scenes/models/teapot.obj -s 2 -rx 90 0 0\n", cwd);
    icg_scene *s = load_ok(text);
    assert_int_equal(s->triangle_count, 6320);
    assert_int_equal(s->vertex_count, 3241); /* OBJ comes as a soup: its corners joined */
    for (size_t t = 0; t < s->triangle_count; t++)
        assert_int_equal(s->triangle_material[t], 0);
    icg_scene_free(s);

    char path[1100];
    snprintf(path, sizeof path, "%s/scenes/models/teapot.obj", cwd);
    const char *files[1] = {path};
    icg_error err;
    assert_int_equal(icg_scene_load(&s, files, 1, &err), ICG_OK);
    assert_int_equal(s->triangle_count, 6320);
    int count;
    const icg_material *m = icg_scene_materials(s, &count);
    assert_true(count >= 1 && m[s->triangle_material[0]].type == ICG_MAT_PLASTIC);
    icg_scene_free(s);
}

/* An indexed mesh (PLY) loads with its vertices as given: a square of 4 vertices
 * and 2 triangles (joining identical vertices is left to soups). */
static void indexed_meshes_keep_their_vertices(void **state)
{
    (void)state;
    char ply[] = "/tmp/icg_test_meshXXXXXX.ply";
    int fd = mkstemps(ply, 4);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
          "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
          "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n",
          f);
    fclose(f);
    char text[256];
    snprintf(text, sizeof text, "void plastic clay 0 0 5 .6 .5 .4 0 0\nclay mesh square 1 %s\n0\n0\n", ply);
    icg_scene *s = load_ok(text);
    assert_int_equal(s->triangle_count, 2);
    assert_int_equal(s->vertex_count, 4);
    icg_scene_free(s);
    unlink(ply);
}

static void expect_error(const char *text, const char *message)
{
    icg_scene *s = NULL;
    icg_error err;
    assert_int_equal(fixture_load(text, &s, &err), ICG_ERR_INPUT);
    assert_null(s);
    if (!strstr(err.message, message))
        fail_msg("expected '%s' in '%s'", message, err.message);
}

static void bad_input_is_reported_with_file_and_line(void **state)
{
    (void)state;
    expect_error("void plastic m 0 0 5 .5 .5 .5 0 0\n\nm polygon p 0 0 6 0 0 0 1 0 0\n",
                 "scene.rad:3: polygon p: polygon needs at least 3 vertices, got 2");
    expect_error("void plastic m 0 0 4 .5 .5 .5 0\n", "scene.rad:1: plastic m: needs 5 real arguments, got 4");
    expect_error("void plastik m 0 0 5 .5 .5 .5 0 0\n", "scene.rad:1: unknown type 'plastik'");
    expect_error("x sphere s 0 0 4 0 0 0 1\n", "scene.rad:1: sphere s: undefined modifier 'x'");
    expect_error("void plastic m 0 0 5 .5 nan .5 0 0\n", "is not finite");
    expect_error("void plastic m 0 0 5 .5 .5 .5 0 0\nm polygon p 0 0 9 0 0 0 1 1 1 2 2 2\n", "degenerate polygon");
    expect_error("void plastic m 0 0 5 .5 .5 .5 0 0\nm polygon p 0 0 12 0 0 0 1 0 0 1 1 0 0 1 1\n",
                 "non-planar polygon");
    expect_error("!obj2rad model.obj\n", "scene.rad:1: inline command '!obj2rad' is not built into icgrid");
    expect_error("!xform -t 1 2 3 nowhere.rad\n", "scene.rad:1: xform: cannot open");
    expect_error("void plastic m 0 0 5 .5 .5\n", "file ends inside a primitive");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(concave_polygon_is_triangulated_without_changing_its_area_or_facing),
        cmocka_unit_test(ray_hits_each_quadric_at_its_surface),
        cmocka_unit_test(bubble_normals_point_inwards),
        cmocka_unit_test(xform_moves_rotates_and_mirrors_included_files),
        cmocka_unit_test(genbox_makes_a_closed_box_facing_out_or_in),
        cmocka_unit_test(light_polygons_and_sources_become_sampled_lights_glow_skies_do_not),
        cmocka_unit_test(a_lone_triangle_is_a_light_cornered_opposite_its_longest_edge),
        cmocka_unit_test(source_subdivision_counts_pieces_by_size_over_distance),
        cmocka_unit_test(closed_form_irradiance_matches_the_form_factor_and_clips_at_the_horizon),
        cmocka_unit_test(several_files_share_one_name_space),
        cmocka_unit_test(meshes_load_through_the_mesh_primitive_and_from_the_command_line),
        cmocka_unit_test(indexed_meshes_keep_their_vertices),
        cmocka_unit_test(bad_input_is_reported_with_file_and_line),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
