/* bench/merge: `icgrid merge` at 10^7 records. Writes N synthetic shards
 * (default 4 of 2.5 x 10^6 records) and merges them with icg_merge_files,
 * timing read, prune and write, and prints records/s and the process's peak
 * memory. Records lie on three planes of a 10 m room (floor, ceiling, a
 * wall), two bounce levels (-ab 2 -aa 0.2), radii 3 to 10 cm, normals tilted
 * by up to ~3 degrees. Shard k covers the x range [1.5 k, 1.5 k + 5.5] m, as
 * keyframes along a path would, so neighbouring shards overlap and records
 * get pruned. Record density follows the radii as in a real cache (spacing
 * about the influence radius a x R), so a search finds a handful of
 * neighbours, not hundreds.
 *
 * usage: bench/merge [SHARDS [RECORDS_PER_SHARD [DIR]]]; the files are
 * removed at the end unless DIR is given. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#include "base/progress.h"
#include "icache/icache.h"
#include "merge/merge.h"

#define MAX_SHARDS 64
#define ROOM 10.0f
#define HEIGHT 3.0f
#define SPAN 5.5f  /* x extent of one shard */
#define STEP 1.5f  /* x offset between shards */

static icg_cache_header bench_header(void)
{
    icg_cache_header h;
    memset(&h, 0, sizeof h);
    h.scene_hash = 0x6d65726765626e63ULL;
    icg_ambient_options_default(&h.options);
    h.options.bounces = 2;
    h.options.accuracy = 0.2f;
    for (int k = 0; k < 3; k++)
        h.hi[k] = k == 2 ? HEIGHT : ROOM;
    return h;
}

static icg_record make_record(icg_rng *r, int shard)
{
    icg_record rec;
    memset(&rec, 0, sizeof rec);
    float x = (float)shard * STEP + SPAN * icg_rng_float(r);
    float u = icg_rng_float(r);
    int plane = (int)(3 * icg_rng_float(r));
    float n[3] = {0.05f * (icg_rng_float(r) - 0.5f), 0.05f * (icg_rng_float(r) - 0.5f), 0};
    if (plane == 0) { /* floor */
        float p[3] = {x, ROOM * u, 0};
        memcpy(rec.pos, p, sizeof p);
        n[2] = 1;
    } else if (plane == 1) { /* ceiling */
        float p[3] = {x, ROOM * u, HEIGHT};
        memcpy(rec.pos, p, sizeof p);
        n[2] = -1;
    } else { /* the wall y = 0 */
        float p[3] = {x, 0, HEIGHT * u};
        memcpy(rec.pos, p, sizeof p);
        n[2] = n[1];
        n[1] = 1;
    }
    float len = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; k++) {
        rec.normal[k] = n[k] / len;
        rec.irradiance[k] = 0.5f + icg_rng_float(r);
        rec.rot_grad[k] = 0.1f * (icg_rng_float(r) - 0.5f);
        rec.trans_grad[k] = 0.1f * (icg_rng_float(r) - 0.5f);
    }
    icg_record_make_round(&rec, 0.03f * powf(10.0f / 3.0f, icg_rng_float(r)));
    rec.level = icg_rng_float(r) < 0.7f ? 0 : 1;
    return rec;
}

static void die(const icg_error *err)
{
    fprintf(stderr, "bench/merge: %s\n", err->message);
    exit(1);
}

int main(int argc, char **argv)
{
    int shards = argc > 1 ? atoi(argv[1]) : 4;
    long per_shard = argc > 2 ? atol(argv[2]) : 2500000;
    const char *dir = argc > 3 ? argv[3] : NULL;
    if (shards < 1 || shards > MAX_SHARDS || per_shard < 0) {
        fprintf(stderr, "usage: bench/merge [SHARDS (1-%d) [RECORDS_PER_SHARD [DIR]]]\n", MAX_SHARDS);
        return 2;
    }
    char tmp[512];
    if (!dir) {
        const char *t = getenv("TMPDIR");
        snprintf(tmp, sizeof tmp, "%s/icgrid-bench-merge-XXXXXX", t && *t ? t : "/tmp");
        if (!mkdtemp(tmp)) {
            perror("bench/merge: mkdtemp");
            return 1;
        }
        dir = tmp;
    }
    icg_cache_header h = bench_header();
    icg_record *recs = malloc((size_t)(per_shard ? per_shard : 1) * sizeof *recs);
    if (!recs) {
        fprintf(stderr, "bench/merge: out of memory\n");
        return 1;
    }
    char paths[MAX_SHARDS][600], out[600];
    const char *names[MAX_SHARDS];
    icg_error err;
    double t0 = icg_now();
    for (int s = 0; s < shards; s++) {
        icg_rng r;
        icg_rng_seed(&r, (uint64_t)s + 1, 11);
        for (long i = 0; i < per_shard; i++)
            recs[i] = make_record(&r, s);
        snprintf(paths[s], sizeof paths[s], "%s/shard%02d.icc", dir, s);
        names[s] = paths[s];
        if (icg_cache_file_save(paths[s], &h, recs, (size_t)per_shard, &err))
            die(&err);
    }
    free(recs);
    double made = icg_now() - t0;
    snprintf(out, sizeof out, "%s/merged.icc", dir);

    icg_merge_stats st;
    double t1 = icg_now();
    if (icg_merge_files(out, names, (size_t)shards, true, &st, &err))
        die(&err);
    double total = icg_now() - t1;
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);

    printf("shards                  : %d x %ld records (written in %.1f s, not timed below)\n", shards, per_shard,
           made);
    printf("records in / pruned / out: %llu / %llu (%.1f%%) / %llu\n", (unsigned long long)st.records_in,
           (unsigned long long)st.pruned, st.records_in ? 100.0 * (double)st.pruned / (double)st.records_in : 0.0,
           (unsigned long long)st.records_out);
    printf("seconds read            : %.2f\n", st.seconds_read);
    printf("seconds prune           : %.2f (canonical order %.2f, FLANN radius searches %.2f)\n",
           st.seconds_prune, st.seconds_order, st.seconds_prune - st.seconds_order);
    printf("seconds write           : %.2f\n", st.seconds_write);
    printf("seconds total           : %.2f\n", total);
    printf("records/s (in, total)   : %.3g\n", total > 0 ? (double)st.records_in / total : 0.0);
    printf("peak memory (process)   : %.1f MiB (%.1f bytes per record in)\n", ru.ru_maxrss / 1024.0,
           st.records_in ? ru.ru_maxrss * 1024.0 / (double)st.records_in : 0.0);

    if (dir == tmp) {
        for (int s = 0; s < shards; s++)
            unlink(paths[s]);
        unlink(out);
        rmdir(tmp);
    }
    return 0;
}
