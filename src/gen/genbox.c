/* genbox: a box (parallelepiped) from the origin to (xsize, ysize, zsize),
 * Radiance's `genbox material name xsize ysize zsize [-i] [-b bevel | -r
 * round [-n nsegs] [-s]]`.  Faces are polygons named name.XXXX after their
 * corner codes; -b cuts the edges and corners flat, -r rounds them with
 * cylinders and spheres (or with polygons, genbox_mesh.c, when -n asks for
 * segments or -i turns the faces inward), -i reverses every face. */
#include "gen/genbox.h"

#include <string.h>

/* The letters genbox names corners by: the code's value indexes it. */
static const char corner_letter[] = "0123456789._ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";

void icg_gen_box_corner(const icg_gen_box *b, int v, double p[3])
{
    for (int i = 0; i < 3; i++) {
        int far = ((v >> i) & 1) ^ b->rev;
        if ((v >> i) & 010)
            p[i] = far ? b->size[i] - b->bevel : b->bevel;
        else
            p[i] = far ? b->size[i] : 0.0;
    }
}

static icg_status vertex(const icg_gen_box *b, int v, icg_gen_text *out, icg_error *err)
{
    double p[3];
    icg_gen_box_corner(b, v, p);
    icg_status st = icg_gen_finite("genbox", p, 3, err);
    return st ? st : icg_gen_printf(out, err, "\t%18.12g\t%18.12g\t%18.12g\n", p[0], p[1], p[2]);
}

/* A polygon through the corners codes[0..n-1], named by their letters. */
static icg_status face(const icg_gen_box *b, const int *codes, int n, icg_gen_text *out, icg_error *err)
{
    char letters[5];
    for (int k = 0; k < n; k++)
        letters[k] = corner_letter[codes[k]];
    letters[n] = '\0';
    icg_status st = icg_gen_printf(out, err, "\n%s polygon %s.%s\n0\n0\n%d\n", b->material, b->name, letters, 3 * n);
    for (int k = 0; k < n && !st; k++)
        st = vertex(b, codes[k], out, err);
    return st;
}

static icg_status faces(const icg_gen_box *b, const int (*list)[4], int count, int n, icg_gen_text *out,
                        icg_error *err)
{
    icg_status st = ICG_OK;
    for (int k = 0; k < count && !st; k++)
        st = face(b, list[k], n, out, err);
    return st;
}

/* The six faces pulled in by the bevel (any bevel or rounding). */
static const int minor_faces[6][4] = {{051, 055, 054, 050}, {064, 066, 062, 060}, {032, 033, 031, 030},
                                      {053, 052, 056, 057}, {065, 061, 063, 067}, {036, 034, 035, 037}};
static const int bevel_faces[12][4] = {{031, 051, 050, 030}, {060, 062, 032, 030}, {050, 054, 064, 060},
                                       {034, 036, 066, 064}, {037, 057, 056, 036}, {052, 062, 066, 056},
                                       {052, 053, 033, 032}, {057, 067, 063, 053}, {061, 031, 033, 063},
                                       {065, 067, 037, 035}, {055, 051, 061, 065}, {034, 054, 055, 035}};
static const int bevel_corners[8][4] = {{030, 050, 060}, {051, 031, 061}, {032, 062, 052}, {064, 054, 034},
                                        {036, 056, 066}, {065, 035, 055}, {053, 063, 033}, {037, 067, 057}};
static const int major_faces[6][4] = {{1, 5, 4, 0}, {4, 6, 2, 0}, {2, 3, 1, 0},
                                      {3, 2, 6, 7}, {5, 1, 3, 7}, {6, 4, 5, 7}};
static const int round_edges[12][2] = {{070, 071}, {070, 074}, {070, 072}, {073, 071}, {073, 072}, {073, 077},
                                       {075, 071}, {075, 074}, {075, 077}, {076, 072}, {076, 074}, {076, 077}};

static icg_status rounded(const icg_gen_box *b, icg_gen_text *out, icg_error *err)
{
    icg_status st = ICG_OK;
    for (int k = 0; k < 12 && !st; k++) {
        int v0 = round_edges[k][0], v1 = round_edges[k][1];
        st = icg_gen_printf(out, err, "\n%s cylinder %s.%c%c\n0\n0\n7\n", b->material, b->name, corner_letter[v0],
                            corner_letter[v1]);
        if (!st)
            st = vertex(b, v0, out, err);
        if (!st)
            st = vertex(b, v1, out, err);
        if (!st)
            st = icg_gen_printf(out, err, "\t%18.12g\n", b->bevel);
    }
    for (int v = 070; v <= 077 && !st; v++) {
        st = icg_gen_printf(out, err, "\n%s sphere %s.%c\n0\n0\n4\n", b->material, b->name, corner_letter[v]);
        if (!st)
            st = vertex(b, v, out, err);
        if (!st)
            st = icg_gen_printf(out, err, "\t%18.12g\n", b->bevel);
    }
    return st;
}

