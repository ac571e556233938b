/* exr: OpenEXR files through the OpenEXR 3.1 C core library (OpenEXRCore).
 *
 * Writing: one scanline part, every channel half float, ZIP compression,
 * encoded in memory and then written to an atomic output (a temporary
 * renamed into place, or a device or FIFO written through).
 * Reading: R, G and B of the first part, half or float, scanline or tiled
 * (full-resolution level), any compression the library decodes. */
#include "image_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <half.h>
#include <openexr.h>

#include "base/atomicfile.h"

/* ---- library messages ------------------------------------------------- */

/* The core library explains a failure (which attribute, which chunk, the
 * strerror) only through an error callback; the return code alone says
 * little. The context's user_data cannot carry our buffer: with the built-in
 * file I/O the library keeps its own file handle there. So messages are
 * collected per thread, which keeps concurrent reads and writes apart. One
 * failure often produces several messages, innermost first; all are kept. */
static _Thread_local char exr_detail[768];

static void keep_exr_detail(exr_const_context_t ctxt, exr_result_t code, const char *msg)
{
    (void)ctxt;
    (void)code;
    size_t used = strlen(exr_detail);
    if (used + 3 < sizeof exr_detail)
        snprintf(exr_detail + used, sizeof exr_detail - used, "%s%s", used ? "; " : "", msg);
}

/* An initializer that routes messages to exr_detail instead of stderr. */
static exr_context_initializer_t exr_initializer(void)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = keep_exr_detail;
    exr_detail[0] = '\0';
    return init;
}

/* Failing to open or write is the OS's doing; anything else is the file's
 * (reading) or the library's (writing). READ_IO is not mapped to ICG_ERR_IO:
 * the file was already opened and read, so a short read is a truncated file. */
static icg_status exr_fail(icg_error *err, exr_result_t rc, icg_status otherwise,
                           const char *path, const char *what)
{
    icg_status st = otherwise;
    if (rc == EXR_ERR_OUT_OF_MEMORY)
        st = ICG_ERR_NOMEM;
    else if (rc == EXR_ERR_FILE_ACCESS || rc == EXR_ERR_WRITE_IO)
        st = ICG_ERR_IO;
    const char *why = exr_detail[0] ? exr_detail : exr_get_default_error_message(rc);
    return icg_error_set(err, st, "%s: %s: %s", path, what, why);
}

/* ---- writing ------------------------------------------------------------ */

/* Where the samples of one EXR channel come from: every `stride`-th float
 * from `base`. */
typedef struct {
    char name[40];          /* a 31-character layer name plus ".X" */
    const float *base;
    int stride;
    exr_perceptual_treatment_t percept; /* only lossy codecs look at it */
} exr_source;

#define EXR_MAX_SOURCES (3 + 3 * ICG_IMAGE_MAX_LAYERS)

static icg_status check_image(const icg_image *img, const char *path, icg_error *err)
{
    if (!img->rgb || img->width < 1 || img->height < 1)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: image has no pixels", path);
    if (img->layer_count < 0 || img->layer_count > ICG_IMAGE_MAX_LAYERS)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: bad layer count %d", path, img->layer_count);
    for (int i = 0; i < img->layer_count; i++) {
        const icg_image_layer *l = &img->layers[i];
        if (!l->data || (l->channels != 1 && l->channels != 3) ||
            !memchr(l->name, '\0', sizeof l->name))
            return icg_error_set(err, ICG_ERR_INPUT, "%s: layer %d is malformed", path, i);
    }
    return ICG_OK;
}

/* R, G, B, then the layers: "depth" is the standard Z channel, normals use
 * vector suffixes (normal.X) and other 3-channel layers colour suffixes
 * (albedo.R); any other 1-channel layer is a channel of its own name. */
