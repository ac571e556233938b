/* temple.c: a Ptolemaic temple after Kalabsha (Mandulis, Nubia), in metres,
 * z up, the axis along +x.  From the front: steps up to a terrace (top at
 * FLOOR), a battered pylon with its gateway, an open court with a roofed
 * colonnade along each side wall, a pronaos (hypostyle hall) behind a facade
 * of columns joined by screen walls, with a clerestory over its middle
 * aisle, and a roofed sanctuary behind a door.  The court is sunlit; the
 * colonnade walks, the hall and the sanctuary are lit mostly or only by
 * light that has bounced.
 *
 * Everything but the columns is boxes, cheap in triangles; the columns are
 * tessellated surfaces of revolution with flutes (not quadrics), so their
 * options set the triangle count.  Solids that meet overlap a little rather
 * than touch, and walls are sunk below the paving, so no two visible faces
 * are coplanar and no seam lets light through. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "mesh.h"
#include "scenes.h"

#define FLOOR 0.8        /* top of the terrace: the paving everywhere */
#define SUNK (FLOOR - 0.1) /* walls start below the paving */

typedef struct {
    sg_mesh columns, walls, ceilings, paving;
} temple_meshes;

/* One ring of a column's profile: height, radius to the arrises, flute depth. */
typedef struct {
    double z, r, depth;
} ring;

static int column_rings(const temple_options *o, int *base, int *capital)
{
    *base = o->segments / 8 > 1 ? o->segments / 8 : 1;
    *capital = o->segments / 4 > 2 ? o->segments / 4 : 2;
    return o->segments;
}

/* A campaniform column on the paving at (cx, cy): a cushion base, a fluted
 * shaft with a slight taper, a bell capital carrying the flutes up as deeper
 * lobes, and a square abacus; h is the height to the top of the abacus, r the
 * shaft radius at its foot. */
static void column(sg_mesh *m, const temple_options *o, double cx, double cy, double h, double r)
{
    int nb, nc;
    int n = column_rings(o, &nb, &nc);
    int ns = n - nb - nc;
    double hb = 0.06 * h, ha = 0.05 * h, hc = 0.22 * h, hs = h - hb - hc - ha;
    double flute = 0.06 * r, r_neck = 0.9 * r, r_bell = 1.5 * r;
    ring *rings = malloc(sizeof *rings * (size_t)(n + 1));
    if (!rings) {
        m->failed = 1;
        return;
    }
    for (int i = 0; i <= n; i++) {
        ring *g = &rings[i];
        if (i <= nb) { /* cushion: 1.25 r at the foot, r where the shaft starts */
            double u = (double)i / nb;
            *g = (ring){FLOOR + hb * u, r * (1 + 0.25 * cos(u * M_PI / 2)), 0};
        } else if (i <= nb + ns) {
            double u = (double)(i - nb) / ns;
            *g = (ring){FLOOR + hb + hs * u, r + (r_neck - r) * u, flute};
        } else { /* the bell widens ever faster towards its lip */
            double u = (double)(i - nb - ns) / nc;
            *g = (ring){FLOOR + hb + hs + hc * u, r_neck + (r_bell - r_neck) * u * u, 1.6 * flute};
        }
    }
    int around = o->flutes * o->facets;
    uint32_t first = 0;
    for (int i = 0; i <= n; i++)
        for (int a = 0; a < around; a++) {
            /* each flute a groove of depth `depth` between sharp arrises */
            double groove = sin(M_PI * (a % o->facets) / o->facets);
            double rho = rings[i].r - rings[i].depth * groove, th = 2 * M_PI * a / around;
            uint32_t v = sg_vertex(m, cx + rho * cos(th), cy + rho * sin(th), rings[i].z);
            if (i == 0 && a == 0)
                first = v;
        }
    for (int i = 0; i < n; i++)
        for (int a = 0; a < around; a++) {
            uint32_t a0 = first + (uint32_t)(i * around), a1 = a0 + (uint32_t)around;
            uint32_t b = (uint32_t)((a + 1) % around);
            sg_quad(m, a0 + (uint32_t)a, a0 + b, a1 + b, a1 + (uint32_t)a);
        }
    /* the capital's top, under and round the abacus */
    double top = rings[n].z;
    uint32_t centre = sg_vertex(m, cx, cy, top), lip = first + (uint32_t)(n * around);
    for (int a = 0; a < around; a++)
        sg_triangle(m, centre, lip + (uint32_t)a, lip + (uint32_t)((a + 1) % around));
    sg_box(m, cx - r, cy - r, top - 0.02, cx + r, cy + r, top + ha, SG_ALL);
    free(rings);
}

