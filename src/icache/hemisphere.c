/* hemisphere.c: a new record from stratified hemisphere sampling: M x N
 * cells (theta by phi, Radiance's split of -ad), cosine-weighted, jittered;
 * -as super-samples in the cells of highest estimated variance; the
 * irradiance, Ward & Heckbert's (1992) rotational and translational
 * gradients, and the ellipse of the irradiance Hessian (hessian.c) from the
 * same samples. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/color.h"
#include "base/onb.h"
#include "icache_internal.h"

#define PI 3.14159265358979323846

typedef struct {
    float radiance[3];
    float lum;
    float distance;   /* of the first sample of the cell */
    float dir[3];     /* the first sample's direction */
    int samples;
} cell;

static void to_world(const float t[3], const float b[3], const float n[3], double x, double y, double z,
                     double out[3])
{
    for (int k = 0; k < 3; k++)
        out[k] = x * t[k] + y * b[k] + z * n[k];
}

/* One jittered sample in cell (j, k) of an M x N stratification. */
static void sample_cell(const icg_record *rec, const float t[3], const float b[3], int j, int k, int M, int N,
                        icg_rng *rng, icg_trace_fn trace, void *user, float radiance[3], float *distance,
                        float first_dir[3])
{
    double u1 = (j + icg_rng_float(rng)) / M, u2 = (k + icg_rng_float(rng)) / N;
    double sin_t = sqrt(u1), cos_t = sqrt(1 - u1), phi = 2 * PI * u2, d[3];
    to_world(t, b, rec->normal, sin_t * cos(phi), sin_t * sin(phi), cos_t, d);
    float dir[3] = {(float)d[0], (float)d[1], (float)d[2]};
    trace(user, rec->pos, dir, radiance, distance);
    for (int c = 0; c < 3; c++)
        if (!isfinite(radiance[c]) || radiance[c] < 0)
            radiance[c] = 0;
    if (!(*distance > 0))
        *distance = 1e-6f;
    if (first_dir) /* ellipse() places the hit point once all distances are known */
        memcpy(first_dir, dir, sizeof dir);
}

/* After Radiance's ambsupersamp: extra samples go where the values vary
 * most, in proportion to that variation. Radiance judges a cell by its own
 * sample, which biases the result (a cell whose first sample missed a rare
 * bright spot looks calm and keeps its dark value): measured 12% dark on
 * scenes/checks/indirect.rad at -as 256. Here the cells form a checkerboard;
 * a cell is judged only by the spread of its four neighbours, which are all
 * of the other colour, and each colour's share of the budget is divided by
 * the other colour's variation alone. So no cell's number of extra samples
 * depends on its own first sample, and every cell's mean stays unbiased. */
static void supersample(cell *cells, int M, int N, int extra, const icg_record *rec, const float t[3],
                        const float b[3], icg_rng *rng, icg_trace_fn trace, void *user)
{
    double *spread = malloc(sizeof *spread * (size_t)(M * N));
    if (!spread)
        return; /* super-sampling only refines: without memory, do without */
    double total[2] = {0, 0};
    for (int j = 0; j < M; j++)
        for (int k = 0; k < N; k++) {
            int nb[4][2] = {{j - 1, k}, {j + 1, k}, {j, (k + N - 1) % N}, {j, (k + 1) % N}};
            double y[4], mean = 0, v = 0;
            int m = 0;
            for (int i = 0; i < 4; i++)
                if (nb[i][0] >= 0 && nb[i][0] < M)
                    mean += y[m++] = cells[nb[i][0] * N + nb[i][1]].lum;
            mean /= m;
            for (int i = 0; i < m; i++)
                v += (y[i] - mean) * (y[i] - mean);
            spread[j * N + k] = v;
            total[(j + k) & 1] += v;
        }
    for (int i = 0; i < M * N; i++) {
        int colour = (i / N + i % N) & 1;
        if (!(total[colour] > 0))
            continue;
        int n = (int)(0.5 * extra * spread[i] / total[colour] + 0.5);
        cell *cl = &cells[i];
        for (int s = 0; s < n; s++) {
            float rad[3], dist;
            sample_cell(rec, t, b, i / N, i % N, M, N, rng, trace, user, rad, &dist, NULL);
            cl->samples++;
            for (int c = 0; c < 3; c++) /* running mean of all the cell's samples */
                cl->radiance[c] += (rad[c] - cl->radiance[c]) / (float)cl->samples;
        }
        if (n > 0)
            cl->lum = icg_luminance_f(cl->radiance);
    }
    free(spread);
}