/* Largest -n: 2^7 segments give 8 x 4^7 corner triangles already (about 30 MB of text). */
#define MAX_SEGMENTS 128

static const char synopsis[] = "genbox material name xsize ysize zsize [-i] [-b bevel | -r round [-n nsegs] [-s]]";

static icg_status usage(const char *msg, const char *word, icg_error *err)
{
    return icg_gen_usage(synopsis, msg, word, err);
}

icg_status icg_gen_genbox(int argc, const char *const *argv, const char *dir, icg_gen_text *out, icg_error *err)
{
    (void)dir;
    if (argc < 6)
        return usage("needs a material, a name and three sizes", NULL, err);
    icg_gen_box b;
    memset(&b, 0, sizeof b);
    b.material = argv[1];
    b.name = argv[2];
    static const char *const axis[3] = {"xsize", "ysize", "zsize"};
    for (int i = 0; i < 3; i++) {
        icg_status st = icg_gen_real("genbox", axis[i], argv[3 + i], &b.size[i], err);
        if (st)
            return st;
        if (!(b.size[i] > 0))
            return icg_error_set(err, ICG_ERR_INPUT, "genbox: %s must be above 0, got %s", axis[i], argv[3 + i]);
    }
    long nsegs = 1;
    bool smooth = false;
    for (int i = 6; i < argc; i++) {
        const char *opt = argv[i];
        if (opt[0] != '-')
            return usage("expected an option, got", opt, err);
        icg_status st;
        switch (opt[1]) {
        case 'o':
            return icg_error_set(err, ICG_ERR_INPUT,
                                 "genbox: -o writes a Wavefront .OBJ file, not Radiance scene text; "
                                 "a scene cannot use it");
        case 'i':
            b.rev = 1;
            break;
        case 's':
            /* smoothing changes only the polygon mesh, where it is refused below */
            smooth = true;
            break;
        case 'r':
        case 'b':
            if (opt[1] == 'r')
                b.rounde = 1;
            if ((st = icg_gen_optreal("genbox", opt, argc, argv, &i, &b.bevel, err)))
                return st;
            if (!(b.bevel > 0))
                return icg_error_set(err, ICG_ERR_INPUT, "genbox: %s must be above 0, got %s", opt, argv[i]);
            break;
        case 'n': {
            const char *word = NULL;
            if ((st = icg_gen_optarg("genbox", opt, argc, argv, &i, &word, err)))
                return st;
            if ((st = icg_gen_int("genbox", "the number of segments (-n)", word, 1, MAX_SEGMENTS, &nsegs, err)))
                return st;
            break;
        }
        default:
            return usage("unknown option", opt, err);
        }
    }
    for (int i = 0; i < 3; i++)
        if (2 * b.bevel > b.size[i])
            return icg_error_set(err, ICG_ERR_INPUT,
                                 "genbox: the bevel or rounding %g is more than half the box's %s %g",
                                 b.bevel, axis[i], b.size[i]);
    /* Radiance 6.0: an inward box defaults to 32 segments, so -i -r is meshed */
    if (b.rev && nsegs == 1)
        nsegs = 32;
    if (b.rounde)
        for (long n = nsegs - 1; (n >>= 1);)
            b.rounde++;
    if (smooth && b.rounde > 1)
        return icg_error_set(err, ICG_ERR_INPUT,
                             "genbox: -s (smoothed normals on a rounded mesh) is not built into icgrid; "
                             "leave out -s, or -n and -i, for true cylinders and spheres");

    icg_status st = icg_gen_print_command(out, argc, argv, err);
    if (st)
        return st;
    if (b.rounde > 1)
        return icg_gen_box_mesh(&b, out, err);
    if (b.bevel > 0 && (st = faces(&b, minor_faces, 6, 4, out, err)))
        return st;
    if (b.bevel > 0 && !b.rounde) {
        if ((st = faces(&b, bevel_faces, 12, 4, out, err)) || (st = faces(&b, bevel_corners, 8, 3, out, err)))
            return st;
    }
    if (b.bevel > 0 && b.rounde && (st = rounded(&b, out, err)))
        return st;
    if (b.bevel == 0)
        st = faces(&b, major_faces, 6, 4, out, err);
    return st;
}
