/* noise: Radiance's noise3 (Perlin's improved noise), its partial derivatives and fnoise3 (fractal noise), same values. */
#include <math.h>
#include <stdint.h>

#include "cal/cal_internal.h"

/* Perlin's reference permutation (Improving Noise, SIGGRAPH 2002), which
 * Radiance uses, so patterns look the same. */
static const uint8_t perm[256] = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225, 140, 36,  103, 30,  69,  142,
    8,   99,  37,  240, 21,  10,  23,  190, 6,   148, 247, 120, 234, 75,  0,   26,  197, 62,  94,  252, 219, 203,
    117, 35,  11,  32,  57,  177, 33,  88,  237, 149, 56,  87,  174, 20,  125, 136, 171, 168, 68,  175, 74,  165,
    71,  134, 139, 48,  27,  166, 77,  146, 158, 231, 83,  111, 229, 122, 60,  211, 133, 230, 220, 105, 92,  41,
    55,  46,  245, 40,  244, 102, 143, 54,  65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,
    18,  169, 200, 196, 135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,  52,  217, 226, 250,
    124, 123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212, 207, 206, 59,  227, 47,  16,  58,  17,  182, 189,
    28,  42,  223, 183, 170, 213, 119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101, 155, 167, 43,  172, 9,
    129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185, 112, 104, 218, 246, 97,  228, 251, 34,
    242, 193, 238, 210, 144, 12,  191, 179, 162, 241, 81,  51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,
    181, 199, 106, 157, 184, 84,  204, 176, 115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,  222, 114,
    67,  29,  24,  72,  243, 141, 128, 195, 78,  66,  215, 61,  156, 180};

#define NOISE_STEP 0.0005 /* Radiance's EPSILON: derivative step and finest fractal cell */

static int P(int i)
{
    return perm[i & 0xff];
}

static double smooth(double t)
{
    return t * t * t * (t * (t * 6. - 15.) + 10.);
}

static double mix(double t, double a, double b)
{
    return a + t * (b - a);
}

/* One of 12 edge directions picked by the low bits of h, dotted with (x,y,z). */
static double slope(int h, double x, double y, double z)
{
    h &= 15;
    double u = h < 8 ? x : y;
    double v = h < 4 ? y : (h == 12 || h == 14) ? x : z;
    return ((h & 1) ? -u : u) + ((h & 2) ? -v : v);
}

/* Lattice cell as Radiance computes it: truncation, one less for negative
 * coordinates (so -2 lies in cell -3 at offset 1). Done in doubles so huge
 * coordinates are defined; below 2^31 this is exactly Radiance's int arithmetic. */
static void cell(double x, int *c, double *f)
{
    double t = trunc(x) - (x < 0);
    *f = x - t;
    double m = fmod(t, 256.0);
    *c = ((int)m) & 0xff;
}

static double perlin(double x, double y, double z)
{
    if (!isfinite(x) || !isfinite(y) || !isfinite(z))
        return 0;
    int X, Y, Z;
    cell(x, &X, &x);
    cell(y, &Y, &y);
    cell(z, &Z, &z);
    double u = smooth(x), v = smooth(y), w = smooth(z);
    int A = P(X) + Y, AA = P(A) + Z, AB = P(A + 1) + Z;
    int B = P(X + 1) + Y, BA = P(B) + Z, BB = P(B + 1) + Z;
    double near = mix(v, mix(u, slope(P(AA), x, y, z), slope(P(BA), x - 1, y, z)),
                      mix(u, slope(P(AB), x, y - 1, z), slope(P(BB), x - 1, y - 1, z)));
    double far = mix(v, mix(u, slope(P(AA + 1), x, y, z - 1), slope(P(BA + 1), x - 1, y, z - 1)),
                     mix(u, slope(P(AB + 1), x, y - 1, z - 1), slope(P(BB + 1), x - 1, y - 1, z - 1)));
    return mix(w, near, far);
}

double icg_cal_noise3(const double x[3])
{
    return perlin(x[0], x[1], x[2]);
}

