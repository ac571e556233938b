/* Text patterns: Radiance fonts (glyph polygons, holes, extents, bad
 * files), the layout of lines (uniform cells, squeezed and proportional
 * spacing, characters without glyph), the inside test on the plane the
 * motion vectors span, and the arguments. The fonts are small ones written
 * here, so the positions can be worked out by hand. */
#include <math.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "pattern/pattern.h"
#include "scratch_dir.h"

/* I: a bar from x 100 to 156, y 20 to 230; a space. Mean width 56. */
static const char *I_FONT = "# just an I\n32 0\n73 4  100 20  156 20  156 230  100 230\n";
/* and O: a ring (outer 36..220, inner 80..176 across), its hole joined by a slit */
static const char *IO_FONT = "32 0\n73 4 100 20 156 20 156 230 100 230\n"
                             "79 18  90 20  166 20  220 70  220 180  166 230  90 230  36 180  36 70  90 20\n"
                             "  100 60  80 80  80 170  100 190  156 190  176 170  176 80  156 60  100 60\n";

static char i_font[300], io_font[300];

static void write_file(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

static int setup(void **state)
{
    (void)state;
    if (scratch_make("text"))
        return -1;
    snprintf(i_font, sizeof i_font, "%s/i.fnt", dir);
    snprintf(io_font, sizeof io_font, "%s/io.fnt", dir);
    write_file(i_font, I_FONT);
    write_file(io_font, IO_FONT);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    return scratch_remove();
}

/* brighttext arguments: origin 0, R = +x, D = -y (one unit each), 1 and 0 */
static icg_text_args plain_args(int count, double spacing)
{
    double reals[12] = {0, 0, 0, 1, 0, 0, 0, -1, 0, 1, 0, spacing};
    icg_text_args a;
    icg_error err;
    if (icg_text_args_parse(ICG_TEXT_BRIGHT, reals, count, &a, &err))
        fail_msg("%s", err.message);
    return a;
}

static icg_text *text_ok(const char *font, const char *const *lines, int n, const icg_text_args *a)
{
    icg_text *t = NULL;
    icg_error err;
    if (icg_text_from_lines(font, lines, n, a, &t, &err))
        fail_msg("%s", err.message);
    return t;
}

static bool at(const icg_text *t, double x, double y)
{
    return icg_text_inside(t, (double[3]){x, y, 0});
}

static void a_point_on_a_stroke_is_inside_and_between_letters_is_not(void **state)
{
    (void)state;
    icg_text_args a = plain_args(11, 0);
    const char *line = "I I";
    icg_text *t = text_ok(i_font, &line, 1, &a);
    assert_int_equal(icg_text_line_count(t), 1);
    assert_int_equal(icg_text_line_width(t, 0), 3 * 255); /* the space takes a cell too */
    assert_true(at(t, 0.5, -0.5));   /* the middle of the first I's stroke */
    assert_false(at(t, 0.2, -0.5));  /* left of it, in its cell */
    assert_false(at(t, 1.0, -0.5));  /* between the two letters */
    assert_false(at(t, 1.5, -0.5));  /* the space */
    assert_true(at(t, 2.5, -0.5));   /* the second I */
    assert_false(at(t, 0.5, -0.05)); /* above the stroke (y 242 of 255) */
    assert_false(at(t, 0.5, 0.1));   /* above the text */
    assert_false(at(t, -0.5, -0.5)); /* left of it */
    assert_false(at(t, 3.5, -0.5));  /* past the line's end */
    assert_false(icg_text_inside(t, (double[3]){NAN, -0.5, 0}));
    icg_text_free(t);
}

static void lines_advance_by_the_down_vector(void **state)
{
    (void)state;
    icg_text_args a = plain_args(11, 0);
    const char *lines[] = {"I", " I", ""};
    icg_text *t = text_ok(i_font, lines, 3, &a);
    assert_int_equal(icg_text_line_count(t), 3);
    assert_true(at(t, 0.5, -0.5));
    assert_false(at(t, 1.5, -0.5));  /* the first line has one character */
    assert_false(at(t, 0.5, -1.5));  /* the second starts with a space */
    assert_true(at(t, 1.5, -1.5));
    assert_false(at(t, 0.5, -2.5));  /* the third is empty */
    assert_false(at(t, 0.5, -3.5));  /* there is no fourth */
    icg_text_free(t);
}

static void characters_without_glyph_take_no_room(void **state)
{
    (void)state;
    icg_text_args a = plain_args(11, 0);
    const char *line = "IZI";
    icg_text *t = text_ok(i_font, &line, 1, &a);
    assert_int_equal(icg_text_line_width(t, 0), 2 * 255);
    assert_true(at(t, 1.5, -0.5)); /* the second I, right after the first */
    icg_text_free(t);
}

static void the_holes_of_a_glyph_are_outside(void **state)
{
    (void)state;
    icg_text_args a = plain_args(11, 0);
    const char *line = "O";
    icg_text *t = text_ok(io_font, &line, 1, &a);
    double y = -(1 - 128.0 / 255); /* the glyph's y = 128 */
    assert_false(at(t, 20 / 255.0, y));
    assert_true(at(t, 60 / 255.0, y));
    assert_false(at(t, 128 / 255.0, y)); /* the hole */
    assert_true(at(t, 200 / 255.0, y));
    assert_false(at(t, 230 / 255.0, y));
    icg_text_free(t);
    icg_font *f;
    icg_error err;
    assert_int_equal(icg_font_load(io_font, &f, &err), ICG_OK);
    assert_true(icg_font_inside(f, 'O', 58.5, 100.5));
    assert_false(icg_font_inside(f, 'O', 128, 128));
    assert_false(icg_font_inside(f, 'Q', 58.5, 100.5)); /* no glyph */
    assert_false(icg_font_inside(f, ' ', 128, 128));
    icg_font_glyph g;
    assert_true(icg_font_glyph_info(f, 'I', &g));
    assert_int_equal(g.vertex_count, 4);
    assert_int_equal(g.left, 100);
    assert_int_equal(g.right, 156);
    assert_true(icg_font_glyph_info(f, ' ', &g));
    assert_int_equal(g.left, 128); /* an empty extent at the middle, as Radiance's */
    assert_int_equal(g.right, 128);
    assert_false(icg_font_glyph_info(f, 'Q', NULL));
    assert_int_equal(icg_font_mean_width(f), (56 + 184) / 2);
    icg_font_free(f);
}

static void negative_spacing_squeezes_glyphs_to_their_widths(void **state)
{
    (void)state;
    /* gap 51 units, rounded to 2 * 25: the first I starts at 2*25 - 100 =
     * -50 (its stroke at 50..106), the second 156 + 50 - 100 = 106 on
     * (156..212), and the line ends 50 past it: 262. R measures 56 + 51. */
    icg_text_args a = plain_args(12, -0.2);
    const char *line = "II";
    icg_text *t = text_ok(i_font, &line, 1, &a);
    assert_int_equal(icg_text_line_width(t, 0), 262);
    double u = 56 + 255 * 0.2;
    assert_false(at(t, 49.5 / u, -0.5));
    assert_true(at(t, 50.5 / u, -0.5));
    assert_true(at(t, 105.5 / u, -0.5));
    assert_false(at(t, 130 / u, -0.5)); /* in the gap */
    assert_false(at(t, 155.5 / u, -0.5));
    assert_true(at(t, 156.5 / u, -0.5));
    assert_true(at(t, 211.5 / u, -0.5));
    assert_false(at(t, 212.5 / u, -0.5));
    icg_text_free(t);
    /* a leading space takes the half gap, then the mean width */
    line = " I";
    t = text_ok(i_font, &line, 1, &a);
    assert_int_equal(icg_text_line_width(t, 0), 25 + (56 + 25 - 100) + (156 + 50));
    icg_text_free(t);
}

static void positive_spacing_sets_characters_proportionally(void **state)
{
    (void)state;
    /* squeezed as above, then the run of two is stretched to 2 (56 + 51):
     * the advances after each I become 57 and 157, the line 164 wide */
    icg_text_args a = plain_args(12, 0.2);
    const char *line = "II";
    icg_text *t = text_ok(i_font, &line, 1, &a);
    assert_int_equal(icg_text_line_width(t, 0), -50 + 214);
    double u = 56 + 255 * 0.2;
    assert_true(at(t, 80.5 / u, -0.5));
    assert_false(at(t, 106.5 / u, -0.5));
    assert_true(at(t, 107.5 / u, -0.5)); /* the second I starts at 7 */
    assert_true(at(t, 162.5 / u, -0.5));
    assert_false(at(t, 163.5 / u, -0.5));
    icg_text_free(t);
}

static void a_spacing_of_zero_keeps_cells_but_rescales_the_right_vector(void **state)
{
    (void)state;
    icg_text_args a = plain_args(12, 0); /* given: R is now the mean width, 56 units */
    const char *line = "I";
    icg_text *t = text_ok(i_font, &line, 1, &a);
    assert_int_equal(icg_text_line_width(t, 0), 255);
    assert_false(at(t, 0.5, -0.5));
    assert_true(at(t, 2.2, -0.5)); /* 123 units */
    icg_text_free(t);
}

static void slanted_vectors_measure_along_themselves(void **state)
{
    (void)state;
    double reals[11] = {2, 3, 1, 1, 0.5, 0, 0.3, -1, 0, 1, 0};
    icg_text_args a;
    icg_error err;
    assert_int_equal(icg_text_args_parse(ICG_TEXT_BRIGHT, reals, 11, &a, &err), ICG_OK);
    const char *line = "I";
    icg_text *t = text_ok(i_font, &line, 1, &a);
    double p[3], q[3];
    for (int k = 0; k < 3; k++) {
        p[k] = a.origin[k] + 0.5 * a.right[k] + 0.5 * a.down[k];
        q[k] = a.origin[k] + 0.2 * a.right[k] + 0.5 * a.down[k];
    }
    assert_true(icg_text_inside(t, p));
    assert_false(icg_text_inside(t, q));
    p[2] += 5; /* off the plane: projected onto it */
    assert_true(icg_text_inside(t, p));
    icg_text_free(t);
}

static void the_arguments_of_each_kind(void **state)
{
    (void)state;
    icg_text_args a;
    icg_error err;
    double r[16] = {0, 0, 0, 1, 0, 0, 0, -1, 0, .9, .5, .2, .1, .3, .05, -.1};
    assert_int_equal(icg_text_args_parse(ICG_TEXT_COLOR, r, 16, &a, &err), ICG_OK);
    assert_float_equal(a.foreground[1], .5, 0);
    assert_float_equal(a.background[2], .05, 0);
    assert_true(a.has_spacing);
    assert_float_equal(a.spacing, -.1, 0);
    assert_int_equal(icg_text_args_parse(ICG_TEXT_COLOR, r, 15, &a, &err), ICG_OK);
    assert_false(a.has_spacing);
    assert_int_equal(icg_text_args_parse(ICG_TEXT_BRIGHT, r, 11, &a, &err), ICG_OK);
    assert_float_equal(a.foreground[2], .9, 0);
    assert_float_equal(a.background[0], .5, 0);
    assert_int_equal(icg_text_args_parse(ICG_TEXT_MIX, r, 10, &a, &err), ICG_OK);
    assert_float_equal(a.spacing, .9, 0);
    assert_int_equal(icg_text_args_parse(ICG_TEXT_BRIGHT, r, 10, &a, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "brighttext needs 11 real arguments"));
    assert_int_equal(icg_text_args_parse(ICG_TEXT_COLOR, r, 11, &a, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "colortext needs 15"));
    r[4] = INFINITY;
    assert_int_equal(icg_text_args_parse(ICG_TEXT_MIX, r, 9, &a, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "real argument 5 is not a finite number"));
    /* R and D parallel: no plane */
    double par[11] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 1, 0};
    assert_int_equal(icg_text_args_parse(ICG_TEXT_BRIGHT, par, 11, &a, &err), ICG_OK);
    const char *line = "I";
    icg_text *t = NULL;
    assert_int_equal(icg_text_from_lines(i_font, &line, 1, &a, &t, &err), ICG_ERR_INPUT);
    assert_null(t);
    assert_non_null(strstr(err.message, "illegal motion vector"));
}

