/* Inline commands and the rest of the scene language's syntax: pipelines of
 * built-ins, xform's options in full, quoted words, alias, and programs run
 * only with --allow-commands (never through a shell). */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "scene/scene_internal.h"
#include "scene_fixture.h"

#define PLASTIC "void plastic m 0 0 5 .5 .5 .5 0 0\n"

static icg_status load_with(const char *text, bool allow, icg_scene **s, icg_error *err)
{
    char path[256];
    fixture_write(path, sizeof path, "commands.rad", text);
    const char *files[1] = {path};
    icg_scene_options o = {.allow_commands = allow};
    icg_status st = icg_scene_load_with(s, files, 1, &o, err);
    unlink(path);
    return st;
}

static icg_scene *load_ok(const char *text)
{
    icg_scene *s = NULL;
    icg_error err;
    if (load_with(text, false, &s, &err))
        fail_msg("%s", err.message);
    return s;
}

static void expect_error(const char *text, bool allow, const char *message)
{
    icg_scene *s = NULL;
    icg_error err;
    assert_int_equal(load_with(text, allow, &s, &err), ICG_ERR_INPUT);
    assert_null(s);
    if (!strstr(err.message, message))
        fail_msg("expected '%s' in '%s'", message, err.message);
}

static void a_generator_piped_into_xform_is_transformed_by_it(void **state)
{
    (void)state;
    icg_scene *s = load_ok(PLASTIC "!genbox m b 1 1 1 | xform -t -.5 -.5 -.5 -rz 90 -t 10 0 0\n");
    float lo[3], hi[3];
    icg_scene_bounds(s, lo, hi);
    assert_float_equal(lo[0], 9.5, 1e-5);
    assert_float_equal(hi[0], 10.5, 1e-5);
    assert_float_equal(lo[2], -0.5, 1e-5);
    icg_scene_free(s);
}

static void later_stages_apply_after_earlier_ones(void **state)
{
    (void)state;
    /* scale then move: a unit box becomes [2,4]; move then scale would give [4,6] */
    icg_scene *s = load_ok(PLASTIC "!genbox m b 1 1 1 | xform -s 2 | xform -t 2 0 0\n");
    float lo[3], hi[3];
    icg_scene_bounds(s, lo, hi);
    assert_float_equal(lo[0], 2, 1e-5);
    assert_float_equal(hi[0], 4, 1e-5);
    icg_scene_free(s);
}

static void xform_array_makes_copies_repeating_the_block_after_it(void **state)
{
    (void)state;
    /* four spheres at x = 1, turned by 0, 90, 180 and 270 degrees */
    icg_scene *s = load_ok(PLASTIC "!genbox m b .1 .1 .1 | xform -t 1 0 0 -a 4 -rz 90\n");
    assert_int_equal(s->triangle_count, 4 * 12);
    float lo[3], hi[3];
    icg_scene_bounds(s, lo, hi);
    assert_float_equal(lo[0], -1.1, 1e-5);
    assert_float_equal(hi[1], 1.1, 1e-5);
    icg_scene_free(s);
}

static void xform_i_repeats_a_block_of_options(void **state)
{
    (void)state;
    icg_scene *s = load_ok(PLASTIC "!genbox m b 1 1 1 | xform -i 3 -t 2 0 0 -i 1 -t 0 5 0\n");
    float lo[3];
    float hi[3];
    icg_scene_bounds(s, lo, hi);
    assert_float_equal(lo[0], 6, 1e-5);
    assert_float_equal(lo[1], 5, 1e-5);
    icg_scene_free(s);
}

static void xform_m_replaces_the_modifier_of_surfaces_and_the_outermost_wins(void **state)
{
    (void)state;
    char inner[256];
    fixture_write(inner, sizeof inner, "inner.rad", "x sphere ball 0 0 4 0 0 0 1\n");
    char text[1024];
    snprintf(text, sizeof text,
             PLASTIC "void metal gold 0 0 5 .8 .6 .3 .9 0\n"
                     "void plastic x 0 0 5 .1 .1 .1 0 0\n"
                     "!xform -m gold -t 5 0 0 %s\n",
             inner);
    icg_scene *s = load_ok(text);
    assert_int_equal(s->quadric_count, 1);
    assert_string_equal(s->materials[s->quadrics[0].material].name, "gold");
    icg_scene_free(s);
    unlink(inner);
}

static void xform_I_turns_surfaces_inside_out(void **state)
{
    (void)state;
    icg_scene *s = load_ok(PLASTIC "!genbox m b 1 1 1 | xform -I\n");
    float org[3] = {0.5f, 0.5f, 0.5f}, dir[3] = {0, 0, 1};
    icg_hit hit;
    assert_true(icg_scene_intersect(s, org, dir, 0, INFINITY, &hit));
    assert_true(hit.front); /* from inside the box its faces now face us */
    icg_scene_free(s);
}

static void negative_scale_mirrors_through_the_origin(void **state)
{
    (void)state;
    icg_scene *s = load_ok(PLASTIC "!genbox m b 1 1 1 | xform -s -2\n");
    float lo[3], hi[3];
    icg_scene_bounds(s, lo, hi);
    assert_float_equal(lo[0], -2, 1e-5);
    assert_float_equal(hi[0], 0, 1e-5);
    float org[3] = {-1, -1, 5}, dir[3] = {0, 0, -1};
    icg_hit hit;
    assert_true(icg_scene_intersect(s, org, dir, 0, INFINITY, &hit));
    assert_true(hit.front); /* mirrored, the box still faces out */
    icg_scene_free(s);
}

