/* Unit tests of src/image: frames, layers, OpenEXR, Radiance pictures and
 * PNG files. Every test works in its own mkdtemp directory, removed
 * afterwards. Test files in other shapes (float, tiled, offset windows, no
 * RGB; Radiance headers) are written here directly, through the OpenEXR
 * core API or byte by byte, independently of the code under test. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <openexr.h>
#include <png.h>

#include "image/image.h"

/* ---- fixture: a temporary directory per test -------------------------- */

typedef struct {
    char dir[64];
    char path[256]; /* scratch for the test's file names */
} fixture;

static int setup(void **state)
{
    fixture *fx = calloc(1, sizeof *fx);
    if (!fx)
        return -1;
    snprintf(fx->dir, sizeof fx->dir, "/tmp/test_image.XXXXXX");
    if (!mkdtemp(fx->dir)) {
        free(fx);
        return -1;
    }
    *state = fx;
    return 0;
}

static int teardown(void **state)
{
    fixture *fx = *state;
    DIR *d = opendir(fx->dir);
    if (d) {
        struct dirent *e;
        char p[512];
        while ((e = readdir(d)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                continue;
            snprintf(p, sizeof p, "%s/%s", fx->dir, e->d_name);
            remove(p);
        }
        closedir(d);
    }
    int rc = rmdir(fx->dir);
    free(fx);
    return rc;
}

static const char *file_in(void **state, const char *name)
{
    fixture *fx = *state;
    snprintf(fx->path, sizeof fx->path, "%s/%s", fx->dir, name);
    return fx->path;
}

static int entries_in(void **state)
{
    fixture *fx = *state;
    DIR *d = opendir(fx->dir);
    assert_non_null(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            n++;
    closedir(d);
    return n;
}

static void write_bytes(const char *path, const void *data, size_t n)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(data, 1, n, fp), n);
    assert_int_equal(fclose(fp), 0);
}

/* A deterministic value per channel and pixel, spanning a few stops. */
static float sample(int c, int x, int y)
{
    return (float)(0.01 + (x * 7 + y * 13 + c * 5) % 97 * 0.37);
}

/* An image of w x h with sample() in its RGB. */
static void make_image(icg_image *img, int w, int h)
{
    icg_error err;
    assert_int_equal(icg_image_init(img, w, h, &err), ICG_OK);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            for (int c = 0; c < 3; c++)
                img->rgb[((size_t)y * w + x) * 3 + c] = sample(c, x, y);
}

/* Half keeps 11 significant bits: relative error at most 2^-11. */
static void assert_half_close(float expect, float got)
{
    assert_true(fabsf(expect - got) <= fabsf(expect) * (1.0f / 2048) + 1e-7f);
}

/* ---- test-only OpenEXR helpers (core API, library conversions) -------- */

static void ignore_exr_error(exr_const_context_t c, exr_result_t code, const char *msg)
{
    (void)c;
    (void)code;
    (void)msg;
}

typedef struct {
    const char *const *names;
    int count;
    exr_pixel_type_t type;
    exr_compression_t compression;
    int tiled;          /* 0: scanlines, else tile size */
    int x0, y0, w, h;   /* data window */
} exr_spec;

/* Writes channel k of every pixel as sample(k, x, y). */
static void write_test_exr(const char *path, const exr_spec *spec)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = ignore_exr_error;
    exr_context_t ctxt;
    int part;
    assert_int_equal(exr_start_write(&ctxt, path, EXR_WRITE_FILE_DIRECTLY, &init), 0);
    assert_int_equal(exr_add_part(ctxt, NULL, spec->tiled ? EXR_STORAGE_TILED : EXR_STORAGE_SCANLINE,
                                  &part), 0);
    exr_attr_box2i_t dw;
    dw.min.x = spec->x0;
    dw.min.y = spec->y0;
    dw.max.x = spec->x0 + spec->w - 1;
    dw.max.y = spec->y0 + spec->h - 1;
    exr_attr_v2f_t center;
    center.x = center.y = 0;
    assert_int_equal(exr_initialize_required_attr(ctxt, part, &dw, &dw, 1.f, &center, 1.f,
                                                  EXR_LINEORDER_INCREASING_Y, spec->compression), 0);
    if (spec->tiled)
        assert_int_equal(exr_set_tile_descriptor(ctxt, part, (uint32_t)spec->tiled,
                                                 (uint32_t)spec->tiled, EXR_TILE_ONE_LEVEL,
                                                 EXR_TILE_ROUND_DOWN), 0);
    for (int k = 0; k < spec->count; k++)
        assert_int_equal(exr_add_channel(ctxt, part, spec->names[k], spec->type,
                                         EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1), 0);
    assert_int_equal(exr_write_header(ctxt), 0);

    int32_t lines = 1;
    if (!spec->tiled)
        assert_int_equal(exr_get_scanlines_per_chunk(ctxt, part, &lines), 0);
    int step_x = spec->tiled ? spec->tiled : spec->w, step_y = spec->tiled ? spec->tiled : lines;
    float *buf = malloc(sizeof(float) * (size_t)step_x * (size_t)step_y * (size_t)spec->count);
    assert_non_null(buf);
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    int started = 0;
    for (int ty = 0; ty * step_y < spec->h; ty++) {
        for (int tx = 0; tx * step_x < spec->w; tx++) {
            exr_chunk_info_t ci;
            if (spec->tiled)
                assert_int_equal(exr_write_tile_chunk_info(ctxt, part, tx, ty, 0, 0, &ci), 0);
            else
                assert_int_equal(exr_write_scanline_chunk_info(ctxt, part, spec->y0 + ty * step_y,
                                                               &ci), 0);
            if (started)
                assert_int_equal(exr_encoding_update(ctxt, part, &ci, &enc), 0);
            else
                assert_int_equal(exr_encoding_initialize(ctxt, part, &ci, &enc), 0);
            for (int i = 0; i < enc.channel_count; i++) {
                exr_coding_channel_info_t *ch = &enc.channels[i];
                int k = 0;
                while (strcmp(spec->names[k], ch->channel_name) != 0)
                    k++;
                float *plane = buf + (size_t)k * step_x * step_y;
                for (int y = 0; y < ci.height; y++)
                    for (int x = 0; x < ci.width; x++)
                        plane[y * ci.width + x] = sample(k, tx * step_x + x, ty * step_y + y);
                ch->encode_from_ptr = (const uint8_t *)plane;
                ch->user_data_type = EXR_PIXEL_FLOAT;
                ch->user_bytes_per_element = 4;
                ch->user_pixel_stride = 4;
                ch->user_line_stride = 4 * ci.width;
            }
            if (!started)
                assert_int_equal(exr_encoding_choose_default_routines(ctxt, part, &enc), 0);
            started = 1;
            assert_int_equal(exr_encoding_run(ctxt, part, &enc), 0);
        }
    }
    exr_encoding_destroy(ctxt, &enc);
    free(buf);
    assert_int_equal(exr_finish(&ctxt), 0);
}

