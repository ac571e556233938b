/* Cache files (.icc, docs/CACHE_FORMAT.md): what is written reads back bit
 * for bit, the bytes sit where the format says, and every damaged, foreign
 * or mismatched file is refused with a message naming the file and the
 * reason, without inserting anything. */
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cmocka.h>

#include "scratch_dir.h"

#include "base/onb.h"
#include "icache/icache.h"

#define SCENE_HASH 0x0123456789abcdefULL
#define HEADER_SIZE 100
#define RECORD_SIZE 84

static int make_dir(void **state)
{
    (void)state;
    return scratch_make("cachefile");
}

static int remove_dir(void **state)
{
    (void)state;
    return scratch_remove();
}

static const float LO[3] = {-1, -2, -3}, HI[3] = {4, 5, 6};

static icg_ambient_options test_options(void)
{
    icg_ambient_options o;
    icg_ambient_options_default(&o);
    o.bounces = 2;
    o.accuracy = 0.2f;
    o.divisions = 64;
    o.supersamples = 16;
    o.ambient_value[0] = 0.01f;
    o.ambient_value[1] = 0.02f;
    o.ambient_value[2] = 0.03f;
    return o;
}

static icg_cache *new_cache_with(const icg_ambient_options *o, uint64_t hash)
{
    icg_cache *c = NULL;
    icg_error err;
    if (icg_cache_create(&c, o, LO, HI, hash, &err))
        fail_msg("%s", err.message);
    return c;
}

static icg_cache *new_cache(void)
{
    icg_ambient_options o = test_options();
    return new_cache_with(&o, SCENE_HASH);
}

/* A valid record with values that use every bit pattern a float may carry
 * (awkward mantissas, negative gradients, both levels). */
static icg_record test_record(uint32_t i)
{
    icg_rng rng;
    icg_rng_seed(&rng, i, 7);
    icg_record r;
    memset(&r, 0, sizeof r);
    for (int k = 0; k < 3; k++) {
        float u = (float)icg_rng_u32(&rng) / 4294967296.0f;
        r.pos[k] = LO[k] + u * (HI[k] - LO[k]);
    }
    float z = 2.0f * (float)icg_rng_u32(&rng) / 4294967296.0f - 1.0f;
    float phi = 6.2831853f * (float)icg_rng_u32(&rng) / 4294967296.0f;
    float s = sqrtf(fmaxf(0.0f, 1.0f - z * z));
    r.normal[0] = s * cosf(phi);
    r.normal[1] = s * sinf(phi);
    r.normal[2] = z;
    for (int k = 0; k < 3; k++) {
        r.irradiance[k] = (float)icg_rng_u32(&rng) / 65536.0f / 7.0f;
        r.rot_grad[k] = ((float)icg_rng_u32(&rng) - 2147483648.0f) / 1e9f;
        r.trans_grad[k] = ((float)icg_rng_u32(&rng) - 2147483648.0f) / 3e9f;
    }
    r.radius[0] = 0.02f + (float)icg_rng_u32(&rng) / 4294967296.0f;
    r.radius[1] = r.radius[0] * (1.0f + (float)icg_rng_u32(&rng) / 4294967296.0f);
    float t[3], b[3];
    icg_onb(r.normal, t, b);
    memcpy(r.axis, t, sizeof r.axis);
    r.level = i % 2;
    return r;
}

static void fill(icg_cache *c, uint32_t n)
{
    icg_error err;
    for (uint32_t i = 0; i < n; i++) {
        icg_record r = test_record(i);
        if (icg_cache_insert(c, &r, &err))
            fail_msg("%s", err.message);
    }
}

/* Writes a cache of n test records to dir/name. */
static void write_good_file(char *path, size_t size, const char *name, uint32_t n)
{
    path_in_dir(path, size, name);
    icg_cache *c = new_cache();
    fill(c, n);
    icg_error err;
    if (icg_cache_write(c, path, &err))
        fail_msg("%s", err.message);
    icg_cache_free(c);
}

/* ---- plain-stdio surgery on files ---- */

static void spill(const char *path, const unsigned char *buf, size_t size)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(buf, 1, size, fp), size);
    assert_int_equal(fclose(fp), 0);
}

static uint32_t le32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void set_le32(unsigned char *p, uint32_t v)
{
    for (int k = 0; k < 4; k++)
        p[k] = (unsigned char)(v >> (8 * k));
}