/* A roof slab: its underside is painted ceiling, the rest is stone. */
static void roof(temple_meshes *t, double x0, double y0, double z0, double x1, double y1, double z1)
{
    sg_box(&t->walls, x0, y0, z0, x1, y1, z1, SG_ALL & ~SG_ZMIN);
    sg_box(&t->ceilings, x0, y0, z0, x1, y1, z1, SG_ZMIN);
}

/* A box and its mirror image across the axis (y -> -y). */
static void pair(sg_mesh *m, double x0, double y0, double z0, double x1, double y1, double z1)
{
    sg_box(m, x0, y0, z0, x1, y1, z1, SG_ALL);
    sg_box(m, x0, -y1, z0, x1, -y0, z1, SG_ALL);
}

static void terrace(temple_meshes *t)
{
    sg_box(&t->walls, -12, -22, -0.2, 58, 22, FLOOR, SG_SIDES);
    sg_box(&t->paving, -12, -22, -0.2, 58, 22, FLOOR, SG_ZMAX);
    for (int k = 1; k <= 3; k++) { /* three steps of 0.2 m up to the terrace */
        double x0 = -12 - 0.4 * (4 - k);
        sg_box(&t->walls, x0, -6, -0.2, -11.9, 6, 0.2 * k, SG_SIDES);
        sg_box(&t->paving, x0, -6, -0.2, -11.9, 6, 0.2 * k, SG_ZMAX);
    }
}

static void pylon(temple_meshes *t)
{
    /* two towers, battered on the outside faces, vertical at the gateway */
    sg_frustum(&t->walls, 0, 3, 5, 17, SUNK, 14, 0.9, 0.9, 0, 0.9, SG_ALL);
    sg_frustum(&t->walls, 0, -17, 5, -3, SUNK, 14, 0.9, 0.9, 0.9, 0, SG_ALL);
    pair(&t->walls, 0.6, 2.9, 13.9, 4.4, 16.4, 14.8); /* cornices */
    sg_box(&t->walls, 0.8, -3.2, 9, 4.2, 3.2, 11, SG_ALL); /* the gateway's lintel */
}

static void court(temple_meshes *t, const temple_options *o)
{
    pair(&t->walls, 4, 15.5, SUNK, 32.1, 17, 9.6); /* side walls, overlapping pylon and hall */
    /* the colonnades: columns on a line 3.5 m from each wall, an architrave
     * on them and a roof from the architrave to the wall */
    double h = 6.4, r = 0.65, x0 = 8, x1 = 29;
    for (int i = 0; i < o->columns; i++) {
        double x = x0 + (x1 - x0) * i / (o->columns - 1);
        column(&t->columns, o, x, 12, h, r);
        column(&t->columns, o, x, -12, h, r);
    }
    pair(&t->walls, 6.6, 11.2, FLOOR + h, 30.4, 12.8, FLOOR + h + 1.1);
    roof(t, 4.4, 11.2, 8.2, 32.1, 15.6, 8.8);
    roof(t, 4.4, -15.6, 8.2, 32.1, -11.2, 8.8);
}

