/* main.c: the single icgrid executable; dispatches to subcommands. */
#include <stdio.h>
#include <string.h>

#include "eval/eval.h"
#include "icache/icache.h"
#include "merge/merge.h"
#include "render/render.h"

#define ICGRID_VERSION "0.1.0"

typedef struct {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} command;

static const command commands[] = {
    {"render", icg_render_command, "render one frame of a Radiance scene to OpenEXR"},
    {"keyframes", icg_keyframes_command, "pick pass 1's keyframes of a camera path by the gamma rule"},
    {"prepass", icg_prepass_command, "pass 1: trace one keyframe in Sobol order until the cache hit ratio is reached"},
    {"merge", icg_merge_command, "merge pass-1 cache shards into one cache, pruning redundant records"},
    {"cache", icg_cache_command, "inspect irradiance cache files: info, dump, verify"},
    {"path", icg_path_command, "make a camera path from key views; check that it misses the walls"},
    {"bfm", icg_bfm_command, "flicker of an animation: BFM, tile BFM, flicker index, plots, heat maps"},
    {"diff", icg_diff_command, "an image against a reference: RMSE, relative RMSE, max error, PSNR"},
};

static void usage(FILE *fp)
{
    fprintf(fp, "usage: icgrid COMMAND [options]\n\n"
                "Global-illumination walk-through rendering with an irradiance cache, split into\n"
                "independent jobs for a cluster.\n\ncommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(fp, "  %-10s %s\n", commands[i].name, commands[i].summary);
    fprintf(fp, "\n'icgrid COMMAND --help' describes a command's options.\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("icgrid %s\n", ICGRID_VERSION);
        return 0;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(argv[1], commands[i].name))
            return commands[i].run(argc - 1, argv + 1);
    fprintf(stderr, "icgrid: unknown command '%s' (see icgrid --help)\n", argv[1]);
    return 2;
}