static void set_f32(unsigned char *p, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    set_le32(p, u);
}

/* Recomputes the trailer, so only the edit itself is wrong. */
static void fix_crc(unsigned char *buf, size_t size)
{
    set_le32(buf + size - 4, (uint32_t)crc32(0L, buf, (uInt)(size - 4)));
}

/* Reading must fail with ICG_ERR_INPUT, a message containing the path and
 * `reason`, and leave the target cache without a single new record. */
static void expect_refused(const char *path, const char *reason)
{
    icg_cache *c = new_cache();
    icg_error err;
    assert_int_equal(icg_cache_read(c, path, true, &err), ICG_ERR_INPUT);
    assert_int_equal(icg_cache_count(c), 0);
    assert_int_equal(icg_cache_base_count(c), 0);
    if (!strstr(err.message, path) || !strstr(err.message, reason))
        fail_msg("expected '%s' and '%s' in '%s'", path, reason, err.message);
    icg_cache_free(c);

    /* the loader and the header check refuse it the same way */
    icg_cache_header h;
    icg_record *recs = (icg_record *)&h; /* must be reset to NULL */
    assert_int_equal(icg_cache_file_load(path, &h, &recs, &err), ICG_ERR_INPUT);
    assert_null(recs);
    assert_non_null(strstr(err.message, reason));
    assert_int_equal(icg_cache_read_header(path, true, &h, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, reason));
}

/* ---- tests ---- */

static void round_trip_keeps_every_record_bit_for_bit_in_index_order(void **state)
{
    (void)state;
    char path[512];
    path_in_dir(path, sizeof path, "round.icc");
    icg_cache *a = new_cache();
    fill(a, 5000); /* more than one chunk of the reader and the writer */
    icg_error err;
    assert_int_equal(icg_cache_write(a, path, &err), ICG_OK);

    icg_cache *b = new_cache();
    assert_int_equal(icg_cache_read(b, path, false, &err), ICG_OK);
    assert_int_equal(icg_cache_count(b), 5000);
    assert_int_equal(icg_cache_base_count(b), 0);
    for (size_t i = 0; i < 5000; i++)
        assert_memory_equal(icg_cache_record(a, i), icg_cache_record(b, i), sizeof(icg_record));

    /* and a second write of what was read gives the same bytes */
    char again[512];
    path_in_dir(again, sizeof again, "round2.icc");
    assert_int_equal(icg_cache_write(b, again, &err), ICG_OK);
    size_t n1, n2;
    unsigned char *f1 = scratch_slurp(path, &n1), *f2 = scratch_slurp(again, &n2);
    assert_int_equal(n1, n2);
    assert_memory_equal(f1, f2, n1);
    free(f1);
    free(f2);
    icg_cache_free(a);
    icg_cache_free(b);
}

static void file_load_returns_the_records_in_file_order(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "load.icc", 10);
    icg_cache_header h;
    icg_record *recs;
    icg_error err;
    assert_int_equal(icg_cache_file_load(path, &h, &recs, &err), ICG_OK);
    assert_int_equal(h.record_count, 10);
    for (uint32_t i = 0; i < 10; i++) {
        icg_record want = test_record(i);
        assert_memory_equal(&recs[i], &want, sizeof want);
    }
    free(recs);
}

static void reading_as_base_marks_the_records_read_only(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "base.icc", 7);
    icg_cache *c = new_cache();
    icg_error err;
    assert_int_equal(icg_cache_read(c, path, true, &err), ICG_OK);
    assert_int_equal(icg_cache_count(c), 7);
    assert_int_equal(icg_cache_base_count(c), 7);
    icg_cache_free(c);
}

static void an_empty_cache_writes_a_file_of_header_and_trailer_only(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "empty.icc", 0);
    struct stat sb;
    assert_int_equal(stat(path, &sb), 0);
    assert_int_equal(sb.st_size, HEADER_SIZE + 4);
    icg_cache *c = new_cache();
    icg_error err;
    assert_int_equal(icg_cache_read(c, path, true, &err), ICG_OK);
    assert_int_equal(icg_cache_count(c), 0);
    icg_cache_free(c);
}

