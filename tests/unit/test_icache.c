/* The irradiance cache: Radiance 5+'s elliptical weights, the gradients
 * and the Hessian's ellipse against known answers, radius limits, and the
 * octree against an exhaustive search. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "icache/icache_internal.h"

static icg_record grey_record(float x, float y, float z, float radius)
{
    icg_record r;
    memset(&r, 0, sizeof r);
    r.pos[0] = x, r.pos[1] = y, r.pos[2] = z;
    r.normal[2] = 1;
    r.irradiance[0] = r.irradiance[1] = r.irradiance[2] = 1;
    icg_record_make_round(&r, radius);
    return r;
}

/* An ellipse of radii 1 along x and 2 along y, on the plane z = 0. */
static void distance_is_measured_in_units_of_the_ellipse(void **state)
{
    (void)state;
    icg_record r = grey_record(0, 0, 0, 1);
    r.radius[1] = 2;
    assert_float_equal(r.axis[0], 1, 1e-6); /* make_round's tangent of +z */
    float along[3] = {0.5f, 0, 0}, across[3] = {0, 1, 0}, above[3] = {0, 0, 0.5f}, both[3] = {0.3f, 0.8f, 0};
    assert_float_equal(icg_record_distance(&r, along), 0.5, 1e-6);
    assert_float_equal(icg_record_distance(&r, across), 0.5, 1e-6);
    assert_float_equal(icg_record_distance(&r, above), 0.5, 1e-6); /* out of the plane: over the shorter */
    assert_float_equal(icg_record_distance(&r, both), 0.5, 1e-6);
}

static void weight_is_radiance_s_tent_within_the_ellipse_and_the_angle(void **state)
{
    (void)state;
    icg_record r = grey_record(0, 0, 0, 10);
    float up[3] = {0, 0, 1};
    float near[3] = {0.5f, 0, 0}, far[3] = {2, 0, 0};
    assert_float_equal(icg_record_weight(&r, near, up, 0.1f), 0.5, 1e-6); /* distance 0.05 of 0.1 */
    assert_true(icg_record_usable(&r, near, up, 0.1f));
    assert_false(icg_record_usable(&r, far, up, 0.1f));   /* distance 0.2 */
    float below[3] = {0, 0, -0.9f};                      /* the record is in front of it */
    assert_false(icg_record_usable(&r, below, up, 0.1f));
    float down[3] = {0, 0, -1};
    assert_false(icg_record_usable(&r, near, down, 0.1f)); /* the other side of the surface */
    /* normals: up to 10 degrees plus a radians (0.2745 at a = 0.1) */
    float o[3] = {0, 0, 0};
    float tilt_in[3] = {(float)sin(0.2), 0, (float)cos(0.2)}, tilt_out[3] = {(float)sin(0.3), 0, (float)cos(0.3)};
    double max_angle = icg_record_max_angle(0.1f), chord = sqrt(2 - 2 * cos(0.2));
    assert_float_equal(max_angle, 10 * M_PI / 180 + 0.1, 1e-6);
    assert_float_equal(icg_record_weight(&r, o, tilt_in, 0.1f), 1 - chord / max_angle, 1e-5);
    assert_false(icg_record_usable(&r, o, tilt_out, 0.1f));
}

static void extrapolation_follows_both_gradients_in_proportion(void **state)
{
    (void)state;
    icg_record r = grey_record(0, 0, 0, 1);
    r.irradiance[0] = 2, r.irradiance[1] = 1, r.irradiance[2] = 0.5f; /* luminance 1.1228 */
    double y = 0.2126 * 2 + 0.7152 * 1 + 0.0722 * 0.5;
    r.trans_grad[0] = 0.4f;
    r.rot_grad[1] = 0.3f;
    float p[3] = {0.5f, 0, 0};
    float n[3] = {(float)sin(0.1), 0, (float)cos(0.1)}; /* N_i x N = (0, sin 0.1, 0) */
    float e[3];
    icg_record_extrapolate(&r, p, n, e);
    double scale = 1 + (0.4 * 0.5 + 0.3 * sin(0.1)) / y;
    assert_float_equal(e[0], 2 * scale, 1e-5);
    assert_float_equal(e[1], 1 * scale, 1e-5);
    assert_float_equal(e[2], 0.5 * scale, 1e-5);
}

