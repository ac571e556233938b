/* genbox: what genbox.c and genbox_mesh.c share: the box being made and the
 * position of a corner code.  Private to src/gen. */
#ifndef ICG_GEN_GENBOX_H
#define ICG_GEN_GENBOX_H

#include "gen/gen_internal.h"

typedef struct {
    const char *material, *name;
    double size[3];
    double bevel; /* bevel amount or radius of the rounded edges, 0 for none */
    int rounde;   /* 0 flat or bevelled, 1 rounded with cylinders and spheres, >1 meshed with 2^rounde segments */
    int rev;      /* 1: faces point inward (-i) */
} icg_gen_box;

/* Corner code v, as genbox numbers them (octal): bit i (i = 0, 1, 2) picks the
 * far side along axis i; bit 3+i pulls that coordinate in by the bevel. */
void icg_gen_box_corner(const icg_gen_box *b, int v, double p[3]);

/* The rounded box as polygons (genbox -r with -n above 2, or -i -r), printed
 * the way Radiance's .OBJ-to-Radiance conversion prints them. */
icg_status icg_gen_box_mesh(const icg_gen_box *b, icg_gen_text *out, icg_error *err);

#endif
