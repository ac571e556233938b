/* Libraries opened when first needed: the ones icgrid opens this way are
 * there by the sonames the build found, and a missing library or symbol is
 * an error that names it and what needed it, not a crash. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "base/dynlib.h"

static void expect_message(const icg_error *err, const char *part)
{
    if (!strstr(err->message, part))
        fail_msg("expected '%s' in '%s'", part, err->message);
}

static void the_libraries_icgrid_opens_are_found(void **state)
{
    (void)state;
    const char *ai[] = {"aiImportFile"}, *fl[] = {"flann_build_index_float", "DEFAULT_FLANN_PARAMETERS"};
    void *f[2];
    icg_error err = {0};
    assert_int_equal(icg_dynlib_open(ICG_ASSIMP_SONAME, "reading meshes", ai, f, 1, &err), ICG_OK);
    assert_non_null(f[0]);
    assert_int_equal(icg_dynlib_open(ICG_FLANN_SONAME, "merging caches", fl, f, 2, &err), ICG_OK);
    assert_non_null(f[0]);
    assert_non_null(f[1]);
}

static void a_missing_library_is_named_with_what_needs_it(void **state)
{
    (void)state;
    const char *names[] = {"f"};
    void *f[1];
    icg_error err = {0};
    assert_int_equal(icg_dynlib_open("libicgrid-no-such.so.1", "testing", names, f, 1, &err), ICG_ERR_LIB);
    expect_message(&err, "testing needs libicgrid-no-such.so.1, which cannot be loaded");
}

static void a_missing_symbol_is_named(void **state)
{
    (void)state;
    const char *names[] = {"aiImportFile", "aiNoSuchFunction"};
    void *f[2];
    icg_error err = {0};
    assert_int_equal(icg_dynlib_open(ICG_ASSIMP_SONAME, "testing", names, f, 2, &err), ICG_ERR_LIB);
    expect_message(&err, "testing needs aiNoSuchFunction from " ICG_ASSIMP_SONAME);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(the_libraries_icgrid_opens_are_found),
        cmocka_unit_test(a_missing_library_is_named_with_what_needs_it),
        cmocka_unit_test(a_missing_symbol_is_named),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
