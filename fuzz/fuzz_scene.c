/* fuzz_scene: the bytes as a scene file's text, through the renderer's own
 * entry (icg_scene_load_with on a file, as `icgrid render` loads a scene):
 * the parser, the built-in inline commands (!xform, !genbox, ...), patterns
 * and their .cal expressions, the light table and the Embree BVH.
 *
 * Programs never run: the options are the default (no --allow-commands),
 * so an inline command that is not built in is refused, and the link wraps
 * icg_command_capture (-Wl,--wrap) so that reaching it at all aborts, a
 * finding. The caps are small so one input cannot take long: 4 MiB read
 * in all (every file read costs at least 4 KiB, so at most about a
 * thousand reads of an include bomb) and 10^5 primitives.
 *
 * The BVH is built too: it costs about a millisecond for the small scenes
 * the fuzzer makes, and it is where geometry the parser let through (huge
 * or degenerate coordinates) would fail. */
#include <stdlib.h>

#include "fuzz_common.h"
#include "scene/scene.h"

icg_status __wrap_icg_command_capture(char *const *argv, const char *dir, size_t max_bytes, char **text,
                                      size_t *len, icg_error *err);

icg_status __wrap_icg_command_capture(char *const *argv, const char *dir, size_t max_bytes, char **text,
                                      size_t *len, icg_error *err)
{
    (void)dir, (void)max_bytes, (void)text, (void)len, (void)err;
    fprintf(stderr, "fuzz_scene: a program would run without --allow-commands: %s\n", argv[0]);
    abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_write_input("input.rad", data, size);
    icg_scene_options options = {.allow_commands = false, .max_bytes = (uint64_t)4 << 20,
                                 .max_primitives = 100000};
    icg_scene *scene = NULL;
    icg_error err = {0};
    icg_status st = icg_scene_load_with(&scene, &path, 1, &options, &err);
    if (st == ICG_OK) {
        if (!scene)
            abort();
        icg_scene_free(scene);
    } else if (scene) {
        abort(); /* a failed load hands back nothing */
    }
    return 0;
}