static int list_sources(const icg_image *img, exr_source *src)
{
    int n = 0;
    for (int c = 0; c < 3; c++) {
        exr_source *s = &src[n++];
        snprintf(s->name, sizeof s->name, "%c", "RGB"[c]);
        s->base = img->rgb + c;
        s->stride = 3;
        s->percept = EXR_PERCEPTUALLY_LOGARITHMIC;
    }
    for (int i = 0; i < img->layer_count; i++) {
        const icg_image_layer *l = &img->layers[i];
        const char *suffix = strcmp(l->name, "normal") == 0 ? "XYZ" : "RGB";
        /* A hint for lossy codecs: colours are treated like R, G, B; depth,
         * normals and other 1-channel data are not. */
        int colour = l->channels == 3 && suffix[0] == 'R';
        for (int c = 0; c < l->channels; c++) {
            exr_source *s = &src[n++];
            if (l->channels == 1)
                snprintf(s->name, sizeof s->name, "%.31s",
                         strcmp(l->name, "depth") == 0 ? "Z" : l->name);
            else
                snprintf(s->name, sizeof s->name, "%.31s.%c", l->name, suffix[c]);
            s->base = l->data + c;
            s->stride = l->channels;
            s->percept = colour ? EXR_PERCEPTUALLY_LOGARITHMIC : EXR_PERCEPTUALLY_LINEAR;
        }
    }
    return n;
}

static int find_source(const exr_source *src, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (strcmp(src[i].name, name) == 0)
            return i;
    return -1;
}

static icg_status write_header(exr_context_t ctxt, const icg_image *img, const exr_source *src,
                               int nsrc, const char *path, icg_error *err)
{
    int part = 0;
    exr_result_t rc = exr_add_part(ctxt, NULL, EXR_STORAGE_SCANLINE, &part);
    /* Data and display window 0..size-1, pixel aspect 1, increasing y. */
    if (!rc)
        rc = exr_initialize_required_attr_simple(ctxt, part, img->width, img->height,
                                                 EXR_COMPRESSION_ZIP);
    /* zlib's level 3, its last fast one (levels 4 and up search lazily):
     * the file is a tenth larger, and at the default level deflate took a
     * tenth of a small frame's job */
    if (!rc)
        rc = exr_set_zip_compression_level(ctxt, part, 3);
    /* Names over 31 bytes (a long layer name plus ".X") need the long-name
     * flag in the version field; set it only then, for older readers. */
    for (int i = 0; !rc && i < nsrc; i++)
        if (strlen(src[i].name) > 31)
            rc = exr_set_longname_support(ctxt, 1);
    for (int i = 0; !rc && i < nsrc; i++)
        rc = exr_add_channel(ctxt, part, src[i].name, EXR_PIXEL_HALF, src[i].percept, 1, 1);
    if (!rc)
        rc = exr_write_header(ctxt);
    if (rc)
        return exr_fail(err, rc, ICG_ERR_LIB, path, "cannot write OpenEXR header");
    return ICG_OK;
}

/* Converts rows [y, y+h) of one source into a planar half buffer. */
static void to_half(const exr_source *s, int width, int y, int h, uint16_t *dst)
{
    for (int row = 0; row < h; row++) {
        const float *p = s->base + ((size_t)(y + row) * width) * s->stride;
        for (int x = 0; x < width; x++, p += s->stride)
            *dst++ = imath_float_to_half(*p);
    }
}

