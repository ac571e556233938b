/* path: file names: the directory a file is in, and names relative to one. */
#ifndef ICG_PATH_H
#define ICG_PATH_H

#include <stddef.h>

#include "error.h"

/* The directory part of path ("." when there is none, "/" for the root). */
void icg_path_dirname(const char *path, char *dir, size_t size);

/* dir/name, or name itself when it is absolute or dir is empty. */
icg_status icg_path_join(const char *dir, const char *name, char *out, size_t size, icg_error *err);

/* Checks before long work that an output can be written at path: it is no
 * folder, its directory exists and is writable (icg_atomic_check); `what`
 * names it in the message ("--stats"). NULL path: nothing to check. */
icg_status icg_path_check_writable(const char *path, const char *what, icg_error *err);

#endif
