/* cachefile.c: the .icc cache file (docs/CACHE_FORMAT.md). Little-endian,
 * every field written explicitly, so the bytes depend neither on struct
 * padding nor on the host's byte order; a CRC-32 trailer over everything
 * before it. A file is checked whole (size against the header's count, the
 * CRC-32, the values of every record) before anything is inserted. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <zlib.h>

#include "base/input.h"
#include "base/atomicfile.h"
#include "icache_internal.h"

#define ICC_MAGIC "ICGCACHE"
#define ICC_MAGIC_SIZE 8
#define ICC_VERSION 2u /* 1: Ward's round records (icgrid before the Hessian), refused */
#define ICC_HEADER_SIZE 100u
#define ICC_RECORD_SIZE 84u
#define ICC_TRAILER_SIZE 4u
/* records decoded per read or write */
#define ICC_CHUNK_RECORDS 4096u

/* header offsets */
enum {
    OFF_MAGIC = 0,
    OFF_VERSION = 8,
    OFF_HEADER_SIZE = 12,
    OFF_RECORD_SIZE = 16,
    OFF_RESERVED = 20,
    OFF_COUNT = 24,
    OFF_SCENE_HASH = 32,
    OFF_BOUNCES = 40,
    OFF_ACCURACY = 44,
    OFF_RESOLUTION = 48,
    OFF_DIVISIONS = 52,
    OFF_SUPERSAMPLES = 56,
    OFF_AMBIENT_VALUE = 60,
    OFF_MAX_REFLECTIONS = 72,
    OFF_LO = 76,
    OFF_HI = 88,
    OFF_HEADER_END = 100
};

_Static_assert(OFF_HEADER_END == ICC_HEADER_SIZE, "header layout");
_Static_assert(sizeof(icg_record) == ICC_RECORD_SIZE, "icg_record is 84 bytes");
_Static_assert(sizeof(float) == 4, "IEEE single floats");

/* ---- little-endian encoding ---- */

static void put_u32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v;
    p[1] = (unsigned char)(v >> 8);
    p[2] = (unsigned char)(v >> 16);
    p[3] = (unsigned char)(v >> 24);
}

static void put_u64(unsigned char *p, uint64_t v)
{
    put_u32(p, (uint32_t)v);
    put_u32(p + 4, (uint32_t)(v >> 32));
}

static void put_i32(unsigned char *p, int32_t v) { put_u32(p, (uint32_t)v); }

static void put_f32(unsigned char *p, float v)
{
    uint32_t u;
    memcpy(&u, &v, 4);
    put_u32(p, u);
}

static uint32_t get_u32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static uint64_t get_u64(const unsigned char *p) { return (uint64_t)get_u32(p) | (uint64_t)get_u32(p + 4) << 32; }

static int32_t get_i32(const unsigned char *p)
{
    uint32_t u = get_u32(p);
    int32_t v;
    memcpy(&v, &u, 4);
    return v;
}

static float get_f32(const unsigned char *p)
{
    uint32_t u = get_u32(p);
    float v;
    memcpy(&v, &u, 4);
    return v;
}

static void encode_header(unsigned char *p, const icg_cache_header *h)
{
    memset(p, 0, ICC_HEADER_SIZE);
    memcpy(p + OFF_MAGIC, ICC_MAGIC, ICC_MAGIC_SIZE);
    put_u32(p + OFF_VERSION, ICC_VERSION);
    put_u32(p + OFF_HEADER_SIZE, ICC_HEADER_SIZE);
    put_u32(p + OFF_RECORD_SIZE, ICC_RECORD_SIZE);
    put_u32(p + OFF_RESERVED, 0);
    put_u64(p + OFF_COUNT, h->record_count);
    put_u64(p + OFF_SCENE_HASH, h->scene_hash);
    put_i32(p + OFF_BOUNCES, h->options.bounces);
    put_f32(p + OFF_ACCURACY, h->options.accuracy);
    put_i32(p + OFF_RESOLUTION, h->options.resolution);
    put_i32(p + OFF_DIVISIONS, h->options.divisions);
    put_i32(p + OFF_SUPERSAMPLES, h->options.supersamples);
    for (int k = 0; k < 3; k++)
        put_f32(p + OFF_AMBIENT_VALUE + 4 * k, h->options.ambient_value[k]);
    put_i32(p + OFF_MAX_REFLECTIONS, h->options.max_reflections);
    for (int k = 0; k < 3; k++) {
        put_f32(p + OFF_LO + 4 * k, h->lo[k]);
        put_f32(p + OFF_HI + 4 * k, h->hi[k]);
    }
}

