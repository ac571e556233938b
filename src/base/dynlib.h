/* dynlib: libraries opened when first needed, not when icgrid starts.
 *
 * assimp (meshes other than .rtm) and FLANN (the merge) are C++ libraries
 * whose start-up relocations cost every icgrid process about 3.4 and 4.5 ms
 * on the development machine, about an eighth of a small pass-2 frame's
 * job, though most jobs use neither. They are opened with dlopen by the
 * one file that needs each (src/scene/mesh.c, src/merge/prune.c), by the
 * soname the build found (Makefile: ICG_ASSIMP_SONAME,
 * ICG_FLANN_SONAME). */
#ifndef ICG_DYNLIB_H
#define ICG_DYNLIB_H

#include "base/error.h"

/* Opens library `soname` and looks up `count` symbols by name into
 * `symbols`; `purpose` says what needs it, for the message when the library
 * or a symbol is missing. The library stays loaded until the process ends.
 * Not thread-safe: callers open it once (pthread_once) before use. */
icg_status icg_dynlib_open(const char *soname, const char *purpose, const char *const *names, void **symbols,
                           int count, icg_error *err);

#endif