static void text_files_and_words(void **state)
{
    (void)state;
    char path[600];
    path_in_dir(path, sizeof path, "t.txt");
    write_file(path, "I\r\n\n I"); /* a carriage return stays (no glyph); no final newline */
    icg_text_args a = plain_args(11, 0);
    icg_text *t = NULL;
    icg_error err;
    if (icg_text_from_file(i_font, path, &a, &t, &err))
        fail_msg("%s", err.message);
    assert_int_equal(icg_text_line_count(t), 3);
    assert_int_equal(icg_text_line_width(t, 0), 255);
    assert_int_equal(icg_text_line_width(t, 1), 0);
    assert_true(at(t, 1.5, -2.5));
    icg_text_free(t);
    const char *words[] = {"I", "I"};
    assert_int_equal(icg_text_from_words(i_font, words, 2, &a, &t, &err), ICG_OK);
    assert_int_equal(icg_text_line_width(t, 0), 3 * 255); /* "I I" */
    assert_true(at(t, 2.5, -0.5));
    icg_text_free(t);
    assert_int_equal(icg_text_from_file(i_font, "/nonexistent/t.txt", &a, &t, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "/nonexistent/t.txt: cannot open text file"));
    /* a line past the limit */
    static char longline[ICG_TEXT_MAX_LINE + 3];
    memset(longline, 'I', ICG_TEXT_MAX_LINE + 1);
    longline[ICG_TEXT_MAX_LINE + 1] = '\n';
    write_file(path, longline);
    assert_int_equal(icg_text_from_file(i_font, path, &a, &t, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, ":1: the line is longer than 4096 characters"));
    assert_null(t);
}