/* The fields after the sizes (magic, version and sizes are checked first). */
static void decode_header(const unsigned char *p, icg_cache_header *h)
{
    memset(h, 0, sizeof *h);
    h->version = get_u32(p + OFF_VERSION);
    h->record_size = get_u32(p + OFF_RECORD_SIZE);
    h->record_count = get_u64(p + OFF_COUNT);
    h->scene_hash = get_u64(p + OFF_SCENE_HASH);
    h->options.bounces = get_i32(p + OFF_BOUNCES);
    h->options.accuracy = get_f32(p + OFF_ACCURACY);
    h->options.resolution = get_i32(p + OFF_RESOLUTION);
    h->options.divisions = get_i32(p + OFF_DIVISIONS);
    h->options.supersamples = get_i32(p + OFF_SUPERSAMPLES);
    for (int k = 0; k < 3; k++)
        h->options.ambient_value[k] = get_f32(p + OFF_AMBIENT_VALUE + 4 * k);
    h->options.max_reflections = get_i32(p + OFF_MAX_REFLECTIONS);
    for (int k = 0; k < 3; k++) {
        h->lo[k] = get_f32(p + OFF_LO + 4 * k);
        h->hi[k] = get_f32(p + OFF_HI + 4 * k);
    }
}

/* record offsets: the fields of icg_record in order */
static void encode_record(unsigned char *p, const icg_record *r)
{
    for (int k = 0; k < 3; k++) {
        put_f32(p + 0 + 4 * k, r->pos[k]);
        put_f32(p + 12 + 4 * k, r->normal[k]);
        put_f32(p + 24 + 4 * k, r->irradiance[k]);
    }
    put_f32(p + 36, r->radius[0]);
    put_f32(p + 40, r->radius[1]);
    for (int k = 0; k < 3; k++) {
        put_f32(p + 44 + 4 * k, r->axis[k]);
        put_f32(p + 56 + 4 * k, r->rot_grad[k]);
        put_f32(p + 68 + 4 * k, r->trans_grad[k]);
    }
    put_u32(p + 80, r->level);
}

static void decode_record(const unsigned char *p, icg_record *r)
{
    memset(r, 0, sizeof *r);
    for (int k = 0; k < 3; k++) {
        r->pos[k] = get_f32(p + 0 + 4 * k);
        r->normal[k] = get_f32(p + 12 + 4 * k);
        r->irradiance[k] = get_f32(p + 24 + 4 * k);
    }
    r->radius[0] = get_f32(p + 36);
    r->radius[1] = get_f32(p + 40);
    for (int k = 0; k < 3; k++) {
        r->axis[k] = get_f32(p + 44 + 4 * k);
        r->rot_grad[k] = get_f32(p + 56 + 4 * k);
        r->trans_grad[k] = get_f32(p + 68 + 4 * k);
    }
    r->level = get_u32(p + 80);
}

static uint32_t crc_update(uint32_t crc, const unsigned char *p, size_t n)
{
    while (n > 0) {
        uInt part = n > 0x40000000u ? 0x40000000u : (uInt)n;
        crc = (uint32_t)crc32(crc, p, part);
        p += part;
        n -= part;
    }
    return crc;
}

/* ---- value checks ---- */

static bool finite3(const float v[3]) { return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]); }

/* Options or bounds in a header that icgrid never writes; names the field
 * and its range in why. The options are held to the ranges `icgrid render`
 * accepts: beyond them a value is damage or a crafted file, and the readers
 * size arrays and loops by some of them (cache info prints one line a
 * level, a cache makes one octree a level). */
static bool header_values_bad(const icg_cache_header *h, char *why, size_t size)
{
    if (!icg_ambient_options_valid(&h->options, why, size))
        return true;
    if (!finite3(h->lo) || !finite3(h->hi) || h->lo[0] > h->hi[0] || h->lo[1] > h->hi[1] || h->lo[2] > h->hi[2])
        return snprintf(why, size, "bounding box (%g %g %g) to (%g %g %g) is not a finite box", (double)h->lo[0],
                        (double)h->lo[1], (double)h->lo[2], (double)h->hi[0], (double)h->hi[1], (double)h->hi[2]),
               true;
    return false;
}