static void header_holds_version_sizes_count_hash_options_and_bounds(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "header.icc", 3);
    icg_cache_header h;
    icg_error err;
    assert_int_equal(icg_cache_read_header(path, false, &h, &err), ICG_OK);
    assert_int_equal(h.version, 2);
    assert_int_equal(h.record_size, RECORD_SIZE);
    assert_int_equal(h.record_count, 3);
    assert_true(h.scene_hash == SCENE_HASH);
    icg_ambient_options want = test_options();
    char why[256];
    if (icg_ambient_options_differ(&want, &h.options, "written", "read", why, sizeof why))
        fail_msg("%s", why);
    for (int k = 0; k < 3; k++) {
        assert_true(h.lo[k] == LO[k]);
        assert_true(h.hi[k] == HI[k]);
    }
    assert_int_equal(icg_cache_read_header(path, true, &h, &err), ICG_OK);
}

static void bytes_sit_at_the_documented_little_endian_offsets(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "layout.icc", 2);
    size_t n;
    unsigned char *b = scratch_slurp(path, &n);
    assert_int_equal(n, HEADER_SIZE + 2 * RECORD_SIZE + 4);
    assert_memory_equal(b, "ICGCACHE", 8);
    assert_int_equal(le32(b + 8), 2);          /* version */
    assert_int_equal(le32(b + 12), HEADER_SIZE);
    assert_int_equal(le32(b + 16), RECORD_SIZE);
    assert_int_equal(le32(b + 20), 0);         /* reserved */
    assert_int_equal(le32(b + 24), 2);         /* record count, low word */
    assert_int_equal(le32(b + 28), 0);
    assert_int_equal(le32(b + 32), (uint32_t)SCENE_HASH);
    assert_int_equal(le32(b + 36), (uint32_t)(SCENE_HASH >> 32));
    assert_int_equal(le32(b + 40), 2);         /* -ab */
    assert_int_equal(le32(b + 52), 64);        /* -ad */
    assert_int_equal(le32(b + 56), 16);        /* -as */
    assert_int_equal(le32(b + 72), 8);         /* -lr */
    float f;
    uint32_t u = le32(b + 44);
    memcpy(&f, &u, 4);
    assert_true(f == 0.2f);                    /* -aa */
    u = le32(b + 96);
    memcpy(&f, &u, 4);
    assert_true(f == HI[2]);                   /* bounds end the header */
    /* record 1, field by field: pos, normal, irradiance, radii, axis, rot_grad, trans_grad */
    icg_record r1 = test_record(1);
    const float *want[] = {r1.pos, r1.normal, r1.irradiance, r1.radius, r1.axis, r1.rot_grad, r1.trans_grad};
    const int offset[] = {0, 12, 24, 36, 44, 56, 68}, floats[] = {3, 3, 3, 2, 3, 3, 3};
    for (int field = 0; field < 7; field++) {
        for (int k = 0; k < floats[field]; k++) {
            uint32_t bits;
            memcpy(&bits, &want[field][k], 4);
            assert_int_equal(le32(b + HEADER_SIZE + RECORD_SIZE + offset[field] + 4 * k), bits);
        }
    }
    assert_int_equal(le32(b + HEADER_SIZE + RECORD_SIZE + 80), 1); /* level */
    assert_int_equal(le32(b + n - 4), (uint32_t)crc32(0L, b, (uInt)(n - 4)));
    free(b);
}

static void missing_file_is_refused_with_the_system_reason(void **state)
{
    (void)state;
    char path[512];
    path_in_dir(path, sizeof path, "nowhere.icc");
    expect_refused(path, strerror(ENOENT));
}

static void a_file_without_the_magic_is_not_a_cache_file(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "magic.icc", 3);
    size_t n;
    unsigned char *b = scratch_slurp(path, &n);
    memcpy(b, "P3\n1 1 2", 8);
    spill(path, b, n);
    expect_refused(path, "not an icgrid cache file");
    spill(path, (const unsigned char *)"ICG", 3); /* shorter than the magic */
    expect_refused(path, "not an icgrid cache file");
    free(b);
}

static void a_future_version_is_refused_naming_both_versions(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "version.icc", 3);
    size_t n;
    unsigned char *b = scratch_slurp(path, &n);
    set_le32(b + 8, 7);
    fix_crc(b, n);
    spill(path, b, n);
    expect_refused(path, "format version 7, this icgrid reads version 2");
    set_le32(b + 8, 1); /* the round records of icgrid before the Hessian */
    fix_crc(b, n);
    spill(path, b, n);
    expect_refused(path, "format version 1 (round records");
    expect_refused(path, "make the cache again");
    free(b);
}

