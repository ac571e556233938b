/* The merge (src/merge, docs/CACHE.md "Merging shards"): the pruning
 * criterion on hand-made records, a merged file that is the same byte for
 * byte whatever the order of its shards, and shards that are refused, with
 * the file and the reason named and nothing written. */
#include <dirent.h>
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

#include "merge/merge.h"
#include "merge/merge_internal.h"

#define SCENE_HASH 0x0123456789abcdefULL

static int make_dir(void **state)
{
    (void)state;
    return scratch_make("merge");
}

static int remove_dir(void **state)
{
    (void)state;
    return scratch_remove();
}

static const float LO[3] = {-1, -1, -1}, HI[3] = {9, 9, 9};

/* -ab 2 -aa 0.2: a/4 is 0.05 at level 0 and 0.1 at level 1 */
static icg_ambient_options test_options(void)
{
    icg_ambient_options o;
    icg_ambient_options_default(&o);
    o.bounces = 2;
    o.accuracy = 0.2f;
    return o;
}

static icg_cache_header test_header(void)
{
    icg_cache_header h;
    memset(&h, 0, sizeof h);
    h.scene_hash = SCENE_HASH;
    h.options = test_options();
    memcpy(h.lo, LO, sizeof h.lo);
    memcpy(h.hi, HI, sizeof h.hi);
    return h;
}

/* A record at (x, y, z) facing +z. */
static icg_record rec_at(float x, float y, float z, float radius, uint32_t level)
{
    icg_record r;
    memset(&r, 0, sizeof r);
    r.pos[0] = x;
    r.pos[1] = y;
    r.pos[2] = z;
    r.normal[2] = 1;
    r.irradiance[0] = r.irradiance[1] = r.irradiance[2] = 1;
    icg_record_make_round(&r, radius);
    r.level = level;
    return r;
}

/* Merges n records of the given shards in memory; returns how many stay. */
static size_t merge_n(icg_record *recs, const uint32_t *shards, size_t n)
{
    uint32_t sh[64];
    assert_true(n <= 64);
    memcpy(sh, shards, n * sizeof *sh);
    icg_ambient_options o = test_options();
    size_t kept = 99;
    icg_error err;
    if (icg_merge_records(&o, LO, HI, recs, sh, n, &kept, &err))
        fail_msg("%s", err.message);
    return kept;
}

/* ---- the criterion ---- */

static void a_record_covered_by_another_shard_is_pruned(void **state)
{
    (void)state;
    /* 1 mm apart, radii 10 cm: errors 0.01 both ways, below a/4 = 0.05 */
    icg_record r[2] = {rec_at(1, 1, 0, 0.1f, 0), rec_at(1.001f, 1, 0, 0.1f, 0)};
    assert_true(icg_merge_redundant(&r[1], &r[0], 0.2f));
    assert_true(icg_merge_redundant(&r[0], &r[1], 0.2f));
    uint32_t sh[2] = {0, 1};
    assert_int_equal(merge_n(r, sh, 2), 1);
    /* the first in canonical order stays: the lower x */
    assert_true(r[0].pos[0] == 1.0f);
}

static void records_of_the_same_shard_are_never_pruned(void **state)
{
    (void)state;
    icg_record r[3] = {rec_at(1, 1, 0, 0.1f, 0), rec_at(1.001f, 1, 0, 0.1f, 0), rec_at(1, 1, 0, 0.1f, 0)};
    uint32_t sh[3] = {4, 4, 4}; /* even two identical ones */
    assert_int_equal(merge_n(r, sh, 3), 3);
}

static void records_of_different_levels_are_never_pruned(void **state)
{
    (void)state;
    icg_record r[2] = {rec_at(1, 1, 0, 0.1f, 0), rec_at(1, 1, 0, 0.1f, 1)};
    assert_false(icg_merge_redundant(&r[1], &r[0], 0.5f));
    uint32_t sh[2] = {0, 1};
    assert_int_equal(merge_n(r, sh, 2), 2);
}