/* Reads one channel of a scanline file as floats; returns NULL if absent. */
static float *read_test_channel(const char *path, const char *name, int *w, int *h)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = ignore_exr_error;
    exr_context_t ctxt;
    assert_int_equal(exr_start_read(&ctxt, path, &init), 0);
    exr_attr_box2i_t dw;
    int32_t lines;
    assert_int_equal(exr_get_data_window(ctxt, 0, &dw), 0);
    assert_int_equal(exr_get_scanlines_per_chunk(ctxt, 0, &lines), 0);
    *w = dw.max.x - dw.min.x + 1;
    *h = dw.max.y - dw.min.y + 1;
    float *out = calloc((size_t)*w * *h, sizeof *out);
    assert_non_null(out);
    int found = 0;
    exr_decode_pipeline_t dec = EXR_DECODE_PIPELINE_INITIALIZER;
    for (int y = dw.min.y; y <= dw.max.y; y += lines) {
        exr_chunk_info_t ci;
        assert_int_equal(exr_read_scanline_chunk_info(ctxt, 0, y, &ci), 0);
        if (y == dw.min.y)
            assert_int_equal(exr_decoding_initialize(ctxt, 0, &ci, &dec), 0);
        else
            assert_int_equal(exr_decoding_update(ctxt, 0, &ci, &dec), 0);
        found = 0;
        for (int i = 0; i < dec.channel_count; i++) {
            exr_coding_channel_info_t *ch = &dec.channels[i];
            ch->decode_to_ptr = NULL;
            if (strcmp(ch->channel_name, name) != 0)
                continue;
            found = 1;
            ch->decode_to_ptr = (uint8_t *)(out + (size_t)(ci.start_y - dw.min.y) * *w);
            ch->user_data_type = EXR_PIXEL_FLOAT;
            ch->user_bytes_per_element = 4;
            ch->user_pixel_stride = 4;
            ch->user_line_stride = 4 * *w;
        }
        if (!found)
            break;
        assert_int_equal(exr_decoding_choose_default_routines(ctxt, 0, &dec), 0);
        assert_int_equal(exr_decoding_run(ctxt, 0, &dec), 0);
    }
    exr_decoding_destroy(ctxt, &dec);
    exr_finish(&ctxt);
    if (!found) {
        free(out);
        return NULL;
    }
    return out;
}

/* ---- frames and layers -------------------------------------------------- */

static void image_init_makes_a_black_image_of_the_given_size(void **state)
{
    (void)state;
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_init(&img, 5, 3, &err), ICG_OK);
    assert_int_equal(img.width, 5);
    assert_int_equal(img.height, 3);
    assert_int_equal(img.layer_count, 0);
    for (int i = 0; i < 5 * 3 * 3; i++)
        assert_true(img.rgb[i] == 0.0f);
    icg_image_free(&img);
}

static void image_init_refuses_a_size_without_pixels(void **state)
{
    (void)state;
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_init(&img, 0, 3, &err), ICG_ERR_INPUT);
    assert_null(img.rgb);
    assert_int_equal(icg_image_init(&img, 4, -1, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "4x-1"));
    icg_image_free(&img); /* harmless on a failed init */
}

static void add_layer_returns_zeroed_data_for_every_channel(void **state)
{
    (void)state;
    icg_image img;
    icg_error err;
    float *albedo, *depth;
    assert_int_equal(icg_image_init(&img, 4, 2, &err), ICG_OK);
    assert_int_equal(icg_image_add_layer(&img, "albedo", 3, &albedo, &err), ICG_OK);
    assert_int_equal(icg_image_add_layer(&img, "depth", 1, &depth, &err), ICG_OK);
    assert_int_equal(img.layer_count, 2);
    assert_ptr_equal(img.layers[0].data, albedo);
    assert_string_equal(img.layers[1].name, "depth");
    for (int i = 0; i < 4 * 2 * 3; i++)
        assert_true(albedo[i] == 0.0f);
    depth[4 * 2 - 1] = 1.0f; /* the last sample is in bounds (valgrind/asan check) */
    icg_image_free(&img);
}

static void add_layer_refuses_bad_channel_counts_and_names(void **state)
{
    (void)state;
    icg_image img;
    icg_error err;
    float *data = (float *)&img;
    assert_int_equal(icg_image_init(&img, 2, 2, &err), ICG_OK);
    assert_int_equal(icg_image_add_layer(&img, "alpha", 2, &data, &err), ICG_ERR_INPUT);
    assert_null(data);
    assert_int_equal(icg_image_add_layer(&img, "", 1, &data, &err), ICG_ERR_INPUT);
    assert_int_equal(icg_image_add_layer(&img, "a.b", 3, &data, &err), ICG_ERR_INPUT);
    assert_int_equal(icg_image_add_layer(&img, "R", 1, &data, &err), ICG_ERR_INPUT);
    assert_int_equal(icg_image_add_layer(&img, "a_name_of_exactly_32_characters_", 1, &data, &err),
                     ICG_ERR_INPUT);
    assert_int_equal(icg_image_add_layer(&img, "albedo", 3, &data, &err), ICG_OK);
    assert_int_equal(icg_image_add_layer(&img, "albedo", 3, &data, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "albedo"));
    assert_int_equal(img.layer_count, 1);
    icg_image_free(&img);
}

static void add_layer_refuses_more_than_the_maximum_layers(void **state)
{
    (void)state;
    icg_image img;
    icg_error err;
    char name[16];
    assert_int_equal(icg_image_init(&img, 2, 2, &err), ICG_OK);
    for (int i = 0; i < ICG_IMAGE_MAX_LAYERS; i++) {
        snprintf(name, sizeof name, "l%d", i);
        assert_int_equal(icg_image_add_layer(&img, name, 1, NULL, &err), ICG_OK);
    }
    assert_int_equal(icg_image_add_layer(&img, "one_more", 1, NULL, &err), ICG_ERR_INPUT);
    icg_image_free(&img);
}

/* ---- OpenEXR writing ---------------------------------------------------- */