static void hall(temple_meshes *t, const temple_options *o)
{
    static const double ys[] = {-6.8, -2.3, 2.3, 6.8};
    static const double xs[] = {33.2, 37.2, 41.2};
    double h = 8.4, r = 0.8, top = FLOOR + h;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++)
            column(&t->columns, o, xs[i], ys[j], h, r);
    pair(&t->walls, 32, 11, SUNK, 46.5, 12.5, 10.2);   /* side walls */
    pair(&t->walls, 32, 12.4, SUNK, 33.6, 17, 10.2);   /* closing the court's corners */
    pair(&t->walls, 45, 1.8, SUNK, 46.5, 11.1, 10.2);  /* back wall, either side of the door */
    sg_box(&t->walls, 45, -1.9, 6, 46.5, 1.9, 10.2, SG_ALL); /* over the door */
    /* architraves: across the facade, and along each line of columns */
    sg_box(&t->walls, 32.4, -11.1, top, 34, 11.1, top + 0.9, SG_ALL);
    for (int j = 0; j < 4; j++)
        sg_box(&t->walls, 32.4, ys[j] - 0.7, top, 45.1, ys[j] + 0.7, top + 0.9, SG_ALL);
    /* the side aisles' roof, and over the middle aisle a clerestory: a roof
     * raised on piers standing on the architraves, open between them and at
     * the front, so sun and sky reach the depth of the hall (as at Karnak) */
    roof(t, 32, 2.9, 10, 46.6, 12.6, 10.8);
    roof(t, 32, -12.6, 10, 46.6, -2.9, 10.8);
    for (int i = 0; i < 3; i++)
        pair(&t->walls, xs[i] - 0.6, 1.6, top + 0.8, xs[i] + 0.6, 3, 12.4);
    sg_box(&t->walls, 44.4, -3, top + 0.8, 46.6, 3, 12.4, SG_ALL); /* closing its back */
    roof(t, 32, -3.2, 12.4, 46.6, 3.2, 13.2);
    /* screen walls between the facade's columns, the middle left open: the
     * hall is lit over them and through the way in */
    pair(&t->walls, 32.9, 2.3, SUNK, 33.5, 6.8, 4.6);
    pair(&t->walls, 32.9, 6.8, SUNK, 33.5, 11.1, 4.6);
    pair(&t->walls, 32.75, 2.3, 4.6, 33.65, 11.1, 4.9); /* their cornice */
}

static void sanctuary(temple_meshes *t)
{
    pair(&t->walls, 46.4, 6, SUNK, 56.2, 7.2, 8.2);
    sg_box(&t->walls, 55, -6.1, SUNK, 56.2, 6.1, 8.2, SG_ALL);
    roof(t, 46.4, -7.3, 7.6, 56.3, 7.3, 8.4);
    sg_box(&t->walls, 52, -1, SUNK, 54, 1, 3.2, SG_ALL); /* the shrine (naos) */
}

double temple_triangle_estimate(const temple_options *o)
{
    double around = (double)o->flutes * o->facets;
    double per_column = 2 * around * o->segments + around + 12;
    return (2.0 * o->columns + 12) * per_column + 570;
}

int temple_generate(const temple_options *o, const char *dir, int verbose)
{
    temple_meshes t = {0};
    terrace(&t);
    pylon(&t);
    court(&t, o);
    hall(&t, o);
    sanctuary(&t);
    char comment[200];
    snprintf(comment, sizeof comment, "scenegen temple --columns %d --flutes %d --facets %d --segments %d",
             o->columns, o->flutes, o->facets, o->segments);
    const struct {
        const sg_mesh *m;
        const char *name;
    } out[] = {{&t.columns, "columns.ply"}, {&t.walls, "walls.ply"},
               {&t.ceilings, "ceilings.ply"}, {&t.paving, "paving.ply"}};
    int bad = 0;
    for (size_t i = 0; i < sizeof out / sizeof out[0] && !bad; i++) {
        bad = sg_mesh_write_ply(out[i].m, dir, out[i].name, comment);
        if (!bad && verbose)
            printf("%s/%s: %zu triangles\n", dir, out[i].name, out[i].m->nt);
    }
    sg_mesh_free(&t.columns);
    sg_mesh_free(&t.walls);
    sg_mesh_free(&t.ceilings);
    sg_mesh_free(&t.paving);
    return bad;
}
