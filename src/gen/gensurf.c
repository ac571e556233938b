/* gensurf: a parametric surface, Radiance's `gensurf material name 'x(s,t)'
 * 'y(s,t)' 'z(s,t)' m n [-e expr] [-f file] [-s] [-i]`.  The surface for s
 * and t from 0 to 1 is cut into m by n quadrilaterals, each written as one
 * polygon when it is flat and else as two triangles, named name.1, name.2,
 * ...; their normals follow the right-hand rule in (s, t) (-i reverses them).
 * A function valid(s,t) <= 0 leaves a point out.  -s adds, before each
 * polygon, a texfunc Phong (surf.cal) that interpolates the normals averaged
 * at the points.  z may instead be a data file of m+1 by n+1 heights (or m by
 * n, sampled at the centres), and when x, y and z all name the same file it
 * holds x y z triplets.  m and n are expressions too.  -o (Wavefront .OBJ)
 * is refused: it is not scene text. */
#include "base/input.h"
#include "gen/gen_internal.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "base/number.h"

#define PROG "gensurf"
#define MAX_CELLS 250000L /* m x n: at most 500,000 triangles (about 250 MB of text with -s) */
#define TINY 1e-6         /* Radiance's FTINY */

static const char synopsis[] = "gensurf material name x(s,t) y(s,t) z(s,t) m n [-e expr] [-f file] [-s] [-i]";

static icg_status usage(const char *msg, const char *word, icg_error *err)
{
    return icg_gen_usage(synopsis, msg, word, err);
}

typedef struct {
    int valid;
    double p[3], n[3];
} point;

/* Heights or triplets read from a file, Radiance's layout: the value for
 * s index i and t index j is at j*m + i. */
typedef struct {
    double *v;
    int m, n;      /* values along s and along t */
    bool border;   /* the values include s = 0 and 1 (else they sit at the cell centres) */
    bool triplets; /* x y z for each point */
} grid;

typedef struct {
    icg_gen_cal g;
    icg_cal_expr f[3]; /* x, y, z; unused for a coordinate the data gives */
    bool data[3];      /* the coordinate comes from the data file */
    bool check_valid;
    icg_cal_expr valid;
    grid d;
    bool smooth, rev;
    const char *mat, *name;
    long polygons;
    icg_gen_text *out;
} surface;

static const char *const fname[3] = {"X`SYS", "Y`SYS", "Z`SYS"};
static const char *const what[3] = {"x(s,t)", "y(s,t)", "z(s,t)"};

/* ---- vectors, with Radiance's arithmetic ---- */
static double dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross(double r[3], const double a[3], const double b[3])
{
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
}

/* r = a + f b */
static void vsum(double r[3], const double a[3], const double b[3], double f)
{
    for (int k = 0; k < 3; k++)
        r[k] = a[k] + f * b[k];
}

/* Scales v to unit length (to first order when it is nearly so, as Radiance
 * does) and returns the old length, 0 for a zero vector. */
static double normalize(double v[3])
{
    double d = dot(v, v), len;
    if (d == 0.0)
        return 0.0;
    if (d <= 1.0 + TINY && d >= 1.0 - TINY) {
        len = 0.5 + 0.5 * d;
        d = 2.0 - len;
    } else {
        len = sqrt(d);
        d = 1.0 / len;
    }
    for (int k = 0; k < 3; k++)
        v[k] *= d;
    return len;
}

/* Inverts m in place by Gauss-Jordan elimination with partial pivoting;
 * false when a pivot is not above TINY (no inverse, as Radiance decides). */
static bool invert4(double m[4][4])
{
    double a[4][4], inv[4][4];
    memcpy(a, m, sizeof a);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            inv[i][j] = i == j;
    for (int i = 0; i < 4; i++) {
        double best = TINY;
        int row = -1;
        for (int k = i; k < 4; k++)
            if (fabs(a[k][i]) > best) {
                best = fabs(a[k][i]);
                row = k;
            }
        if (row < 0)
            return false;
        if (row != i)
            for (int k = 0; k < 4; k++) {
                double t = a[i][k];
                a[i][k] = a[row][k], a[row][k] = t;
                t = inv[i][k];
                inv[i][k] = inv[row][k], inv[row][k] = t;
            }
        double pivot = a[i][i];
        for (int k = 0; k < 4; k++) {
            a[i][k] /= pivot;
            inv[i][k] /= pivot;
        }
        for (int j = 0; j < 4; j++) {
            if (j == i)
                continue;
            double f = a[j][i];
            for (int k = 0; k < 4; k++) {
                a[j][k] -= a[i][k] * f;
                inv[j][k] -= inv[i][k] * f;
            }
        }
    }
    memcpy(m, inv, sizeof inv);
    return true;
}

