/* cache_cmd.c: `icgrid cache info|dump|verify FILE`, a look into .icc cache
 * files (docs/CACHE_FORMAT.md). Every subcommand checks the whole file
 * first; a bad file is an error with exit status 2. */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "icache.h"

static void usage(FILE *fp)
{
    fprintf(fp, "usage: icgrid cache info FILE.icc\n"
                "       icgrid cache dump FILE.icc\n"
                "       icgrid cache verify FILE.icc...\n\n"
                "Looks into irradiance cache files (.icc, docs/CACHE_FORMAT.md). Each subcommand\n"
                "checks the whole file first (magic, version, sizes, CRC-32, record values).\n\n"
                "  info    the header (scene hash, ambient options, bounds), records per bounce\n"
                "          level, the validity radii (shorter and longer) min/mean/max, and the\n"
                "          file's size in bytes\n"
                "  dump    one record a line, as Radiance's lookamb prints them: position, normal,\n"
                "          irradiance RGB, radii (shorter, longer), the shorter's axis, rotational\n"
                "          and translational gradient, level\n"
                "  verify  prints \"FILE: ok, N records\" for each good file; exit status 2 if any\n"
                "          file is bad, with the reason on stderr\n\n"
                "options:\n"
                "  -h, --help   this help\n");
}

static int fail(const icg_error *err)
{
    fprintf(stderr, "icgrid cache: %s\n", err->message);
    return icg_error_exit_code(err->status);
}

/* stdout errors (a full disk) must not pass for success */
static int finish_output(void)
{
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "icgrid cache: writing to standard output failed\n");
        return 1;
    }
    return 0;
}

static void print_options(const icg_ambient_options *o)
{
    printf("-ab %" PRId32 " -aa %g -ar %" PRId32 " -ad %" PRId32 " -as %" PRId32 " -av %g %g %g -lr %" PRId32,
           o->bounces, (double)o->accuracy, o->resolution, o->divisions, o->supersamples,
           (double)o->ambient_value[0], (double)o->ambient_value[1], (double)o->ambient_value[2],
           o->max_reflections);
}

static int cmd_info(const char *path)
{
    icg_cache_header h;
    icg_record *recs;
    icg_error err;
    icg_status st = icg_cache_file_load(path, &h, &recs, &err);
    if (st)
        return fail(&err);
    /* levels are below -ab (checked on loading) */
    size_t levels = h.options.bounces > 0 ? (size_t)h.options.bounces : 0;
    uint64_t *per_level = calloc(levels ? levels : 1, sizeof *per_level);
    if (!per_level) {
        free(recs);
        fprintf(stderr, "icgrid cache: out of memory\n");
        return 1;
    }
    double rmin[2] = {INFINITY, INFINITY}, rmax[2] = {0, 0}, rsum[2] = {0, 0};
    for (uint64_t i = 0; i < h.record_count; i++) {
        per_level[recs[i].level]++;
        for (int k = 0; k < 2; k++) {
            double r = recs[i].radius[k];
            rmin[k] = r < rmin[k] ? r : rmin[k];
            rmax[k] = r > rmax[k] ? r : rmax[k];
            rsum[k] += r;
        }
    }
    uint64_t records_bytes = h.record_count * h.record_size;
    printf("file:         %s\n", path);
    printf("format:       version %" PRIu32 ", header 100 bytes, record %" PRIu32 " bytes\n", h.version,
           h.record_size);
    printf("scene hash:   %016" PRIx64 "\n", h.scene_hash);
    printf("options:      ");
    print_options(&h.options);
    printf("\n");
    printf("bounds:       %.9g %.9g %.9g to %.9g %.9g %.9g\n", (double)h.lo[0], (double)h.lo[1], (double)h.lo[2],
           (double)h.hi[0], (double)h.hi[1], (double)h.hi[2]);
    printf("records:      %" PRIu64 "\n", h.record_count);
    for (size_t l = 0; l < levels; l++)
        printf("  level %-5zu %" PRIu64 "\n", l, per_level[l]);
    if (h.record_count > 0) {
        printf("radius:       min %.6g mean %.6g max %.6g\n", rmin[0], rsum[0] / (double)h.record_count, rmax[0]);
        printf("radius long:  min %.6g mean %.6g max %.6g\n", rmin[1], rsum[1] / (double)h.record_count, rmax[1]);
    } else {
        printf("radius:       -\n");
    }
    printf("bytes:        %" PRIu64 " (header 100, records %" PRIu64 ", CRC-32 4)\n", 100 + records_bytes + 4,
           records_bytes);
    free(per_level);
    free(recs);
    return finish_output();
}