/* Encodes and writes every chunk, top to bottom, as INCREASING_Y requires. */
static icg_status write_pixels(exr_context_t ctxt, const icg_image *img, const exr_source *src,
                               int nsrc, const char *path, icg_error *err)
{
    int32_t lines = 0;
    exr_result_t rc = exr_get_scanlines_per_chunk(ctxt, 0, &lines);
    if (rc || lines < 1)
        return exr_fail(err, rc, ICG_ERR_LIB, path, "cannot get chunk size");
    size_t plane = (size_t)img->width * (size_t)lines;
    uint16_t *halves = malloc(plane * (size_t)nsrc * sizeof *halves);
    if (!halves)
        return icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory for OpenEXR chunks", path);

    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    int started = 0;
    for (int y = 0; !rc && y < img->height; y += lines) {
        exr_chunk_info_t ci;
        int first = !started;
        rc = exr_write_scanline_chunk_info(ctxt, 0, y, &ci);
        if (!rc)
            rc = first ? exr_encoding_initialize(ctxt, 0, &ci, &enc)
                       : exr_encoding_update(ctxt, 0, &ci, &enc);
        if (rc)
            break;
        started = 1;
        /* The pipeline lists channels in file order, which EXR sorts by name
         * (B, G, R, Z, albedo.B, ...), not in the order they were added: so
         * each is matched to its source by name. */
        for (int i = 0; i < enc.channel_count; i++) {
            exr_coding_channel_info_t *ch = &enc.channels[i];
            int s = find_source(src, nsrc, ch->channel_name);
            if (s < 0) {
                snprintf(exr_detail, sizeof exr_detail, "unexpected channel %s", ch->channel_name);
                rc = EXR_ERR_INVALID_ARGUMENT;
                break;
            }
            uint16_t *dst = halves + (size_t)s * plane;
            to_half(&src[s], img->width, ci.start_y, ci.height, dst);
            ch->encode_from_ptr = (const uint8_t *)dst;
            ch->user_data_type = EXR_PIXEL_HALF;
            ch->user_bytes_per_element = 2;
            ch->user_pixel_stride = 2;
            ch->user_line_stride = 2 * img->width;
        }
        if (!rc && first)
            rc = exr_encoding_choose_default_routines(ctxt, 0, &enc);
        if (!rc)
            rc = exr_encoding_run(ctxt, 0, &enc);
    }
    if (started)
        exr_encoding_destroy(ctxt, &enc);
    free(halves);
    if (rc)
        return exr_fail(err, rc, ICG_ERR_LIB, path, "cannot write OpenEXR pixels");
    return ICG_OK;
}

/* The encoded file, in memory: the library writes the chunk offset table
 * last, at an offset before the chunks, which a FIFO or a pipe cannot take;
 * so the file is assembled here and written out in one pass. (It is ZIP
 * compressed half floats: less than the float image already in memory.) */
typedef struct {
    unsigned char *data;
    uint64_t size, capacity;
} exr_memory;

static int64_t write_to_memory(exr_const_context_t ctxt, void *user, const void *buffer, uint64_t sz,
                               uint64_t offset, exr_stream_error_func_ptr_t error_cb)
{
    exr_memory *m = user;
    if (offset + sz > m->capacity) {
        uint64_t cap = m->capacity ? m->capacity : 1 << 16;
        while (cap < offset + sz)
            cap *= 2;
        unsigned char *data = cap <= SIZE_MAX ? realloc(m->data, (size_t)cap) : NULL;
        if (!data) {
            error_cb(ctxt, EXR_ERR_OUT_OF_MEMORY, "out of memory for the encoded file");
            return -1;
        }
        memset(data + m->capacity, 0, (size_t)(cap - m->capacity));
        m->data = data;
        m->capacity = cap;
    }
    memcpy(m->data + offset, buffer, (size_t)sz);
    if (offset + sz > m->size)
        m->size = offset + sz;
    return (int64_t)sz;
}