/* ---- the data file ---- */
static icg_status load_data(surface *sf, const char *file, const char *path, int m, int n, int size,
                            icg_error *err)
{
    grid *d = &sf->d;
    d->border = true;
    d->m = m + 1;
    d->n = n + 1;
    d->triplets = size == 3;
    size_t want = (size_t)d->m * (size_t)d->n * (size_t)size, got = 0;
    d->v = malloc(want * sizeof *d->v);
    if (!d->v)
        return icg_error_set(err, ICG_ERR_NOMEM, PROG ": out of memory for %zu data values", want);
    FILE *fp;
    if (icg_input_open(path, "r", "data file", &fp, NULL, err))
        return icg_error_prefix(err, PROG ": ");
    char word[128];
    bool extra = false;
    icg_status st = ICG_OK;
    for (;;) {
        int c;
        while ((c = getc(fp)) != EOF && isspace(c))
            ;
        if (c == EOF)
            break;
        size_t len = 0;
        for (; c != EOF && !isspace(c); c = getc(fp))
            if (len + 1 < sizeof word)
                word[len++] = (char)c;
        word[len] = '\0';
        if (got == want) {
            extra = true;
            break;
        }
        if (!icg_parse_double(word, &d->v[got])) {
            st = icg_error_set(err, ICG_ERR_INPUT, PROG ": %s: garbled data value: %s", file, word);
            break;
        }
        got++;
    }
    if (!st && ferror(fp))
        st = icg_error_set(err, ICG_ERR_IO, PROG ": %s: read error", file);
    fclose(fp);
    if (st)
        return st;
    if (want - got == (size_t)(m + n + 1) * (size_t)size) {
        /* m by n values: no border after all */
        d->border = false;
        d->m = m;
        d->n = n;
        got = want = (size_t)m * (size_t)n * (size_t)size;
    }
    if (d->m < 2 || d->n < 2 || got != want || extra)
        return icg_error_set(err, ICG_ERR_INPUT,
                             PROG ": %s: bad number of data points (%s%zu values; %d by %d %s or %d by %d without "
                             "the border)",
                             file, extra ? "more than " : "", got, m + 1, n + 1,
                             size == 3 ? "triplets" : "values", m, n);
    return ICG_OK;
}

/* Coordinate k of the data at (s, t), interpolated bilinearly as Radiance does. */
static double data_value(const grid *d, int k, double u, double v)
{
    int i, j;
    if (d->border) {
        u *= d->m - 1;
        v *= d->n - 1;
    } else {
        u = u * d->m - .5;
        v = v * d->n - .5;
    }
    i = (int)u;
    j = (int)v;
    if (i < 0)
        i = 0;
    else if (i > d->m - 2)
        i = d->m - 2;
    if (j < 0)
        j = 0;
    else if (j > d->n - 2)
        j = d->n - 2;
    double d00, d01, d10, d11;
    if (d->triplets) {
        const double *p = d->v + 3 * ((size_t)j * d->m + i) + k;
        d00 = p[0], d01 = p[3];
        p += 3 * (size_t)d->m;
        d10 = p[0], d11 = p[3];
    } else {
        const double *p = d->v + (size_t)j * d->m + i;
        d00 = p[0], d01 = p[1];
        p += d->m;
        d10 = p[0], d11 = p[1];
    }
    return (j + 1 - v) * ((i + 1 - u) * d00 + (u - i) * d01) + (v - j) * ((i + 1 - u) * d10 + (u - i) * d11);
}

