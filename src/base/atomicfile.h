/* atomicfile: the one place outputs are opened. A file is written under a
 * temporary name and renamed into place, so a killed job never leaves a
 * half-written file under the final name; several outputs of one command
 * form a group that is renamed into place all together or not at all.
 *
 * What is at the destination decides how (docs/DESIGN.md, "File formats"):
 * a character or block device or a FIFO is written straight through (no
 * temporary, no rename: /dev/null stays /dev/null); a symlink is followed,
 * the temporary made beside its target and renamed onto the target, so the
 * link stays a link; a folder is refused before anything is written. */
#ifndef ICG_ATOMICFILE_H
#define ICG_ATOMICFILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "error.h"

#define ICG_PATH_MAX 4096

typedef struct {
    FILE *fp;                     /* write here */
    char path[ICG_PATH_MAX];      /* as given, for messages */
    char final_path[ICG_PATH_MAX]; /* where the bytes go: path, or a symlink's target resolved */
    char temp_path[ICG_PATH_MAX]; /* final_path + ".tmp.<pid>.<n>", same folder; "" when none */
    bool through;                 /* a device or FIFO: written directly, nothing renamed */
    bool finished;                /* flushed, synced and closed: only the rename is left */
} icg_atomic_file;

/* Makes a temporary name beside `path` (same directory, so rename is atomic). */
icg_status icg_atomic_temp_name(const char *path, char *temp, size_t temp_size, icg_error *err);

/* Renames a finished temporary file into place; removes it on failure. */
icg_status icg_atomic_rename(const char *temp, const char *path, icg_error *err);

/* Checks before long work that icg_atomic_open will take `path`: not a
 * folder, its (resolved) folder exists and is writable, a device or FIFO is
 * writable. `what` names it in the message ("--stats"); NULL path: nothing
 * to check. Failures are ICG_ERR_INPUT (exit status 2). */
icg_status icg_atomic_check(const char *path, const char *what, icg_error *err);

/* Opens a stdio stream on a temporary file that becomes `path` on commit
 * (or on the device or FIFO itself, see above). */
icg_status icg_atomic_open(icg_atomic_file *af, const char *path, icg_error *err);

/* The name a writer that opens files by name (gnuplot) must write to: the
 * temporary, or the device itself. */
const char *icg_atomic_write_path(const icg_atomic_file *af);

/* Flushes, syncs and closes: the temporary is complete but not yet in
 * place. On failure the temporary is removed and the error says why. */
icg_status icg_atomic_finish(icg_atomic_file *af, icg_error *err);

/* icg_atomic_finish, then the rename; on any failure the temporary is
 * removed. A device or FIFO is only flushed and closed (errors reported). */
icg_status icg_atomic_commit(icg_atomic_file *af, icg_error *err);

/* Closes and removes the temporary file; the final path is left untouched. */
void icg_atomic_abort(icg_atomic_file *af);

/* All outputs of one command: every one is written to its temporary first;
 * then either all are renamed into place or, when any failed, none is and
 * the temporaries are removed. (Bytes already written through to a device
 * or FIFO cannot be taken back.) */
typedef struct {
    icg_atomic_file **files;
    size_t count, capacity;
} icg_atomic_group;

void icg_atomic_group_init(icg_atomic_group *g);

/* Opens one more output of the group; *af is where to write. On failure
 * nothing is added (the caller then aborts the group). */
icg_status icg_atomic_group_open(icg_atomic_group *g, const char *path, icg_atomic_file **af, icg_error *err);

/* Finishes every output, then renames them all; if any fails to finish,
 * all temporaries are removed and nothing is renamed. The group is empty
 * afterwards either way. */
icg_status icg_atomic_group_commit(icg_atomic_group *g, icg_error *err);

/* Removes every temporary of the group and empties it. */
void icg_atomic_group_abort(icg_atomic_group *g);

#endif
