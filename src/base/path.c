#include "path.h"

#include "atomicfile.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

void icg_path_dirname(const char *path, char *dir, size_t size)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, size, ".");
    else if (slash == path)
        snprintf(dir, size, "/");
    else
        snprintf(dir, size, "%.*s", (int)(slash - path), path);
}

icg_status icg_path_join(const char *dir, const char *name, char *out, size_t size, icg_error *err)
{
    int n = name[0] == '/' || !dir || !dir[0] ? snprintf(out, size, "%s", name)
                                              : snprintf(out, size, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= size)
        return icg_error_set(err, ICG_ERR_INPUT, "file name too long: %s", name);
    return ICG_OK;
}

/* The checks are atomicfile's, which knows what writing an output means
 * (a symlink followed, a device written through, a folder refused). */
icg_status icg_path_check_writable(const char *path, const char *what, icg_error *err)
{
    return icg_atomic_check(path, what, err);
}