static void exr_round_trip_keeps_values_within_half_precision(void **state)
{
    /* 37 x 21: neither a multiple of the 16-line ZIP chunk. */
    const char *path = file_in(state, "rt.exr");
    icg_image img, back;
    icg_error err;
    make_image(&img, 37, 21);
    img.rgb[0] = 0.0f;
    img.rgb[1] = 1e-3f;
    img.rgb[2] = 60000.0f;
    assert_int_equal(icg_image_write_exr(&img, path, &err), ICG_OK);
    assert_int_equal(icg_image_read_exr(&back, path, &err), ICG_OK);
    assert_int_equal(back.width, 37);
    assert_int_equal(back.height, 21);
    assert_int_equal(back.layer_count, 0);
    for (size_t i = 0; i < 37 * 21 * 3; i++)
        assert_half_close(img.rgb[i], back.rgb[i]);
    icg_image_free(&img);
    icg_image_free(&back);
}

/* A frame of NaN or infinity is refused when it is read: every measure of it
 * (diff, BFM) would be NaN and pass as a number (issue 14, 9). */
static void reading_refuses_a_frame_that_is_not_finite(void **state)
{
    const char *path = file_in(state, "nan.exr");
    icg_image img, back;
    icg_error err;
    make_image(&img, 8, 4);
    img.rgb[5] = NAN;
    img.rgb[17] = INFINITY;
    assert_int_equal(icg_image_write_exr(&img, path, &err), ICG_OK);
    assert_int_equal(icg_image_read(&back, path, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "2 of its 96 colour values are not finite"));
    icg_image_free(&img);
}

static void exr_write_leaves_no_temporary_file(void **state)
{
    const char *path = file_in(state, "only.exr");
    icg_image img;
    icg_error err;
    make_image(&img, 8, 8);
    assert_int_equal(icg_image_write_exr(&img, path, &err), ICG_OK);
    assert_int_equal(entries_in(state), 1);
    assert_int_equal(access(path, R_OK), 0);
    icg_image_free(&img);
}

static void exr_write_replaces_an_existing_file(void **state)
{
    const char *path = file_in(state, "again.exr");
    icg_image img, back;
    icg_error err;
    write_bytes(path, "old contents", 12);
    make_image(&img, 3, 2);
    assert_int_equal(icg_image_write_exr(&img, path, &err), ICG_OK);
    assert_int_equal(icg_image_read_exr(&back, path, &err), ICG_OK);
    assert_int_equal(back.width, 3);
    assert_int_equal(entries_in(state), 1);
    icg_image_free(&img);
    icg_image_free(&back);
}

static void exr_write_is_half_zip_with_the_image_as_data_window(void **state)
{
    const char *path = file_in(state, "hdr.exr");
    icg_image img;
    icg_error err;
    make_image(&img, 9, 4);
    assert_int_equal(icg_image_write_exr(&img, path, &err), ICG_OK);

    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t ctxt;
    assert_int_equal(exr_start_read(&ctxt, path, &init), 0);
    exr_compression_t comp;
    exr_storage_t storage;
    exr_attr_box2i_t dw;
    float aspect;
    assert_int_equal(exr_get_compression(ctxt, 0, &comp), 0);
    assert_int_equal(exr_get_storage(ctxt, 0, &storage), 0);
    assert_int_equal(exr_get_data_window(ctxt, 0, &dw), 0);
    assert_int_equal(exr_get_pixel_aspect_ratio(ctxt, 0, &aspect), 0);
    assert_int_equal(comp, EXR_COMPRESSION_ZIP);
    assert_int_equal(storage, EXR_STORAGE_SCANLINE);
    assert_int_equal(dw.min.x, 0);
    assert_int_equal(dw.min.y, 0);
    assert_int_equal(dw.max.x, 8);
    assert_int_equal(dw.max.y, 3);
    assert_true(aspect == 1.0f);
    const exr_attr_chlist_t *chl;
    assert_int_equal(exr_get_channels(ctxt, 0, &chl), 0);
    for (int i = 0; i < chl->num_channels; i++)
        assert_int_equal(chl->entries[i].pixel_type, EXR_PIXEL_HALF);
    exr_finish(&ctxt);
    icg_image_free(&img);
}

static void exr_write_names_layer_channels_by_convention(void **state)
{
    const char *path = file_in(state, "names.exr");
    icg_image img;
    icg_error err;
    make_image(&img, 4, 4);
    assert_int_equal(icg_image_add_layer(&img, "depth", 1, NULL, &err), ICG_OK);
    assert_int_equal(icg_image_add_layer(&img, "normal", 3, NULL, &err), ICG_OK);
    assert_int_equal(icg_image_add_layer(&img, "albedo", 3, NULL, &err), ICG_OK);
    assert_int_equal(icg_image_write_exr(&img, path, &err), ICG_OK);

    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t ctxt;
    const exr_attr_chlist_t *chl;
    assert_int_equal(exr_start_read(&ctxt, path, &init), 0);
    assert_int_equal(exr_get_channels(ctxt, 0, &chl), 0);
    static const char *const expect[] = {"B", "G", "R", "Z", "albedo.B", "albedo.G",
                                         "albedo.R", "normal.X", "normal.Y", "normal.Z"};
    assert_int_equal(chl->num_channels, 10);
    for (int i = 0; i < 10; i++)
        assert_string_equal(chl->entries[i].name.str, expect[i]);
    exr_finish(&ctxt);
    icg_image_free(&img);
}

static void exr_layers_round_trip_into_their_own_channels(void **state)
{
    const char *path = file_in(state, "layers.exr");
    icg_image img;
    icg_error err;
    float *depth, *normal, *albedo;
    const int w = 6, h = 19;
    make_image(&img, w, h);
    assert_int_equal(icg_image_add_layer(&img, "depth", 1, &depth, &err), ICG_OK);
    assert_int_equal(icg_image_add_layer(&img, "normal", 3, &normal, &err), ICG_OK);
    assert_int_equal(icg_image_add_layer(&img, "albedo", 3, &albedo, &err), ICG_OK);
    for (int i = 0; i < w * h; i++) {
        depth[i] = 1.5f + (float)i;
        for (int c = 0; c < 3; c++) {
            normal[i * 3 + c] = (float)(c - 1) * 0.5f + (float)i / 1000;
            albedo[i * 3 + c] = 0.1f * (float)(c + 1) + (float)i / 500;
        }
    }
    assert_int_equal(icg_image_write_exr(&img, path, &err), ICG_OK);

    static const struct { const char *name; int layer, c; } chans[] = {
        {"Z", 0, 0}, {"normal.X", 1, 0}, {"normal.Y", 1, 1}, {"normal.Z", 1, 2},
        {"albedo.R", 2, 0}, {"albedo.G", 2, 1}, {"albedo.B", 2, 2}};
    for (size_t k = 0; k < sizeof chans / sizeof chans[0]; k++) {
        int rw, rh;
        float *got = read_test_channel(path, chans[k].name, &rw, &rh);
        assert_non_null(got);
        assert_int_equal(rw, w);
        assert_int_equal(rh, h);
        const icg_image_layer *l = &img.layers[chans[k].layer];
        for (int i = 0; i < w * h; i++)
            assert_half_close(l->data[i * l->channels + chans[k].c], got[i]);
        free(got);
    }
    int rw, rh;
    float *red = read_test_channel(path, "R", &rw, &rh);
    assert_non_null(red);
    for (int i = 0; i < w * h; i++)
        assert_half_close(img.rgb[i * 3], red[i]);
    free(red);
    icg_image_free(&img);
}

