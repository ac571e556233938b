/* cachefile_append.c: -af's write-back when several processes share one
 * cache file (docs/CACHE.md, "Sharing an -af file").
 *
 * Radiance appends its new values to the ambient file in place, under an
 * fcntl lock, after loading what other processes appended since it last
 * looked (ambient.c's ambsync). An .icc file ends in a CRC-32 over all of
 * it and is only ever replaced by rename, so that a reader or a killed
 * writer never sees half a file; appending in place would break both. So a
 * writer here locks, reads the whole file as it is now, writes those
 * records and its own new ones to a temporary file, renames that onto the
 * file, and only then unlocks: whoever takes the lock next reads a file
 * that holds every record written before. Readers take no lock (they see
 * the old file or the new one, each complete). */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "base/filelock.h"
#include "icache_internal.h"

typedef struct {
    const icg_record *disk; /* the file's records, first, in the file's order */
    size_t disk_count;
    icg_record_source get;  /* then the new records kept, in their order */
    const void *source;
    const size_t *keep;     /* their indices in source */
} joined;

static const icg_record *joined_record(const void *p, size_t i)
{
    const joined *j = p;
    return i < j->disk_count ? &j->disk[i] : j->get(j->source, j->keep[i - j->disk_count]);
}

/* icg_record has no padding (68 bytes of 4-byte fields, asserted in
 * cachefile.c), so memcmp orders records by their bits: equal means the
 * same record, -0 and +0 differ, as a merge sees them */
static int compare_records(const void *a, const void *b)
{
    return memcmp(*(const icg_record *const *)a, *(const icg_record *const *)b, sizeof(icg_record));
}

/* Says that nothing was written and why, after the reason in err. */
static icg_status not_written(icg_error *err, icg_status st, size_t new_count)
{
    char why[ICG_ERROR_MAX];
    snprintf(why, sizeof why, "%s", err ? err->message : "");
    return icg_error_set(err, st, "%s; this process's %zu new records were not written back (the file is left as "
                         "it is: write them with --cache-out next time)", why, new_count);
}

static icg_status append(const char *path, const icg_cache_header *header, icg_record_source get,
                         const void *source, size_t count, size_t first_new, icg_cache_append_stats *stats,
                         icg_error *err)
{
    if (first_new > count)
        first_new = count;
    icg_file_lock lock;
    icg_status st = icg_file_lock_acquire(&lock, path, err);
    if (st)
        return st;
    icg_record *disk = NULL;
    const icg_record **sorted = NULL;
    size_t *keep = NULL, disk_count = 0, kept = 0, duplicates = 0, from = first_new;
    struct stat sb;
    if (stat(path, &sb) != 0 && errno == ENOENT) {
        from = 0; /* gone since the start: nothing holds the records read then */
    } else {
        /* as it is now, checked whole: another writer may have added records */
        icg_cache_header now;
        st = icg_cache_file_load(path, &now, &disk, err);
        if (st) {
            st = not_written(err, st, count - first_new);
            goto done;
        }
        char why[512];
        if (now.scene_hash != header->scene_hash) {
            st = icg_error_set(err, ICG_ERR_INPUT,
                               "%s: now made for another scene (scene hash %016" PRIx64 " in the file, %016" PRIx64
                               " here): written by another process since this one started",
                               path, now.scene_hash, header->scene_hash);
            st = not_written(err, st, count - first_new);
            goto done;
        }
        if (icg_ambient_options_differ(&header->options, &now.options, "here", "in the file", why, sizeof why)) {
            st = icg_error_set(err, ICG_ERR_INPUT,
                               "%s: now made with other ambient options (%s): written by another process since this one started",
                               path, why);
            st = not_written(err, st, count - first_new);
            goto done;
        }
        disk_count = (size_t)now.record_count;
    }
    sorted = malloc((disk_count ? disk_count : 1) * sizeof *sorted);
    keep = malloc((count - from ? count - from : 1) * sizeof *keep);
    if (!sorted || !keep) {
        st = icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory for %zu records", path, disk_count + count);
        goto done;
    }
    for (size_t i = 0; i < disk_count; i++)
        sorted[i] = &disk[i];
    qsort(sorted, disk_count, sizeof *sorted, compare_records);
    for (size_t i = from; i < count; i++) {
        const icg_record *r = get(source, i);
        if (!r) {
            st = icg_error_set(err, ICG_ERR_IO, "%s: not written: record %zu missing", path, i);
            goto done;
        }
        /* the same record twice is the same estimate twice (a rerun of the same render) */
        if (disk_count && bsearch(&r, sorted, disk_count, sizeof *sorted, compare_records))
            duplicates++;
        else
            keep[kept++] = i;
    }
    joined j = {disk, disk_count, get, source, keep};
    st = icg_cachefile_write(path, header, disk_count + kept, joined_record, &j, err);
    if (!st && stats) {
        stats->on_disk = disk_count;
        stats->appended = kept;
        stats->duplicates = duplicates;
    }

done:
    /* after the rename: the next writer reads the file with these records */
    icg_file_lock_release(&lock);
    free(keep);
    free(sorted);
    free(disk);
    return st;
}

static const icg_record *array_record(const void *records, size_t index)
{
    return (const icg_record *)records + index;
}

static const icg_record *cache_record(const void *cache, size_t index) { return icg_cache_record(cache, index); }

icg_status icg_cache_file_append(const char *path, const icg_cache_header *header, const icg_record *records,
                                 size_t count, size_t first_new, icg_cache_append_stats *stats, icg_error *err)
{
    return append(path, header, array_record, records, count, first_new, stats, err);
}

icg_status icg_cache_write_back(const icg_cache *cache, const char *path, icg_cache_append_stats *stats,
                                icg_error *err)
{
    icg_cache_header h;
    memset(&h, 0, sizeof h);
    h.scene_hash = icg_cache_scene_hash(cache);
    h.options = *icg_cache_options(cache);
    icg_cache_bounds(cache, h.lo, h.hi);
    return append(path, &h, cache_record, cache, icg_cache_count(cache), icg_cache_base_count(cache), stats, err);
}
