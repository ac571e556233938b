/* fuzz_cache: the bytes as an .icc cache file, through every reader:
 * icg_cache_read_header without and with verification, icg_cache_file_load
 * (what `icgrid cache` and the merge use), and icg_cache_read into a cache
 * (what a render with --cache-in or -af does), followed by lookups.
 *
 * A random file almost never has a right CRC-32, which would stop the
 * readers before the records' values are checked; so each input is read
 * twice: as it is, and with its last four bytes replaced by the CRC-32 of
 * the rest (what a hostile writer would do). icg_cache_read needs a cache
 * made with the file's own options and bounds, as a render with those
 * options would make: only when they are within what `icgrid render`
 * accepts (-ab 0..100, -ar 0..2^24, -ad 1..2^20, -as 0..2^20, a scene
 * inside ICG_COORD_MAX). */
#include <math.h>
#include <stdlib.h>
#include <zlib.h>

#include "fuzz_common.h"
#include "icache/icache.h"

#define ICC_HEADER 100
#define ICC_TRAILER 4

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static bool renderable(const icg_cache_header *h)
{
    const icg_ambient_options *o = &h->options;
    if (o->bounces < 0 || o->bounces > 100 || !(o->accuracy >= 0 && o->accuracy < 1) || o->resolution < 0 ||
        o->resolution > (1 << 24) || o->divisions < 1 || o->divisions > (1 << 20) || o->supersamples < 0 ||
        o->supersamples > (1 << 20))
        return false;
    for (int k = 0; k < 3; k++)
        if (!(fabsf(h->lo[k]) <= 1e15f && fabsf(h->hi[k]) <= 1e15f && h->lo[k] <= h->hi[k]))
            return false;
    return true;
}

static void read_all(const char *path)
{
    icg_cache_header h;
    icg_error err = {0};
    (void)icg_cache_read_header(path, false, &h, &err);
    (void)icg_cache_read_header(path, true, &h, &err);

    icg_record *recs = NULL;
    icg_status st = icg_cache_file_load(path, &h, &recs, &err);
    if (st) {
        if (recs)
            abort(); /* a failure hands back nothing */
        return;
    }
    if (h.record_count > 0 && !recs)
        abort();

    if (renderable(&h)) {
        icg_cache *cache = NULL;
        if (icg_cache_create(&cache, &h.options, h.lo, h.hi, h.scene_hash, &err) == ICG_OK) {
            if (icg_cache_read(cache, path, true, &err) == ICG_OK)
                for (uint64_t i = 0; i < h.record_count && i < 16; i++) {
                    float e[3];
                    (void)icg_cache_lookup(cache, (int)recs[i].level, recs[i].pos, recs[i].normal, e);
                }
            icg_cache_free(cache);
        }
    }
    free(recs);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    read_all(fuzz_write_input("input.icc", data, size));
    if (size >= ICC_HEADER + ICC_TRAILER) {
        uint8_t *fixed = malloc(size);
        if (!fixed)
            return 0;
        memcpy(fixed, data, size);
        uint32_t crc = (uint32_t)crc32(crc32(0L, Z_NULL, 0), fixed, (uInt)(size - ICC_TRAILER));
        for (int k = 0; k < 4; k++)
            fixed[size - ICC_TRAILER + (size_t)k] = (uint8_t)(crc >> (8 * k));
        read_all(fuzz_write_input("input.icc", fixed, size));
        free(fixed);
    }
    return 0;
}