static void exr_write_accepts_a_31_character_layer_name(void **state)
{
    /* "<31 chars>.R" is 33 bytes: needs the long-name flag. */
    const char *path = file_in(state, "long.exr");
    const char *name = "a_layer_name_of_31_characters__";
    icg_image img, back;
    icg_error err;
    float *data;
    make_image(&img, 3, 3);
    assert_int_equal(icg_image_add_layer(&img, name, 3, &data, &err), ICG_OK);
    data[4] = 0.75f;
    assert_int_equal(icg_image_write_exr(&img, path, &err), ICG_OK);
    assert_int_equal(icg_image_read_exr(&back, path, &err), ICG_OK);
    char chan[40];
    snprintf(chan, sizeof chan, "%s.G", name);
    int w, h;
    float *got = read_test_channel(path, chan, &w, &h);
    assert_non_null(got);
    assert_true(got[1] == 0.75f);
    free(got);
    icg_image_free(&img);
    icg_image_free(&back);
}

static void exr_write_into_a_missing_directory_is_an_io_error(void **state)
{
    const char *path = file_in(state, "no/such/dir.exr");
    icg_image img;
    icg_error err;
    make_image(&img, 2, 2);
    assert_int_equal(icg_image_write_exr(&img, path, &err), ICG_ERR_IO);
    assert_non_null(strstr(err.message, path));
    assert_int_equal(entries_in(state), 0);
    icg_image_free(&img);
}

static void exr_write_onto_a_folder_is_refused_leaving_no_temporary_file(void **state)
{
    /* A folder in the way is refused before anything is written (it once
     * made the final rename fail, after the whole write). */
    const char *path = file_in(state, "taken.exr");
    icg_image img;
    icg_error err;
    assert_int_equal(mkdir(path, 0700), 0);
    make_image(&img, 2, 2);
    assert_int_equal(icg_image_write_exr(&img, path, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "is a folder"));
    assert_int_equal(entries_in(state), 1);
    icg_image_free(&img);
}

static void exr_write_refuses_an_image_without_pixels(void **state)
{
    icg_image img;
    icg_error err;
    memset(&img, 0, sizeof img);
    assert_int_equal(icg_image_write_exr(&img, file_in(state, "empty.exr"), &err), ICG_ERR_INPUT);
    assert_int_equal(entries_in(state), 0);
}

/* ---- OpenEXR reading ---------------------------------------------------- */

static const char *const rgb_names[] = {"R", "G", "B"};

static void assert_rgb_is_sample(const icg_image *img, float tolerance_rel)
{
    for (int y = 0; y < img->height; y++)
        for (int x = 0; x < img->width; x++)
            for (int c = 0; c < 3; c++) {
                float expect = sample(c, x, y);
                float got = img->rgb[((size_t)y * img->width + x) * 3 + c];
                assert_true(fabsf(expect - got) <= fabsf(expect) * tolerance_rel);
            }
}

static void exr_read_accepts_float_channels_exactly(void **state)
{
    const char *path = file_in(state, "float.exr");
    exr_spec spec = {rgb_names, 3, EXR_PIXEL_FLOAT, EXR_COMPRESSION_NONE, 0, 0, 0, 11, 5};
    write_test_exr(path, &spec);
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_read_exr(&img, path, &err), ICG_OK);
    assert_int_equal(img.width, 11);
    assert_int_equal(img.height, 5);
    assert_rgb_is_sample(&img, 0.0f);
    icg_image_free(&img);
}

static void exr_read_accepts_tiled_files_with_partial_edge_tiles(void **state)
{
    const char *path = file_in(state, "tiled.exr");
    exr_spec spec = {rgb_names, 3, EXR_PIXEL_HALF, EXR_COMPRESSION_PIZ, 8, 0, 0, 21, 13};
    write_test_exr(path, &spec);
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_read_exr(&img, path, &err), ICG_OK);
    assert_int_equal(img.width, 21);
    assert_int_equal(img.height, 13);
    assert_rgb_is_sample(&img, 1.0f / 2048);
    icg_image_free(&img);
}

static void exr_read_ignores_extra_channels_and_a_data_window_offset(void **state)
{
    /* Channels sorted A, B, G, R, Y in the file; window from (-4, 7). */
    static const char *const names[] = {"R", "G", "B", "A", "Y"};
    const char *path = file_in(state, "offset.exr");
    exr_spec spec = {names, 5, EXR_PIXEL_HALF, EXR_COMPRESSION_RLE, 0, -4, 7, 10, 40};
    write_test_exr(path, &spec);
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_read_exr(&img, path, &err), ICG_OK);
    assert_int_equal(img.width, 10);
    assert_int_equal(img.height, 40);
    assert_rgb_is_sample(&img, 1.0f / 2048);
    icg_image_free(&img);
}

static void exr_read_refuses_a_file_without_rgb_channels(void **state)
{
    static const char *const names[] = {"R", "Y"};
    const char *path = file_in(state, "gray.exr");
    exr_spec spec = {names, 2, EXR_PIXEL_HALF, EXR_COMPRESSION_ZIP, 0, 0, 0, 4, 4};
    write_test_exr(path, &spec);
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_read_exr(&img, path, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, path));
    assert_non_null(strstr(err.message, "no G, B channel"));
    assert_null(img.rgb);
}

static void exr_read_refuses_a_file_that_is_not_exr(void **state)
{
    const char *path = file_in(state, "text.exr");
    write_bytes(path, "hello, world\n", 13);
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_read_exr(&img, path, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, path));
    assert_non_null(strstr(err.message, "not an OpenEXR file"));
    assert_null(img.rgb);
}

static void exr_read_refuses_an_empty_file(void **state)
{
    const char *path = file_in(state, "empty.exr");
    write_bytes(path, "", 0);
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_read_exr(&img, path, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "empty file"));
}

static void exr_read_refuses_a_missing_file(void **state)
{
    const char *path = file_in(state, "absent.exr");
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_read_exr(&img, path, &err), ICG_ERR_INPUT); /* the user named it: exit 2 */
    assert_non_null(strstr(err.message, path));
    assert_non_null(strstr(err.message, "No such file"));
}

static void exr_read_refuses_a_directory(void **state)
{
    fixture *fx = *state;
    icg_image img;
    icg_error err;
    /* the user's mistake, exit status 2, and said in so many words */
    assert_int_equal(icg_image_read_exr(&img, fx->dir, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "is a folder, not an image"));
}