static void a_small_record_near_a_big_one_is_kept(void **state)
{
    (void)state;
    /* the small one lies well inside the big one's region (0.004 / 1), but
     * not the big one in the small one's (0.004 / 0.01 = 0.4): geometry
     * near the small one made it small, and the big one does not know */
    icg_record big = rec_at(2, 2, 0, 1.0f, 0), small = rec_at(2.004f, 2, 0, 0.01f, 0);
    assert_true(icg_record_distance(&big, small.pos) < 0.1);
    assert_false(icg_merge_redundant(&small, &big, 0.2f));
    assert_false(icg_merge_redundant(&big, &small, 0.2f));
    icg_record r[2] = {big, small};
    uint32_t sh[2] = {0, 1};
    assert_int_equal(merge_n(r, sh, 2), 2);
    icg_record s[2] = {small, big}; /* either order */
    assert_int_equal(merge_n(s, sh, 2), 2);
}

static void identical_records_of_several_shards_leave_one(void **state)
{
    (void)state;
    icg_record one = rec_at(3, 1, 0, 0.2f, 1);
    icg_record r[4] = {one, one, one, one};
    uint32_t sh[4] = {2, 0, 1, 0};
    assert_int_equal(merge_n(r, sh, 4), 2); /* shard 0 holds it twice: both stay */
    icg_record s[3] = {one, one, one};
    uint32_t sh3[3] = {2, 0, 1};
    assert_int_equal(merge_n(s, sh3, 3), 1);
    /* identical is redundant at any accuracy, even one finer than the
     * rounding of a normal's dot product with itself */
    assert_true(icg_merge_redundant(&one, &one, 1e-6f));
}

static void the_limit_is_a_quarter_of_the_level_accuracy_both_ways_in_the_ellipses(void **state)
{
    (void)state;
    /* distance 0.075 R: above a/4 = 0.05 at level 0, below 0.1 at level 1 */
    icg_record r0[2] = {rec_at(1, 1, 0, 0.1f, 0), rec_at(1.0075f, 1, 0, 0.1f, 0)};
    icg_record r1[2] = {rec_at(1, 1, 0, 0.1f, 1), rec_at(1.0075f, 1, 0, 0.1f, 1)};
    uint32_t sh[2] = {0, 1};
    assert_int_equal(merge_n(r0, sh, 2), 2);
    assert_int_equal(merge_n(r1, sh, 2), 1);
    /* ellipses 0.1 by 0.2, the longer along y: 0.0075 apart along y is
     * 0.0375 of it (one goes), along x 0.075 (both stay) */
    icg_record e[2] = {rec_at(1, 1, 0, 0.1f, 0), rec_at(1, 1.0075f, 0, 0.1f, 0)};
    e[0].radius[1] = e[1].radius[1] = 0.2f;
    assert_int_equal(merge_n(e, sh, 2), 1);
    icg_record f[2] = {rec_at(1, 1, 0, 0.1f, 0), rec_at(1.0075f, 1, 0, 0.1f, 0)};
    f[0].radius[1] = f[1].radius[1] = 0.2f;
    assert_int_equal(merge_n(f, sh, 2), 2);
    /* the normals count too: same place, 30 degrees apart is beyond half
     * of a lookup's 10 degrees + a radians (at level 1, a = 0.4); 5 degrees
     * is within */
    icg_record t[2] = {rec_at(1, 1, 0, 0.1f, 1), rec_at(1, 1, 0, 0.1f, 1)};
    t[1].normal[0] = 0.5f;
    t[1].normal[2] = sqrtf(0.75f);
    assert_int_equal(merge_n(t, sh, 2), 2);
    t[1].normal[0] = sinf(5 * (float)M_PI / 180);
    t[1].normal[2] = cosf(5 * (float)M_PI / 180);
    assert_int_equal(merge_n(t, sh, 2), 1);
}

/* Enough records for the searches to run on several threads (4096 and
 * more a thread): the decisions must be those of deciding record by record
 * in order, which a plain quadratic loop gives here. */