static void expect_font_error(const char *text, const char *message)
{
    char path[600];
    path_in_dir(path, sizeof path, "bad.fnt");
    write_file(path, text);
    icg_font *f = NULL;
    icg_error err;
    assert_int_equal(icg_font_load(path, &f, &err), ICG_ERR_INPUT);
    assert_null(f);
    if (!strstr(err.message, message) || strncmp(err.message, path, strlen(path)))
        fail_msg("expected '%s' in '%s', after the path", message, err.message);
}

static void missing_and_bad_fonts_are_refused_naming_file_and_line(void **state)
{
    (void)state;
    icg_font *f = NULL;
    icg_error err;
    assert_int_equal(icg_font_load("/nonexistent/helvet.fnt", &f, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "/nonexistent/helvet.fnt: cannot open font file"));
    icg_text_args a = plain_args(11, 0);
    const char *line = "I";
    icg_text *t = NULL;
    assert_int_equal(icg_text_from_lines("/nonexistent/helvet.fnt", &line, 1, &a, &t, &err), ICG_ERR_INPUT);
    assert_null(t);
    expect_font_error("73 4 100 20 156 20 156 230 100\n", ":2: the font file ends where a vertex's y was expected");
    expect_font_error("73 4 100 20 156 20 300 230 100 230\n", ":1: glyph 73: vertex coordinate 300 is not in 0..255");
    expect_font_error("73 0\n73 0\n", ":2: duplicate glyph for character 73");
    expect_font_error("0 0\n", ":1: illegal character code 0");
    expect_font_error("# c\n73 x\n", ":2: expected the number of vertices of a glyph (an integer), got 'x'");
    expect_font_error("73 -1\n", ":1: glyph 73: bad number of vertices -1");
    expect_font_error("73 4 1.5 2 3 4 5 6 7 8\n", ":1: expected a vertex's x (an integer), got '1.5'");
}