static void exr_read_refuses_a_file_with_a_bad_header(void **state)
{
    /* Right magic number, garbage after it. */
    const char *path = file_in(state, "garbage.exr");
    unsigned char bytes[64] = {0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0};
    for (size_t i = 8; i < sizeof bytes; i++)
        bytes[i] = (unsigned char)(i * 37);
    write_bytes(path, bytes, sizeof bytes);
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_read_exr(&img, path, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, path));
    assert_null(img.rgb);
}

static void exr_read_refuses_a_truncated_file(void **state)
{
    const char *path = file_in(state, "cut.exr");
    icg_image img;
    icg_error err;
    make_image(&img, 64, 64);
    assert_int_equal(icg_image_write_exr(&img, path, &err), ICG_OK);
    icg_image_free(&img);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal(truncate(path, st.st_size * 2 / 3), 0);
    assert_int_equal(icg_image_read_exr(&img, path, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, path));
    assert_null(img.rgb);
}

/* ---- PNG previews --------------------------------------------------------- */

/* Reads an 8-bit RGB PNG with libpng; returns the pixels (caller frees). */
static png_bytep read_png(const char *path, png_uint_32 *w, png_uint_32 *h)
{
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    assert_non_null(info);
    if (setjmp(png_jmpbuf(png)))
        fail_msg("libpng could not read %s", path);
    png_init_io(png, fp);
    png_read_info(png, info);
    *w = png_get_image_width(png, info);
    *h = png_get_image_height(png, info);
    assert_int_equal(png_get_bit_depth(png, info), 8);
    assert_int_equal(png_get_color_type(png, info), PNG_COLOR_TYPE_RGB);
    assert_true(png_get_valid(png, info, PNG_INFO_sRGB));
    png_bytep pixels = malloc((size_t)*w * *h * 3);
    assert_non_null(pixels);
    for (png_uint_32 y = 0; y < *h; y++)
        png_read_row(png, pixels + (size_t)y * *w * 3, NULL);
    png_read_end(png, NULL);
    png_destroy_read_struct(&png, &info, NULL);
    fclose(fp);
    return pixels;
}

static void png_preview_has_the_image_size(void **state)
{
    const char *path = file_in(state, "size.png");
    icg_image img;
    icg_error err;
    make_image(&img, 13, 7);
    assert_int_equal(icg_image_write_png(&img, 0.0, path, &err), ICG_OK);
    png_uint_32 w, h;
    png_bytep px = read_png(path, &w, &h);
    assert_int_equal(w, 13);
    assert_int_equal(h, 7);
    free(px);
    icg_image_free(&img);
}

static void png_preview_applies_exposure_clamp_and_the_srgb_curve(void **state)
{
    const char *path = file_in(state, "curve.png");
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_init(&img, 3, 1, &err), ICG_OK);
    const float in[9] = {0.0f, 0.001f, 0.09f, 0.5f, 1.0f, 7.0f, -1.0f, NAN, 0.15f};
    memcpy(img.rgb, in, sizeof in);
    /* Exposure 1 doubles: 0.002 -> 12.92 * 0.002 * 255 = 6.6 -> 7;
     * 0.18 -> (1.055 * 0.18^(1/2.4) - 0.055) * 255 = 117.7 -> 118;
     * 1, 2 and 14 clamp to 255; -2 and NaN to 0; 0.3 -> 148.9 -> 149. */
    const png_byte expect[9] = {0, 7, 118, 255, 255, 255, 0, 0, 149};
    assert_int_equal(icg_image_write_png(&img, 1.0, path, &err), ICG_OK);
    png_uint_32 w, h;
    png_bytep px = read_png(path, &w, &h);
    for (int i = 0; i < 9; i++)
        assert_int_equal(px[i], expect[i]);
    free(px);
    icg_image_free(&img);
}

static void png_write_leaves_no_temporary_file(void **state)
{
    const char *path = file_in(state, "only.png");
    icg_image img;
    icg_error err;
    make_image(&img, 4, 4);
    assert_int_equal(icg_image_write_png(&img, -2.0, path, &err), ICG_OK);
    assert_int_equal(entries_in(state), 1);
    icg_image_free(&img);
}

static void png_write_into_a_missing_directory_is_an_io_error(void **state)
{
    const char *path = file_in(state, "no/such/dir.png");
    icg_image img;
    icg_error err;
    make_image(&img, 2, 2);
    assert_int_equal(icg_image_write_png(&img, 0.0, path, &err), ICG_ERR_IO);
    assert_int_equal(entries_in(state), 0);
    icg_image_free(&img);
}

static void png_write_onto_a_folder_is_refused_leaving_no_temporary_file(void **state)
{
    const char *path = file_in(state, "taken.png");
    icg_image img;
    icg_error err;
    assert_int_equal(mkdir(path, 0700), 0);
    make_image(&img, 2, 2);
    assert_int_equal(icg_image_write_png(&img, 0.0, path, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "is a folder"));
    assert_int_equal(entries_in(state), 1);
    icg_image_free(&img);
}

static void png_write_refuses_a_non_finite_exposure(void **state)
{
    icg_image img;
    icg_error err;
    make_image(&img, 2, 2);
    assert_int_equal(icg_image_write_png(&img, NAN, file_in(state, "nan.png"), &err),
                     ICG_ERR_INPUT);
    assert_int_equal(entries_in(state), 0);
    icg_image_free(&img);
}

/* ---- Radiance pictures ---------------------------------------------------- */

/* A Radiance picture written byte by byte, independently of the code under
 * test: the header text (its lines, without the blank line that ends it),
 * the resolution line, then flat RGBE pixels, 4 bytes each (no run-length
 * encoding, as Radiance writes pictures under 8 pixels wide). */
static void write_radiance(const char *path, const char *header, const char *resolution,
                           const unsigned char *pixels, size_t n)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_true(fprintf(fp, "%s\n\n%s\n", header, resolution) > 0);
    assert_int_equal(fwrite(pixels, 1, n, fp), n);
    assert_int_equal(fclose(fp), 0);
}

/* What Radiance reads an RGBE byte quadruple as: (m + 1/2) 2^(e - 136). */
static double radiance_value(const unsigned char *px, int c)
{
    return px[3] ? ldexp(px[c] + 0.5, px[3] - 136) : 0.0;
}

/* 4 x 2 normalised pixels (largest mantissa at least 128), all different. */
static void flat_pixels(unsigned char px[32])
{
    for (int i = 0; i < 8; i++) {
        px[4 * i] = (unsigned char)(128 + 15 * i);
        px[4 * i + 1] = (unsigned char)(60 + 7 * i);
        px[4 * i + 2] = (unsigned char)(3 + 20 * i);
        px[4 * i + 3] = (unsigned char)(126 + i);
    }
}