static void the_threaded_searches_decide_as_the_sequential_rule(void **state)
{
    (void)state;
    enum { N = 16000 };
    icg_record *recs = malloc(N * sizeof *recs);
    uint32_t *shard = malloc(N * sizeof *shard);
    unsigned char *keep = malloc(N), *want = malloc(N);
    assert_non_null(recs);
    assert_non_null(shard);
    assert_non_null(keep);
    assert_non_null(want);
    icg_rng rng;
    icg_rng_seed(&rng, 17, 5);
    for (int i = 0; i < N; i++) { /* level 0 first, then level 1: prune takes levels in runs */
        uint32_t level = i < N * 2 / 3 ? 0 : 1;
        recs[i] = rec_at(0.6f * icg_rng_float(&rng), 0.6f * icg_rng_float(&rng), 0, 0.02f + 0.1f * icg_rng_float(&rng),
                         level);
        recs[i].radius[1] = recs[i].radius[0] * (1 + icg_rng_float(&rng));
        shard[i] = (uint32_t)(icg_rng_float(&rng) * 3);
    }
    icg_ambient_options o = test_options();
    icg_error err;
    assert_int_equal(icg_merge_prune(&o, recs, shard, N, keep, NULL, &err), ICG_OK);
    size_t pruned = 0;
    for (size_t i = 0; i < N; i++) {
        want[i] = 1;
        float a = icg_ambient_level_accuracy(&o, (int)recs[i].level);
        for (size_t q = 0; q < i && want[i]; q++) {
            float dx = recs[i].pos[0] - recs[q].pos[0], dy = recs[i].pos[1] - recs[q].pos[1];
            float reach = a * recs[i].radius[1];
            if (dx * dx + dy * dy > reach * reach || !want[q] || shard[q] == shard[i])
                continue;
            if (icg_merge_redundant(&recs[i], &recs[q], a))
                want[i] = 0;
        }
        pruned += !want[i];
    }
    assert_true(pruned > N / 20); /* the test prunes something */
    assert_memory_equal(keep, want, N);
    free(recs);
    free(shard);
    free(keep);
    free(want);
}

static void only_a_kept_record_prunes(void **state)
{
    (void)state;
    /* A (shard 0) prunes B (shard 1); C (shard 0) is covered by B alone,
     * but B was pruned and A is of C's own shard: C stays */
    icg_record r[3] = {rec_at(1, 1, 0, 0.1f, 0), rec_at(1.005f, 1, 0, 0.1f, 0), rec_at(1.012f, 1, 0, 0.1f, 0)};
    uint32_t sh[3] = {0, 1, 0};
    assert_int_equal(merge_n(r, sh, 3), 2);
    assert_true(r[0].pos[0] == 1.0f);
    assert_true(r[1].pos[0] == 1.012f);
}

static void a_dense_cluster_is_searched_whole(void **state)
{
    (void)state;
    /* 60 records of shard 0 in a 1 mm patch, with radii 1 m, and a copy of
     * each in shard 1: a search finds more neighbours than its first buffer
     * holds, and still every copy goes */
    icg_record r[64];
    uint32_t sh[64];
    for (int i = 0; i < 30; i++) {
        r[i] = rec_at(1 + 3e-5f * (float)i, 1 + 1e-5f * (float)(i % 7), 0, 1.0f, 0);
        r[i + 30] = r[i];
        sh[i] = 0;
        sh[i + 30] = 1;
    }
    assert_int_equal(merge_n(r, sh, 60), 30);
    for (int i = 0; i < 30; i++)
        for (int j = i + 1; j < 30; j++)
            assert_true(memcmp(&r[i], &r[j], sizeof r[i]) != 0);
}

/* ---- files ---- */

static void save(const char *path, const icg_cache_header *h, const icg_record *recs, size_t n)
{
    icg_error err;
    if (icg_cache_file_save(path, h, recs, n, &err))
        fail_msg("%s", err.message);
}

static void spill(const char *path, const unsigned char *buf, size_t size)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(buf, 1, size, fp), size);
    assert_int_equal(fclose(fp), 0);
}

/* Shard k: 400 records on the floor and a wall for x in [1 + k, 3 + k], so
 * neighbouring shards overlap. */
