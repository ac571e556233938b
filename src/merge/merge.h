/* merge: the merge step of the two-pass pipeline (DESIGN.md). Pass-1 cache
 * shards (.icc) are validated together, their records merged, records that
 * another shard already covers pruned (a FLANN radius search on positions),
 * and the rest written in one canonical order, so the merged file does not
 * depend on the order of the shards (docs/CACHE.md, "Merging shards"). */
#ifndef ICG_MERGE_H
#define ICG_MERGE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "base/error.h"
#include "icache/icache.h"

/* What a merge did, for the `records:` line and --stats. */
typedef struct {
    size_t shards;
    uint64_t records_in, pruned, records_out;
    double seconds_read;   /* reading and validating the shards */
    double seconds_prune;  /* canonical order and pruning */
    double seconds_order;  /* of which the canonical order */
    double seconds_write;  /* writing the merged file */
} icg_merge_stats;

/* The pruning criterion: whether record r is redundant given q, a kept
 * record of another shard at the same level, at that level's accuracy a.
 * True when r and q are identical, or when each lies well inside the other's
 * region: icg_record_distance(q, P_r) < a/4 and icg_record_distance(r, P_q)
 * < a/4, their normals less than half a lookup's angle apart. The second
 * distance keeps a small record near geometry that a big record merely
 * overlaps. */
bool icg_merge_redundant(const icg_record *r, const icg_record *q, float accuracy);

/* Merges records in memory: records[i] comes from shard shard[i]. Sorts
 * both arrays into the canonical order (level, Morton order of the position
 * within the bounds lo..hi, then every field; identical records by shard),
 * prunes by icg_merge_redundant in that order (a record is pruned only by an
 * earlier kept record of another shard, at the accuracy of its level under
 * `opt`), and moves the kept records to the front, still in canonical order:
 * *kept of them. The result depends on the shard numbers only through which
 * are equal, and through the order of identical records of different shards
 * (number the shards by their content, as icg_merge_files does, for a result
 * that ignores the order they were given in). */
icg_status icg_merge_records(const icg_ambient_options *opt, const float lo[3], const float hi[3],
                             icg_record *records, uint32_t *shard, size_t count, size_t *kept, icg_error *err);

/* Reads and validates every shard (each file whole, then the same scene
 * hash, ambient options and bounds for all), merges them with
 * icg_merge_records and writes the result to `out` (a temporary file renamed
 * into place). Nothing is written unless every shard is valid; a bad shard is
 * ICG_ERR_INPUT with a message naming the file and the reason. `quiet`: no
 * progress bar and no notes on stderr. `stats` may be NULL. */
icg_status icg_merge_files(const char *out, const char *const *shards, size_t count, bool quiet,
                           icg_merge_stats *stats, icg_error *err);
/* The same into an open output (one of the merge job's group of outputs),
 * which the caller commits or aborts. */
icg_status icg_merge_files_to(icg_atomic_file *out, const char *const *shards, size_t count, bool quiet,
                              icg_merge_stats *stats, icg_error *err);

/* `icgrid merge -o OUT.icc [--stats F.json] [-q] SHARDS.icc...`: returns the
 * exit status (2 for bad input). */
int icg_merge_command(int argc, char **argv);

#endif