icg_status icg_image_write_exr_to(const icg_image *img, icg_atomic_file *af, icg_error *err)
{
    const char *path = af->path;
    icg_status st = check_image(img, path, err);
    if (st)
        return st;
    exr_source src[EXR_MAX_SOURCES];
    int nsrc = list_sources(img, src);

    exr_memory mem = {NULL, 0, 0};
    exr_context_t ctxt = NULL;
    exr_context_initializer_t init = exr_initializer();
    init.user_data = &mem;
    init.write_fn = write_to_memory;
    exr_result_t rc = exr_start_write(&ctxt, path, EXR_WRITE_FILE_DIRECTLY, &init);
    if (rc) {
        st = exr_fail(err, rc, ICG_ERR_LIB, path, "cannot start an OpenEXR file");
    } else {
        st = write_header(ctxt, img, src, nsrc, path, err);
        if (!st)
            st = write_pixels(ctxt, img, src, nsrc, path, err);
    }
    /* exr_finish writes the chunk offset table, so its result matters. */
    if (ctxt) {
        rc = exr_finish(&ctxt);
        if (!st && rc)
            st = exr_fail(err, rc, ICG_ERR_LIB, path, "cannot finish OpenEXR file");
    }
    if (!st && fwrite(mem.data, 1, (size_t)mem.size, af->fp) != mem.size)
        st = icg_error_set(err, ICG_ERR_IO, "%s: write failed: %s", path, strerror(errno));
    free(mem.data);
    return st;
}

icg_status icg_image_write_exr(const icg_image *img, const char *path, icg_error *err)
{
    icg_atomic_file af;
    icg_status st = icg_atomic_open(&af, path, err);
    if (!st)
        st = icg_image_write_exr_to(img, &af, err);
    if (st) {
        icg_atomic_abort(&af);
        return st;
    }
    return icg_atomic_commit(&af, err);
}

/* ---- reading ------------------------------------------------------------ */

/* The library's own message for a text file is about a bad version field;
 * checking the magic number first gives a plainer one, and tells a missing
 * or unreadable file (the OS) from an empty or foreign one (the user). */
static icg_status check_magic(const char *path, icg_error *err)
{
    unsigned char head[4];
    size_t n;
    icg_status st = icg_image_read_head(path, head, sizeof head, &n, err);
    if (st)
        return st;
    if (n == 0)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: empty file, not an OpenEXR image", path);
    if (n < sizeof head || memcmp(head, icg_exr_magic, sizeof icg_exr_magic) != 0)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: not an OpenEXR file (bad magic number)", path);
    return ICG_OK;
}

/* State shared by the chunks of one read. */
typedef struct {
    exr_const_context_t ctxt;
    exr_decode_pipeline_t dec;
    int started;
    unsigned char *planes;  /* R, G, B, each plane_bytes, in the file's type */
    size_t plane_bytes;
    icg_image *img;
} exr_reader;

static int rgb_index(const char *name)
{
    return strcmp(name, "R") == 0 ? 0 : strcmp(name, "G") == 0 ? 1 : strcmp(name, "B") == 0 ? 2 : -1;
}

/* Decodes one chunk whose top-left pixel is (x0, y0), counted from the
 * data window's corner, into img->rgb. */
static exr_result_t decode_chunk(exr_reader *r, const exr_chunk_info_t *ci, int64_t x0, int64_t y0)
{
    icg_image *img = r->img;
    if (x0 < 0 || y0 < 0 || ci->width < 1 || ci->height < 1 || x0 + ci->width > img->width ||
        y0 + ci->height > img->height ||
        (size_t)ci->width * (size_t)ci->height * 4 > r->plane_bytes) {
        snprintf(exr_detail, sizeof exr_detail, "chunk %d does not fit the data window", ci->idx);
        return EXR_ERR_CORRUPT_CHUNK;
    }
    exr_result_t rc = r->started ? exr_decoding_update(r->ctxt, 0, ci, &r->dec)
                                 : exr_decoding_initialize(r->ctxt, 0, ci, &r->dec);
    if (rc)
        return rc;
    r->started = 1;

    /* Decode in the file's own type (the conversion is ours, below) and
     * skip every channel but R, G, B by leaving its pointer NULL. */
    uint16_t type[3] = {EXR_PIXEL_HALF, EXR_PIXEL_HALF, EXR_PIXEL_HALF};
    for (int i = 0; i < r->dec.channel_count; i++) {
        exr_coding_channel_info_t *ch = &r->dec.channels[i];
        int c = rgb_index(ch->channel_name);
        if (c < 0) {
            ch->decode_to_ptr = NULL;
            continue;
        }
        type[c] = ch->data_type;
        ch->decode_to_ptr = r->planes + (size_t)c * r->plane_bytes;
        ch->user_data_type = ch->data_type;
        ch->user_bytes_per_element = ch->bytes_per_element;
        ch->user_pixel_stride = ch->bytes_per_element;
        ch->user_line_stride = ci->width * ch->bytes_per_element;
    }
    /* Chosen again for every chunk: the choice depends on the strides,
     * which change with the width of edge tiles. */
    rc = exr_decoding_choose_default_routines(r->ctxt, 0, &r->dec);
    if (!rc)
        rc = exr_decoding_run(r->ctxt, 0, &r->dec);
    if (rc)
        return rc;

    for (int c = 0; c < 3; c++) {
        const unsigned char *p = r->planes + (size_t)c * r->plane_bytes;
        for (int y = 0; y < ci->height; y++) {
            float *out = img->rgb + ((size_t)(y0 + y) * img->width + (size_t)x0) * 3 + c;
            for (int x = 0; x < ci->width; x++, out += 3) {
                if (type[c] == EXR_PIXEL_HALF) {
                    uint16_t h;
                    memcpy(&h, p, sizeof h);
                    *out = imath_half_to_float(h);
                    p += sizeof h;
                } else {
                    memcpy(out, p, sizeof *out);
                    p += sizeof *out;
                }
            }
        }
    }
    return EXR_ERR_SUCCESS;
}