static void radii_are_held_to_radiance_s_limits(void **state)
{
    (void)state;
    icg_record r = grey_record(0, 0, 0, 50);
    icg_record_clamp_radius(&r, 0.01f, 10); /* R_max */
    assert_float_equal(r.radius[0], 10, 0);
    assert_float_equal(r.radius[1], 10, 0);
    r = grey_record(0, 0, 0, 0.5f);
    r.radius[1] = 0.8f;
    icg_record_clamp_radius(&r, 2, 10); /* R_min */
    assert_float_equal(r.radius[0], 2, 0);
    assert_float_equal(r.radius[1], 2, 0);
    r = grey_record(0, 0, 0, 1);
    r.radius[1] = 5;
    icg_record_clamp_radius(&r, 0.01f, 10); /* at most twice as long as wide */
    assert_float_equal(r.radius[1], 2, 0);
    r = grey_record(0, 0, 0, 3);
    r.radius[1] = 1.5f;
    icg_record_clamp_radius(&r, 0.01f, 10); /* the shorter first: the axis turns to +y */
    assert_float_equal(r.radius[0], 1.5, 0);
    assert_float_equal(r.radius[1], 3, 0);
    assert_float_equal(r.axis[1], 1, 1e-6);
    r = grey_record(0, 0, 0, 2);
    r.trans_grad[1] = 1; /* luminance 1, so 2 across the ellipse: capped to 1 */
    icg_record_clamp_radius(&r, 0.01f, 10);
    assert_float_equal(r.trans_grad[1], 0.5, 1e-6);
}

/* Radiance arriving from a sky-like environment L(w) = 1 + w_x: at normal
 * +z, E = pi and the rotational gradient is (0, 2 pi / 3, 0). */
static void environment(void *user, const float org[3], const float dir[3], float radiance[3], float *distance)
{
    (void)user, (void)org;
    radiance[0] = radiance[1] = radiance[2] = 1 + dir[0];
    *distance = INFINITY;
}

/* Below a plane at height h that glows with L1 where x > 0 and L0 elsewhere:
 * E(x) = pi (L0 + (L1 - L0) (1 + x / sqrt(x^2 + h^2)) / 2), so at x = 0 the
 * translational gradient is (pi (L1 - L0) / (2 h), 0, 0). */
typedef struct {
    double h, l0, l1;
} half_plane;

static void half_plane_trace(void *user, const float org[3], const float dir[3], float radiance[3], float *distance)
{
    const half_plane *hp = user;
    double t = (hp->h - org[2]) / dir[2];
    double x = org[0] + t * dir[0];
    radiance[0] = radiance[1] = radiance[2] = (float)(x > 0 ? hp->l1 : hp->l0);
    *distance = (float)t;
}

/* A rare bright spot (radiance 100 within 25 degrees of +x, 0.5 elsewhere):
 * super-samples drawn to the cells where values vary must not lower the mean
 * (choosing cells by their own first sample did, by 4%). */
static void bright_spot(void *user, const float org[3], const float dir[3], float radiance[3], float *distance)
{
    (void)user, (void)org;
    radiance[0] = radiance[1] = radiance[2] = dir[0] > 0.9f ? 100.0f : 0.5f;
    *distance = 1;
}

static void super_samples_do_not_bias_the_irradiance(void **state)
{
    (void)state;
    icg_error err;
    double mean[2];
    for (int i = 0; i < 2; i++) {
        icg_rng rng;
        icg_rng_seed(&rng, 11, 1);
        double sum = 0;
        const int n = 3000;
        for (int r = 0; r < n; r++) {
            icg_record rec;
            float p[3] = {0, 0, 0}, up[3] = {0, 0, 1};
            assert_int_equal(icg_hemisphere_record(256, i ? 512 : 0, 0, p, up, bright_spot, NULL, &rng, &rec, &err),
                             ICG_OK);
            sum += rec.irradiance[0];
        }
        mean[i] = sum / n;
    }
    assert_float_equal(mean[1], mean[0], 0.01 * mean[0]);
}