static void a_wrong_header_or_record_size_is_refused(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "sizes.icc", 3);
    size_t n;
    unsigned char *b = scratch_slurp(path, &n);
    set_le32(b + 12, 104);
    fix_crc(b, n);
    spill(path, b, n);
    expect_refused(path, "header size 104");
    set_le32(b + 12, HEADER_SIZE);
    set_le32(b + 16, 72);
    fix_crc(b, n);
    spill(path, b, n);
    expect_refused(path, "record size 72");
    free(b);
}

static void a_truncated_file_is_refused_with_records_expected_and_bytes_found(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "short.icc", 3);
    size_t n;
    unsigned char *b = scratch_slurp(path, &n);
    spill(path, b, n - RECORD_SIZE); /* lost the last record */
    char want[128];
    snprintf(want, sizeof want, "truncated: the header says 3 records (%zu bytes), the file has %zu bytes", n,
             n - RECORD_SIZE);
    expect_refused(path, want);
    spill(path, b, 1 + HEADER_SIZE / 2); /* inside the header */
    expect_refused(path, "truncated");
    free(b);
}

static void a_huge_count_is_refused_before_anything_is_allocated(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "huge.icc", 3);
    size_t n;
    unsigned char *b = scratch_slurp(path, &n);
    set_le32(b + 24, 0xffffffffu); /* 2^64 - 1 records: more than any file could hold */
    set_le32(b + 28, 0xffffffffu);
    fix_crc(b, n);
    spill(path, b, n);
    expect_refused(path, "truncated: the header says 18446744073709551615 records");
    set_le32(b + 28, 0);           /* 2^32 - 1 records: a size that exists */
    fix_crc(b, n);
    spill(path, b, n);
    expect_refused(path, "truncated: the header says 4294967295 records");
    free(b);
}

static void trailing_bytes_after_the_crc_are_refused(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "trailing.icc", 3);
    FILE *fp = fopen(path, "ab");
    assert_non_null(fp);
    fputs("junk", fp);
    fclose(fp);
    expect_refused(path, "trailing garbage: 4 bytes");
}

static void a_flipped_byte_anywhere_is_caught_by_the_crc(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "flip.icc", 3);
    size_t n;
    unsigned char *b = scratch_slurp(path, &n);
    /* in the scene hash, in a record, in the trailer */
    size_t where[] = {33, HEADER_SIZE + RECORD_SIZE + 5, n - 2};
    for (size_t i = 0; i < sizeof where / sizeof where[0]; i++) {
        b[where[i]] ^= 0x10;
        spill(path, b, n);
        expect_refused(path, "corrupt: CRC-32 ");
        expect_refused(path, " stored, ");
        b[where[i]] ^= 0x10;
    }
    free(b);
}

static void a_nan_or_negative_radius_is_refused_even_with_a_good_crc(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "values.icc", 3);
    size_t n;
    unsigned char *b = scratch_slurp(path, &n);
    unsigned char *radius = b + HEADER_SIZE + 2 * RECORD_SIZE + 36;
    set_f32(radius, -0.5f);
    fix_crc(b, n);
    spill(path, b, n);
    expect_refused(path, "record 2: radii -0.5 ");
    set_f32(radius, NAN);
    fix_crc(b, n);
    spill(path, b, n);
    expect_refused(path, "record 2: radii nan ");
    set_f32(radius, 1e6f); /* longer than the longer one */
    fix_crc(b, n);
    spill(path, b, n);
    expect_refused(path, "not finite, positive and in increasing order");
    free(b);
}

static void an_impossible_header_value_is_refused_even_with_a_good_crc(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "badheader.icc", 3);
    size_t n;
    unsigned char *b = scratch_slurp(path, &n);
    set_f32(b + 44, NAN); /* -aa */
    spill(path, b, n);
    expect_refused(path, "corrupt: CRC-32"); /* damage reads as damage */
    fix_crc(b, n);
    spill(path, b, n);
    expect_refused(path, "impossible header: -aa nan");
    set_f32(b + 44, 0.2f);
    set_f32(b + 76, 10.0f); /* lo.x above hi.x */
    fix_crc(b, n);
    spill(path, b, n);
    expect_refused(path, "impossible header: bounding box");
    free(b);
}

