/* gen_print: runs one of icgrid's built-in scene generators and prints the
 * Radiance scene text it makes, `gen_print genbox mat name 1 2 3 -r .1`, as
 * Radiance's program of that name would.  --dir DIR resolves the files a
 * generator reads (genprism's point file).  Exit status 2 with the message
 * on stderr for bad arguments, 1 for other failures. */
#include <stdio.h>
#include <string.h>

#include "gen/gen.h"

int main(int argc, char **argv)
{
    const char *dir = NULL;
    int first = 1;
    if (argc > 2 && !strcmp(argv[1], "--dir")) {
        dir = argv[2];
        first = 3;
    }
    if (argc - first < 1) {
        fprintf(stderr, "usage: gen_print [--dir DIR] GENERATOR [ARGUMENTS...]\n");
        return 2;
    }
    icg_gen_text out = {0};
    icg_error err;
    icg_error_clear(&err);
    icg_status st = icg_gen_run(argc - first, (const char *const *)argv + first, dir, &out, &err);
    if (st != ICG_OK) {
        fprintf(stderr, "%s\n", err.message);
        icg_gen_text_free(&out);
        return icg_error_exit_code(st);
    }
    if (out.len && fwrite(out.text, 1, out.len, stdout) != out.len) {
        perror("gen_print: stdout");
        icg_gen_text_free(&out);
        return 1;
    }
    icg_gen_text_free(&out);
    return 0;
}