static icg_cache *new_cache(int bounces, float accuracy, int divisions, int supersamples)
{
    icg_ambient_options opt;
    icg_ambient_options_default(&opt);
    opt.bounces = bounces;
    opt.accuracy = accuracy;
    opt.divisions = divisions;
    opt.supersamples = supersamples;
    opt.resolution = 0;
    float lo[3] = {-10, -10, -10}, hi[3] = {10, 10, 10};
    icg_cache *c;
    icg_error err;
    assert_int_equal(icg_cache_create(&c, &opt, lo, hi, 42, &err), ICG_OK);
    return c;
}

static void rotational_gradient_matches_the_analytic_environment(void **state)
{
    (void)state;
    icg_cache *c = new_cache(1, 0.1f, 4096, 0);
    icg_rng rng;
    icg_rng_seed(&rng, 1, 1);
    icg_record rec;
    icg_error err;
    float p[3] = {0, 0, 0}, n[3] = {0, 0, 1};
    assert_int_equal(icg_hemisphere_record(4096, 0, 0, p, n, environment, NULL, &rng, &rec, &err), ICG_OK);
    assert_float_equal(rec.irradiance[0], M_PI, 0.01 * M_PI);
    assert_float_equal(rec.rot_grad[0], 0, 0.03);
    assert_float_equal(rec.rot_grad[1], 2 * M_PI / 3, 0.03 * 2 * M_PI / 3);
    assert_float_equal(rec.rot_grad[2], 0, 1e-6);
    icg_cache_free(c);
}

/* A record of `divisions` samples at (x, 0, 0), facing +z, under hp. */
static icg_record under_half_plane(half_plane hp, float x, int divisions, uint64_t seed)
{
    icg_rng rng;
    icg_rng_seed(&rng, seed, 1);
    icg_record rec;
    icg_error err;
    float p[3] = {x, 0, 0}, n[3] = {0, 0, 1};
    assert_int_equal(icg_hemisphere_record(divisions, 0, 0, p, n, half_plane_trace, &hp, &rng, &rec, &err), ICG_OK);
    return rec;
}

static void translational_gradient_matches_the_half_plane(void **state)
{
    (void)state;
    half_plane hp = {2.0, 1.0, 3.0};
    icg_record rec = under_half_plane(hp, 0, 4096, 2);
    double expect = M_PI * (hp.l1 - hp.l0) / (2 * hp.h);
    assert_float_equal(rec.irradiance[0], M_PI * 2.0, 0.01 * M_PI * 2);
    assert_float_equal(rec.trans_grad[0], expect, 0.05 * expect);
    assert_float_equal(rec.trans_grad[1], 0, 0.05 * expect);
}

/* Under the half plane, the irradiance E(x) = pi (l0 + (l1 - l0) f(x)) with
 * f(x) = 1/2 + x / (2 sqrt(x^2 + h^2)) curves only along x. At x = h,
 * f'' = -3 / (2^(7/2) h^2), and the Hessian of E / E(h) (times Radiance's
 * 0.99) gives the shorter radius (4 / |lambda|)^(1/4) along x; along y the
 * irradiance does not change, so the longer radius is much longer. */
static void hessian_ellipse_matches_the_half_plane(void **state)
{
    (void)state;
    half_plane hp = {2.0, 1.0, 3.0};
    icg_record rec = under_half_plane(hp, (float)hp.h, 4096, 6);
    double f = 0.5 + 1 / (2 * sqrt(2.0)), f2 = -3 / (pow(2, 3.5) * hp.h * hp.h);
    double lambda = 0.99 * (hp.l1 - hp.l0) * f2 / (hp.l0 + (hp.l1 - hp.l0) * f);
    double expect = pow(4 / fabs(lambda), 0.25);
    assert_float_equal(rec.radius[0], expect, 0.1 * expect);
    assert_true(fabsf(rec.axis[0]) > 0.95f);
    assert_true(rec.radius[1] > 2 * rec.radius[0]);
}