static int cmd_dump(const char *path)
{
    icg_cache_header h;
    icg_record *recs;
    icg_error err;
    icg_status st = icg_cache_file_load(path, &h, &recs, &err);
    if (st)
        return fail(&err);
    /* %.9g: every float prints to a decimal that reads back bit for bit */
    printf("# %s: %" PRIu64 " records, scene hash %016" PRIx64 ", ", path, h.record_count, h.scene_hash);
    print_options(&h.options);
    printf("\n# px py pz nx ny nz Er Eg Eb r0 r1 ux uy uz rgx rgy rgz tgx tgy tgz level\n");
    for (uint64_t i = 0; i < h.record_count; i++) {
        const icg_record *r = &recs[i];
        printf("%.9g %.9g %.9g  %.9g %.9g %.9g  %.9g %.9g %.9g  %.9g %.9g  %.9g %.9g %.9g  %.9g %.9g %.9g  "
               "%.9g %.9g %.9g  %" PRIu32 "\n",
               (double)r->pos[0], (double)r->pos[1], (double)r->pos[2], (double)r->normal[0], (double)r->normal[1],
               (double)r->normal[2], (double)r->irradiance[0], (double)r->irradiance[1], (double)r->irradiance[2],
               (double)r->radius[0], (double)r->radius[1], (double)r->axis[0], (double)r->axis[1],
               (double)r->axis[2], (double)r->rot_grad[0], (double)r->rot_grad[1], (double)r->rot_grad[2],
               (double)r->trans_grad[0], (double)r->trans_grad[1], (double)r->trans_grad[2], r->level);
    }
    free(recs);
    return finish_output();
}

static int cmd_verify(int count, char **paths)
{
    int status = 0;
    for (int i = 0; i < count; i++) {
        icg_cache_header h;
        icg_error err;
        icg_status st = icg_cache_read_header(paths[i], true, &h, &err);
        if (st) {
            int code = fail(&err);
            if (code > status)
                status = code;
            continue;
        }
        printf("%s: ok, %" PRIu64 " records\n", paths[i], h.record_count);
    }
    int out = finish_output();
    return status ? status : out;
}

int icg_cache_command(int argc, char **argv)
{
    /* argv[0] is "cache" */
    int first = 1;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return 0;
        }
    }
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    const char *sub = argv[first];
    char **files = argv + first + 1;
    int nfiles = argc - first - 1;
    for (int i = 0; i < nfiles; i++) {
        if (files[i][0] == '-' && files[i][1] != '\0') {
            fprintf(stderr, "icgrid cache: unknown option %s (see icgrid cache --help)\n", files[i]);
            return 2;
        }
    }
    if (!strcmp(sub, "info") || !strcmp(sub, "dump")) {
        if (nfiles != 1) {
            fprintf(stderr, "icgrid cache: %s takes one FILE, got %d (see icgrid cache --help)\n", sub, nfiles);
            return 2;
        }
        return !strcmp(sub, "info") ? cmd_info(files[0]) : cmd_dump(files[0]);
    }
    if (!strcmp(sub, "verify")) {
        if (nfiles < 1) {
            fprintf(stderr, "icgrid cache: verify takes at least one FILE (see icgrid cache --help)\n");
            return 2;
        }
        return cmd_verify(nfiles, files);
    }
    fprintf(stderr, "icgrid cache: unknown subcommand '%s' (see icgrid cache --help)\n", sub);
    return 2;
}
