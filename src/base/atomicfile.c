#include "atomicfile.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "path.h"

static atomic_uint temp_counter;

icg_status icg_atomic_temp_name(const char *path, char *temp, size_t temp_size, icg_error *err)
{
    unsigned n = atomic_fetch_add(&temp_counter, 1);
    int len = snprintf(temp, temp_size, "%s.tmp.%ld.%u", path, (long)getpid(), n);
    if (len < 0 || (size_t)len >= temp_size)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: path too long", path);
    return ICG_OK;
}

icg_status icg_atomic_rename(const char *temp, const char *path, icg_error *err)
{
    if (rename(temp, path) != 0) {
        int e = errno;
        unlink(temp);
        return icg_error_set(err, ICG_ERR_IO, "%s: cannot rename into place: %s", path, strerror(e));
    }
    return ICG_OK;
}

/* ---- where an output goes ---------------------------------------------- */

typedef struct {
    char final_path[ICG_PATH_MAX];
    bool through;
} destination;

/* Follows symlinks at `path` to what they name, which need not exist yet
 * (a dangling link is how one says "write the file there"): the last link's
 * target with its folder resolved by realpath, so the temporary and the
 * rename happen in the target's folder and the link itself is left alone.
 * A path that is no link stays as given. */
static icg_status follow_links(const char *path, const char *prefix, char *out, icg_error *err)
{
    char cur[ICG_PATH_MAX];
    snprintf(cur, sizeof cur, "%s", path);
    int links = 0;
    for (;;) {
        struct stat sb;
        if (lstat(cur, &sb) != 0 || !S_ISLNK(sb.st_mode))
            break;
        if (++links > 40) /* the kernel's own limit (ELOOP) */
            return icg_error_set(err, ICG_ERR_INPUT, "%s%s: too many levels of symbolic links", prefix, path);
        char target[ICG_PATH_MAX], dir[ICG_PATH_MAX];
        ssize_t n = readlink(cur, target, sizeof target - 1);
        if (n < 0)
            return icg_error_set(err, ICG_ERR_INPUT, "%s%s: cannot read the link %s: %s", prefix, path, cur,
                                 strerror(errno));
        target[n] = '\0';
        icg_path_dirname(cur, dir, sizeof dir);
        icg_status st = icg_path_join(target[0] == '/' ? NULL : dir, target, cur, sizeof cur, err);
        if (st) {
            icg_error_prefix(err, "%s%s: ", prefix, path);
            return st;
        }
    }
    if (links == 0) {
        snprintf(out, ICG_PATH_MAX, "%s", path);
        return ICG_OK;
    }
    char dir[ICG_PATH_MAX], real[PATH_MAX];
    icg_path_dirname(cur, dir, sizeof dir);
    const char *slash = strrchr(cur, '/'), *base = slash ? slash + 1 : cur;
    if (!realpath(dir, real))
        return icg_error_set(err, ICG_ERR_INPUT, "%s%s: the link's target %s is in %s: %s", prefix, path, cur, dir,
                             strerror(errno));
    int len = snprintf(out, ICG_PATH_MAX, "%s/%s", strcmp(real, "/") ? real : "", base);
    if (len < 0 || len >= ICG_PATH_MAX)
        return icg_error_set(err, ICG_ERR_INPUT, "%s%s: the link's target's path is too long", prefix, path);
    return ICG_OK;
}

/* What writing `path` means: where the bytes go, and whether straight
 * through (a device or FIFO). Refuses what cannot be written, before
 * anything is: a folder (always the user's doing: ICG_ERR_INPUT), a missing
 * or unwritable folder or device (`unwritable`: the user's before the work,
 * the system's when found only as the output is written), an empty name. */