/* RGBE keeps 8 bits of the largest channel: any channel is within 1/256 of
 * it (Radiance's reading is the middle of the encoder's step of 1/128). */
static void assert_rgbe_close(const float *expect, const float *got)
{
    float top = fmaxf(expect[0], fmaxf(expect[1], expect[2]));
    for (int c = 0; c < 3; c++)
        assert_true(fabsf(expect[c] - got[c]) <= top / 250 + 1e-30f);
}

static void assert_relative(double expect, double got, double rel)
{
    if (!(fabs(expect - got) <= rel * fabs(expect)))
        fail_msg("%.9g is not within %g of %.9g", got, rel, expect);
}

static void read_expecting(const char *path, icg_status want, const char *text)
{
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_read(&img, path, &err), want);
    assert_null(img.rgb);
    assert_non_null(strstr(err.message, path));
    if (!strstr(err.message, text))
        fail_msg("message '%s' lacks '%s'", err.message, text);
}

static void rgbe_round_trip_keeps_values_within_rgbe_precision(void **state)
{
    /* 37 wide is run-length encoded, 5 wide is flat */
    const int widths[2] = {37, 5};
    for (int k = 0; k < 2; k++) {
        const char *path = file_in(state, k ? "flat.hdr" : "rle.hdr");
        icg_image img, back;
        icg_error err;
        make_image(&img, widths[k], 21);
        img.rgb[0] = 0.0f;
        img.rgb[3] = 1e-6f;
        img.rgb[4] = 3e5f;
        assert_int_equal(icg_image_write_rgbe(&img, path, &err), ICG_OK);
        assert_int_equal(icg_image_read_rgbe(&back, path, &err), ICG_OK);
        assert_int_equal(back.width, widths[k]);
        assert_int_equal(back.height, 21);
        for (size_t i = 0; i < (size_t)widths[k] * 21; i++)
            assert_rgbe_close(img.rgb + 3 * i, back.rgb + 3 * i);
        icg_image_free(&img);
        icg_image_free(&back);
    }
}

static void rgbe_write_is_a_top_row_first_picture_without_temporary_files(void **state)
{
    const char *path = file_in(state, "only.pic");
    icg_image img;
    icg_error err;
    make_image(&img, 9, 4);
    assert_int_equal(icg_image_write(&img, path, &err), ICG_OK);
    assert_int_equal(entries_in(state), 1);
    char head[256] = "";
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    assert_true(fread(head, 1, sizeof head - 1, fp) > 0);
    fclose(fp);
    assert_memory_equal(head, "#?RADIANCE\n", 11);
    assert_non_null(strstr(head, "FORMAT=32-bit_rle_rgbe\n"));
    assert_non_null(strstr(head, "\n\n-Y 4 +X 9\n"));
    icg_image_free(&img);
}

static void rgbe_write_stores_negative_values_and_nan_as_black(void **state)
{
    const char *path = file_in(state, "neg.hdr");
    icg_image img, back;
    icg_error err;
    assert_int_equal(icg_image_init(&img, 2, 1, &err), ICG_OK);
    const float in[6] = {-1.0f, NAN, -INFINITY, 0.5f, -0.25f, NAN};
    memcpy(img.rgb, in, sizeof in);
    assert_int_equal(icg_image_write_rgbe(&img, path, &err), ICG_OK);
    assert_int_equal(icg_image_read_rgbe(&back, path, &err), ICG_OK);
    for (int i = 0; i < 3; i++)
        assert_true(back.rgb[i] == 0.0f);
    assert_true(fabsf(back.rgb[3] - 0.5f) < 0.5f / 128);
    assert_true(back.rgb[4] < 0.5f / 128 && back.rgb[5] < 0.5f / 128);
    icg_image_free(&img);
    icg_image_free(&back);
}

static void rgbe_write_refuses_layers(void **state)
{
    const char *path = file_in(state, "layers.hdr");
    icg_image img;
    icg_error err;
    make_image(&img, 4, 4);
    assert_int_equal(icg_image_add_layer(&img, "depth", 1, NULL, &err), ICG_OK);
    assert_int_equal(icg_image_write(&img, path, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "depth"));
    assert_int_equal(entries_in(state), 0);
    assert_int_equal(icg_image_check_output(path, true, &err), ICG_ERR_INPUT);
    assert_int_equal(icg_image_check_output(path, false, &err), ICG_OK);
    icg_image_free(&img);
}

static void rgbe_read_takes_radiance_values_over_the_exposure(void **state)
{
    /* pfilt -e 2 doubles the pixels and says EXPOSURE=2: radiance is half
     * of what is stored; several EXPOSURE= lines multiply */
    const char *headers[3] = {"#?RADIANCE\nFORMAT=32-bit_rle_rgbe",
                              "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=2",
                              "#?RADIANCE\nEXPOSURE= 0.5\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=8.0e+00 "};
    const double exposure[3] = {1, 2, 4};
    unsigned char px[32];
    flat_pixels(px);
    for (int k = 0; k < 3; k++) {
        const char *path = file_in(state, "e.hdr");
        write_radiance(path, headers[k], "-Y 2 +X 4", px, sizeof px);
        icg_image img;
        icg_error err;
        assert_int_equal(icg_image_read(&img, path, &err), ICG_OK);
        assert_int_equal(img.width, 4);
        assert_int_equal(img.height, 2);
        for (int i = 0; i < 8; i++) /* top row first, as stored */
            for (int c = 0; c < 3; c++)
                assert_relative(radiance_value(px + 4 * i, c) / exposure[k], img.rgb[3 * i + c], 1e-6);
        icg_image_free(&img);
    }
}

static void rgbe_read_divides_each_channel_by_its_colour_correction(void **state)
{
    const char *path = file_in(state, "cc.hdr");
    unsigned char px[32];
    flat_pixels(px);
    write_radiance(path, "#?RGBE\nCOLORCORR= 2 0.5 4\nEXPOSURE=3\nFORMAT=32-bit_rle_rgbe", "-Y 2 +X 4", px,
                   sizeof px);
    const double by[3] = {6, 1.5, 12};
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_read(&img, path, &err), ICG_OK);
    for (int i = 0; i < 8; i++)
        for (int c = 0; c < 3; c++)
            assert_relative(radiance_value(px + 4 * i, c) / by[c], img.rgb[3 * i + c], 1e-6);
    icg_image_free(&img);
}