static void other_impossible_record_values_are_refused(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "values2.icc", 3);
    size_t n;
    unsigned char *good = scratch_slurp(path, &n);
    struct { size_t offset; float value; const char *reason; } cases[] = {
        {0, INFINITY, "record 0: position"},
        {12, 2.0f, "record 0: normal"},
        {28, -1.0f, "record 0: irradiance"},
        {44, 2.0f, "record 0: axis"},
        {60, NAN, "record 0: rotational gradient"},
        {76, -INFINITY, "record 0: translational gradient"},
    };
    unsigned char *b = malloc(n);
    assert_non_null(b);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        memcpy(b, good, n);
        set_f32(b + HEADER_SIZE + cases[i].offset, cases[i].value);
        fix_crc(b, n);
        spill(path, b, n);
        expect_refused(path, cases[i].reason);
    }
    memcpy(b, good, n);
    set_le32(b + HEADER_SIZE + 80, 2); /* level 2 in a cache of -ab 2 */
    fix_crc(b, n);
    spill(path, b, n);
    expect_refused(path, "record 0: bounce level 2 is not below -ab 2");
    free(b);
    free(good);
}

static void a_cache_of_another_scene_is_refused_naming_both_hashes(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "scene.icc", 3);
    icg_ambient_options o = test_options();
    icg_cache *c = new_cache_with(&o, 0x4567);
    icg_error err;
    assert_int_equal(icg_cache_read(c, path, false, &err), ICG_ERR_INPUT);
    assert_int_equal(icg_cache_count(c), 0);
    assert_non_null(strstr(err.message, path));
    assert_non_null(strstr(err.message, "made for another scene (scene hash 0123456789abcdef in the file, "
                                        "0000000000004567 here)"));
    icg_cache_free(c);
}

static void a_cache_made_with_other_options_is_refused_naming_the_option(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "options.icc", 3);
    icg_ambient_options o = test_options();
    o.divisions = 512;
    icg_cache *c = new_cache_with(&o, SCENE_HASH);
    icg_error err;
    assert_int_equal(icg_cache_read(c, path, true, &err), ICG_ERR_INPUT);
    assert_int_equal(icg_cache_count(c), 0);
    assert_int_equal(icg_cache_base_count(c), 0);
    assert_non_null(strstr(err.message, path));
    if (!strstr(err.message, "-ad 512 here, 64 in the file"))
        fail_msg("'%s' does not name -ad and both values", err.message);
    icg_cache_free(c);

    o = test_options();
    o.accuracy = 0.1f;
    c = new_cache_with(&o, SCENE_HASH);
    assert_int_equal(icg_cache_read(c, path, true, &err), ICG_ERR_INPUT);
    assert_int_equal(icg_cache_count(c), 0);
    assert_non_null(strstr(err.message, "-aa 0.1 here, 0.2 in the file"));
    icg_cache_free(c);
}

/* Names in dir that start with prefix (the temporaries are NAME.tmp.PID.N). */
static int files_starting_with(const char *prefix)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int found = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (!strncmp(e->d_name, prefix, strlen(prefix)))
            found++;
    closedir(d);
    return found;
}

static void saving_an_array_writes_the_same_bytes_as_writing_the_cache(void **state)
{
    (void)state;
    char from_cache[512], from_array[512];
    write_good_file(from_cache, sizeof from_cache, "saved_cache.icc", 5000);
    icg_cache_header h;
    icg_record *recs;
    icg_error err;
    assert_int_equal(icg_cache_file_load(from_cache, &h, &recs, &err), ICG_OK);
    h.record_count = 7; /* ignored: the count given wins */
    h.version = 99;     /* ignored too */
    path_in_dir(from_array, sizeof from_array, "saved_array.icc");
    assert_int_equal(icg_cache_file_save(from_array, &h, recs, 5000, &err), ICG_OK);
    size_t n1, n2;
    unsigned char *f1 = scratch_slurp(from_cache, &n1), *f2 = scratch_slurp(from_array, &n2);
    assert_int_equal(n1, n2);
    assert_memory_equal(f1, f2, n1);
    free(f1);
    free(f2);

    /* a record that reading would refuse: nothing is written, no temporary */
    recs[4999].radius[0] = -1;
    path_in_dir(from_array, sizeof from_array, "saved_bad.icc");
    assert_int_equal(icg_cache_file_save(from_array, &h, recs, 5000, &err), ICG_ERR_IO);
    assert_non_null(strstr(err.message, "record 4999: radii -1 "));
    assert_int_equal(files_starting_with("saved_bad.icc"), 0);
    free(recs);
}