static exr_result_t read_scanlines(exr_reader *r, const exr_attr_box2i_t *dw)
{
    int32_t lines = 0;
    exr_result_t rc = exr_get_scanlines_per_chunk(r->ctxt, 0, &lines);
    if (rc)
        return rc;
    if (lines < 1)
        return EXR_ERR_CORRUPT_CHUNK;
    r->plane_bytes = (size_t)r->img->width * (size_t)lines * 4;
    r->planes = malloc(3 * r->plane_bytes);
    if (!r->planes)
        return EXR_ERR_OUT_OF_MEMORY;
    /* int64_t: the last chunk's y + lines may pass INT_MAX. */
    for (int64_t y = dw->min.y; !rc && y <= dw->max.y; y += lines) {
        exr_chunk_info_t ci;
        rc = exr_read_scanline_chunk_info(r->ctxt, 0, (int)y, &ci);
        if (!rc)
            rc = decode_chunk(r, &ci, 0, (int64_t)ci.start_y - dw->min.y);
    }
    return rc;
}

/* Only level (0, 0), the full-resolution image, of mipmaps and ripmaps. */
static exr_result_t read_tiles(exr_reader *r)
{
    int32_t tw = 0, th = 0;
    exr_result_t rc = exr_get_tile_sizes(r->ctxt, 0, 0, 0, &tw, &th);
    if (rc)
        return rc;
    if (tw < 1 || th < 1)
        return EXR_ERR_CORRUPT_CHUNK;
    int w = r->img->width, h = r->img->height;
    r->plane_bytes = (size_t)(tw < w ? tw : w) * (size_t)(th < h ? th : h) * 4;
    r->planes = malloc(3 * r->plane_bytes);
    if (!r->planes)
        return EXR_ERR_OUT_OF_MEMORY;
    int nx = (int)(((int64_t)w + tw - 1) / tw), ny = (int)(((int64_t)h + th - 1) / th);
    for (int ty = 0; !rc && ty < ny; ty++) {
        for (int tx = 0; !rc && tx < nx; tx++) {
            exr_chunk_info_t ci;
            /* For tiles the chunk's start_x/start_y are tile indices, not
             * pixels (for scanlines start_y is a pixel row): place by hand. */
            rc = exr_read_tile_chunk_info(r->ctxt, 0, tx, ty, 0, 0, &ci);
            if (!rc)
                rc = decode_chunk(r, &ci, (int64_t)tx * tw, (int64_t)ty * th);
        }
    }
    return rc;
}

