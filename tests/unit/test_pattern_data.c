/* Radiance data files: reading regular and listed grids, interpolating
 * between points, the taper past the grid, and the messages bad files get. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "pattern/pattern.h"

static void write_file(char *path, size_t size, const char *text)
{
    snprintf(path, size, "/tmp/icgrid-test-%ld.dat", (long)getpid());
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

static icg_data *load_ok(const char *text)
{
    char path[256];
    write_file(path, sizeof path, text);
    icg_data *d = NULL;
    icg_error err;
    if (icg_data_load(path, &d, &err))
        fail_msg("%s", err.message);
    unlink(path);
    return d;
}

static void expect_error(const char *text, const char *message)
{
    char path[256];
    write_file(path, sizeof path, text);
    icg_data *d = NULL;
    icg_error err;
    assert_int_equal(icg_data_load(path, &d, &err), ICG_ERR_INPUT);
    assert_null(d);
    unlink(path);
    if (!strstr(err.message, message))
        fail_msg("expected '%s' in '%s'", message, err.message);
}

static void a_regular_grid_interpolates_linearly_between_its_points(void **state)
{
    (void)state;
    icg_data *d = load_ok("1\n0 10 3\n1 3 7\n");
    assert_float_equal(icg_data_value(d, (double[]){0}), 1, 1e-12);
    assert_float_equal(icg_data_value(d, (double[]){2.5}), 2, 1e-12);
    assert_float_equal(icg_data_value(d, (double[]){7.5}), 5, 1e-12);
    assert_float_equal(icg_data_value(d, (double[]){10}), 7, 1e-12);
    icg_data_free(d);
}

static void past_the_grid_it_extrapolates_one_division_then_tapers(void **state)
{
    (void)state;
    icg_data *d = load_ok("1\n0 1 2\n0 1\n");
    assert_float_equal(icg_data_value(d, (double[]){2}), 2, 1e-12); /* the line, one division on */
    /* further out the weights fall as 1/distance: far away it tends to 0 */
    assert_true(fabs(icg_data_value(d, (double[]){1000})) < 0.01);
    icg_data_free(d);
}

static void listed_points_may_be_uneven_and_falling(void **state)
{
    (void)state;
    icg_data *d = load_ok("1\n0 0 3 0 1 4\n0 10 40\n");
    assert_float_equal(icg_data_value(d, (double[]){2.5}), 25, 1e-12);
    icg_data_free(d);
    d = load_ok("1\n0 0 3  4 1 0\n40 10 0\n");
    assert_float_equal(icg_data_value(d, (double[]){0.5}), 5, 1e-12);
    icg_data_free(d);
}

static void two_dimensions_vary_the_last_fastest_and_mix_bilinearly(void **state)
{
    (void)state;
    /* v(x, y) = x + 10 y on x in {0, 1}, y in {0, 1, 2} */
    icg_data *d = load_ok("2\n0 1 2\n0 2 3\n0 10 20\n1 11 21\n");
    assert_float_equal(icg_data_value(d, (double[]){0.5, 1.5}), 15.5, 1e-6);
    icg_data_free(d);
}

static void bad_files_are_refused_naming_file_and_line(void **state)
{
    (void)state;
    expect_error("7\n", "a data file has 1 to 6 dimensions, got 7");
    expect_error("1\n0 1 1\n5\n", "dimension 1 needs at least 2 points, got 1");
    expect_error("1\n0 1 3\n1 2\n", "the file ends where a data value was expected");
    expect_error("1\n0 1 2\n1 x\n", ":3: expected a data value, got 'x'");
    expect_error("1\n0 0 3 0 2 1\n1 2 3\n", "the points of dimension 1 must rise or fall");
    icg_data *d = NULL;
    icg_error err;
    assert_int_equal(icg_data_load("/nonexistent/x.dat", &d, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "cannot open data file"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_regular_grid_interpolates_linearly_between_its_points),
        cmocka_unit_test(past_the_grid_it_extrapolates_one_division_then_tapers),
        cmocka_unit_test(listed_points_may_be_uneven_and_falling),
        cmocka_unit_test(two_dimensions_vary_the_last_fastest_and_mix_bilinearly),
        cmocka_unit_test(bad_files_are_refused_naming_file_and_line),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