/* ---- rows of points ---- */
static icg_status comprow(surface *sf, double s, point *row, long siz, icg_error *err)
{
    long i, end;
    if (sf->smooth) {
        i = -1; /* one past each end, for the normals */
        end = siz + 1;
    } else {
        if (s < -TINY || s > 1.0 + TINY)
            return ICG_OK;
        i = 0;
        end = siz;
    }
    double st[2] = {s, 0};
    icg_status status = ICG_OK;
    for (; i <= end && !status; i++) {
        st[1] = (double)i / siz;
        double ok = 1;
        if (sf->check_valid && (status = icg_gen_cal_value(&sf->g, sf->valid, st, 2, "valid(s,t)", &ok, err)))
            return status;
        if (ok <= 0.0) {
            row[i].valid = 0;
            row[i].p[0] = row[i].p[1] = row[i].p[2] = 0.0;
            continue;
        }
        row[i].valid = 1;
        for (int k = 0; k < 3 && !status; k++) {
            if (sf->data[k])
                row[i].p[k] = data_value(&sf->d, k, st[0], st[1]);
            else
                status = icg_gen_cal_value(&sf->g, sf->f[k], st, 2, what[k], &row[i].p[k], err);
        }
    }
    return status;
}

/* Averaged normals of row r1 from its neighbours (r0 before, r2 after);
 * a point with no valid neighbour on a side keeps the normal it had. */
static void compnorms(const surface *sf, const point *r0, point *r1, const point *r2, long siz)
{
    if (!sf->smooth)
        return;
    for (long i = 0; i <= siz; i++) {
        double v1[3], v2[3];
        if (!r1[i].valid)
            continue;
        if (!r0[i].valid) {
            if (!r2[i].valid) {
                r1[i].n[0] = r1[i].n[1] = r1[i].n[2] = 0.0;
                continue;
            }
            vsum(v1, r2[i].p, r1[i].p, -1.0);
        } else if (!r2[i].valid) {
            vsum(v1, r1[i].p, r0[i].p, -1.0);
        } else {
            vsum(v1, r2[i].p, r0[i].p, -1.0);
        }
        if (!r1[i - 1].valid) {
            if (!r1[i + 1].valid) {
                r1[i].n[0] = r1[i].n[1] = r1[i].n[2] = 0.0;
                continue;
            }
            vsum(v2, r1[i + 1].p, r1[i].p, -1.0);
        } else if (!r1[i + 1].valid) {
            vsum(v2, r1[i].p, r1[i - 1].p, -1.0);
        } else {
            vsum(v2, r1[i + 1].p, r1[i - 1].p, -1.0);
        }
        if (sf->rev)
            cross(r1[i].n, v2, v1);
        else
            cross(r1[i].n, v1, v2);
        normalize(r1[i].n);
    }
}

/* The bilinear normal interpolation over the quadrilateral: the dominant
 * axis (the other two are surf.cal's u and v), or -1 with no smoothing or
 * no solution; res[j] multiplies [u*v u v 1][j]. */
static int norminterp(const surface *sf, double res[4][3], const point *const q[4])
{
    if (!sf->smooth)
        return -1;
    double v[3];
    memcpy(v, q[0]->n, sizeof v);
    for (int k = 1; k < 4; k++)
        vsum(v, v, q[k]->n, 1.0);
    int ax = fabs(v[0]) > fabs(v[1]) ? 0 : 1;
    ax = fabs(v[ax]) > fabs(v[2]) ? ax : 2;
    int u = (ax + 1) % 3, w = (ax + 2) % 3;
    double m[4][4];
    for (int k = 0; k < 4; k++) {
        m[k][0] = q[k]->p[u] * q[k]->p[w];
        m[k][1] = q[k]->p[u];
        m[k][2] = q[k]->p[w];
        m[k][3] = 1.0;
    }
    if (!invert4(m))
        return -1;
    for (int j = 0; j < 4; j++)
        for (int i = 0; i < 3; i++)
            res[j][i] = m[j][0] * q[0]->n[i] + m[j][1] * q[1]->n[i] + m[j][2] * q[2]->n[i] + m[j][3] * q[3]->n[i];
    return ax;
}

static icg_status vec(surface *sf, const double v[3], icg_error *err)
{
    icg_status st = icg_gen_finite(PROG, v, 3, err);
    return st ? st : icg_gen_printf(sf->out, err, "%18.12g %18.12g %18.12g\n", v[0], v[1], v[2]);
}

/* One polygon through the corners c[0..nc-1], after its Phong texfunc when
 * the normals are interpolated (last: the constant row less the face normal
 * in proportion f of each of the two triangles' normals). */