static double min2(double a, double b) { return a < b ? a : b; }

/* Ward & Heckbert's gradients from the cells (luminance). The rotational
 * gradient is the integral of L (N x w), estimated as pi/(MN) sum L tan(theta)
 * v(phi); the translational one sums, over every cell boundary, the
 * projected solid angle it sweeps as the point moves (through the nearer of
 * the two distances) times the difference of the two cells. Both derived
 * anew and checked against analytic cases in tests/unit/test_icache.c. */
static void gradients(const cell *cells, int M, int N, const float t[3], const float b[3], const float n[3],
                      float rot[3], float trans[3])
{
    /* the mean of tan(theta) over each ring (sin^2 theta uniform in it):
     * the integral of sqrt(u / (1 - u)) du is asin(sqrt u) - sqrt(u (1 - u));
     * tan at the ring's centre would underestimate the outer rings */
    double *tan_mean = malloc(sizeof *tan_mean * (size_t)M);
    if (!tan_mean) {
        memset(rot, 0, 3 * sizeof(float));
        memset(trans, 0, 3 * sizeof(float));
        return;
    }
    for (int j = 0; j < M; j++) {
        double lo = (double)j / M, hi = (double)(j + 1) / M;
        double flo = asin(sqrt(lo)) - sqrt(lo * (1 - lo)), fhi = asin(sqrt(hi)) - sqrt(hi * (1 - hi));
        tan_mean[j] = (fhi - flo) / (hi - lo);
    }
    double r_loc[2] = {0, 0}, t_loc[2] = {0, 0};
    for (int k = 0; k < N; k++) {
        double phi = 2 * PI * (k + 0.5) / N, phi_edge = 2 * PI * k / N;
        double u[2] = {cos(phi), sin(phi)}, v[2] = {-sin(phi), cos(phi)};
        double v_edge[2] = {-sin(phi_edge), cos(phi_edge)};
        double rot_sum = 0, radial = 0, azimuthal = 0;
        for (int j = 0; j < M; j++) {
            const cell *c = &cells[j * N + k];
            rot_sum += tan_mean[j] * c->lum;
            if (j > 0) { /* boundary between rings j-1 and j, at theta_j- */
                const cell *in = &cells[(j - 1) * N + k];
                double s2 = (double)j / M, sin_m = sqrt(s2), cos2_m = 1 - s2;
                radial += sin_m * cos2_m / min2(c->distance, in->distance) * (c->lum - in->lum);
            }
            /* boundary at phi_k-: moving by d across it turns its points by
             * d / (r sin(theta)); the projected solid angle swept is
             * d/r * (sin(theta_j+) - sin(theta_j-)) */
            const cell *prev = &cells[j * N + (k + N - 1) % N];
            double sweep = sqrt((double)(j + 1) / M) - sqrt((double)j / M);
            azimuthal += sweep / min2(c->distance, prev->distance) * (c->lum - prev->lum);
        }
        for (int i = 0; i < 2; i++) {
            r_loc[i] += v[i] * rot_sum;
            t_loc[i] += u[i] * (2 * PI / N) * radial + v_edge[i] * azimuthal;
        }
    }
    free(tan_mean);
    double scale = PI / ((double)M * N), rw[3], tw[3];
    to_world(t, b, n, r_loc[0] * scale, r_loc[1] * scale, 0, rw);
    to_world(t, b, n, t_loc[0], t_loc[1], 0, tw);
    for (int k = 0; k < 3; k++) {
        rot[k] = (float)rw[k];
        trans[k] = (float)tw[k];
    }
}

/* The triangle of cells a b c, with the value of its farthest vertex. */
static void add_triangle(icg_hessian_mesh *m, const cell *cells, const float *value, int a, int b, int c)
{
    int far = cells[a].distance >= cells[b].distance ? a : b;
    far = cells[far].distance >= cells[c].distance ? far : c;
    icg_hessian_mesh_triangle(m, a, b, c, value[far]);
}

/* The record's ellipse from the Hessian of its normalised irradiance. The
 * first samples' hit points form a mesh over the hemisphere: two triangles
 * between neighbouring cells of neighbouring rings (the sectors wrap round)
 * and a fan over the innermost ring, all running the same way round. Each
 * cell's value is its luminance over the mean (times 0.99, plus 0.01, so
 * that black cells still count as geometry; where everything is black the
 * Hessian is of the geometry alone), as Radiance does. Without memory the
 * radii stay unlimited by curvature, and R_max decides. */