/* Under a uniform ceiling the irradiance does not change at all: records
 * are large. */
static void uniform_light_leaves_the_radii_unlimited(void **state)
{
    (void)state;
    half_plane hp = {1.0, 2.0, 2.0};
    icg_record rec = under_half_plane(hp, 0, 1024, 7);
    /* the mesh of hit points ends at the outermost ring of samples, short
     * of the horizon, and the patch it covers curves a little as the point
     * moves (Radiance's mesh ends the same way): 5.5 h here, against Ward's
     * harmonic mean distance of 1.5 h */
    assert_true(rec.radius[0] > 4 * hp.h);
}

/* Far from everything (distance 10), but next to a record of radius 1:
 * Křivánek's neighbour clamp keeps the new radius within 1 + distance. */
static void far_plane(void *user, const float org[3], const float dir[3], float radiance[3], float *distance)
{
    (void)user, (void)org, (void)dir;
    radiance[0] = radiance[1] = radiance[2] = 1;
    *distance = 10;
}

static void new_radius_is_clamped_by_its_neighbours(void **state)
{
    (void)state;
    icg_cache *c = new_cache(1, 0.2f, 64, 0);
    icg_record small = grey_record(0, 0, 0, 1);
    icg_error err;
    assert_int_equal(icg_cache_insert(c, &small, &err), ICG_OK);
    icg_rng rng;
    icg_rng_seed(&rng, 5, 1);
    float p[3] = {0.5f, 0, 0}, n[3] = {0, 0, 1}, e[3];
    assert_int_equal(icg_cache_compute(c, 0, p, n, 1.0f, far_plane, NULL, &rng, e, &err), ICG_OK);
    const icg_record *fresh = icg_cache_record(c, 1);
    assert_float_equal(fresh->radius[1], 1.5, 1e-5);
    float q[3] = {-1, 9, 0};
    assert_int_equal(icg_cache_compute(c, 0, q, n, 1.0f, far_plane, NULL, &rng, e, &err), ICG_OK);
    assert_true(icg_cache_record(c, 2)->radius[0] > 3); /* too far to be held back */
    icg_cache_free(c);
}

static void record_computed_at_a_point_is_returned_exactly_there(void **state)
{
    (void)state;
    icg_cache *c = new_cache(2, 0.2f, 64, 16);
    icg_rng rng;
    icg_rng_seed(&rng, 3, 1);
    half_plane hp = {1.0, 0.5, 2.0};
    float p[3] = {0.3f, -0.2f, 0}, n[3] = {0, 0, 1}, e[3], again[3];
    icg_error err;
    assert_false(icg_cache_lookup(c, 1, p, n, e));
    assert_int_equal(icg_cache_compute(c, 1, p, n, 1.0f, half_plane_trace, &hp, &rng, e, &err), ICG_OK);
    assert_true(icg_cache_lookup(c, 1, p, n, again));
    assert_memory_equal(e, again, sizeof e);
    assert_false(icg_cache_lookup(c, 0, p, n, again)); /* levels are separate */
    icg_level_stats s = icg_cache_level_stats(c, 1);
    assert_int_equal(s.hits, 1);
    assert_int_equal(s.misses, 1);
    icg_cache_free(c);
}

typedef struct {
    const icg_record **found;
    int count;
    const float *pos, *normal;
    float a;
} collect_ctx;

static void collect(void *arg, const icg_record *rec)
{
    collect_ctx *c = arg;
    if (icg_record_usable(rec, c->pos, c->normal, c->a))
        c->found[c->count++] = rec;
}

static int compare_pointers(const void *a, const void *b)
{
    uintptr_t x = (uintptr_t) * (const icg_record *const *)a, y = (uintptr_t) * (const icg_record *const *)b;
    return x < y ? -1 : x > y;
}

