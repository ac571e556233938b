/* frames.c: lists of frame files, in frame order. */
#include <ctype.h>
#include <glob.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "eval.h"

long icg_frame_number(const char *path)
{
    const char *name = strrchr(path, '/');
    name = name ? name + 1 : path;
    long number = -1;
    for (const char *p = name; *p; p++) {
        if (!isdigit((unsigned char)*p))
            continue;
        number = strtol(p, NULL, 10);
        while (isdigit((unsigned char)p[1]))
            p++;
    }
    return number;
}

typedef struct {
    long number;
    const char *file;
} numbered;

static int by_number(const void *a, const void *b)
{
    long x = ((const numbered *)a)->number, y = ((const numbered *)b)->number;
    return (x > y) - (x < y);
}

icg_status icg_frames_sort(const char **files, int count, icg_error *err)
{
    if (count < 2)
        return ICG_OK;
    numbered *n = malloc((size_t)count * sizeof *n);
    if (!n)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %d frame names", count);
    for (int i = 0; i < count; i++) {
        n[i] = (numbered){icg_frame_number(files[i]), files[i]};
        if (n[i].number < 0) {
            free(n);
            return icg_error_set(err, ICG_ERR_INPUT, "%s: no frame number in the name (like frame_0012.exr)", files[i]);
        }
    }
    qsort(n, (size_t)count, sizeof *n, by_number);
    icg_status st = ICG_OK;
    for (int i = 0; i < count; i++) {
        if (i > 0 && n[i].number == n[i - 1].number && !st)
            st = icg_error_set(err, ICG_ERR_INPUT, "%s and %s are both frame %ld", n[i - 1].file, n[i].file,
                               n[i].number);
        files[i] = n[i].file;
    }
    free(n);
    return st;
}

void icg_frames_free(char **files, int count)
{
    for (int i = 0; files && i < count; i++)
        free(files[i]);
    free(files);
}

/* The files that match any of the patterns (at least one must match). */
static icg_status from_globs(const char *const *patterns, int npatterns, char ***files, int *count, icg_error *err)
{
    glob_t g;
    int rc = GLOB_NOMATCH;
    bool any = false;
    for (int i = 0; i < npatterns; i++) {
        rc = glob(patterns[i], any ? GLOB_APPEND : 0, NULL, &g);
        if (rc == 0)
            any = true;
        else if (rc != GLOB_NOMATCH)
            break;
        else if (!any) /* glob may hold memory even when nothing matched */
            globfree(&g);
    }
    if (rc && rc != GLOB_NOMATCH) {
        if (any)
            globfree(&g);
        return icg_error_set(err, ICG_ERR_IO, "%s: cannot list the files", patterns[0]);
    }
    if (!any)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: no such folder, and no file matches it", patterns[0]);
    char **out = calloc(g.gl_pathc, sizeof *out);
    icg_status st = out ? ICG_OK : icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    for (size_t i = 0; !st && i < g.gl_pathc; i++)
        if (!(out[i] = strdup(g.gl_pathv[i])))
            st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    int n = (int)g.gl_pathc;
    globfree(&g);
    if (st) {
        icg_frames_free(out, n);
        return st;
    }
    *files = out;
    *count = n;
    return ICG_OK;
}

icg_status icg_frames_expand(const char *dir_or_glob, char ***files, int *count, icg_error *err)
{
    *files = NULL;
    *count = 0;
    struct stat sb;
    icg_status st;
    if (stat(dir_or_glob, &sb) == 0 && S_ISDIR(sb.st_mode)) {
        /* the frame formats icg_image_read takes, by their usual names */
        static const char *const ext[] = {"exr", "hdr", "pic"};
        char patterns[3][4096];
        const char *p[3];
        size_t len = strlen(dir_or_glob);
        for (int i = 0; i < 3; i++) {
            snprintf(patterns[i], sizeof patterns[i], "%s%s*.%s", dir_or_glob,
                     len && dir_or_glob[len - 1] == '/' ? "" : "/", ext[i]);
            p[i] = patterns[i];
        }
        st = from_globs(p, 3, files, count, err);
        if (st && err->status == ICG_ERR_INPUT)
            st = icg_error_set(err, ICG_ERR_INPUT, "%s: no .exr, .hdr or .pic frames in the folder", dir_or_glob);
    } else {
        st = from_globs(&dir_or_glob, 1, files, count, err);
    }
    if (!st)
        st = icg_frames_sort((const char **)*files, *count, err);
    if (st) {
        icg_frames_free(*files, *count);
        *files = NULL;
        *count = 0;
    }
    return st;
}
