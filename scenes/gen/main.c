/* main.c: scenegen, the generator of the procedural scenes' geometry
 * (scenes/NAME/generated/, rebuilt by scenes/gen/generate.sh).  Exit status 0
 * on success, 1 when a file cannot be written, 2 on bad arguments. */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "scenes.h"

/* Beyond this the meshes would not fit a workstation's memory (the renderer
 * keeps about 60 bytes a triangle): surely a typo. */
#define MAX_TRIANGLES 5e7

static void usage(FILE *fp)
{
    temple_options d = TEMPLE_DEFAULTS;
    fprintf(fp,
            "usage: scenegen temple [options] -o DIR\n\n"
            "Writes the temple's meshes (binary PLY, one per material: columns.ply,\n"
            "walls.ply, ceilings.ply, paving.ply) into DIR, created if missing.\n\n"
            "options:\n"
            "  --columns N    columns along each side of the court, 2-11 (default %d; more\n"
            "                 would touch); the hall has 12 more\n"
            "  --flutes F     flutes round each column, 3-128 (default %d)\n"
            "  --facets K     flat facets across each flute, 1-64 (default %d)\n"
            "  --segments S   rings from a column's foot to its capital's top, 4-4096 (default %d)\n"
            "  -o DIR         output folder\n"
            "  -v             print each file's triangle count\n"
            "  -h, --help     this help\n\n"
            "Triangles: (2N + 12) x (2 F K S + F K + 12), plus about 570 for the walls.\n",
            d.columns, d.flutes, d.facets, d.segments);
}

static int bad_args(const char *msg, const char *arg)
{
    fprintf(stderr, "scenegen: %s%s%s\n", msg, arg ? ": " : "", arg ? arg : "");
    fprintf(stderr, "run 'scenegen --help' for the options\n");
    return 2;
}

/* A whole-string decimal integer in [lo, hi]. */
static int parse_int(const char *s, int lo, int hi, int *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (!*s || *end || errno || v < lo || v > hi)
        return -1;
    *out = (int)v;
    return 0;
}

static int make_dirs(const char *dir)
{
    char buf[4096];
    if (snprintf(buf, sizeof buf, "%s", dir) >= (int)sizeof buf) {
        fprintf(stderr, "scenegen: output folder name too long\n");
        return -1;
    }
    for (char *p = buf + 1;; p++) {
        if (*p == '/' || !*p) {
            char c = *p;
            *p = 0;
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
                fprintf(stderr, "scenegen: cannot create %s: %s\n", buf, strerror(errno));
                return -1;
            }
            *p = c;
            if (!c)
                break;
        }
    }
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "scenegen: %s is not a folder\n", dir);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2)
        return bad_args("name the scene to generate (temple)", NULL);
    if (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
        usage(stdout);
        return 0;
    }
    if (strcmp(argv[1], "temple") != 0)
        return bad_args("unknown scene (the only one is temple)", argv[1]);
    temple_options o = TEMPLE_DEFAULTS;
    const char *dir = NULL;
    int verbose = 0;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return 0;
        }
        if (!strcmp(a, "-v")) {
            verbose = 1;
            continue;
        }
        struct {
            const char *name;
            int *value, lo, hi;
        } ints[] = {{"--columns", &o.columns, 2, 11},
                    {"--flutes", &o.flutes, 3, 128},
                    {"--facets", &o.facets, 1, 64},
                    {"--segments", &o.segments, 4, 4096}};
        int known = 0;
        for (size_t k = 0; k < sizeof ints / sizeof ints[0]; k++) {
            if (strcmp(a, ints[k].name))
                continue;
            known = 1;
            if (i + 1 >= argc)
                return bad_args("option needs a value", a);
            if (parse_int(argv[++i], ints[k].lo, ints[k].hi, ints[k].value)) {
                char msg[120];
                snprintf(msg, sizeof msg, "%s needs a whole number from %d to %d, got", a, ints[k].lo,
                         ints[k].hi);
                return bad_args(msg, argv[i]);
            }
        }
        if (known)
            continue;
        if (!strcmp(a, "-o")) {
            if (i + 1 >= argc || !argv[i + 1][0])
                return bad_args("-o needs the output folder", NULL);
            dir = argv[++i];
            continue;
        }
        return bad_args("unknown option", a);
    }
    if (!dir)
        return bad_args("give the output folder with -o DIR", NULL);
    double tris = temple_triangle_estimate(&o);
    if (tris > MAX_TRIANGLES) {
        fprintf(stderr, "scenegen: these options make %.3g triangles, more than the limit of %.0e: "
                        "lower --columns, --flutes, --facets or --segments\n", tris, MAX_TRIANGLES);
        return 2;
    }
    if (make_dirs(dir))
        return 1;
    return temple_generate(&o, dir, verbose) ? 1 : 0;
}
