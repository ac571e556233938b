/* merge_cmd.c: `icgrid merge -o OUT.icc [--stats F.json] [-q] SHARDS.icc...`,
 * the merge job of the two-pass pipeline. The outputs are checked before the
 * shards are read, every shard before anything is written. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "base/atomicfile.h"
#include "base/path.h"
#include "base/progress.h"
#include "merge.h"

static void usage(FILE *fp)
{
    fprintf(fp, "usage: icgrid merge -o OUT.icc [--stats F.json] [-q] SHARDS.icc...\n\n"
                "Merges pass-1 cache shards into one cache. Every shard is checked first (the\n"
                "whole file, then the same scene, ambient options and bounds for all); nothing\n"
                "is written unless all are good. A record is pruned when a record of another\n"
                "shard at the same bounce level was kept and each lies well inside the other's\n"
                "region (docs/CACHE.md, \"Merging shards\"). The output is the same, byte for\n"
                "byte, whatever the order of the shards. Prints \"records: in N, pruned M, out K\".\n\n"
                "options:\n"
                "  -o, --output OUT.icc   the merged cache (written to a temporary file, renamed)\n"
                "  --stats F.json         the job's statistics (records, seconds, peak memory)\n"
                "  -q, --quiet            no progress bar and no notes (batch jobs)\n"
                "  -h, --help             this help\n");
}

typedef struct {
    const char *output, *stats;
    bool quiet, help;
    const char **shards;
    size_t shard_count;
} merge_args;

static icg_status parse_args(merge_args *a, int argc, char **argv, icg_error *err)
{
    memset(a, 0, sizeof *a);
    a->shards = calloc(argc > 0 ? (size_t)argc : 1, sizeof *a->shards);
    if (!a->shards)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    bool options_done = false;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (options_done || arg[0] != '-' || !arg[1]) {
            a->shards[a->shard_count++] = arg;
        } else if (!strcmp(arg, "--")) {
            options_done = true;
        } else if (!strcmp(arg, "-h") || !strcmp(arg, "--help")) {
            a->help = true;
        } else if (!strcmp(arg, "-q") || !strcmp(arg, "--quiet")) {
            a->quiet = true;
        } else if (!strcmp(arg, "-o") || !strcmp(arg, "--output") || !strcmp(arg, "--stats")) {
            if (i + 1 >= argc)
                return icg_error_set(err, ICG_ERR_INPUT, "%s needs a file name", arg);
            if (!strcmp(arg, "--stats"))
                a->stats = argv[++i];
            else
                a->output = argv[++i];
        } else {
            return icg_error_set(err, ICG_ERR_INPUT, "unknown option %s (see icgrid merge --help)", arg);
        }
    }
    return ICG_OK;
}

static long peak_memory_bytes(void)
{
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss * 1024L : -1;
}

static void write_stats(FILE *fp, const icg_merge_stats *s, double total_s)
{
    fprintf(fp,
            "{\n  \"command\": \"merge\",\n  \"shards\": %zu,\n  \"records_in\": %llu,\n  \"pruned\": %llu,\n"
            "  \"records_out\": %llu,\n  \"seconds\": {\"read\": %.6f, \"prune\": %.6f, \"write\": %.6f, "
            "\"total\": %.6f},\n  \"peak_memory_bytes\": %ld\n}\n",
            s->shards, (unsigned long long)s->records_in, (unsigned long long)s->pruned,
            (unsigned long long)s->records_out, s->seconds_read, s->seconds_prune, s->seconds_write, total_s,
            peak_memory_bytes());
}

int icg_merge_command(int argc, char **argv)
{
    double t0 = icg_now();
    icg_error err;
    icg_error_clear(&err);
    merge_args a;
    icg_status st = parse_args(&a, argc, argv, &err);
    if (!st && a.help) {
        usage(stdout);
        free(a.shards);
        return 0;
    }
    if (!st && !a.output)
        st = icg_error_set(&err, ICG_ERR_INPUT, "no output file: give -o OUT.icc");
    if (!st && a.shard_count == 0)
        st = icg_error_set(&err, ICG_ERR_INPUT, "no shards given: icgrid merge -o OUT.icc SHARDS.icc...");
    if (!st)
        st = icg_path_check_writable(a.output, "-o", &err);
    if (!st)
        st = icg_path_check_writable(a.stats, "--stats", &err);
    /* The merged cache and the stats are one group: both reach their names
     * or neither does. */
    icg_merge_stats stats;
    icg_atomic_group outputs;
    icg_atomic_group_init(&outputs);
    icg_atomic_file *out = NULL, *stats_out = NULL;
    if (!st)
        st = icg_atomic_group_open(&outputs, a.output, &out, &err);
    if (!st)
        st = icg_merge_files_to(out, a.shards, a.shard_count, a.quiet, &stats, &err);
    if (!st && a.stats)
        st = icg_atomic_group_open(&outputs, a.stats, &stats_out, &err);
    if (!st && stats_out)
        write_stats(stats_out->fp, &stats, icg_now() - t0);
    if (!st)
        st = icg_atomic_group_commit(&outputs, &err);
    else
        icg_atomic_group_abort(&outputs);
    if (!st) {
        printf("records: in %llu, pruned %llu, out %llu\n", (unsigned long long)stats.records_in,
               (unsigned long long)stats.pruned, (unsigned long long)stats.records_out);
        if (fflush(stdout) != 0 || ferror(stdout))
            st = icg_error_set(&err, ICG_ERR_IO, "writing to standard output failed");
    }
    free(a.shards);
    if (st) {
        fprintf(stderr, "icgrid merge: %s\n", err.message);
        return icg_error_exit_code(st);
    }
    return 0;
}