static icg_status polygon(surface *sf, int axis, double norm[4][3], const double *tri1, const double *tri2,
                          double f, const point *const *c, int nc, icg_error *err)
{
    icg_status st = icg_gen_printf(sf->out, err, "\n%s ", sf->mat);
    if (!st && axis != -1) {
        double last[3];
        vsum(last, norm[3], tri1, -f);
        if (tri2)
            vsum(last, last, tri2, -f);
        st = icg_gen_printf(sf->out, err, "texfunc Phong\n4 surf_dx surf_dy surf_dz surf.cal\n0\n13\t%d\n", axis);
        for (int k = 0; k < 3 && !st; k++)
            st = vec(sf, norm[k], err);
        if (!st)
            st = vec(sf, last, err);
        if (!st)
            st = icg_gen_printf(sf->out, err, "\nPhong ");
    }
    if (!st)
        st = icg_gen_printf(sf->out, err, "polygon %s.%ld\n0\n0\n%d\n", sf->name, ++sf->polygons, 3 * nc);
    for (int k = 0; k < nc && !st; k++)
        st = vec(sf, c[k]->p, err);
    return st;
}

static icg_status putsquare(surface *sf, const point *p0, const point *p1, const point *p2, const point *p3,
                            icg_error *err)
{
    if (sf->rev) {
        const point *t = p1;
        p1 = p2, p2 = t;
    }
    double v1[3], v2[3], vc1[3], vc2[3];
    int ok1 = p0->valid && p1->valid && p2->valid;
    if (ok1) {
        vsum(v1, p1->p, p0->p, -1.0);
        vsum(v2, p2->p, p0->p, -1.0);
        cross(vc1, v1, v2);
        ok1 = normalize(vc1) != 0.0;
    }
    int ok2 = p1->valid && p2->valid && p3->valid;
    if (ok2) {
        vsum(v1, p2->p, p3->p, -1.0);
        vsum(v2, p1->p, p3->p, -1.0);
        cross(vc2, v1, v2);
        ok2 = normalize(vc2) != 0.0;
    }
    if (!(ok1 | ok2))
        return ICG_OK;
    double norm[4][3];
    const point *q[4] = {p0, p1, p2, p3};
    int axis = norminterp(sf, norm, q);
    if (ok1 && ok2 && dot(vc1, vc2) >= 1.0 - TINY * TINY) {
        const point *c[4] = {p0, p1, p3, p2};
        return polygon(sf, axis, norm, vc1, vc2, 0.5, c, 4, err);
    }
    icg_status st = ICG_OK;
    if (ok1) {
        const point *c[3] = {p0, p1, p2};
        st = polygon(sf, axis, norm, vc1, NULL, 1.0, c, 3, err);
    }
    if (ok2 && !st) {
        const point *c[3] = {p2, p1, p3};
        st = polygon(sf, axis, norm, vc2, NULL, 1.0, c, 3, err);
    }
    return st;
}

static icg_status tessellate(surface *sf, long m, long n, icg_error *err)
{
    /* three rows of n + 3 points, indexed from -1 */
    point *mem = calloc(3 * (size_t)(n + 3), sizeof *mem);
    if (!mem)
        return icg_error_set(err, ICG_ERR_NOMEM, PROG ": out of memory for rows of %ld points", n + 3);
    point *row0 = mem + 1, *row1 = mem + (n + 3) + 1, *row2 = mem + 2 * (n + 3) + 1;
    icg_status st = comprow(sf, -1.0 / m, row0, n, err);
    if (!st)
        st = comprow(sf, 0.0, row1, n, err);
    if (!st)
        st = comprow(sf, 1.0 / m, row2, n, err);
    if (!st)
        compnorms(sf, row0, row1, row2, n);
    for (long i = 0; i < m && !st; i++) {
        point *rp = row0;
        row0 = row1;
        row1 = row2;
        row2 = rp;
        if ((st = comprow(sf, (double)(i + 2) / m, row2, n, err)))
            break;
        compnorms(sf, row0, row1, row2, n);
        for (long j = 0; j < n && !st; j++) {
            int orient = j & 1;
            if (!(row0[j].valid && row1[j + 1].valid))
                orient = 1;
            else if (!(row1[j].valid && row0[j + 1].valid))
                orient = 0;
            if (orient)
                st = putsquare(sf, &row0[j], &row1[j], &row0[j + 1], &row1[j + 1], err);
            else
                st = putsquare(sf, &row1[j], &row1[j + 1], &row0[j], &row0[j + 1], err);
        }
    }
    free(mem);
    return st;
}

