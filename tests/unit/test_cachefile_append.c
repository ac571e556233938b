/* -af's write-back, merge on write (issue 14, defect 3): the file is re-read
 * under a lock as it is now, only the records made since the start are
 * appended (never those read at the start, nor records already there bit
 * for bit), a file replaced by another scene's is refused and left alone,
 * and processes appending at the same moment lose nothing. */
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
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "scratch_dir.h"

#include "icache/icache.h"

static int make_dir(void **state)
{
    (void)state;
    return scratch_make("cacheappend");
}

static int remove_dir(void **state)
{
    (void)state;
    return scratch_remove();
}

static icg_cache_header test_header(uint64_t hash)
{
    icg_cache_header h;
    memset(&h, 0, sizeof h);
    icg_ambient_options_default(&h.options);
    h.options.bounces = 2;
    h.scene_hash = hash;
    for (int k = 0; k < 3; k++) {
        h.lo[k] = 0;
        h.hi[k] = 100;
    }
    return h;
}

/* Record `id`: its x position tells records apart in the file. */
static icg_record rec(uint32_t id)
{
    icg_record r;
    memset(&r, 0, sizeof r);
    r.pos[0] = (float)id * 0.01f;
    r.normal[2] = 1;
    r.irradiance[0] = r.irradiance[1] = r.irradiance[2] = 1;
    icg_record_make_round(&r, 1);
    r.level = id % 2;
    return r;
}

static void records(icg_record *out, uint32_t first_id, size_t n)
{
    for (size_t i = 0; i < n; i++)
        out[i] = rec(first_id + (uint32_t)i);
}

static void save(const char *path, const icg_record *r, size_t n)
{
    icg_cache_header h = test_header(7);
    icg_error err;
    if (icg_cache_file_save(path, &h, r, n, &err))
        fail_msg("%s", err.message);
}

/* The ids of the file's records, in order, into ids (at most max); returns the count. */
static size_t load_ids(const char *path, uint32_t *ids, size_t max)
{
    icg_cache_header h;
    icg_record *r;
    icg_error err;
    if (icg_cache_file_load(path, &h, &r, &err))
        fail_msg("%s", err.message);
    assert_true(h.record_count <= max);
    for (size_t i = 0; i < h.record_count; i++)
        ids[i] = (uint32_t)lroundf(r[i].pos[0] * 100.0f);
    free(r);
    return (size_t)h.record_count;
}

static void appends_only_the_new_records_to_what_is_there_now(void **state)
{
    (void)state;
    char path[512];
    path_in_dir(path, sizeof path, "shared.icc");
    icg_record base[3], mine[5], theirs[4];
    records(base, 0, 3);
    save(path, base, 3);
    /* this process read base[0..3) and made ids 100.. 101; the other made 200..201 */
    records(mine, 0, 3);
    mine[3] = rec(100);
    mine[4] = rec(101);
    records(theirs, 0, 3);
    theirs[3] = rec(200);
    icg_cache_header h = test_header(7);
    icg_cache_append_stats s;
    icg_error err;
    assert_int_equal(icg_cache_file_append(path, &h, theirs, 4, 3, &s, &err), ICG_OK);
    assert_int_equal(s.on_disk, 3);
    assert_int_equal(s.appended, 1);
    assert_int_equal(icg_cache_file_append(path, &h, mine, 5, 3, &s, &err), ICG_OK);
    assert_int_equal(s.on_disk, 4);
    assert_int_equal(s.appended, 2);
    assert_int_equal(s.duplicates, 0);
    uint32_t ids[16];
    size_t n = load_ids(path, ids, 16);
    /* the file's records in its order, then the new ones: base once, both writers' */
    uint32_t want[] = {0, 1, 2, 200, 100, 101};
    assert_int_equal(n, 6);
    assert_memory_equal(ids, want, sizeof want);
}

static void records_already_in_the_file_are_not_added_again(void **state)
{
    (void)state;
    char path[512];
    path_in_dir(path, sizeof path, "dup.icc");
    icg_record r[4];
    records(r, 0, 4);
    save(path, r, 4);
    /* read nothing at the start (first_new 0), made 2 and 3 again and 9 */
    icg_record again[3] = {rec(2), rec(3), rec(9)};
    icg_cache_header h = test_header(7);
    icg_cache_append_stats s;
    icg_error err;
    assert_int_equal(icg_cache_file_append(path, &h, again, 3, 0, &s, &err), ICG_OK);
    assert_int_equal(s.appended, 1);
    assert_int_equal(s.duplicates, 2);
    uint32_t ids[16];
    uint32_t want[] = {0, 1, 2, 3, 9};
    assert_int_equal(load_ids(path, ids, 16), 5);
    assert_memory_equal(ids, want, sizeof want);
}

static void a_missing_file_gets_every_record(void **state)
{
    (void)state;
    char path[512];
    path_in_dir(path, sizeof path, "gone.icc");
    unlink(path);
    icg_record r[3];
    records(r, 10, 3);
    icg_cache_header h = test_header(7);
    icg_cache_append_stats s;
    icg_error err;
    /* read at the start (first_new 2) but deleted since: nothing else holds them */
    assert_int_equal(icg_cache_file_append(path, &h, r, 3, 2, &s, &err), ICG_OK);
    assert_int_equal(s.on_disk, 0);
    assert_int_equal(s.appended, 3);
    uint32_t ids[8];
    assert_int_equal(load_ids(path, ids, 8), 3);
    assert_int_equal(ids[0], 10);
}

