/* fuzz_common: what the libFuzzer harnesses share. The readers under test
 * take a path, so each input's bytes go to one file in a private folder
 * made once per process (mkdtemp, removed at exit), rewritten for every
 * input: a write of a few KiB to the page cache, cheap beside a parse. */
#ifndef ICG_FUZZ_COMMON_H
#define ICG_FUZZ_COMMON_H

#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char fuzz_dir[256];
static char fuzz_file[320];

static void fuzz_cleanup(void)
{
    if (fuzz_file[0])
        unlink(fuzz_file);
    if (fuzz_dir[0])
        rmdir(fuzz_dir);
}

/* Writes data to DIR/name (`name` gives the extension some readers look
 * at) and returns that path; aborts if the file cannot be written, which
 * is the machine's fault, not a finding. */
static const char *fuzz_write_input(const char *name, const uint8_t *data, size_t size)
{
    if (!fuzz_dir[0]) {
        const char *tmp = getenv("TMPDIR");
        snprintf(fuzz_dir, sizeof fuzz_dir, "%s/icgrid-fuzz.XXXXXX", tmp && *tmp ? tmp : "/tmp");
        if (!mkdtemp(fuzz_dir)) {
            perror("fuzz: mkdtemp");
            abort();
        }
        snprintf(fuzz_file, sizeof fuzz_file, "%s/%s", fuzz_dir, name);
        atexit(fuzz_cleanup);
    }
    int fd = open(fuzz_file, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd < 0) {
        perror("fuzz: open");
        abort();
    }
    size_t done = 0;
    while (done < size) {
        ssize_t n = write(fd, data + done, size - done);
        if (n <= 0) {
            perror("fuzz: write");
            abort();
        }
        done += (size_t)n;
    }
    close(fd);
    return fuzz_file;
}

#endif