static void writing_leaves_no_temporary_file_beside_the_cache(void **state)
{
    (void)state;
    char path[512];
    write_good_file(path, sizeof path, "clean.icc", 20);
    write_good_file(path, sizeof path, "clean.icc", 5); /* replaces it */
    assert_int_equal(files_starting_with("clean.icc"), 1);
    icg_cache_header h;
    icg_error err;
    assert_int_equal(icg_cache_read_header(path, true, &h, &err), ICG_OK);
    assert_int_equal(h.record_count, 5);
}

static void writing_where_it_cannot_fails_cleanly_and_leaves_nothing(void **state)
{
    (void)state;
    icg_cache *c = new_cache();
    fill(c, 4);
    icg_error err;
    char path[512];

    /* a directory that does not exist */
    path_in_dir(path, sizeof path, "no/such/dir/x.icc");
    assert_int_equal(icg_cache_write(c, path, &err), ICG_ERR_IO);
    assert_non_null(strstr(err.message, path));

    /* a directory where the file should be: refused before anything is
     * written (the user's mistake: exit 2), no temporary */
    path_in_dir(path, sizeof path, "adir.icc");
    assert_int_equal(mkdir(path, 0755), 0);
    assert_int_equal(icg_cache_write(c, path, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, path));
    assert_non_null(strstr(err.message, "is a folder"));
    assert_int_equal(files_starting_with("adir.icc"), 1);

    /* a directory without write permission (root may write anyway) */
    if (geteuid() != 0) {
        char ro[256];
        path_in_dir(ro, sizeof ro, "readonly");
        assert_int_equal(mkdir(ro, 0555), 0);
        snprintf(path, sizeof path, "%s/x.icc", ro);
        assert_int_equal(icg_cache_write(c, path, &err), ICG_ERR_IO);
        assert_non_null(strstr(err.message, path));
        assert_non_null(strstr(err.message, strerror(EACCES)));
        DIR *d = opendir(ro);
        assert_non_null(d);
        int entries = 0;
        while (readdir(d))
            entries++;
        closedir(d);
        assert_int_equal(entries, 2); /* . and .. */
        chmod(ro, 0755);
    }
    icg_cache_free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(round_trip_keeps_every_record_bit_for_bit_in_index_order),
        cmocka_unit_test(file_load_returns_the_records_in_file_order),
        cmocka_unit_test(reading_as_base_marks_the_records_read_only),
        cmocka_unit_test(an_empty_cache_writes_a_file_of_header_and_trailer_only),
        cmocka_unit_test(header_holds_version_sizes_count_hash_options_and_bounds),
        cmocka_unit_test(bytes_sit_at_the_documented_little_endian_offsets),
        cmocka_unit_test(missing_file_is_refused_with_the_system_reason),
        cmocka_unit_test(a_file_without_the_magic_is_not_a_cache_file),
        cmocka_unit_test(a_future_version_is_refused_naming_both_versions),
        cmocka_unit_test(a_wrong_header_or_record_size_is_refused),
        cmocka_unit_test(a_truncated_file_is_refused_with_records_expected_and_bytes_found),
        cmocka_unit_test(a_huge_count_is_refused_before_anything_is_allocated),
        cmocka_unit_test(trailing_bytes_after_the_crc_are_refused),
        cmocka_unit_test(a_flipped_byte_anywhere_is_caught_by_the_crc),
        cmocka_unit_test(a_nan_or_negative_radius_is_refused_even_with_a_good_crc),
        cmocka_unit_test(an_impossible_header_value_is_refused_even_with_a_good_crc),
        cmocka_unit_test(other_impossible_record_values_are_refused),
        cmocka_unit_test(a_cache_of_another_scene_is_refused_naming_both_hashes),
        cmocka_unit_test(a_cache_made_with_other_options_is_refused_naming_the_option),
        cmocka_unit_test(saving_an_array_writes_the_same_bytes_as_writing_the_cache),
        cmocka_unit_test(writing_leaves_no_temporary_file_beside_the_cache),
        cmocka_unit_test(writing_where_it_cannot_fails_cleanly_and_leaves_nothing),
    };
    return cmocka_run_group_tests(tests, make_dir, remove_dir);
}