static void write_shard(const char *path, int k)
{
    icg_rng rng;
    icg_rng_seed(&rng, (uint64_t)k + 1, 3);
    icg_record recs[400];
    for (int i = 0; i < 400; i++) {
        float x = 1 + (float)k + 2 * icg_rng_float(&rng), u = 3 * icg_rng_float(&rng);
        float radius = 0.05f + 0.3f * icg_rng_float(&rng);
        uint32_t level = icg_rng_float(&rng) < 0.6f ? 0 : 1;
        recs[i] = i % 2 ? rec_at(x, u, 0, radius, level) : rec_at(x, 0, u, radius, level);
        if (i % 2 == 0) { /* the wall y = 0 faces +y */
            recs[i].normal[1] = 1;
            recs[i].normal[2] = 0;
        }
        recs[i].irradiance[0] = icg_rng_float(&rng);
    }
    icg_cache_header h = test_header();
    save(path, &h, recs, 400);
}

static void the_merged_file_is_the_same_for_every_order_of_three_shards(void **state)
{
    (void)state;
    char p[3][512], out[512], ref[512];
    for (int k = 0; k < 3; k++) {
        char name[32];
        snprintf(name, sizeof name, "order%d.icc", k);
        path_in_dir(p[k], sizeof p[k], name);
        write_shard(p[k], k);
    }
    /* shard 2 also holds some of shard 0's records, bit for bit */
    icg_cache_header h;
    icg_record *r0, *r2;
    icg_error err;
    assert_int_equal(icg_cache_file_load(p[0], &h, &r0, &err), ICG_OK);
    assert_int_equal(icg_cache_file_load(p[2], &h, &r2, &err), ICG_OK);
    for (int i = 0; i < 400; i += 9)
        r2[i] = r0[i];
    save(p[2], &h, r2, 400);
    free(r0);
    free(r2);

    const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    path_in_dir(ref, sizeof ref, "merged012.icc");
    unsigned char *want = NULL;
    size_t want_size = 0;
    for (int o = 0; o < 6; o++) {
        const char *shards[3] = {p[orders[o][0]], p[orders[o][1]], p[orders[o][2]]};
        path_in_dir(out, sizeof out, o == 0 ? "merged012.icc" : "merged.icc");
        icg_merge_stats st;
        assert_int_equal(icg_merge_files(out, shards, 3, true, &st, &err), ICG_OK);
        assert_int_equal(st.shards, 3);
        assert_int_equal(st.records_in, 1200);
        assert_int_equal(st.records_in, st.pruned + st.records_out);
        assert_true(st.pruned > 45); /* the copies at least, and overlaps */
        assert_true(st.records_out > 600);
        size_t size;
        unsigned char *got = scratch_slurp(out, &size);
        assert_int_equal(size, 104 + 84 * st.records_out);
        if (!want) {
            want = got;
            want_size = size;
            continue;
        }
        assert_int_equal(size, want_size);
        assert_memory_equal(got, want, size);
        free(got);
    }
    free(want);

    /* the result is a valid cache of the shards' scene and options */
    icg_record *m;
    assert_int_equal(icg_cache_file_load(ref, &h, &m, &err), ICG_OK);
    assert_true(h.scene_hash == SCENE_HASH);
    assert_int_equal(h.options.bounces, 2);
    for (uint64_t i = 1; i < h.record_count; i++)
        assert_true(m[i - 1].level <= m[i].level); /* canonical: level first */
    free(m);
}

static void identical_records_go_by_shard_content_not_argument_order(void **state)
{
    (void)state;
    /* A holds x and s, B a copy of x; x covers s. Whichever copy of x comes
     * first in the canonical order decides s's fate (A's own x cannot prune
     * it, B's can), so that order must come from the shards' contents */
    char a[512], b[512], ab[512], ba[512];
    path_in_dir(a, sizeof a, "tie_a.icc");
    path_in_dir(b, sizeof b, "tie_b.icc");
    path_in_dir(ab, sizeof ab, "tie_ab.icc");
    path_in_dir(ba, sizeof ba, "tie_ba.icc");
    icg_record recs[2] = {rec_at(1, 1, 0, 0.1f, 0), rec_at(1.005f, 1, 0, 0.1f, 0)};
    icg_cache_header h = test_header();
    save(a, &h, recs, 2);
    save(b, &h, recs, 1);
    icg_error err;
    icg_merge_stats s1, s2;
    const char *first[2] = {a, b}, *second[2] = {b, a};
    assert_int_equal(icg_merge_files(ab, first, 2, true, &s1, &err), ICG_OK);
    assert_int_equal(icg_merge_files(ba, second, 2, true, &s2, &err), ICG_OK);
    assert_int_equal(s1.records_out, s2.records_out);
    size_t n1, n2;
    unsigned char *f1 = scratch_slurp(ab, &n1), *f2 = scratch_slurp(ba, &n2);
    assert_int_equal(n1, n2);
    assert_memory_equal(f1, f2, n1);
    free(f1);
    free(f2);
}

