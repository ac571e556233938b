/* gen: Radiance's scene generators (genbox, genprism, genblinds, gensky,
 * gendaylit, genrev, genworm, gensurf) built into icgrid, so a scene's `!genbox ...` line is run in
 * process and never through a shell.  Each generator takes Radiance 6.0's
 * command-line arguments and appends the same primitives, in the same order
 * and with the same names, that Radiance's program prints (docs/GENERATORS.md). */
#ifndef ICG_GEN_H
#define ICG_GEN_H

#include <stdbool.h>
#include <stddef.h>

#include "base/error.h"

/* A growing buffer of scene text; zero-initialise it ({0}) before the first
 * use.  text is NUL-terminated whenever len > 0. */
typedef struct {
    char *text;
    size_t len, cap;
} icg_gen_text;

/* Whether `name` ("genbox", ...) is a generator icg_gen_run knows. */
bool icg_gen_known(const char *name);

/* Runs generator argv[0] ("genbox", "genprism", ...) with Radiance's
 * command-line arguments and appends the Radiance scene text it prints to
 * *out.  `dir` resolves relative file names the generator reads (genprism's
 * point file, gensurf's data file, -f function files); NULL means the
 * current directory.  Errors: ICG_ERR_INPUT for bad arguments ("genbox:
 * needs ..."), ICG_ERR_IO for an unreadable file, ICG_ERR_NOMEM; on error *out keeps only what it held before the call. */
icg_status icg_gen_run(int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                       icg_error *err);

/* Frees the buffer and leaves it empty ({0}); safe on an empty buffer. */
void icg_gen_text_free(icg_gen_text *t);

#endif
