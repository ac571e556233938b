/* scratch_dir: a fresh folder under /tmp for a test program's files, removed
 * with what is in it (files and empty folders) at the end. */
#ifndef ICG_SCRATCH_DIR_H
#define ICG_SCRATCH_DIR_H

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char dir[256];

/* /tmp/icgrid-test-TAG-PID-XXXXXX; 0 on success, as cmocka's setups want. */
static inline int scratch_make(const char *tag)
{
    snprintf(dir, sizeof dir, "/tmp/icgrid-test-%s-%ld-XXXXXX", tag, (long)getpid());
    return mkdtemp(dir) ? 0 : -1;
}

static inline int scratch_remove(void)
{
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    struct dirent *e;
    char path[600];
    while ((e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (rmdir(path) != 0)
            unlink(path);
    }
    closedir(d);
    rmdir(dir);
    return 0;
}

/* dir/name into path; the test fails if it does not fit. */
static inline void path_in_dir(char *path, size_t size, const char *name)
{
    int n = snprintf(path, size, "%s/%s", dir, name);
    assert_true(n > 0 && (size_t)n < size);
}

/* The whole of a file the test made, NUL-terminated, for the test to free. */
static inline unsigned char *scratch_slurp(const char *path, size_t *size)
{
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    assert_true(n >= 0);
    unsigned char *buf = malloc((size_t)n + 1);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)n, fp), (size_t)n);
    fclose(fp);
    buf[n] = 0;
    *size = (size_t)n;
    return buf;
}

#endif