static void octree_finds_the_same_usable_records_as_an_exhaustive_search(void **state)
{
    (void)state;
    const int count = 20000, queries = 2000;
    const float a = 0.3f;
    icg_cache *c = new_cache(1, a, 16, 0);
    icg_rng rng;
    icg_rng_seed(&rng, 4, 1);
    icg_error err;
    for (int i = 0; i < count; i++) {
        /* radii over three decades, so records live at many depths */
        icg_record r = grey_record(20 * icg_rng_float(&rng) - 10, 20 * icg_rng_float(&rng) - 10,
                                   20 * icg_rng_float(&rng) - 10, 0.01f * powf(1000, icg_rng_float(&rng)));
        r.normal[0] = 0.3f * (icg_rng_float(&rng) - 0.5f);
        float l = sqrtf(r.normal[0] * r.normal[0] + 1);
        r.normal[0] /= l, r.normal[2] /= l;
        icg_record_make_round(&r, r.radius[0]); /* an axis in the tilted tangent plane */
        assert_int_equal(icg_cache_insert(c, &r, &err), ICG_OK);
    }
    const icg_record **tree = malloc(sizeof *tree * count), **all = malloc(sizeof *all * count);
    int total = 0;
    for (int q = 0; q < queries; q++) {
        float p[3] = {20 * icg_rng_float(&rng) - 10, 20 * icg_rng_float(&rng) - 10, 20 * icg_rng_float(&rng) - 10};
        float n[3] = {0, 0, 1};
        collect_ctx t = {tree, 0, p, n, a};
        icg_octree_visit(&c->levels[0], p, collect, &t);
        int m = 0;
        for (size_t i = 0; i < icg_cache_count(c); i++)
            if (icg_record_usable(icg_cache_record(c, i), p, n, a))
                all[m++] = icg_cache_record(c, i);
        assert_int_equal(t.count, m);
        qsort(tree, (size_t)t.count, sizeof *tree, compare_pointers);
        qsort(all, (size_t)m, sizeof *all, compare_pointers);
        assert_memory_equal(tree, all, sizeof *tree * (size_t)m);
        total += m;
    }
    assert_true(total > queries); /* the test looked at many records, not none */
    free(tree);
    free(all);
    icg_cache_free(c);
}

static void cache_refuses_records_of_levels_it_does_not_have(void **state)
{
    (void)state;
    icg_cache *c = new_cache(2, 0.1f, 16, 0);
    icg_record r = grey_record(0, 0, 0, 1);
    r.level = 2;
    icg_error err;
    assert_int_equal(icg_cache_insert(c, &r, &err), ICG_ERR_INPUT);
    r.level = 1;
    icg_record_make_round(&r, NAN);
    assert_int_equal(icg_cache_insert(c, &r, &err), ICG_ERR_INPUT);
    assert_int_equal(icg_cache_count(c), 0);
    icg_cache_free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(distance_is_measured_in_units_of_the_ellipse),
        cmocka_unit_test(weight_is_radiance_s_tent_within_the_ellipse_and_the_angle),
        cmocka_unit_test(extrapolation_follows_both_gradients_in_proportion),
        cmocka_unit_test(radii_are_held_to_radiance_s_limits),
        cmocka_unit_test(rotational_gradient_matches_the_analytic_environment),
        cmocka_unit_test(translational_gradient_matches_the_half_plane),
        cmocka_unit_test(hessian_ellipse_matches_the_half_plane),
        cmocka_unit_test(uniform_light_leaves_the_radii_unlimited),
        cmocka_unit_test(super_samples_do_not_bias_the_irradiance),
        cmocka_unit_test(new_radius_is_clamped_by_its_neighbours),
        cmocka_unit_test(record_computed_at_a_point_is_returned_exactly_there),
        cmocka_unit_test(octree_finds_the_same_usable_records_as_an_exhaustive_search),
        cmocka_unit_test(cache_refuses_records_of_levels_it_does_not_have),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