/* Non-finite or impossible values in a record of a cache made with `bounces`. */
static bool record_values_bad(const icg_record *r, int32_t bounces, char *why, size_t size)
{
    if (!finite3(r->pos))
        return snprintf(why, size, "position %g %g %g is not finite", (double)r->pos[0], (double)r->pos[1],
                        (double)r->pos[2]),
               true;
    double n2 = (double)r->normal[0] * r->normal[0] + (double)r->normal[1] * r->normal[1] +
                (double)r->normal[2] * r->normal[2];
    if (!finite3(r->normal) || !(fabs(n2 - 1.0) <= 1e-3))
        return snprintf(why, size, "normal %g %g %g is not a unit vector", (double)r->normal[0],
                        (double)r->normal[1], (double)r->normal[2]),
               true;
    if (!finite3(r->irradiance) || r->irradiance[0] < 0 || r->irradiance[1] < 0 || r->irradiance[2] < 0)
        return snprintf(why, size, "irradiance %g %g %g is not finite and non-negative", (double)r->irradiance[0],
                        (double)r->irradiance[1], (double)r->irradiance[2]),
               true;
    if (!isfinite(r->radius[0]) || !isfinite(r->radius[1]) || !(r->radius[0] > 0) || !(r->radius[1] >= r->radius[0]))
        return snprintf(why, size, "radii %g %g are not finite, positive and in increasing order",
                        (double)r->radius[0], (double)r->radius[1]),
               true;
    double u2 = (double)r->axis[0] * r->axis[0] + (double)r->axis[1] * r->axis[1] + (double)r->axis[2] * r->axis[2];
    double un = (double)r->axis[0] * r->normal[0] + (double)r->axis[1] * r->normal[1] + (double)r->axis[2] * r->normal[2];
    if (!finite3(r->axis) || !(fabs(u2 - 1.0) <= 1e-3) || !(fabs(un) <= 1e-3))
        return snprintf(why, size, "axis %g %g %g is not a unit vector in the tangent plane", (double)r->axis[0],
                        (double)r->axis[1], (double)r->axis[2]),
               true;
    if (!finite3(r->rot_grad))
        return snprintf(why, size, "rotational gradient %g %g %g is not finite", (double)r->rot_grad[0],
                        (double)r->rot_grad[1], (double)r->rot_grad[2]),
               true;
    if (!finite3(r->trans_grad))
        return snprintf(why, size, "translational gradient %g %g %g is not finite", (double)r->trans_grad[0],
                        (double)r->trans_grad[1], (double)r->trans_grad[2]),
               true;
    if (bounces < 0 || r->level >= (uint32_t)bounces)
        return snprintf(why, size, "bounce level %" PRIu32 " is not below -ab %" PRId32, r->level, bounces), true;
    return false;
}

/* ---- reading ---- */

static icg_status read_exact(FILE *fp, const char *path, void *buf, size_t n, icg_error *err)
{
    if (fread(buf, 1, n, fp) != n) {
        if (ferror(fp))
            return icg_error_set(err, ICG_ERR_IO, "%s: read failed: %s", path, strerror(errno));
        /* the size was checked against fstat: the file shrank while we read it */
        return icg_error_set(err, ICG_ERR_INPUT, "%s: truncated while being read", path);
    }
    return ICG_OK;
}

/* Opens and checks a file. Always: magic, version, sizes, the file size
 * against the header's record count. With `verify`: also the CRC-32 and the
 * values of every record. With `records`: decodes them into a new array
 * (verify is then implied). Nothing is allocated for the caller on failure. */