static void ellipse(cell *cells, int M, int N, const float pos[3], const float normal[3], const float t[3],
                    const float b[3], icg_record *rec)
{
    rec->radius[0] = rec->radius[1] = INFINITY;
    memcpy(rec->axis, t, sizeof rec->axis);
    size_t n = (size_t)(M * N);
    float *value = malloc(sizeof *value * n), (*points)[3] = malloc(sizeof *points * n);
    icg_hessian_mesh mesh;
    if (!value || !points || icg_hessian_mesh_init(&mesh, 2 * n, NULL)) {
        free(value);
        free(points);
        return;
    }
    double mean = 0, far = 0;
    for (size_t i = 0; i < n; i++) {
        mean += cells[i].lum;
        if (isfinite(cells[i].distance) && cells[i].distance > far)
            far = cells[i].distance;
    }
    mean /= (double)n;
    /* escaped samples: far beyond everything that was hit, where their
     * patches' form factors barely change as the point moves */
    far = 100 * (far > 0 ? far : 1);
    for (size_t i = 0; i < n; i++) {
        cell *c = &cells[i];
        double d = isfinite(c->distance) ? c->distance : far;
        for (int k = 0; k < 3; k++)
            points[i][k] = (float)(pos[k] + d * c->dir[k]);
        if (!isfinite(c->distance))
            c->distance = (float)far;
        value[i] = mean > 0 ? (float)(0.99 * c->lum / mean + 0.01) : 1.0f;
    }
    for (int k = 1; k + 1 < N; k++) /* the cap: a fan over ring 0 */
        add_triangle(&mesh, cells, value, 0, k, k + 1);
    for (int j = 0; j + 1 < M; j++)
        for (int k = 0; k < N; k++) {
            int k1 = (k + 1) % N;
            int a = j * N + k, bb = j * N + k1, c = (j + 1) * N + k, d = (j + 1) * N + k1;
            add_triangle(&mesh, cells, value, a, c, bb);
            add_triangle(&mesh, cells, value, c, d, bb);
        }
    double h[3][3];
    icg_hessian_mesh_sum(&mesh, (const float (*)[3])points, pos, normal, h);
    icg_hessian_mesh_free(&mesh);
    free(value);
    free(points);
    icg_hessian_ellipse(h, t, b, rec->radius, rec->axis);
}

icg_status icg_hemisphere_record(int divisions, int supersamples, int level, const float pos[3],
                                 const float normal[3], icg_trace_fn trace, void *user, icg_rng *rng,
                                 icg_record *rec, icg_error *err)
{
    /* Radiance's split of the divisions: M ~ sqrt(ad/pi) rings, N ~ pi M sectors */
    int M = (int)(sqrt(divisions / PI) + 0.5);
    if (M < 1)
        M = 1;
    int N = 2 * (int)(0.5 * PI * M + 0.5); /* even, so the checkerboard of supersample() closes */
    if (N < 2)
        N = 2;
    cell *cells = calloc((size_t)(M * N), sizeof *cells);
    if (!cells)
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory for %d hemisphere samples", M * N);
    memset(rec, 0, sizeof *rec);
    memcpy(rec->pos, pos, sizeof rec->pos);
    memcpy(rec->normal, normal, sizeof rec->normal);
    rec->level = (uint32_t)level;
    float t[3], b[3];
    icg_onb(normal, t, b);
    for (int j = 0; j < M; j++)
        for (int k = 0; k < N; k++) {
            cell *c = &cells[j * N + k];
            sample_cell(rec, t, b, j, k, M, N, rng, trace, user, c->radiance, &c->distance, c->dir);
            c->lum = icg_luminance_f(c->radiance);
            c->samples = 1;
        }
    if (supersamples > 0)
        supersample(cells, M, N, supersamples, rec, t, b, rng, trace, user);
    double sum[3] = {0, 0, 0};
    for (int i = 0; i < M * N; i++)
        for (int c = 0; c < 3; c++)
            sum[c] += cells[i].radiance[c];
    for (int c = 0; c < 3; c++)
        rec->irradiance[c] = (float)(PI * sum[c] / (M * N));
    gradients(cells, M, N, t, b, normal, rec->rot_grad, rec->trans_grad);
    ellipse(cells, M, N, pos, normal, t, b, rec);
    free(cells);
    return ICG_OK;
}