static icg_status find_destination(const char *path, const char *what, icg_status unwritable, destination *d,
                                   icg_error *err)
{
    char prefix[64] = "";
    if (what)
        snprintf(prefix, sizeof prefix, "%s ", what);
    memset(d, 0, sizeof *d);
    size_t len = strlen(path);
    if (len == 0)
        return icg_error_set(err, ICG_ERR_INPUT, "%san empty file name", prefix);
    if (len >= ICG_PATH_MAX - 32) /* room for the temporary's suffix */
        return icg_error_set(err, ICG_ERR_INPUT, "%s%s: path too long", prefix, path);
    icg_status st = follow_links(path, prefix, d->final_path, err);
    if (st)
        return st;
    struct stat sb;
    if (stat(d->final_path, &sb) == 0) {
        if (S_ISDIR(sb.st_mode))
            return icg_error_set(err, ICG_ERR_INPUT, "%s%s: is a folder (give a file name)", prefix, path);
        if (S_ISCHR(sb.st_mode) || S_ISBLK(sb.st_mode) || S_ISFIFO(sb.st_mode)) {
            d->through = true;
            if (access(d->final_path, W_OK) != 0)
                return icg_error_set(err, unwritable, "%s%s: cannot write: %s", prefix, path, strerror(errno));
            return ICG_OK;
        }
    } else if (errno != ENOENT) { /* ENOTDIR: a file where a folder should be; EACCES */
        return icg_error_set(err, unwritable, "%s%s: %s", prefix, path, strerror(errno));
    }
    if (path[len - 1] == '/')
        return icg_error_set(err, ICG_ERR_INPUT, "%s%s: names a folder (give a file name)", prefix, path);
    char dir[ICG_PATH_MAX];
    icg_path_dirname(d->final_path, dir, sizeof dir);
    if (access(dir, W_OK | X_OK) != 0)
        return icg_error_set(err, unwritable, "%s%s: cannot write into %s: %s", prefix, path, dir, strerror(errno));
    return ICG_OK;
}

icg_status icg_atomic_check(const char *path, const char *what, icg_error *err)
{
    destination d;
    return path ? find_destination(path, what, ICG_ERR_INPUT, &d, err) : ICG_OK;
}

/* ---- one output ------------------------------------------------------- */

icg_status icg_atomic_open(icg_atomic_file *af, const char *path, icg_error *err)
{
    memset(af, 0, sizeof *af);
    destination d;
    icg_status st = find_destination(path, NULL, ICG_ERR_IO, &d, err);
    if (st)
        return st;
    snprintf(af->path, sizeof af->path, "%s", path);
    memcpy(af->final_path, d.final_path, sizeof af->final_path);
    af->through = d.through;
    if (af->through) {
        /* A FIFO blocks here until something reads it, as `cat > fifo` does. */
        af->fp = fopen(af->final_path, "wb");
        if (!af->fp)
            return icg_error_set(err, ICG_ERR_IO, "%s: cannot open for writing: %s", path, strerror(errno));
        return ICG_OK;
    }
    char temp[ICG_PATH_MAX];
    st = icg_atomic_temp_name(af->final_path, temp, sizeof temp, err);
    if (st)
        return st;
    /* O_EXCL: never write through a file or link someone put at that name. */
    int fd = open(temp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0)
        return icg_error_set(err, ICG_ERR_IO, "%s: cannot create (as %s): %s", path, temp, strerror(errno));
    memcpy(af->temp_path, temp, sizeof temp); /* only now is the name ours to remove */
    af->fp = fdopen(fd, "wb");
    if (!af->fp) {
        int e = errno;
        close(fd);
        icg_atomic_abort(af);
        return icg_error_set(err, ICG_ERR_NOMEM, "%s: cannot open a stream: %s", path, strerror(e));
    }
    return ICG_OK;
}

const char *icg_atomic_write_path(const icg_atomic_file *af)
{
    return af->through ? af->final_path : af->temp_path;
}