/* The append is refused with `reason` and the file stays byte for byte. */
static void expect_refused_unchanged(const char *path, const icg_cache_header *h, const char *reason)
{
    size_t n0, n1;
    unsigned char *before = scratch_slurp(path, &n0);
    icg_record r[2] = {rec(50), rec(51)};
    icg_error err;
    assert_int_equal(icg_cache_file_append(path, h, r, 2, 0, NULL, &err), ICG_ERR_INPUT);
    if (!strstr(err.message, path) || !strstr(err.message, reason) || !strstr(err.message, "not written back"))
        fail_msg("expected '%s' and '%s' in '%s'", path, reason, err.message);
    unsigned char *after = scratch_slurp(path, &n1);
    assert_int_equal(n0, n1);
    assert_memory_equal(before, after, n0);
    free(before);
    free(after);
}

static void a_file_now_of_another_scene_options_or_damaged_is_left_alone(void **state)
{
    (void)state;
    char path[512];
    path_in_dir(path, sizeof path, "other.icc");
    icg_record r[2];
    records(r, 0, 2);
    save(path, r, 2); /* scene hash 7 */
    icg_cache_header h = test_header(8);
    expect_refused_unchanged(path, &h, "now made for another scene (scene hash 0000000000000007 in the file");
    h = test_header(7);
    h.options.divisions = 512;
    expect_refused_unchanged(path, &h, "now made with other ambient options (-ad 512 here, 1024 in the file)");
    /* a damaged file: one byte of a record changed */
    size_t n;
    unsigned char *b = scratch_slurp(path, &n);
    b[100 + 5] ^= 0x40;
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(b, 1, n, fp), n);
    fclose(fp);
    free(b);
    h = test_header(7);
    expect_refused_unchanged(path, &h, "corrupt: CRC-32");
}

static void only_the_lock_file_is_left_beside_it(void **state)
{
    (void)state;
    char path[512], lock[600];
    path_in_dir(path, sizeof path, "tidy.icc");
    icg_record r[2];
    records(r, 0, 2);
    icg_cache_header h = test_header(7);
    icg_error err;
    assert_int_equal(icg_cache_file_append(path, &h, r, 2, 0, NULL, &err), ICG_OK);
    snprintf(lock, sizeof lock, "%s.lock", path);
    struct stat sb;
    assert_int_equal(stat(lock, &sb), 0);
    DIR *d = opendir(dir);
    assert_non_null(d);
    struct dirent *e;
    while ((e = readdir(d)))
        if (strstr(e->d_name, "tidy.icc.tmp"))
            fail_msg("temporary file left: %s", e->d_name);
    closedir(d);
}

/* Processes appending to one file at once (each its own records, many
 * times): the lock serialises them, so the file ends with every record. */
#define WRITERS 4
#define ROUNDS 20
#define PER_ROUND 100

static int writer(const char *path, int w)
{
    icg_cache_header h = test_header(7);
    icg_record r[PER_ROUND];
    for (int k = 0; k < ROUNDS; k++) {
        records(r, (uint32_t)(10000 * (w + 1) + PER_ROUND * k), PER_ROUND);
        icg_error err;
        if (icg_cache_file_append(path, &h, r, PER_ROUND, 0, NULL, &err)) {
            fprintf(stderr, "writer %d: %s\n", w, err.message);
            return 1;
        }
    }
    return 0;
}

static void concurrent_writers_lose_no_record(void **state)
{
    (void)state;
    char path[512];
    path_in_dir(path, sizeof path, "concurrent.icc");
    unlink(path);
    fflush(NULL);
    pid_t pids[WRITERS];
    for (int w = 0; w < WRITERS; w++) {
        pids[w] = fork();
        assert_true(pids[w] >= 0);
        if (pids[w] == 0)
            _exit(writer(path, w));
    }
    for (int w = 0; w < WRITERS; w++) {
        int status;
        assert_int_equal(waitpid(pids[w], &status, 0), pids[w]);
        assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    static uint32_t ids[WRITERS * ROUNDS * PER_ROUND + 1];
    size_t n = load_ids(path, ids, sizeof ids / sizeof ids[0]);
    assert_int_equal(n, WRITERS * ROUNDS * PER_ROUND);
    /* every writer's records, each once, in the order that writer added them */
    for (int w = 0; w < WRITERS; w++) {
        uint32_t next = (uint32_t)(10000 * (w + 1));
        for (size_t i = 0; i < n; i++)
            if (ids[i] / 10000 == (uint32_t)(w + 1))
                assert_int_equal(ids[i], next++);
        assert_int_equal(next, (uint32_t)(10000 * (w + 1) + ROUNDS * PER_ROUND));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(appends_only_the_new_records_to_what_is_there_now),
        cmocka_unit_test(records_already_in_the_file_are_not_added_again),
        cmocka_unit_test(a_missing_file_gets_every_record),
        cmocka_unit_test(a_file_now_of_another_scene_options_or_damaged_is_left_alone),
        cmocka_unit_test(only_the_lock_file_is_left_beside_it),
        cmocka_unit_test(concurrent_writers_lose_no_record),
    };
    return cmocka_run_group_tests(tests, make_dir, remove_dir);
}
