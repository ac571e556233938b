/* filelock: an exclusive lock that several processes, also on several hosts
 * sharing a file over NFS, take in turn before they change one file. */
#ifndef ICG_FILELOCK_H
#define ICG_FILELOCK_H

#include "atomicfile.h"
#include "error.h"

typedef struct {
    int fd;                       /* the lock file, open while the lock is held; -1 when not */
    char path[ICG_PATH_MAX];      /* `target` + ".lock" */
} icg_file_lock;

/* Waits for and takes an exclusive fcntl lock on `target`.lock, creating
 * that file if it is missing (it is left behind on release). */
icg_status icg_file_lock_acquire(icg_file_lock *lock, const char *target, icg_error *err);

/* Releases the lock (closing the file releases it); harmless when not held. */
void icg_file_lock_release(icg_file_lock *lock);

#endif