/* Many threads testing one text get what one thread gets. */
typedef struct {
    const icg_text *t;
    int count;
} job;

static void *count_inside(void *arg)
{
    job *j = arg;
    j->count = 0;
    for (int r = 0; r < 200; r++)
        for (int c = 0; c < 400; c++)
            j->count += at(j->t, (c + 0.5) / 100.0, -(r + 0.5) / 100.0);
    return NULL;
}

static void threads_share_a_text(void **state)
{
    (void)state;
    icg_text_args a = plain_args(12, 0.1);
    const char *lines[] = {"IO OI", "O  I    O"};
    icg_text *t = text_ok(io_font, lines, 2, &a);
    job serial = {t, 0};
    count_inside(&serial);
    assert_true(serial.count > 1000);
    pthread_t th[4];
    job jobs[4];
    for (int k = 0; k < 4; k++) {
        jobs[k] = (job){t, -1};
        assert_int_equal(pthread_create(&th[k], NULL, count_inside, &jobs[k]), 0);
    }
    for (int k = 0; k < 4; k++) {
        pthread_join(th[k], NULL);
        assert_int_equal(jobs[k].count, serial.count);
    }
    icg_text_free(t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_point_on_a_stroke_is_inside_and_between_letters_is_not),
        cmocka_unit_test(lines_advance_by_the_down_vector),
        cmocka_unit_test(characters_without_glyph_take_no_room),
        cmocka_unit_test(the_holes_of_a_glyph_are_outside),
        cmocka_unit_test(negative_spacing_squeezes_glyphs_to_their_widths),
        cmocka_unit_test(positive_spacing_sets_characters_proportionally),
        cmocka_unit_test(a_spacing_of_zero_keeps_cells_but_rescales_the_right_vector),
        cmocka_unit_test(slanted_vectors_measure_along_themselves),
        cmocka_unit_test(the_arguments_of_each_kind),
        cmocka_unit_test(text_files_and_words),
        cmocka_unit_test(missing_and_bad_fonts_are_refused_naming_file_and_line),
        cmocka_unit_test(threads_share_a_text),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