/* Radiance's backward difference over NOISE_STEP. */
double icg_cal_noise3_partial(const double x[3], int axis)
{
    double y[3] = {x[0], x[1], x[2]};
    y[axis] -= NOISE_STEP;
    return (perlin(x[0], x[1], x[2]) - perlin(y[0], y[1], y[2])) / NOISE_STEP;
}

/* Radiance's integer hash to [-1,1): arithmetic modulo 2^64 as its longs wrap. */
static double lattice_rand(int64_t x, int64_t y, int64_t z)
{
    uint64_t s = 17 * (uint64_t)x + 23 * (uint64_t)y + 29 * (uint64_t)z;
    s = (s << 13) ^ s;
    uint64_t r = (s * (s * s * 15731u + 789221u) + 1376312589u) & 0x7fffffffu;
    return 1.0 - (double)r / 1073741824.0;
}

/* Coordinates beyond this are where Radiance's conversions overflow; they
 * are clamped so the result stays defined. */
#define FNOISE_LIMIT 1e12

static int64_t to_lattice(double v)
{
    if (!(v > -FNOISE_LIMIT))
        return (int64_t)-FNOISE_LIMIT;
    if (!(v < FNOISE_LIMIT))
        return (int64_t)FNOISE_LIMIT;
    return (int64_t)v;
}

/* Midpoint displacement in an octree of cells around x: start with the
 * corners of the unit cell (2000 steps wide), then halve the cell towards x
 * while the cell is wider than one step, giving each new corner (the center,
 * the face centers and the edge midpoints of the cell) the mean of its
 * neighbours plus a random offset scaled by the cell size. */
double icg_cal_fnoise3(const double x[3])
{
    int64_t size = (int64_t)(1.0 / NOISE_STEP);
    int64_t target[3], lo[3], v[3];
    double corner[8];
    for (int i = 0; i < 3; i++) {
        double xi = isfinite(x[i]) ? x[i] : 0;
        target[i] = to_lattice((double)size * xi);
        lo[i] = to_lattice((double)size * floor(xi));
    }
    for (int j = 0; j < 8; j++) {
        for (int i = 0; i < 3; i++)
            v[i] = lo[i] + ((j >> i & 1) ? size : 0);
        corner[j] = lattice_rand(v[0], v[1], v[2]);
    }
    for (;;) {
        double mean = 0;
        for (int j = 0; j < 8; j++)
            mean += corner[j];
        mean *= 0.125;
        size >>= 1;
        if (size == 0)
            return mean;
        /* which half of the cell holds the target, per axis */
        int side = 0;
        for (int i = 0; i < 3; i++) {
            v[i] = lo[i] + size;
            if (target[i] > v[i])
                side |= 1 << i;
        }
        double scale = (double)size * NOISE_STEP;
        double center = mean + scale * lattice_rand(v[0], v[1], v[2]);
        corner[~side & 7] = center;
        for (int i = 0; i < 3; i++) { /* face centers towards the target */
            v[i] += (side >> i & 1) ? size : -size;
            double sum = 0;
            for (int j = 0; j < 8; j++)
                if (~(j ^ side) & 1 << i)
                    sum += corner[j];
            corner[~(side ^ 1 << i) & 7] = 0.25 * sum + scale * lattice_rand(v[0], v[1], v[2]);
            v[i] = lo[i] + size;
        }
        for (int i = 0; i < 3; i++) { /* edge midpoints along axis i */
            int j = (i + 1) % 3, k = (i + 2) % 3;
            v[j] += (side >> j & 1) ? size : -size;
            v[k] += (side >> k & 1) ? size : -size;
            double sum = corner[side & ~(1 << i)] + corner[side | 1 << i];
            corner[side ^ 1 << i] = 0.5 * sum + scale * lattice_rand(v[0], v[1], v[2]);
            v[j] = lo[j] + size;
            v[k] = lo[k] + size;
        }
        for (int i = 0; i < 3; i++)
            if (side >> i & 1)
                lo[i] += size;
    }
}