static icg_status load(const char *path, icg_cache_header *header, icg_record **records, bool verify,
                       icg_error *err)
{
    if (records) {
        *records = NULL;
        verify = true;
    }
    FILE *fp;
    uint64_t file_size;
    icg_status opened = icg_input_open(path, "rb", "cache file", &fp, &file_size, err);
    if (opened)
        return opened;
    unsigned char head[ICC_HEADER_SIZE];
    size_t head_len = file_size < ICC_HEADER_SIZE ? (size_t)file_size : ICC_HEADER_SIZE;
    icg_status st = read_exact(fp, path, head, head_len, err);
    icg_record *recs = NULL;
    unsigned char *chunk = NULL;
    if (st)
        goto done;

    if (head_len < ICC_MAGIC_SIZE || memcmp(head, ICC_MAGIC, ICC_MAGIC_SIZE) != 0) {
        st = icg_error_set(err, ICG_ERR_INPUT, "%s: not an icgrid cache file (bad magic)", path);
        goto done;
    }
    if (head_len < OFF_VERSION + 4) {
        st = icg_error_set(err, ICG_ERR_INPUT, "%s: truncated: %" PRIu64 " bytes, shorter than a header", path,
                           file_size);
        goto done;
    }
    uint32_t version = get_u32(head + OFF_VERSION);
    if (version == 1) { /* Ward's round records: their radii mean something else */
        st = icg_error_set(err, ICG_ERR_INPUT,
                           "%s: format version 1 (round records, icgrid before Hessian-sized records); "
                           "this icgrid reads version %u: make the cache again",
                           path, ICC_VERSION);
        goto done;
    }
    if (version != ICC_VERSION) {
        st = icg_error_set(err, ICG_ERR_INPUT, "%s: format version %" PRIu32 ", this icgrid reads version %u",
                           path, version, ICC_VERSION);
        goto done;
    }
    if (head_len < ICC_HEADER_SIZE) {
        st = icg_error_set(err, ICG_ERR_INPUT,
                           "%s: truncated: %" PRIu64 " bytes, shorter than the %u-byte header", path, file_size,
                           ICC_HEADER_SIZE);
        goto done;
    }
    uint32_t header_size = get_u32(head + OFF_HEADER_SIZE);
    if (header_size != ICC_HEADER_SIZE) {
        st = icg_error_set(err, ICG_ERR_INPUT, "%s: header size %" PRIu32 ", version %u has %u", path,
                           header_size, ICC_VERSION, ICC_HEADER_SIZE);
        goto done;
    }
    uint32_t record_size = get_u32(head + OFF_RECORD_SIZE);
    if (record_size != ICC_RECORD_SIZE) {
        st = icg_error_set(err, ICG_ERR_INPUT, "%s: record size %" PRIu32 ", version %u has %u", path,
                           record_size, ICC_VERSION, ICC_RECORD_SIZE);
        goto done;
    }
    uint32_t reserved = get_u32(head + OFF_RESERVED);
    if (reserved != 0) {
        st = icg_error_set(err, ICG_ERR_INPUT, "%s: reserved header field is 0x%08" PRIx32 ", version %u has 0",
                           path, reserved, ICC_VERSION);
        goto done;
    }
    icg_cache_header h;
    decode_header(head, &h);

    /* the size the count implies, without overflow: a huge count is a short file */
    uint64_t max_count = (UINT64_MAX - ICC_HEADER_SIZE - ICC_TRAILER_SIZE) / ICC_RECORD_SIZE;
    uint64_t expected = h.record_count > max_count
                            ? UINT64_MAX
                            : ICC_HEADER_SIZE + h.record_count * ICC_RECORD_SIZE + ICC_TRAILER_SIZE;
    if (file_size < expected) {
        if (expected == UINT64_MAX)
            st = icg_error_set(err, ICG_ERR_INPUT,
                               "%s: truncated: the header says %" PRIu64
                               " records (more bytes than any file holds), the file has %" PRIu64 " bytes",
                               path, h.record_count, file_size);
        else
            st = icg_error_set(err, ICG_ERR_INPUT,
                               "%s: truncated: the header says %" PRIu64 " records (%" PRIu64
                               " bytes), the file has %" PRIu64 " bytes",
                               path, h.record_count, expected, file_size);
        goto done;
    }
    if (file_size > expected) {
        st = icg_error_set(err, ICG_ERR_INPUT,
                           "%s: trailing garbage: %" PRIu64 " bytes after the CRC-32 trailer (%" PRIu64
                           " records make %" PRIu64 " bytes, the file has %" PRIu64 ")",
                           path, file_size - expected, h.record_count, expected, file_size);
        goto done;
    }
    /* with `verify`, after the CRC-32: a damaged header reads as corrupt */
    char why[512];
    if (!verify && header_values_bad(&h, why, sizeof why)) {
        st = icg_error_set(err, ICG_ERR_INPUT, "%s: impossible header: %s", path, why);
        goto done;
    }

    if (verify) {
        if (records && h.record_count > 0) {
            if (h.record_count > SIZE_MAX / sizeof(icg_record)) {
                st = icg_error_set(err, ICG_ERR_NOMEM, "%s: %" PRIu64 " records do not fit in memory", path,
                                   h.record_count);
                goto done;
            }
            recs = malloc((size_t)h.record_count * sizeof(icg_record));
            if (!recs) {
                st = icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory for %" PRIu64 " records", path,
                                   h.record_count);
                goto done;
            }
        }
        chunk = malloc((size_t)ICC_CHUNK_RECORDS * ICC_RECORD_SIZE);
        if (!chunk) {
            st = icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory", path);
            goto done;
        }
        uint32_t crc = crc_update((uint32_t)crc32(0L, Z_NULL, 0), head, ICC_HEADER_SIZE);
        /* the CRC-32 first, then the values: a damaged file reads as corrupt */
        uint64_t done_count = 0;
        while (done_count < h.record_count) {
            uint64_t left = h.record_count - done_count;
            size_t n = left < ICC_CHUNK_RECORDS ? (size_t)left : ICC_CHUNK_RECORDS;
            st = read_exact(fp, path, chunk, n * ICC_RECORD_SIZE, err);
            if (st)
                goto done;
            crc = crc_update(crc, chunk, n * ICC_RECORD_SIZE);
            if (recs)
                for (size_t i = 0; i < n; i++)
                    decode_record(chunk + i * ICC_RECORD_SIZE, &recs[done_count + i]);
            done_count += n;
        }
        unsigned char trailer[ICC_TRAILER_SIZE];
        st = read_exact(fp, path, trailer, sizeof trailer, err);
        if (st)
            goto done;
        uint32_t stored = get_u32(trailer);
        if (stored != crc) {
            st = icg_error_set(err, ICG_ERR_INPUT, "%s: corrupt: CRC-32 %08" PRIx32 " stored, %08" PRIx32 " computed",
                               path, stored, crc);
            goto done;
        }
        if (header_values_bad(&h, why, sizeof why)) {
            st = icg_error_set(err, ICG_ERR_INPUT, "%s: impossible header: %s", path, why);
            goto done;
        }
        /* values: a second pass over the file when not keeping the records */
        if (!recs && h.record_count > 0 && fseek(fp, ICC_HEADER_SIZE, SEEK_SET) != 0) {
            st = icg_error_set(err, ICG_ERR_IO, "%s: cannot seek: %s", path, strerror(errno));
            goto done;
        }
        for (uint64_t i = 0; i < h.record_count; i++) {
            icg_record one;
            const icg_record *r;
            if (recs) {
                r = &recs[i];
            } else {
                if (i % ICC_CHUNK_RECORDS == 0) {
                    uint64_t left = h.record_count - i;
                    size_t n = left < ICC_CHUNK_RECORDS ? (size_t)left : ICC_CHUNK_RECORDS;
                    st = read_exact(fp, path, chunk, n * ICC_RECORD_SIZE, err);
                    if (st)
                        goto done;
                }
                decode_record(chunk + (i % ICC_CHUNK_RECORDS) * ICC_RECORD_SIZE, &one);
                r = &one;
            }
            if (record_values_bad(r, h.options.bounces, why, sizeof why)) {
                st = icg_error_set(err, ICG_ERR_INPUT, "%s: record %" PRIu64 ": %s", path, i, why);
                goto done;
            }
        }
    }
    *header = h;
    if (records) {
        *records = recs;
        recs = NULL;
    }

