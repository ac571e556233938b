/* input.c: see input.h. */
#include "input.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *article(const char *what)
{
    return what[0] && strchr("aeiouAEIOU", what[0]) ? "an" : "a";
}

/* Why st is not a file to read, or ICG_OK. */
static icg_status refuse_kind(const struct stat *sb, const char *path, const char *what, icg_error *err)
{
    if (S_ISDIR(sb->st_mode))
        return icg_error_set(err, ICG_ERR_INPUT, "%s: is a folder, not %s %s", path, article(what), what);
    if (!S_ISREG(sb->st_mode))
        return icg_error_set(err, ICG_ERR_INPUT, "%s: not a regular file (%s %s must be one)", path, article(what),
                             what);
    return ICG_OK;
}

icg_status icg_input_open(const char *path, const char *mode, const char *what, FILE **fp, uint64_t *size,
                          icg_error *err)
{
    *fp = NULL;
    /* O_NONBLOCK: opening a FIFO without a writer returns at once, so it is
     * refused below instead of hanging the job; cleared before reading */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        int e = errno;
        bool user = e == ENOENT || e == ENOTDIR || e == EACCES || e == ELOOP || e == ENAMETOOLONG || e == EPERM;
        return icg_error_set(err, user ? ICG_ERR_INPUT : ICG_ERR_IO, "%s: cannot open %s: %s", path, what,
                             strerror(e));
    }
    struct stat sb;
    icg_status st = ICG_OK;
    if (fstat(fd, &sb) != 0)
        st = icg_error_set(err, ICG_ERR_IO, "%s: cannot stat: %s", path, strerror(errno));
    else
        st = refuse_kind(&sb, path, what, err);
    int flags = st ? 0 : fcntl(fd, F_GETFL);
    if (!st && (flags < 0 || fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0))
        st = icg_error_set(err, ICG_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
    FILE *f = st ? NULL : fdopen(fd, mode);
    if (!st && !f)
        st = icg_error_set(err, ICG_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
    if (st) {
        close(fd);
        return st;
    }
    if (size)
        *size = (uint64_t)sb.st_size;
    *fp = f;
    return ICG_OK;
}

icg_status icg_input_check(const char *path, const char *what, icg_error *err)
{
    struct stat sb;
    if (!path || stat(path, &sb) != 0)
        return ICG_OK;
    return refuse_kind(&sb, path, what, err);
}

/* Length of the valid UTF-8 sequence at b (n bytes left), or 0. */
static size_t utf8_length(const unsigned char *b, size_t n)
{
    size_t len = b[0] >= 0xf0 && b[0] <= 0xf4 ? 4 : b[0] >= 0xe0 ? 3 : b[0] >= 0xc2 && b[0] < 0xe0 ? 2 : 0;
    if (!len || len > n)
        return 0;
    for (size_t k = 1; k < len; k++)
        if ((b[k] & 0xc0) != 0x80)
            return 0;
    return len;
}

bool icg_input_is_binary(const unsigned char *bytes, size_t n)
{
    size_t control = 0, foreign = 0;
    for (size_t i = 0; i < n; i++) {
        unsigned char c = bytes[i];
        if (c == 0)
            return true;
        if ((c < 0x20 && !strchr("\t\n\v\f\r", c)) || c == 0x7f) {
            control++;
        } else if (c >= 0x80) {
            size_t len = utf8_length(bytes + i, n - i);
            if (len)
                i += len - 1;
            else if (i + 4 < n) /* a sequence cut at the end of the sample is not held against it */
                foreign++;
        }
    }
    /* a few stray control bytes (an escape in a comment) leave a file text */
    return (control > 4 && control * 100 > n) || (foreign > 4 && foreign * 10 > n);
}
