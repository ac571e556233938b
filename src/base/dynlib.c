/* dynlib.c: dlopen and dlsym with messages a person can act on. */
#include "base/dynlib.h"

#include <dlfcn.h>

icg_status icg_dynlib_open(const char *soname, const char *purpose, const char *const *names, void **symbols,
                           int count, icg_error *err)
{
    /* RTLD_NOW: a missing symbol is found here, not at the first call;
     * RTLD_LOCAL: its symbols do not leak into later lookups */
    void *lib = dlopen(soname, RTLD_NOW | RTLD_LOCAL);
    if (!lib)
        return icg_error_set(err, ICG_ERR_LIB, "%s needs %s, which cannot be loaded: %s (is its package installed?)",
                             purpose, soname, dlerror());
    for (int i = 0; i < count; i++) {
        dlerror();
        symbols[i] = dlsym(lib, names[i]);
        if (!symbols[i]) {
            const char *why = dlerror();
            icg_status st = icg_error_set(err, ICG_ERR_LIB, "%s needs %s from %s: %s", purpose, names[i], soname,
                                          why ? why : "not found");
            dlclose(lib);
            return st;
        }
    }
    return ICG_OK;
}