done:
    free(chunk);
    free(recs);
    fclose(fp);
    return st;
}

icg_status icg_cache_file_load(const char *path, icg_cache_header *header, icg_record **records, icg_error *err)
{
    return load(path, header, records, true, err);
}

icg_status icg_cache_read_header(const char *path, bool verify, icg_cache_header *header, icg_error *err)
{
    return load(path, header, NULL, verify, err);
}

static void hex_hash(char out[17], uint64_t h) { snprintf(out, 17, "%016" PRIx64, h); }

icg_status icg_cache_read(icg_cache *cache, const char *path, bool as_base, icg_error *err)
{
    icg_cache_header h;
    icg_record *recs;
    icg_status st = icg_cache_file_load(path, &h, &recs, err);
    if (st)
        return st;
    uint64_t here = icg_cache_scene_hash(cache);
    if (h.scene_hash != here) {
        char a[17], b[17];
        hex_hash(a, h.scene_hash);
        hex_hash(b, here);
        free(recs);
        return icg_error_set(err, ICG_ERR_INPUT,
                             "%s: made for another scene (scene hash %s in the file, %s here)", path, a, b);
    }
    char why[512];
    if (icg_ambient_options_differ(icg_cache_options(cache), &h.options, "here", "in the file", why, sizeof why)) {
        free(recs);
        return icg_error_set(err, ICG_ERR_INPUT, "%s: made with other ambient options (%s)", path, why);
    }
    for (uint64_t i = 0; i < h.record_count; i++) {
        st = icg_cache_insert(cache, &recs[i], err);
        if (st) {
            icg_error_prefix(err, "%s: record %" PRIu64 ": ", path, i);
            free(recs);
            return st;
        }
    }
    free(recs);
    if (as_base)
        icg_cache_mark_base(cache);
    return ICG_OK;
}