static void quoted_words_hold_spaces_in_commands_and_primitives(void **state)
{
    (void)state;
    char inner[256];
    fixture_write(inner, sizeof inner, "with space.rad", "m sphere 'a ball' 0 0 4 0 0 0 1\n");
    char text[1024];
    snprintf(text, sizeof text, PLASTIC "!xform -t 1 0 0 \"%s\"\n", inner);
    icg_scene *s = load_ok(text);
    assert_int_equal(s->quadric_count, 1);
    icg_scene_free(s);
    unlink(inner);
    expect_error(PLASTIC "m sphere 'open 0 0 4 0 0 0 1\n", false, "never closed");
}

static void alias_names_a_copy_of_a_material(void **state)
{
    (void)state;
    icg_scene *s = load_ok(PLASTIC "void alias other m\ninherit alias third other\n"
                                   "void plastic m 0 0 5 .9 .9 .9 0 0\nthird sphere s 0 0 4 0 0 0 1\n");
    /* the alias stands for m as it was when the alias was read */
    assert_float_equal(s->materials[s->quadrics[0].material].color[0], 0.5, 1e-6);
    icg_scene_free(s);
    expect_error("void alias a nosuch\n", false, "alias of 'nosuch', which is not a material defined before it");
}

/* RAYPATH set to pyradiance's lib/ (rayinit.cal, rev.cal, surf.cal); false without it. */
static bool use_radiance_lib(void)
{
    char pkg[900] = "";
    FILE *p = popen("python3 -c 'import os,pyradiance;print(os.path.dirname(pyradiance.__file__))' 2>/dev/null", "r");
    if (!p)
        return false;
    if (!fgets(pkg, sizeof pkg, p))
        pkg[0] = '\0';
    pclose(p);
    pkg[strcspn(pkg, "\n")] = '\0';
    if (!pkg[0])
        return false;
    char lib[1024];
    snprintf(lib, sizeof lib, ".:%s/lib", pkg);
    setenv("RAYPATH", lib, 1);
    return true;
}

static void genrev_smoothed_texture_ahead_of_its_material_is_read_as_radiance_does(void **state)
{
    (void)state;
    if (!use_radiance_lib())
        skip();
    /* Radiance's test suite: each piece is modified by a texfunc Phong whose
       modifier is the material, so it is shaded by striped with the texture */
    icg_scene *s = load_ok("void plastic striped 0 0 5 .6 .3 .2 0 0\n"
                           "!genrev striped torus \"sin(2*PI*t)\" \"2+cos(2*PI*t)\" 32 -s"
                           " | xform -ry 52 -s .2 -t -4 2.5 1.5\n");
    assert_int_equal(icg_scene_quadric_count(s), 32);
    int first = s->quadrics[0].material, last = s->quadrics[31].material;
    assert_true(first != last); /* a texture of its own for every piece */
    for (int k = 0; k < 32; k++) {
        const icg_material *m = &s->materials[s->quadrics[k].material];
        assert_string_equal(m->name, "Phong");
        assert_float_equal(m->color[0], 0.6, 1e-6); /* striped's reflectance */
        assert_true(m->pattern >= 0);
        assert_string_equal(s->patterns[m->pattern].name, "Phong");
        assert_int_equal(s->patterns[m->pattern].modifier, -1); /* striped's own chain: none */
    }
    icg_scene_free(s);
}

static void shell_syntax_is_refused_and_no_program_runs_unless_allowed(void **state)
{
    (void)state;
    expect_error("!genbox m b 1 1 1 > /tmp/x\n", false, "'>' in an inline command");
    expect_error("!genbox m b 1 1 1 |\n", false, "'|' at the end");
    expect_error("!cat /dev/null\n", false, "'!cat' is not built into icgrid");
    expect_error(PLASTIC "!genbox m b 1 1 1 | sort\n", true, "'sort' after a '|'");
}

static void allowed_programs_run_without_a_shell_and_their_output_is_read(void **state)
{
    (void)state;
    char inner[256];
    fixture_write(inner, sizeof inner, "program.rad", "m sphere s 0 0 4 0 0 0 1\n");
    char text[1024];
    /* with a shell, the ';' would run a second command; here it is cat's argument */
    snprintf(text, sizeof text, PLASTIC "!cat %s | xform -t 3 0 0\n", inner);
    icg_scene *s = NULL;
    icg_error err;
    assert_int_equal(load_with(text, true, &s, &err), ICG_OK);
    assert_float_equal(s->quadrics[0].p0[0], 3, 1e-6);
    icg_scene_free(s);
    snprintf(text, sizeof text, PLASTIC "!cat '%s;' \n", inner);
    expect_error(text, true, "'cat' failed with exit status 1");
    expect_error(PLASTIC "!no-such-program-here\n", true, "cannot run 'no-such-program-here'");
    unlink(inner);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_generator_piped_into_xform_is_transformed_by_it),
        cmocka_unit_test(genrev_smoothed_texture_ahead_of_its_material_is_read_as_radiance_does),
        cmocka_unit_test(later_stages_apply_after_earlier_ones),
        cmocka_unit_test(xform_array_makes_copies_repeating_the_block_after_it),
        cmocka_unit_test(xform_i_repeats_a_block_of_options),
        cmocka_unit_test(xform_m_replaces_the_modifier_of_surfaces_and_the_outermost_wins),
        cmocka_unit_test(xform_I_turns_surfaces_inside_out),
        cmocka_unit_test(negative_scale_mirrors_through_the_origin),
        cmocka_unit_test(quoted_words_hold_spaces_in_commands_and_primitives),
        cmocka_unit_test(alias_names_a_copy_of_a_material),
        cmocka_unit_test(shell_syntax_is_refused_and_no_program_runs_unless_allowed),
        cmocka_unit_test(allowed_programs_run_without_a_shell_and_their_output_is_read),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
