/* radfile_internal: what the octree and mesh readers share: a bounds-checked
 * cursor over the file's bytes, Radiance's portable integers, reals and
 * strings (portio), the information header, the octree's pre-order tree and
 * the binary scene block (sceneio). */
#ifndef ICG_RADFILE_INTERNAL_H
#define ICG_RADFILE_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "radfile.h"

typedef struct {
    unsigned char *data;
    size_t size, pos;
    const char *path;     /* for messages */
    const char *what;     /* "octree", "mesh" */
} icg_octree_in;

/* Reads the whole file (at most ICG_OCTREE_FILE_MAX bytes). */
#define ICG_OCTREE_FILE_MAX ((size_t)1 << 34)
icg_status icg_octree_in_open(icg_octree_in *in, const char *path, const char *what,
                              icg_error *err);
void icg_octree_in_close(icg_octree_in *in);

/* Fails with "PATH: truncated WHAT (reading WHY at byte N)". */
icg_status icg_octree_in_truncated(icg_octree_in *in, const char *why, icg_error *err);
/* Fails with "PATH: damaged WHAT at byte N: MESSAGE". */
icg_status icg_octree_in_bad(icg_octree_in *in, icg_error *err, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* A big-endian signed integer of siz bytes (1..8). */
icg_status icg_octree_in_int(icg_octree_in *in, int siz, const char *why, int64_t *v,
                             icg_error *err);
/* A real: 4-byte mantissa and 1-byte exponent. */
icg_status icg_octree_in_real(icg_octree_in *in, const char *why, double *v, icg_error *err);
/* A NUL-terminated string; *s points into the file's bytes. */
icg_status icg_octree_in_string(icg_octree_in *in, const char *why, const char **s,
                                icg_error *err);
/* A string holding a finite number (the cube's corner and size). */
icg_status icg_octree_in_number(icg_octree_in *in, const char *why, double *v, icg_error *err);

/* The information header up to its blank line: must start "#?" and, when
 * it has a FORMAT= line, name `format`.  *header (the caller frees) gets
 * its lines after the first. */
icg_status icg_octree_in_header(icg_octree_in *in, const char *format, char **header,
                                icg_error *err);

/* Skips a pre-order octree (no recursion: any depth is safe) whose leaf
 * sets hold ids of objsize bytes; `limit` > 0 bounds the ids (objects of an
 * octree), 0 leaves them unchecked (triangle ids of a mesh). */
icg_status icg_octree_in_skip_tree(icg_octree_in *in, int objsize, int64_t limit,
                                   icg_error *err);

/* The primitives of a binary scene block and their storage. */
typedef struct {
    icg_octree_prim *prims;
    size_t count;
    char *text;
    const char **strs;
    double *reals;
} icg_octree_block;

/* Reads a scene block (type names, objects, terminator) with object ids of
 * objsize bytes. */
icg_status icg_octree_in_scene(icg_octree_in *in, int objsize, icg_octree_block *b,
                               icg_error *err);
void icg_octree_block_free(icg_octree_block *b);

#endif