static void a_shard_given_twice_adds_nothing(void **state)
{
    (void)state;
    char a[512], b[512], once[512], twice[512];
    path_in_dir(a, sizeof a, "twice_a.icc");
    path_in_dir(b, sizeof b, "twice_b.icc");
    path_in_dir(once, sizeof once, "twice_once.icc");
    path_in_dir(twice, sizeof twice, "twice_twice.icc");
    write_shard(a, 0);
    write_shard(b, 1);
    icg_error err;
    icg_merge_stats s1, s2;
    const char *one[2] = {a, b}, *two[3] = {a, b, a};
    assert_int_equal(icg_merge_files(once, one, 2, true, &s1, &err), ICG_OK);
    assert_int_equal(icg_merge_files(twice, two, 3, true, &s2, &err), ICG_OK);
    assert_int_equal(s2.records_out, s1.records_out);
    assert_int_equal(s2.pruned, s1.pruned + 400);
    size_t n1, n2;
    unsigned char *f1 = scratch_slurp(once, &n1), *f2 = scratch_slurp(twice, &n2);
    assert_int_equal(n1, n2);
    assert_memory_equal(f1, f2, n1);
    free(f1);
    free(f2);
}

/* ---- refusals ---- */

static int entries_in_dir(void)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
    closedir(d);
    return n;
}

/* Merging `good` and `bad` (in both orders) fails with ICG_ERR_INPUT, a
 * message naming `blamed` and `reason`, and adds no file to the directory. */
static void expect_refused(const char *good, const char *bad, const char *blamed, const char *reason)
{
    char out[512];
    path_in_dir(out, sizeof out, "refused.icc");
    for (int order = 0; order < 2; order++) {
        const char *shards[2] = {order ? bad : good, order ? good : bad};
        int before = entries_in_dir();
        icg_error err;
        assert_int_equal(icg_merge_files(out, shards, 2, true, NULL, &err), ICG_ERR_INPUT);
        if (!strstr(err.message, blamed) || !strstr(err.message, reason))
            fail_msg("expected '%s' and '%s' in '%s'", blamed, reason, err.message);
        assert_int_equal(entries_in_dir(), before); /* not even a temporary file */
        struct stat sb;
        assert_int_not_equal(stat(out, &sb), 0);
    }
}

static void a_shard_of_another_scene_is_refused(void **state)
{
    (void)state;
    char good[512], bad[512];
    path_in_dir(good, sizeof good, "scene_good.icc");
    path_in_dir(bad, sizeof bad, "scene_bad.icc");
    write_shard(good, 0);
    icg_cache_header h = test_header();
    h.scene_hash = 0xfedcba9876543210ULL;
    icg_record r = rec_at(1, 1, 0, 0.1f, 0);
    save(bad, &h, &r, 1);
    expect_refused(good, bad, bad, "made for another scene than");
    expect_refused(good, bad, "fedcba9876543210", "0123456789abcdef");
}

