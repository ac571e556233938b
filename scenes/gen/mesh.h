/* mesh.h: triangle meshes built in memory and written as binary
 * little-endian PLY, the format assimp reads fastest.  A mesh that ran out of
 * memory remembers it (`failed`) and refuses to be written, so builders need
 * not check every call. */
#ifndef SCENEGEN_MESH_H
#define SCENEGEN_MESH_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    float *v;        /* x y z per vertex */
    uint32_t *t;     /* three vertex indices per triangle */
    size_t nv, nt, cap_v, cap_t;
    int failed;      /* an allocation failed: the mesh is incomplete */
} sg_mesh;

/* Faces of a box, for sg_box's mask: which of the six to emit. */
enum {
    SG_XMIN = 1, SG_XMAX = 2, SG_YMIN = 4, SG_YMAX = 8, SG_ZMIN = 16, SG_ZMAX = 32,
    SG_ALL = 63, SG_SIDES = 15
};

void sg_mesh_free(sg_mesh *m);
uint32_t sg_vertex(sg_mesh *m, double x, double y, double z);
/* Vertex order is counter-clockwise seen from the front (outside). */
void sg_triangle(sg_mesh *m, uint32_t a, uint32_t b, uint32_t c);
void sg_quad(sg_mesh *m, uint32_t a, uint32_t b, uint32_t c, uint32_t d);

/* An axis-aligned box, normals out; only the faces in `faces`. */
void sg_box(sg_mesh *m, double x0, double y0, double z0, double x1, double y1, double z1, int faces);

/* A battered (tapered) block: bottom rectangle [x0,x1]x[y0,y1] at z0, top
 * rectangle inset by the four amounts at z1, normals out.  Every face is a
 * planar trapezoid, since its top and bottom edges are parallel. */
void sg_frustum(sg_mesh *m, double x0, double y0, double x1, double y1, double z0, double z1,
                double in_x0, double in_x1, double in_y0, double in_y1, int faces);

/* Writes DIR/NAME as binary little-endian PLY through a temporary file in DIR
 * renamed into place, so a killed run never leaves a half-written mesh.
 * Returns 0, or -1 after printing why. */
int sg_mesh_write_ply(const sg_mesh *m, const char *dir, const char *name, const char *comment);

#endif