/* The data file z names, relative to dir, if it is one (Radiance: a file
 * that can be read). */
static bool data_path(const char *word, const char *dir, char *path, size_t size)
{
    int w = word[0] != '/' && dir && *dir ? snprintf(path, size, "%s/%s", dir, word) : snprintf(path, size, "%s", word);
    return w > 0 && (size_t)w < size && access(path, R_OK) == 0;
}

static icg_status run(surface *sf, int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                      icg_error *err)
{
    icg_status st;
    for (int i = 8; i < argc; i++) {
        bool taken;
        if ((st = icg_gen_cal_option(&sf->g, argc, argv, &i, dir, &taken, err)))
            return st;
        if (taken)
            continue;
        if (!strcmp(argv[i], "-s"))
            sf->smooth = true;
        else if (!strcmp(argv[i], "-i"))
            sf->rev = true;
        else if (!strcmp(argv[i], "-o"))
            return icg_error_set(err, ICG_ERR_INPUT,
                                 PROG ": -o writes a Wavefront .OBJ file, not Radiance scene text; a scene cannot "
                                 "use it");
        else
            return usage("unknown option", argv[i], err);
    }
    icg_cal_expr mexpr, nexpr;
    if ((st = icg_gen_cal_compile(&sf->g, argv[6], "m", &mexpr, err)) ||
        (st = icg_gen_cal_compile(&sf->g, argv[7], "n", &nexpr, err)))
        return st;
    if (!strcmp(argv[5], "-"))
        return icg_error_set(err, ICG_ERR_INPUT,
                             PROG ": data from the standard input ('-') cannot be read inside a scene; "
                             "name a data file");
    char path[4096];
    bool from_file = data_path(argv[5], dir, path, sizeof path);
    int size = 0;
    if (from_file) {
        sf->data[2] = true;
        if (!strcmp(argv[5], argv[3]) && !strcmp(argv[5], argv[4])) {
            sf->data[0] = sf->data[1] = true;
            size = 3;
        } else {
            size = 1;
        }
    }
    for (int k = 0; k < 3; k++)
        if (!sf->data[k] && (st = icg_gen_cal_function(&sf->g, fname[k], "s,t", argv[3 + k], what[k], &sf->f[k], err)))
            return st;
    sf->check_valid = icg_cal_params(sf->g.cal, "valid") == 2;
    if (sf->check_valid && (st = icg_gen_cal_compile(&sf->g, "valid", "valid(s,t)", &sf->valid, err)))
        return st;
    if ((st = icg_gen_cal_finalize(&sf->g, err)))
        return st;
    long m, n;
    if ((st = icg_gen_cal_count(&sf->g, mexpr, "m", argv[6], MAX_CELLS, &m, err)) ||
        (st = icg_gen_cal_count(&sf->g, nexpr, "n", argv[7], MAX_CELLS, &n, err)))
        return st;
    if (m * n > MAX_CELLS)
        return icg_error_set(err, ICG_ERR_INPUT, PROG ": %ld by %ld is more than %ld quadrilaterals", m, n, MAX_CELLS);
    if (from_file && (st = load_data(sf, argv[5], path, (int)m, (int)n, size, err)))
        return st;
    if ((st = icg_gen_print_command(out, argc, argv, err)))
        return st;
    sf->out = out;
    sf->mat = argv[1];
    sf->name = argv[2];
    return tessellate(sf, m, n, err);
}

icg_status icg_gen_gensurf(int argc, const char *const *argv, const char *dir, icg_gen_text *out, icg_error *err)
{
    if (argc < 8)
        return usage("needs a material, a name, x(s,t), y(s,t), z(s,t), m and n", NULL, err);
    surface sf;
    memset(&sf, 0, sizeof sf);
    icg_status st = icg_gen_cal_open(&sf.g, PROG, err);
    if (st)
        return st;
    st = run(&sf, argc, argv, dir, out, err);
    icg_gen_cal_close(&sf.g);
    free(sf.d.v);
    return st;
}
