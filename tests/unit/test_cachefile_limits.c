/* Cache file headers are held to the ranges `icgrid render` accepts (issue
 * 14, defect 7): a header with a field beyond them, under a correct CRC-32,
 * is refused by every reader with a message naming the field, its value and
 * its range, and `cache info` returns at once instead of looping on it. The
 * writer and the cache refuse the same values. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <zlib.h>

#include <cmocka.h>

#include "scratch_dir.h"

#include "icache/icache.h"

static int make_dir(void **state)
{
    (void)state;
    return scratch_make("cachelimits");
}

static int remove_dir(void **state)
{
    (void)state;
    return scratch_remove();
}

static icg_cache_header good_header(void)
{
    icg_cache_header h;
    memset(&h, 0, sizeof h);
    icg_ambient_options_default(&h.options);
    h.options.bounces = 2;
    h.scene_hash = 0x1234;
    for (int k = 0; k < 3; k++) {
        h.lo[k] = -1;
        h.hi[k] = 1;
    }
    return h;
}

static icg_record good_record(uint32_t level)
{
    icg_record r;
    memset(&r, 0, sizeof r);
    r.normal[2] = 1;
    r.irradiance[0] = r.irradiance[1] = r.irradiance[2] = 0.5f;
    icg_record_make_round(&r, 0.1f);
    r.level = level;
    return r;
}

/* A good file of two records (levels 0 and 1) at dir/name. */
static void write_good(char *path, size_t size, const char *name)
{
    path_in_dir(path, size, name);
    icg_cache_header h = good_header();
    icg_record r[2] = {good_record(0), good_record(1)};
    icg_error err;
    if (icg_cache_file_save(path, &h, r, 2, &err))
        fail_msg("%s", err.message);
}

/* Writes a 4-byte field (an i32 or f32's bits) little-endian and recomputes
 * the CRC-32 trailer as cachefile.c does, so only the field is wrong. */
static void patch(const char *path, size_t offset, const void *value4)
{
    size_t n;
    unsigned char *b = scratch_slurp(path, &n);
    uint32_t u;
    memcpy(&u, value4, 4);
    for (int k = 0; k < 4; k++)
        b[offset + (size_t)k] = (unsigned char)(u >> (8 * k));
    uint32_t crc = (uint32_t)crc32(crc32(0L, Z_NULL, 0), b, (uInt)(n - 4));
    for (int k = 0; k < 4; k++)
        b[n - 4 + (size_t)k] = (unsigned char)(crc >> (8 * k));
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(b, 1, n, fp), n);
    assert_int_equal(fclose(fp), 0);
    free(b);
}

/* Every reader refuses the file with ICG_ERR_INPUT and `reason`. */
static void expect_refused(const char *path, const char *reason)
{
    icg_cache_header h;
    icg_record *recs = NULL;
    icg_error err;
    assert_int_equal(icg_cache_file_load(path, &h, &recs, &err), ICG_ERR_INPUT);
    assert_null(recs);
    if (!strstr(err.message, path) || !strstr(err.message, reason))
        fail_msg("expected '%s' and '%s' in '%s'", path, reason, err.message);
    for (int verify = 0; verify <= 1; verify++) {
        assert_int_equal(icg_cache_read_header(path, verify, &h, &err), ICG_ERR_INPUT);
        if (!strstr(err.message, reason))
            fail_msg("read_header(verify %d): expected '%s' in '%s'", verify, reason, err.message);
    }
}

typedef struct {
    size_t offset;
    bool real;
    int32_t i;
    float f;
    const char *reason;
} field_case;

/* Offsets of docs/CACHE_FORMAT.md's header table. */
static const field_case CASES[] = {
    {40, false, 2147483647, 0, "-ab 2147483647 is not in 1..100"},
    {40, false, 101, 0, "-ab 101 is not in 1..100"},
    {40, false, 0, 0, "-ab 0 is not in 1..100"},
    {40, false, -1, 0, "-ab -1 is not in 1..100"},
    {44, true, 0, 1.0f, "-aa 1 is not in (0, 1)"},
    {44, true, 0, 0.0f, "-aa 0 is not in (0, 1)"},
    {44, true, 0, -0.25f, "-aa -0.25 is not in (0, 1)"},
    {44, true, 0, INFINITY, "-aa inf is not in (0, 1)"},
    {44, true, 0, NAN, "-aa nan is not in (0, 1)"},
    {48, false, -1, 0, "-ar -1 is not in 0..16777216"},
    {48, false, (1 << 24) + 1, 0, "-ar 16777217 is not in 0..16777216"},
    {52, false, 0, 0, "-ad 0 is not in 1..1048576"},
    {52, false, 2147483647, 0, "-ad 2147483647 is not in 1..1048576"},
    {56, false, -1, 0, "-as -1 is not in 0..1048576"},
    {56, false, (1 << 20) + 1, 0, "-as 1048577 is not in 0..1048576"},
    {60, true, 0, -1.0f, "-av -1 0 0 is not finite and non-negative"},
    {64, true, 0, NAN, "-av 0 nan 0 is not finite and non-negative"},
    {68, true, 0, INFINITY, "-av 0 0 inf is not finite and non-negative"},
    {72, false, 0, 0, "-lr 0 is not in 1..1000"},
    {72, false, -8, 0, "-lr -8 is not in 1..1000"},
    {72, false, 1001, 0, "-lr 1001 is not in 1..1000"},
    {76, true, 0, INFINITY, "bounding box"},
    {92, true, 0, NAN, "bounding box"},
};