static void rgbe_read_converts_xyze_to_radiance_rgb(void **state)
{
    /* XYZE holds Y in cd/m^2, 179 times radiance (rpict -pXYZ). Radiance's
     * white is equal energy, XYZ (1,1,1) is RGB (1,1,1); and the Y of RGB is
     * Radiance's brightness, 0.265074126 R + 0.670114631 G + 0.064811243 B
     * (color.h). */
    const char *path = file_in(state, "xyz.hdr");
    const unsigned char px[8] = {179, 179, 179, 136, 150, 200, 100, 136};
    write_radiance(path, "#?RADIANCE\nFORMAT=32-bit_rle_xyze", "-Y 1 +X 2", px, sizeof px);
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_read(&img, path, &err), ICG_OK);
    double white = radiance_value(px, 0) / 179;
    for (int c = 0; c < 3; c++)
        assert_relative(white, img.rgb[c], 1e-5);
    const float *rgb = img.rgb + 3;
    double y = 0.265074126 * rgb[0] + 0.670114631 * rgb[1] + 0.064811243 * rgb[2];
    assert_relative(radiance_value(px + 4, 1) / 179, y, 1e-5);
    assert_true(rgb[0] > 0 && rgb[1] > 0 && rgb[2] > 0);
    icg_image_free(&img);
}

static void rgbe_read_takes_rpicts_header_and_one_without_format(void **state)
{
    /* rpict's lines (padded resolution, PRIMARIES= the standard ones, a
     * VIEW=) and Radiance's default of RGBE when FORMAT= is missing */
    const char *headers[2] = {"#?RADIANCE\noconv -f s.rad\nrpict -vf v.vf\nSOFTWARE= RADIANCE 6.0a\n"
                              "VIEW= -vtv -vp 0 0 -2\nPRIMARIES= 0.6400 0.3300 0.2900 0.6000 0.1500 0.0600 "
                              "0.3333 0.3333\nFORMAT=32-bit_rle_rgbe",
                              "#?RADIANCE\nSOFTWARE= hand-made"};
    unsigned char px[32];
    flat_pixels(px);
    for (int k = 0; k < 2; k++) {
        const char *path = file_in(state, "any_name");
        write_radiance(path, headers[k], "-Y        2 +X        4", px, sizeof px);
        icg_image img;
        icg_error err;
        assert_int_equal(icg_image_read(&img, path, &err), ICG_OK);
        assert_relative(radiance_value(px + 28, 0), img.rgb[21], 1e-6);
        icg_image_free(&img);
    }
}

