/* scenes.h: the procedural scenes scenegen builds. */
#ifndef SCENEGEN_SCENES_H
#define SCENEGEN_SCENES_H

#include <stddef.h>

/* Tessellation and layout of the temple (scenes/temple/README). */
typedef struct {
    int columns;   /* columns along each side of the court */
    int flutes;    /* flutes round a column */
    int facets;    /* flat facets across one flute */
    int segments;  /* rings from the foot of a column to the top of its capital */
} temple_options;

#define TEMPLE_DEFAULTS {8, 24, 8, 96}

/* Triangles the temple will have with these options (to refuse absurd sizes
 * before allocating them). */
double temple_triangle_estimate(const temple_options *o);

/* Writes columns.ply, walls.ply, ceilings.ply and paving.ply into dir (one
 * mesh per material).  Returns 0, or -1 after printing why.  With verbose,
 * prints each file's triangle count. */
int temple_generate(const temple_options *o, const char *dir, int verbose);

#endif
