/* merge_internal.h: what the merge's files share; not part of the contract. */
#ifndef ICG_MERGE_INTERNAL_H
#define ICG_MERGE_INTERNAL_H

#include "base/progress.h"
#include "merge.h"

/* A total order on a record's contents (level, then every float by value,
 * -0 before +0): 0 exactly when the two records are bit for bit the same. */
int icg_merge_record_cmp(const icg_record *a, const icg_record *b);

/* Sorts records and their shard numbers together into the canonical order
 * (merge.h, icg_merge_records). */
icg_status icg_merge_sort(const float lo[3], const float hi[3], icg_record *records, uint32_t *shard, size_t count,
                          icg_error *err);

/* For records in canonical order: keep[i] = 0 when an earlier kept record of
 * another shard at the same level makes records[i] redundant, else 1.
 * `progress` (may be NULL) counts the records decided. */
icg_status icg_merge_prune(const icg_ambient_options *opt, const icg_record *records, const uint32_t *shard,
                           size_t count, unsigned char *keep, icg_progress *progress, icg_error *err);

#endif