icg_status icg_atomic_finish(icg_atomic_file *af, icg_error *err)
{
    if (af->finished)
        return ICG_OK;
    if (!af->fp)
        return icg_error_set(err, ICG_ERR_IO, "%s: not open for writing", af->path);
    int failed = fflush(af->fp) != 0 || ferror(af->fp);
    int e = errno;
    /* A device or FIFO has nothing to sync (EINVAL); a file must reach the
     * disk before the rename, or a crash could leave an empty file in place. */
    if (!failed && !af->through && fsync(fileno(af->fp)) != 0 && errno != EINVAL) {
        failed = 1;
        e = errno;
    }
    if (fclose(af->fp) != 0 && !failed) {
        failed = 1;
        e = errno;
    }
    af->fp = NULL;
    if (failed) {
        icg_atomic_abort(af);
        return icg_error_set(err, ICG_ERR_IO, "%s: write failed: %s", af->path, strerror(e ? e : EIO));
    }
    af->finished = true;
    return ICG_OK;
}

/* The rename of a finished output. */
static icg_status publish(icg_atomic_file *af, icg_error *err)
{
    if (af->through)
        return ICG_OK;
    icg_status st = icg_atomic_rename(af->temp_path, af->final_path, err);
    af->temp_path[0] = '\0';
    if (st && strcmp(af->path, af->final_path))
        icg_error_prefix(err, "%s: ", af->path);
    return st;
}

icg_status icg_atomic_commit(icg_atomic_file *af, icg_error *err)
{
    icg_status st = icg_atomic_finish(af, err);
    return st ? st : publish(af, err);
}

void icg_atomic_abort(icg_atomic_file *af)
{
    if (af->fp) {
        fclose(af->fp);
        af->fp = NULL;
    }
    if (!af->through && af->temp_path[0])
        unlink(af->temp_path);
    af->temp_path[0] = '\0';
}

/* ---- a group of outputs ----------------------------------------------- */

void icg_atomic_group_init(icg_atomic_group *g)
{
    memset(g, 0, sizeof *g);
}

icg_status icg_atomic_group_open(icg_atomic_group *g, const char *path, icg_atomic_file **af, icg_error *err)
{
    *af = NULL;
    if (g->count == g->capacity) {
        size_t cap = g->capacity ? 2 * g->capacity : 4;
        icg_atomic_file **files = realloc(g->files, cap * sizeof *files);
        if (!files)
            return icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory", path);
        g->files = files;
        g->capacity = cap;
    }
    icg_atomic_file *f = malloc(sizeof *f);
    if (!f)
        return icg_error_set(err, ICG_ERR_NOMEM, "%s: out of memory", path);
    icg_status st = icg_atomic_open(f, path, err);
    if (st) {
        free(f);
        return st;
    }
    g->files[g->count++] = f;
    *af = f;
    return ICG_OK;
}

static void group_free(icg_atomic_group *g)
{
    for (size_t i = 0; i < g->count; i++)
        free(g->files[i]);
    free(g->files);
    icg_atomic_group_init(g);
}

icg_status icg_atomic_group_commit(icg_atomic_group *g, icg_error *err)
{
    icg_status st = ICG_OK;
    for (size_t i = 0; i < g->count && !st; i++)
        st = icg_atomic_finish(g->files[i], err);
    if (st) {
        icg_atomic_group_abort(g);
        return st;
    }
    /* Every temporary is complete: only now does any reach its final name.
     * A rename failing here (rare: same folder) still leaves the others. */
    for (size_t i = 0; i < g->count; i++) {
        icg_status r = publish(g->files[i], st ? NULL : err);
        st = st ? st : r;
    }
    if (st)
        icg_atomic_group_abort(g); /* the temporaries not yet renamed */
    else
        group_free(g);
    return st;
}

void icg_atomic_group_abort(icg_atomic_group *g)
{
    for (size_t i = 0; i < g->count; i++)
        icg_atomic_abort(g->files[i]);
    group_free(g);
}