static void each_field_beyond_its_range_is_refused_under_a_good_crc(void **state)
{
    (void)state;
    char path[512];
    for (size_t i = 0; i < sizeof CASES / sizeof CASES[0]; i++) {
        write_good(path, sizeof path, "field.icc");
        if (CASES[i].real)
            patch(path, CASES[i].offset, &CASES[i].f);
        else
            patch(path, CASES[i].offset, &CASES[i].i);
        expect_refused(path, CASES[i].reason);
    }
}

static void the_limits_themselves_are_accepted(void **state)
{
    (void)state;
    char path[512];
    struct {
        size_t offset;
        int32_t value;
    } edges[] = {{40, 100}, {48, 0}, {48, 1 << 24}, {52, 1}, {52, 1 << 20}, {56, 0}, {56, 1 << 20}, {72, 1}, {72, 1000}};
    for (size_t i = 0; i < sizeof edges / sizeof edges[0]; i++) {
        write_good(path, sizeof path, "edge.icc");
        patch(path, edges[i].offset, &edges[i].value);
        icg_cache_header h;
        icg_record *recs = NULL;
        icg_error err;
        if (icg_cache_file_load(path, &h, &recs, &err))
            fail_msg("offset %zu value %d: %s", edges[i].offset, edges[i].value, err.message);
        free(recs);
    }
}

/* A count the file's size does not hold is refused before anything else. */
static void a_record_count_beyond_the_file_size_is_refused(void **state)
{
    (void)state;
    char path[512];
    write_good(path, sizeof path, "count.icc");
    int32_t lo = 3; /* the low half of the u64 count at offset 24 */
    patch(path, 24, &lo);
    expect_refused(path, "truncated: the header says 3 records");
    int32_t hi = 0x7fffffff;
    patch(path, 28, &hi);
    expect_refused(path, "more bytes than any file holds");
}

/* The regression: `cache info` of an -ab 2147483647 file returns status 2
 * at once (it printed one line per level, 2^31 lines). */
static void cache_info_refuses_a_huge_bounce_count_at_once(void **state)
{
    (void)state;
    char path[512];
    write_good(path, sizeof path, "huge_ab.icc");
    int32_t ab = 2147483647;
    patch(path, 40, &ab);
    char *argv[] = {"cache", "info", path, NULL};
    fflush(stdout);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    assert_int_equal(icg_cache_command(3, argv), 2);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    assert_true(s < 1.0);
    char *dump[] = {"cache", "dump", path, NULL};
    assert_int_equal(icg_cache_command(3, dump), 2);
}

/* What reading refuses is neither written nor made into a cache. */
static void the_writer_and_the_cache_refuse_the_same_values(void **state)
{
    (void)state;
    char path[512];
    path_in_dir(path, sizeof path, "never.icc");
    icg_cache_header h = good_header();
    h.options.bounces = ICG_AMBIENT_MAX_BOUNCES + 1;
    icg_error err;
    assert_int_equal(icg_cache_file_save(path, &h, NULL, 0, &err), ICG_ERR_IO);
    assert_non_null(strstr(err.message, "-ab 101 is not in 1..100"));
    assert_int_equal(access(path, F_OK), -1);

    h = good_header();
    h.options.divisions = 0;
    icg_cache *c = NULL;
    assert_int_equal(icg_cache_create(&c, &h.options, h.lo, h.hi, 1, &err), ICG_ERR_INPUT);
    assert_null(c);
    assert_non_null(strstr(err.message, "-ad 0 is not in 1..1048576"));
    h = good_header();
    h.options.bounces = 2147483647;
    assert_int_equal(icg_cache_create(&c, &h.options, h.lo, h.hi, 1, &err), ICG_ERR_INPUT);
    assert_null(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(each_field_beyond_its_range_is_refused_under_a_good_crc),
        cmocka_unit_test(the_limits_themselves_are_accepted),
        cmocka_unit_test(a_record_count_beyond_the_file_size_is_refused),
        cmocka_unit_test(cache_info_refuses_a_huge_bounce_count_at_once),
        cmocka_unit_test(the_writer_and_the_cache_refuse_the_same_values),
    };
    return cmocka_run_group_tests(tests, make_dir, remove_dir);
}