/* Checks that R, G and B exist in a form we decode. */
static icg_status check_channels(exr_const_context_t ctxt, const char *path, icg_error *err)
{
    const exr_attr_chlist_t *chl = NULL;
    exr_result_t rc = exr_get_channels(ctxt, 0, &chl);
    if (rc)
        return exr_fail(err, rc, ICG_ERR_INPUT, path, "cannot read channel list");
    const exr_attr_chlist_entry_t *found[3] = {NULL, NULL, NULL};
    for (int i = 0; i < chl->num_channels; i++) {
        int c = rgb_index(chl->entries[i].name.str);
        if (c >= 0)
            found[c] = &chl->entries[i];
    }
    char missing[8] = "";
    for (int c = 0; c < 3; c++)
        if (!found[c])
            snprintf(missing + strlen(missing), sizeof missing - strlen(missing), "%s%c",
                     missing[0] ? ", " : "", "RGB"[c]);
    if (missing[0])
        return icg_error_set(err, ICG_ERR_INPUT, "%s: no %s channel (R, G and B are required)",
                             path, missing);
    for (int c = 0; c < 3; c++) {
        const exr_attr_chlist_entry_t *e = found[c];
        if (e->pixel_type != EXR_PIXEL_HALF && e->pixel_type != EXR_PIXEL_FLOAT)
            return icg_error_set(err, ICG_ERR_INPUT, "%s: channel %c is not half or float",
                                 path, "RGB"[c]);
        if (e->x_sampling != 1 || e->y_sampling != 1)
            return icg_error_set(err, ICG_ERR_INPUT, "%s: channel %c is subsampled",
                                 path, "RGB"[c]);
    }
    return ICG_OK;
}

static icg_status read_part(exr_const_context_t ctxt, icg_image *img, const char *path,
                            icg_error *err)
{
    exr_storage_t storage;
    exr_attr_box2i_t dw;
    exr_result_t rc = exr_get_storage(ctxt, 0, &storage);
    if (!rc)
        rc = exr_get_data_window(ctxt, 0, &dw);
    if (rc)
        return exr_fail(err, rc, ICG_ERR_INPUT, path, "cannot read OpenEXR header");
    if (storage != EXR_STORAGE_SCANLINE && storage != EXR_STORAGE_TILED)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: deep OpenEXR images are not supported", path);
    icg_status st = check_channels(ctxt, path, err);
    if (st)
        return st;

    int64_t w = (int64_t)dw.max.x - dw.min.x + 1, h = (int64_t)dw.max.y - dw.min.y + 1;
    if (w < 1 || h < 1 || w > INT32_MAX || h > INT32_MAX)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: invalid data window", path);
    st = icg_image_init(img, (int)w, (int)h, err);
    if (st) {
        icg_error_prefix(err, "%s: ", path);
        return st;
    }

    exr_reader r = {.ctxt = ctxt, .img = img};
    rc = storage == EXR_STORAGE_TILED ? read_tiles(&r) : read_scanlines(&r, &dw);
    if (r.started)
        exr_decoding_destroy(ctxt, &r.dec);
    free(r.planes);
    if (rc)
        return exr_fail(err, rc, ICG_ERR_INPUT, path, "cannot decode OpenEXR pixels");
    return ICG_OK;
}

icg_status icg_image_read_exr(icg_image *img, const char *path, icg_error *err)
{
    memset(img, 0, sizeof *img);
    icg_status st = check_magic(path, err);
    if (st)
        return st;
    /* Multi-part files: the first part is the image. */
    exr_context_t ctxt = NULL;
    exr_context_initializer_t init = exr_initializer();
    exr_result_t rc = exr_start_read(&ctxt, path, &init);
    if (rc)
        st = exr_fail(err, rc, ICG_ERR_INPUT, path, "not a readable OpenEXR file");
    else
        st = read_part(ctxt, img, path, err);
    if (ctxt)
        exr_finish(&ctxt);
    if (st)
        icg_image_free(img);
    return st;
}