static void a_shard_with_other_options_is_refused_naming_the_option(void **state)
{
    (void)state;
    char good[512], bad[512], want[1200];
    path_in_dir(good, sizeof good, "options_good.icc");
    path_in_dir(bad, sizeof bad, "options_bad.icc");
    write_shard(good, 0);
    icg_cache_header h = test_header();
    h.options.divisions = 512;
    icg_record r = rec_at(1, 1, 0, 0.1f, 0);
    save(bad, &h, &r, 1);
    expect_refused(good, bad, "made with other ambient options than", "-ad ");
    /* naming both files and both values, whichever came first */
    snprintf(want, sizeof want, "-ad 512 in %s, 1024 in %s", bad, good);
    const char *shards[2] = {good, bad};
    char out[512];
    path_in_dir(out, sizeof out, "refused.icc");
    icg_error err;
    assert_int_equal(icg_merge_files(out, shards, 2, true, NULL, &err), ICG_ERR_INPUT);
    if (!strstr(err.message, want))
        fail_msg("expected '%s' in '%s'", want, err.message);
}

static void a_shard_with_other_bounds_is_refused(void **state)
{
    (void)state;
    char good[512], bad[512];
    path_in_dir(good, sizeof good, "bounds_good.icc");
    path_in_dir(bad, sizeof bad, "bounds_bad.icc");
    write_shard(good, 0);
    icg_cache_header h = test_header();
    h.hi[1] = 10;
    save(bad, &h, NULL, 0);
    expect_refused(good, bad, "other scene bounds than", "9 10 9");
}

static void a_corrupt_truncated_or_future_shard_is_refused(void **state)
{
    (void)state;
    char good[512], bad[512];
    path_in_dir(good, sizeof good, "damage_good.icc");
    path_in_dir(bad, sizeof bad, "damage_bad.icc");
    write_shard(good, 0);
    size_t n;
    unsigned char *b = scratch_slurp(good, &n);

    b[100 + 84 * 7 + 3] ^= 0x40; /* a flipped bit in record 7 */
    spill(bad, b, n);
    expect_refused(good, bad, bad, "corrupt: CRC-32");
    b[100 + 84 * 7 + 3] ^= 0x40;

    spill(bad, b, n - 84);
    expect_refused(good, bad, bad, "truncated");

    b[8] = 7; /* version 7, with a CRC to match */
    uint32_t crc = (uint32_t)crc32(0L, b, (uInt)(n - 4));
    for (int k = 0; k < 4; k++)
        b[n - 4 + k] = (unsigned char)(crc >> (8 * k));
    spill(bad, b, n);
    expect_refused(good, bad, bad, "format version 7, this icgrid reads version 2");
    free(b);

    unlink(bad);
    expect_refused(good, bad, bad, "cannot open");
}

static void no_shards_is_an_input_error(void **state)
{
    (void)state;
    char out[512];
    path_in_dir(out, sizeof out, "none.icc");
    icg_error err;
    assert_int_equal(icg_merge_files(out, NULL, 0, true, NULL, &err), ICG_ERR_INPUT);
    struct stat sb;
    assert_int_not_equal(stat(out, &sb), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_record_covered_by_another_shard_is_pruned),
        cmocka_unit_test(records_of_the_same_shard_are_never_pruned),
        cmocka_unit_test(records_of_different_levels_are_never_pruned),
        cmocka_unit_test(a_small_record_near_a_big_one_is_kept),
        cmocka_unit_test(identical_records_of_several_shards_leave_one),
        cmocka_unit_test(the_limit_is_a_quarter_of_the_level_accuracy_both_ways_in_the_ellipses),
        cmocka_unit_test(the_threaded_searches_decide_as_the_sequential_rule),
        cmocka_unit_test(only_a_kept_record_prunes),
        cmocka_unit_test(a_dense_cluster_is_searched_whole),
        cmocka_unit_test(the_merged_file_is_the_same_for_every_order_of_three_shards),
        cmocka_unit_test(identical_records_go_by_shard_content_not_argument_order),
        cmocka_unit_test(a_shard_given_twice_adds_nothing),
        cmocka_unit_test(a_shard_of_another_scene_is_refused),
        cmocka_unit_test(a_shard_with_other_options_is_refused_naming_the_option),
        cmocka_unit_test(a_shard_with_other_bounds_is_refused),
        cmocka_unit_test(a_corrupt_truncated_or_future_shard_is_refused),
        cmocka_unit_test(no_shards_is_an_input_error),
    };
    return cmocka_run_group_tests(tests, make_dir, remove_dir);
}
