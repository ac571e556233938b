/* Insertions from several threads while others look up: no lost records, no
 * torn reads. Meant to run under ThreadSanitizer (`make tsan`) as well. */
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "icache/icache_internal.h"

#define WRITERS 3
#define READERS 3
#define PER_WRITER 6000

static icg_cache *shared_cache;
static _Atomic int writers_done;

static icg_record record_of(int writer, int i)
{
    icg_rng rng;
    icg_rng_seed(&rng, (uint64_t)writer * 1000003u + (uint64_t)i, 9);
    icg_record r;
    memset(&r, 0, sizeof r);
    for (int k = 0; k < 3; k++)
        r.pos[k] = 20 * icg_rng_float(&rng) - 10;
    r.normal[2] = 1;
    r.irradiance[0] = r.irradiance[1] = r.irradiance[2] = (float)(writer * PER_WRITER + i + 1);
    icg_record_make_round(&r, 0.05f + icg_rng_float(&rng));
    return r;
}

static void *writer(void *arg)
{
    int w = (int)(intptr_t)arg;
    icg_error err;
    for (int i = 0; i < PER_WRITER; i++) {
        icg_record r = record_of(w, i);
        if (icg_cache_insert(shared_cache, &r, &err) != ICG_OK)
            return (void *)1;
    }
    atomic_fetch_add(&writers_done, 1);
    return NULL;
}

static void *reader(void *arg)
{
    icg_rng rng;
    icg_rng_seed(&rng, (uint64_t)(intptr_t)arg, 3);
    long bad = 0;
    float n[3] = {0, 0, 1};
    while (atomic_load(&writers_done) < WRITERS) {
        float p[3] = {20 * icg_rng_float(&rng) - 10, 20 * icg_rng_float(&rng) - 10, 20 * icg_rng_float(&rng) - 10};
        float e[3];
        /* any answer must be a weighted mean of whole records: finite, positive, grey */
        if (icg_cache_lookup(shared_cache, 0, p, n, e) && (!(e[0] > 0) || !isfinite(e[0]) || e[0] != e[1]))
            bad++;
    }
    return (void *)(intptr_t)bad;
}

typedef struct {
    const icg_record *want;
    bool found;
} find_ctx;

static void find(void *arg, const icg_record *rec)
{
    find_ctx *f = arg;
    f->found |= memcmp(rec, f->want, sizeof *rec) == 0;
}

static void concurrent_inserts_and_lookups_lose_nothing(void **state)
{
    (void)state;
    icg_ambient_options opt;
    icg_ambient_options_default(&opt);
    opt.bounces = 1;
    opt.accuracy = 0.3f;
    float lo[3] = {-10, -10, -10}, hi[3] = {10, 10, 10};
    icg_error err;
    assert_int_equal(icg_cache_create(&shared_cache, &opt, lo, hi, 1, &err), ICG_OK);
    pthread_t w[WRITERS], r[READERS];
    for (int i = 0; i < READERS; i++)
        pthread_create(&r[i], NULL, reader, (void *)(intptr_t)(i + 1));
    for (int i = 0; i < WRITERS; i++)
        pthread_create(&w[i], NULL, writer, (void *)(intptr_t)i);
    for (int i = 0; i < WRITERS; i++) {
        void *res;
        pthread_join(w[i], &res);
        assert_null(res);
    }
    for (int i = 0; i < READERS; i++) {
        void *res;
        pthread_join(r[i], &res);
        assert_int_equal((intptr_t)res, 0);
    }
    assert_int_equal(icg_cache_count(shared_cache), WRITERS * PER_WRITER);
    /* every record is in the octree: a lookup at its own point finds it */
    float n[3] = {0, 0, 1};
    for (int wr = 0; wr < WRITERS; wr++)
        for (int i = 0; i < PER_WRITER; i++) {
            icg_record rec = record_of(wr, i);
            find_ctx f = {&rec, false};
            icg_octree_visit(&shared_cache->levels[0], rec.pos, find, &f);
            assert_true(f.found);
            float e[3];
            assert_true(icg_cache_lookup(shared_cache, 0, rec.pos, n, e));
        }
    icg_cache_free(shared_cache);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(concurrent_inserts_and_lookups_lose_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