/* ---- writing ---- */

static const icg_record *cache_record(const void *cache, size_t index) { return icg_cache_record(cache, index); }

static const icg_record *array_record(const void *records, size_t index)
{
    return (const icg_record *)records + index;
}

/* The one writer: header, `count` records from `source`, CRC-32, into an
 * open output, which the caller commits or aborts. */
static icg_status write_records(icg_atomic_file *af, const icg_cache_header *header, size_t count,
                                icg_record_source get, const void *source, icg_error *err)
{
    const char *path = af->path;
    icg_cache_header h = *header;
    h.version = ICC_VERSION;
    h.record_size = ICC_RECORD_SIZE;
    h.record_count = count;

    /* a file that would be refused on reading is not written */
    char why[512];
    if (header_values_bad(&h, why, sizeof why))
        return icg_error_set(err, ICG_ERR_IO, "%s: not written: impossible cache header: %s", path, why);

    unsigned char *chunk = malloc((size_t)ICC_CHUNK_RECORDS * ICC_RECORD_SIZE);
    if (!chunk)
        return icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory", path);
    unsigned char head[ICC_HEADER_SIZE];
    encode_header(head, &h);
    uint32_t crc = crc_update((uint32_t)crc32(0L, Z_NULL, 0), head, sizeof head);
    if (fwrite(head, 1, sizeof head, af->fp) != sizeof head)
        goto write_failed;
    for (size_t i = 0; i < count;) {
        size_t n = count - i < ICC_CHUNK_RECORDS ? count - i : ICC_CHUNK_RECORDS;
        for (size_t j = 0; j < n; j++) {
            const icg_record *r = get(source, i + j);
            if (!r || record_values_bad(r, h.options.bounces, why, sizeof why)) {
                free(chunk);
                return icg_error_set(err, ICG_ERR_IO, "%s: not written: record %zu: %s", path, i + j,
                                     r ? why : "missing");
            }
            encode_record(chunk + j * ICC_RECORD_SIZE, r);
        }
        crc = crc_update(crc, chunk, n * ICC_RECORD_SIZE);
        if (fwrite(chunk, ICC_RECORD_SIZE, n, af->fp) != n)
            goto write_failed;
        i += n;
    }
    unsigned char trailer[ICC_TRAILER_SIZE];
    put_u32(trailer, crc);
    if (fwrite(trailer, 1, sizeof trailer, af->fp) != sizeof trailer)
        goto write_failed;
    free(chunk);
    return ICG_OK;

write_failed:;
    int e = errno;
    free(chunk);
    return icg_error_set(err, ICG_ERR_IO, "%s: write failed: %s", path, strerror(e));
}

/* write_records to a file of its own, renamed into place. */
icg_status icg_cachefile_write(const char *path, const icg_cache_header *header, size_t count,
                               icg_record_source get, const void *source, icg_error *err)
{
    icg_atomic_file af;
    icg_status st = icg_atomic_open(&af, path, err);
    if (!st)
        st = write_records(&af, header, count, get, source, err);
    if (st) {
        icg_atomic_abort(&af);
        return st;
    }
    return icg_atomic_commit(&af, err);
}

static void cache_header(const icg_cache *cache, icg_cache_header *h)
{
    memset(h, 0, sizeof *h);
    h->scene_hash = icg_cache_scene_hash(cache);
    h->options = *icg_cache_options(cache);
    icg_cache_bounds(cache, h->lo, h->hi);
}

icg_status icg_cache_file_save_to(icg_atomic_file *af, const icg_cache_header *header, const icg_record *records,
                                  size_t count, icg_error *err)
{
    return write_records(af, header, count, array_record, records, err);
}

icg_status icg_cache_write_to(const icg_cache *cache, icg_atomic_file *af, icg_error *err)
{
    icg_cache_header h;
    cache_header(cache, &h);
    return write_records(af, &h, icg_cache_count(cache), cache_record, cache, err);
}

icg_status icg_cache_file_save(const char *path, const icg_cache_header *header, const icg_record *records,
                               size_t count, icg_error *err)
{
    return icg_cachefile_write(path, header, count, array_record, records, err);
}

icg_status icg_cache_write(const icg_cache *cache, const char *path, icg_error *err)
{
    icg_cache_header h;
    cache_header(cache, &h);
    return icg_cachefile_write(path, &h, icg_cache_count(cache), cache_record, cache, err);
}
