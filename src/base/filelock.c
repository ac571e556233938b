/* filelock.c: an exclusive lock on a file beside the one to be changed.
 *
 * Why a lock file beside the target, not the target itself: the target is
 * replaced by rename (atomicfile.c), so a lock on it would be on the old
 * inode. A process that waited for that lock would hold it on a file no
 * longer at the path while a newcomer locked the new one, and both would
 * write. `FILE.lock` is never replaced, so everyone locks the same inode.
 * It is also never removed: unlinking it while another process waits on it
 * would split the lockers in the same way. It holds no data.
 *
 * Why fcntl (POSIX record locks) and not flock: fcntl locks are the ones
 * NFS carries to the server (in the protocol with NFSv4, through lockd with
 * NFSv3), so renders on different nodes of a cluster exclude each other;
 * flock is local to one host on many systems (Linux emulates it with fcntl
 * locks over NFS, others do not). Radiance locks its ambient file with
 * fcntl for the same reason. fcntl locks belong to the process and are
 * released when it closes any descriptor of the file, so the lock file is
 * opened only here, and they are released if the holder dies (NFSv4: when
 * its lease expires), so a killed render never leaves the file locked. */
#include "filelock.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <unistd.h>

icg_status icg_file_lock_acquire(icg_file_lock *lock, const char *target, icg_error *err)
{
    lock->fd = -1;
    int len = snprintf(lock->path, sizeof lock->path, "%s.lock", target);
    if (len < 0 || (size_t)len >= sizeof lock->path)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: path too long for its lock file", target);
    /* 0666 before the umask: the others who share the file must open it too */
    int fd = open(lock->path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0)
        return icg_error_set(err, ICG_ERR_IO, "%s: cannot open the lock file %s: %s", target, lock->path,
                             strerror(errno));
    struct flock fl;
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET; /* start 0, length 0: the whole file */
    int r;
    do
        r = fcntl(fd, F_SETLKW, &fl);
    while (r != 0 && errno == EINTR);
    if (r != 0) {
        int e = errno;
        close(fd);
        return icg_error_set(err, ICG_ERR_IO, "%s: cannot lock %s: %s%s", target, lock->path, strerror(e),
                             e == ENOLCK ? " (on NFS: is the file system mounted with nolock, or is the lock "
                                           "service not running?)"
                                         : "");
    }
    lock->fd = fd;
    return ICG_OK;
}

void icg_file_lock_release(icg_file_lock *lock)
{
    if (lock->fd >= 0)
        close(lock->fd); /* releases the process's fcntl locks on the file */
    lock->fd = -1;
}
