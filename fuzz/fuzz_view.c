/* fuzz_view: the bytes as a view file (icg_view_file with a frame, with
 * every line in order and counting frames, and icg_view_file_all, which
 * sets every view up), each view set up and sized and a few of its rays
 * traced as the renderer does; and the first line as a command line of
 * view options (icg_view_option, as `icgrid render -vp ...` reads them). */
#include <math.h>
#include <stdlib.h>

#include "fuzz_common.h"
#include "render/render.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void use_view(icg_view *v)
{
    icg_error err = {0};
    if (icg_view_setup(v, &err) != ICG_OK)
        return;
    int w = 0, h = 0;
    icg_view_image_size(v, 64, 48, 1.0, &w, &h);
    if (w < 1 || h < 1 || w > 64 || h > 48)
        abort(); /* the size is a maximum, and at least one pixel */
    static const double xy[][2] = {{0.5, 0.5}, {0, 0}, {1, 1}, {0.01, 0.99}, {0.99, 0.01}};
    for (size_t i = 0; i < sizeof xy / sizeof xy[0]; i++) {
        double org[3], dir[3], tmax;
        if (icg_view_ray(v, xy[i][0], xy[i][1], org, dir, &tmax) &&
            !(isfinite(org[0]) && isfinite(org[1]) && isfinite(org[2]) && isfinite(dir[0]) && isfinite(dir[1]) &&
              isfinite(dir[2])))
            abort(); /* a ray the view has must be finite */
    }
    char line[1024];
    icg_view_format(v, line, sizeof line);
}

/* The first line of data (at most 4 KiB), split at blanks, as argv. */
static void option_line(const uint8_t *data, size_t size)
{
    char buf[4096];
    size_t n = 0;
    while (n < size && n < sizeof buf - 1 && data[n] != '\n' && data[n] != '\0') {
        buf[n] = (char)data[n];
        n++;
    }
    buf[n] = '\0';
    char *argv[512];
    int argc = 0;
    for (char *p = strtok(buf, " \t\r"); p && argc < 511; p = strtok(NULL, " \t\r"))
        argv[argc++] = p;
    argv[argc] = NULL;
    icg_view v;
    icg_view_default(&v);
    for (int i = 0; i < argc; i++) {
        icg_error err = {0};
        icg_status st;
        int before = i;
        if (!icg_view_option(&v, argc, argv, &i, &err, &st))
            continue; /* not a view option: the command line reader's business */
        if (i < before || i >= argc)
            abort(); /* it must leave i on the option's last word */
        if (st)
            return;
    }
    use_view(&v);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_write_input("input.vf", data, size);
    icg_error err = {0};
    icg_view v;
    int frames = 0;

    icg_view_default(&v);
    if (icg_view_file(&v, path, 0, NULL, &err) == ICG_OK)
        use_view(&v);
    icg_view_default(&v);
    if (icg_view_file(&v, path, ICG_VIEW_ALL_LINES, &frames, &err) == ICG_OK) {
        if (frames < 1)
            abort();
        use_view(&v);
        icg_view_default(&v);
        if (icg_view_file(&v, path, frames - 1, NULL, &err) != ICG_OK && err.status != ICG_ERR_INPUT)
            abort();
    }

    icg_view *all = NULL;
    int count = 0;
    if (icg_view_file_all(path, &all, &count, &err) == ICG_OK) {
        if (count < 1 || !all)
            abort();
        for (int i = 0; i < count && i < 8; i++)
            use_view(&all[i]);
    } else if (all || count) {
        abort(); /* a failure hands back nothing */
    }
    free(all);

    option_line(data, size);
    return 0;
}
