#include "path.h"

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

icg_status icg_path_check_writable(const char *path, const char *what, icg_error *err)
{
    if (!path)
        return ICG_OK;
    char dir[4096];
    icg_path_dirname(path, dir, sizeof dir);
    if (access(dir, W_OK | X_OK) != 0)
        return icg_error_set(err, ICG_ERR_INPUT, "%s %s: cannot write into %s: %s", what, path, dir, strerror(errno));
    return ICG_OK;
}