static void rgbe_read_takes_flat_scanlines_where_stb_expects_run_lengths(void **state)
{
    /* Radiance writes scanlines of 8 to 16 pixels flat too */
    const char *path = file_in(state, "flat12.hdr");
    unsigned char px[12 * 2 * 4];
    for (size_t i = 0; i < sizeof px; i++)
        px[i] = (unsigned char)(i % 4 == 3 ? 130 : i % 4 == 0 ? 128 + i / 4 : 3 * i);
    write_radiance(path, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe", "-Y 2 +X 12", px, sizeof px);
    icg_image img;
    icg_error err;
    assert_int_equal(icg_image_read(&img, path, &err), ICG_OK);
    for (int i = 0; i < 24; i++)
        for (int c = 0; c < 3; c++)
            assert_relative(radiance_value(px + 4 * i, c), img.rgb[3 * i + c], 1e-6);
    icg_image_free(&img);
    write_radiance(path, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe", "-Y 2 +X 12", px, sizeof px - 1);
    read_expecting(path, ICG_ERR_INPUT, "truncated");
}

static void image_read_tells_formats_apart_by_content_not_name(void **state)
{
    const char *exr = file_in(state, "is_exr.hdr");
    icg_image img, back;
    icg_error err;
    make_image(&img, 9, 3);
    assert_int_equal(icg_image_write_exr(&img, exr, &err), ICG_OK);
    assert_int_equal(icg_image_read(&back, exr, &err), ICG_OK);
    assert_half_close(img.rgb[5], back.rgb[5]);
    icg_image_free(&back);
    const char *hdr = file_in(state, "is_hdr.exr");
    assert_int_equal(icg_image_write_rgbe(&img, hdr, &err), ICG_OK);
    assert_int_equal(icg_image_read(&back, hdr, &err), ICG_OK);
    assert_rgbe_close(img.rgb + 3, back.rgb + 3);
    icg_image_free(&back);
    icg_image_free(&img);
    const char *junk = file_in(state, "junk.hdr");
    write_bytes(junk, "P6\n4 4\n255\n", 11);
    read_expecting(junk, ICG_ERR_INPUT, "neither an OpenEXR file nor a Radiance picture");
    write_bytes(junk, "", 0);
    read_expecting(junk, ICG_ERR_INPUT, "empty file");
    read_expecting(file_in(state, "absent.hdr"), ICG_ERR_INPUT, "No such file");
}

static void image_write_goes_by_the_extension(void **state)
{
    icg_image img, back;
    icg_error err;
    make_image(&img, 3, 2);
    const char *names[3] = {"a.pic", "b.HDR", "c.exr"};
    for (int k = 0; k < 3; k++) {
        assert_int_equal(icg_image_write(&img, file_in(state, names[k]), &err), ICG_OK);
        FILE *fp = fopen(file_in(state, names[k]), "rb");
        assert_non_null(fp);
        unsigned char head[2];
        assert_int_equal(fread(head, 1, 2, fp), 2);
        fclose(fp);
        assert_int_equal(head[0], k < 2 ? '#' : 0x76);
        assert_int_equal(icg_image_read(&back, file_in(state, names[k]), &err), ICG_OK);
        icg_image_free(&back);
    }
    const char *bad[3] = {"d.tif", "hdr", "dir.hdr/e"};
    for (int k = 0; k < 3; k++) {
        assert_int_equal(icg_image_write(&img, file_in(state, bad[k]), &err), ICG_ERR_INPUT);
        assert_non_null(strstr(err.message, ".exr (OpenEXR) or .hdr or .pic"));
        assert_int_equal(icg_image_check_output(file_in(state, bad[k]), false, &err), ICG_ERR_INPUT);
    }
    assert_int_equal(icg_image_check_output(NULL, true, &err), ICG_OK);
    assert_int_equal(entries_in(state), 3);
    icg_image_free(&img);
}

static void rgbe_read_refuses_a_truncated_file(void **state)
{
    /* cut in the run-length encoded pixels (stb alone would loop forever on
     * some cuts), right after the header, inside the header, and in flat
     * pixels */
    const char *path = file_in(state, "cut.hdr");
    icg_image img;
    icg_error err;
    make_image(&img, 64, 64);
    assert_int_equal(icg_image_write_rgbe(&img, path, &err), ICG_OK);
    icg_image_free(&img);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    for (off_t cut = st.st_size - 1; cut > st.st_size / 2; cut -= 97) {
        assert_int_equal(truncate(path, cut), 0);
        read_expecting(path, ICG_ERR_INPUT, "truncated");
    }
    unsigned char px[32];
    flat_pixels(px);
    write_radiance(path, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe", "-Y 2 +X 4", px, 0);
    read_expecting(path, ICG_ERR_INPUT, "truncated");
    write_radiance(path, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe", "-Y 2 +X 4", px, sizeof px - 1);
    read_expecting(path, ICG_ERR_INPUT, "truncated");
    write_bytes(path, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n", 34);
    read_expecting(path, ICG_ERR_INPUT, "the header does not end");
    write_bytes(path, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2", 39);
    read_expecting(path, ICG_ERR_INPUT, "no resolution line");
}

static void rgbe_read_refuses_garbage(void **state)
{
    const char *path = file_in(state, "garbage.hdr");
    unsigned char bytes[300] = "#?RADIANCE\n";
    for (size_t i = 11; i < sizeof bytes; i++)
        bytes[i] = (unsigned char)(i * 37 + 11);
    write_bytes(path, bytes, sizeof bytes);
    read_expecting(path, ICG_ERR_INPUT, path);
    /* a good header, then a run longer than the scanline */
    unsigned char rle[8] = {2, 2, 0, 37, 200, 7, 0, 0};
    write_radiance(path, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe", "-Y 2 +X 37", rle, sizeof rle);
    read_expecting(path, ICG_ERR_INPUT, "corrupt");
    write_radiance(path, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe", "-Y 2 +X four", rle, sizeof rle);
    read_expecting(path, ICG_ERR_INPUT, "bad resolution line '-Y 2 +X four'");
    write_radiance(path, "#?RADIANCE\nEXPOSURE=bright", "-Y 2 +X 4", rle, sizeof rle);
    read_expecting(path, ICG_ERR_INPUT, "bad header line 'EXPOSURE=bright'");
    write_radiance(path, "#?RADIANCE\nEXPOSURE=0", "-Y 2 +X 4", rle, sizeof rle);
    read_expecting(path, ICG_ERR_INPUT, "EXPOSURE=0");
    write_radiance(path, "#?RADIANCE\nFORMAT=Radiance_spectra", "-Y 2 +X 4", rle, sizeof rle);
    read_expecting(path, ICG_ERR_INPUT, "pixel format 'Radiance_spectra' is not supported");
    write_radiance(path, "#?RADIANCE\nPRIMARIES= 0.7 0.3 0.2 0.7 0.1 0.1 0.3333 0.3333", "-Y 2 +X 4", rle,
                   sizeof rle);
    read_expecting(path, ICG_ERR_INPUT, "ra_xyze -r");
}

static void rgbe_read_refuses_other_pixel_orders_and_sizes(void **state)
{
    const char *path = file_in(state, "order.hdr");
    unsigned char px[32];
    flat_pixels(px);
    const char *orders[4] = {"+Y 2 +X 4", "-Y 2 -X 4", "+X 4 -Y 2", "-X 4 +Y 2"};
    for (int k = 0; k < 4; k++) {
        write_radiance(path, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe", orders[k], px, sizeof px);
        read_expecting(path, ICG_ERR_INPUT, orders[k]);
        read_expecting(path, ICG_ERR_INPUT, "only -Y H +X W");
    }
    write_radiance(path, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe", "-Y 0 +X 4", px, sizeof px);
    read_expecting(path, ICG_ERR_INPUT, "picture size 4x0 is out of range");
    write_radiance(path, "#?RADIANCE\nFORMAT=32-bit_rle_rgbe", "-Y 2 +X 100000", px, sizeof px);
    read_expecting(path, ICG_ERR_INPUT, "out of range");
}

#define T(f) cmocka_unit_test_setup_teardown(f, setup, teardown)

int main(void)
{
    const struct CMUnitTest tests[] = {
        T(image_init_makes_a_black_image_of_the_given_size),
        T(image_init_refuses_a_size_without_pixels),
        T(add_layer_returns_zeroed_data_for_every_channel),
        T(add_layer_refuses_bad_channel_counts_and_names),
        T(add_layer_refuses_more_than_the_maximum_layers),
        T(exr_round_trip_keeps_values_within_half_precision),
        T(reading_refuses_a_frame_that_is_not_finite),
        T(exr_write_leaves_no_temporary_file),
        T(exr_write_replaces_an_existing_file),
        T(exr_write_is_half_zip_with_the_image_as_data_window),
        T(exr_write_names_layer_channels_by_convention),
        T(exr_layers_round_trip_into_their_own_channels),
        T(exr_write_accepts_a_31_character_layer_name),
        T(exr_write_into_a_missing_directory_is_an_io_error),
        T(exr_write_onto_a_folder_is_refused_leaving_no_temporary_file),
        T(exr_write_refuses_an_image_without_pixels),
        T(exr_read_accepts_float_channels_exactly),
        T(exr_read_accepts_tiled_files_with_partial_edge_tiles),
        T(exr_read_ignores_extra_channels_and_a_data_window_offset),
        T(exr_read_refuses_a_file_without_rgb_channels),
        T(exr_read_refuses_a_file_that_is_not_exr),
        T(exr_read_refuses_an_empty_file),
        T(exr_read_refuses_a_missing_file),
        T(exr_read_refuses_a_directory),
        T(exr_read_refuses_a_file_with_a_bad_header),
        T(exr_read_refuses_a_truncated_file),
        T(png_preview_has_the_image_size),
        T(png_preview_applies_exposure_clamp_and_the_srgb_curve),
        T(png_write_leaves_no_temporary_file),
        T(png_write_into_a_missing_directory_is_an_io_error),
        T(png_write_onto_a_folder_is_refused_leaving_no_temporary_file),
        T(png_write_refuses_a_non_finite_exposure),
        T(rgbe_round_trip_keeps_values_within_rgbe_precision),
        T(rgbe_write_is_a_top_row_first_picture_without_temporary_files),
        T(rgbe_write_stores_negative_values_and_nan_as_black),
        T(rgbe_write_refuses_layers),
        T(rgbe_read_takes_radiance_values_over_the_exposure),
        T(rgbe_read_divides_each_channel_by_its_colour_correction),
        T(rgbe_read_converts_xyze_to_radiance_rgb),
        T(rgbe_read_takes_rpicts_header_and_one_without_format),
        T(rgbe_read_takes_flat_scanlines_where_stb_expects_run_lengths),
        T(image_read_tells_formats_apart_by_content_not_name),
        T(image_write_goes_by_the_extension),
        T(rgbe_read_refuses_a_truncated_file),
        T(rgbe_read_refuses_garbage),
        T(rgbe_read_refuses_other_pixel_orders_and_sizes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
