/* The built-in scene generators on hand-checked properties: genbox's faces
 * face outward and -i turns them inward (flat, bevelled and meshed boxes),
 * a genrev torus is closed, gensurf follows the right-hand rule, genworm's
 * cones touch its spheres, bad expressions are refused with their place,
 * the box spans its size, time zones set the meridian, the sun is down at
 * night, bad arguments are refused with a message and leave the buffer as it
 * was, huge counts and NaN are refused, the buffer grows and appends. */
#include <ctype.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "gen/gen.h"
#include "scratch_dir.h"

/* Runs a generator from one string of words; returns its status. */
static icg_status run_in(const char *words, const char *in_dir, icg_gen_text *out, icg_error *err)
{
    char buf[1024];
    const char *argv[64];
    int argc = 0;
    snprintf(buf, sizeof buf, "%s", words);
    for (char *w = strtok(buf, " "); w && argc < 64; w = strtok(NULL, " "))
        argv[argc++] = w;
    icg_error_clear(err);
    return icg_gen_run(argc, argv, in_dir, out, err);
}

static icg_gen_text run_ok(const char *words)
{
    icg_gen_text out = {0};
    icg_error err;
    icg_status st = run_in(words, NULL, &out, &err);
    if (st != ICG_OK)
        fail_msg("%s: %s", words, err.message);
    return out;
}

typedef struct {
    int polygons;
    int outward, inward;
    double lo[3], hi[3];
} polygon_stats;

/* Reads every polygon of the text and tells whether its normal (Newell's,
 * from the vertex order) points away from the point c or towards it. */
static polygon_stats polygons(const char *text, const double c[3])
{
    polygon_stats s = {0, 0, 0, {INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    const char *p = text;
    while ((p = strstr(p, " polygon "))) {
        p = strchr(p, '\n');
        int n0, n1, n3;
        int used;
        if (sscanf(p, " %d %d %d%n", &n0, &n1, &n3, &used) != 3)
            fail_msg("polygon without its counts");
        p += used;
        int nv = n3 / 3;
        double v[64][3], centre[3] = {0, 0, 0}, nrm[3] = {0, 0, 0};
        assert_true(nv >= 3 && nv <= 64);
        for (int k = 0; k < nv; k++) {
            for (int i = 0; i < 3; i++) {
                if (sscanf(p, " %lf%n", &v[k][i], &used) != 1)
                    fail_msg("polygon vertex missing");
                p += used;
                centre[i] += v[k][i] / nv;
                s.lo[i] = fmin(s.lo[i], v[k][i]);
                s.hi[i] = fmax(s.hi[i], v[k][i]);
            }
        }
        for (int k = 0; k < nv; k++) {
            const double *a = v[k], *b = v[(k + 1) % nv];
            nrm[0] += (a[1] - b[1]) * (a[2] + b[2]);
            nrm[1] += (a[2] - b[2]) * (a[0] + b[0]);
            nrm[2] += (a[0] - b[0]) * (a[1] + b[1]);
        }
        double d = 0;
        for (int i = 0; i < 3; i++)
            d += nrm[i] * (centre[i] - c[i]);
        s.polygons++;
        if (d > 0)
            s.outward++;
        else if (d < 0)
            s.inward++;
    }
    return s;
}

static void box_faces_point(const char *words, bool outward, int expect_polygons)
{
    const double centre[3] = {0.5, 1, 1.5};
    icg_gen_text out = run_ok(words);
    polygon_stats s = polygons(out.text, centre);
    if (expect_polygons)
        assert_int_equal(s.polygons, expect_polygons);
    assert_true(s.polygons > 0);
    assert_int_equal(outward ? s.outward : s.inward, s.polygons);
    icg_gen_text_free(&out);
}

static void genbox_faces_face_outward(void **state)
{
    (void)state;
    box_faces_point("genbox m b 1 2 3", true, 6);
    box_faces_point("genbox m b 1 2 3 -b .1", true, 6 + 12 + 8);
    box_faces_point("genbox m b 1 2 3 -r .1", true, 6); /* plus cylinders and spheres */
    box_faces_point("genbox m b 1 2 3 -r .1 -n 4", true, 0);
}

static void genbox_i_turns_every_face_inward(void **state)
{
    (void)state;
    box_faces_point("genbox m b 1 2 3 -i", false, 6);
    box_faces_point("genbox m b 1 2 3 -i -b .1", false, 6 + 12 + 8);
    box_faces_point("genbox m b 1 2 3 -i -r .1", false, 0);
}

static void genbox_spans_its_size_from_the_origin(void **state)
{
    (void)state;
    const double c[3] = {0, 0, 0};
    icg_gen_text out = run_ok("genbox wall_mat end_wall .2 5.2 3.2");
    polygon_stats s = polygons(out.text, c);
    const double size[3] = {.2, 5.2, 3.2};
    for (int i = 0; i < 3; i++) {
        assert_float_equal(s.lo[i], 0, 1e-12);
        assert_float_equal(s.hi[i], size[i], 1e-12);
    }
    assert_non_null(strstr(out.text, "\nwall_mat polygon end_wall.1540\n"));
    icg_gen_text_free(&out);
}

static void bad_arguments_are_refused_with_a_message_naming_the_generator(void **state)
{
    (void)state;
    static const struct {
        const char *words, *message;
    } bad[] = {
        {"genbox m n 1 2", "genbox: needs"},
        {"genbox m n 1 -2 3", "ysize must be above 0"},
        {"genbox m n 1 2 3 -r", "-r needs a value"},
        {"genbox m n 1 2 3 -b nan", "must be a finite number"},
        {"genbox m n 1 2 3 -x", "unknown option"},
        {"genprism m n 3 0 0 1 0", "3 points need 6 coordinates"},
        {"genprism m n 3 0 0 1 0 0 1 -l 0 0 0", "illegal extrusion vector"},
        {"genprism m n 4 0 0 1 0 1 0 0 1 -r .1", "degenerate side"},
        {"genblinds m n .1 1 2 5", "genblinds: needs"},
        {"genblinds m n .1 1 2 5 30 -r .01", "cannot bend"},
        {"gensky 0 1 12", "bad month"},
        {"gensky 3 21 12QQQ", "unknown time zone"},
        {"gensky 3 21 12 -y", "-y needs a value"},
        {"gendaylit 3 21 12", "needs the sky"},
        {"gendaylit 3 21 12 -P 2", "-P needs a value"},
        {"gendaylit 3 21 12 -W 1 1 -O 7", "wrong output specification"},
        {"xform -rz 90", "not a generator"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        icg_gen_text out = {0};
        icg_error err;
        icg_status st = run_in(bad[k].words, NULL, &out, &err);
        if (st != ICG_ERR_INPUT)
            fail_msg("%s: status %d, expected ICG_ERR_INPUT", bad[k].words, st);
        if (!strstr(err.message, bad[k].message))
            fail_msg("%s: message '%s' lacks '%s'", bad[k].words, err.message, bad[k].message);
        assert_int_equal(out.len, 0);
        icg_gen_text_free(&out);
    }
}

static void an_error_leaves_the_buffer_as_it_was(void **state)
{
    (void)state;
    icg_gen_text out = run_ok("genbox m a 1 1 1");
    size_t len = out.len;
    char *before = strdup(out.text);
    icg_error err;
    /* refused before printing: the earlier text stays, nothing is added */
    assert_int_equal(run_in("genprism m p 3 0 0 1 0 0 1 -r .1 -l 0 0 .05", NULL, &out, &err), ICG_ERR_INPUT);
    assert_int_equal(out.len, len);
    assert_string_equal(out.text, before);
    /* refused halfway through its output (the heights overflow only from the
     * second slat on): the half-made blind is taken out again */
    assert_int_equal(run_in("genblinds m b .1 1 1e308 3 0", NULL, &out, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "too large"));
    assert_int_equal(out.len, len);
    assert_string_equal(out.text, before);
    free(before);
    icg_gen_text_free(&out);
}

static void huge_counts_and_non_numbers_are_refused_not_attempted(void **state)
{
    (void)state;
    static const char *const bad[] = {
        "genbox m n 1 2 3 -r .1 -n 2147483647",
        "genbox m n 1 2 3 -r .1 -n 99999999999999999999",
        "genblinds m n .1 1 2 2000000000 30",
        "genprism m n 999999999999 0 0 1 0 0 1",
        "genprism m n 2000000 0 0 1 0 0 1",
        "genbox m n inf 1 1",
        "genbox m n 1e999 1 1",
        "gensky -ang nan 0",
        "gensky 3 21 99999999999999999999",
        "gensky 3 21 12 -y 100000",
        "gendaylit 3 21 12 -W nan 1",
        "gendaylit 3 21 12 -W 1 1 -a 1e300",
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        icg_gen_text out = {0};
        icg_error err;
        if (run_in(bad[k], NULL, &out, &err) != ICG_ERR_INPUT)
            fail_msg("%s was not refused", bad[k]);
        assert_true(strlen(err.message) > 10);
        icg_gen_text_free(&out);
    }
}

static void runs_append_and_the_buffer_grows(void **state)
{
    (void)state;
    icg_gen_text out = {0};
    icg_error err;
    assert_int_equal(run_in("genbox m first 1 1 1", NULL, &out, &err), ICG_OK);
    size_t first = out.len;
    assert_int_equal(run_in("genbox m second 1 1 1 -r .2 -n 64", NULL, &out, &err), ICG_OK);
    assert_true(out.len > 100 * first); /* 6 + 12 x 64 + 8 x 4^6 polygons */
    assert_true(out.cap > out.len);
    assert_int_equal(strlen(out.text), out.len);
    assert_non_null(strstr(out.text, "m polygon first.1540"));
    assert_non_null(strstr(out.text, "m polygon second.1\n"));
    assert_true(strstr(out.text, "first.1540") < strstr(out.text, "second.1\n"));
    icg_gen_text_free(&out);
    assert_null(out.text);
    assert_int_equal(out.len, 0);
    icg_gen_text_free(&out); /* twice is harmless */
}

static void genprism_reads_its_point_file_from_the_given_folder(void **state)
{
    (void)state;
    assert_int_equal(scratch_make("gen"), 0);
    char path[512];
    snprintf(path, sizeof path, "%s/outline.pts", dir);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs("0 0\n1 0\n1 1\n0 1\n", fp);
    fclose(fp);
    icg_gen_text out = {0}, args = run_ok("genprism m p 4 0 0 1 0 1 1 0 1");
    icg_error err;
    assert_int_equal(run_in("genprism m p outline.pts", dir, &out, &err), ICG_OK);
    /* the same primitives as from the arguments, past the header line */
    assert_string_equal(strchr(out.text, '\n'), strchr(args.text, '\n'));
    icg_gen_text_free(&out);
    assert_int_equal(run_in("genprism m p missing.pts", dir, &out, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "missing.pts"));
    icg_gen_text_free(&args);
    scratch_remove();
}

/* The text after the comment lines. */
static const char *body(const char *text)
{
    while (*text == '#' || *text == '\n') {
        const char *nl = strchr(text, '\n');
        if (!nl)
            return "";
        text = nl + 1;
    }
    return text;
}

static void gensky_time_zone_sets_the_meridian_and_overrides_m(void **state)
{
    (void)state;
    icg_gen_text a = run_ok("gensky 6 21 14EDT -a 40 -o 74");
    icg_gen_text b = run_ok("gensky 6 21 14 -a 40 -o 74 -m 60");
    icg_gen_text c = run_ok("gensky 6 21 14EDT -a 40 -o 74 -m 120");
    icg_gen_text d = run_ok("gensky 6 21 14 -a 40 -o 74 -m 75");
    assert_string_equal(body(a.text), body(b.text));
    assert_string_equal(body(a.text), body(c.text));
    assert_string_not_equal(body(a.text), body(d.text)); /* an hour of daylight saving */
    icg_gen_text_free(&a), icg_gen_text_free(&b), icg_gen_text_free(&c), icg_gen_text_free(&d);
}

static void gensky_noon_sun_is_high_and_its_direction_a_unit_vector(void **state)
{
    (void)state;
    icg_gen_text t = run_ok("gensky 6 21 +12 -a 40");
    const char *s = strstr(t.text, "solar source sun\n0\n0\n4 ");
    assert_non_null(s);
    double x, y, z, angle;
    assert_int_equal(sscanf(s + strlen("solar source sun\n0\n0\n4 "), "%lf %lf %lf %lf", &x, &y, &z, &angle), 4);
    assert_float_equal(x * x + y * y + z * z, 1, 1e-5);
    assert_float_equal(asin(z) * 180 / 3.14159265358979, 90 - 40 + 23.45, 0.2); /* solstice noon */
    assert_float_equal(angle, 0.5, 0);
    icg_gen_text_free(&t);
}

static void gendaylit_prints_the_error_sky_when_the_sun_is_down(void **state)
{
    (void)state;
    icg_gen_text t = run_ok("gendaylit 1 15 2 -a 40 -o 100 -m 105 -W 100 50");
    assert_null(strstr(t.text, "light solar"));
    assert_non_null(strstr(t.text, "\n10 0.00 0.00  0.000 0.000 0.000 0.000 0.000 "));
    assert_non_null(strstr(t.text, "warning: sun altitude below zero"));
    icg_gen_text_free(&t);
    t = run_ok("gendaylit 1 15 2 -a 40 -o 100 -m 105 -W 100 50 -w");
    assert_null(strstr(t.text, "warning"));
    icg_gen_text_free(&t);
}

static void genblinds_makes_one_polygon_per_facet_of_every_slat(void **state)
{
    (void)state;
    icg_gen_text flat = run_ok("genblinds m b .1 1 2 7 30");
    const double c[3] = {0, 0, 0};
    assert_int_equal(polygons(flat.text, c).polygons, 7);
    icg_gen_text curved = run_ok("genblinds m b .1 1 2 7 30 -r .1");
    /* a depth equal to the radius spans 60 degrees: 20 facets of 3 */
    assert_int_equal(polygons(curved.text, c).polygons, 7 * 20);
    assert_non_null(strstr(curved.text, "m polygon b.7.19\n"));
    icg_gen_text_free(&flat), icg_gen_text_free(&curved);
}

/* The pieces of a genrev profile as (z0, r0) -> (z1, r1), in order. */
typedef struct {
    int count, cones, cups, cylinders, tubes, rings, texfuncs;
    double z0[64], r0[64], z1[64], r1[64];
    char modifier[64][16];
} rev_pieces;

static rev_pieces rev_profile(const char *text)
{
    rev_pieces r;
    memset(&r, 0, sizeof r);
    for (const char *p = text; (p = strchr(p, '\n')); ) {
        p++;
        char mod[16], type[16], name[64];
        int used;
        /* a primitive's first line starts with its modifier's name */
        if (!isalpha((unsigned char)*p) || sscanf(p, "%15s %15s %63s%n", mod, type, name, &used) != 3)
            continue;
        if (!strcmp(type, "texfunc")) {
            r.texfuncs++;
            continue;
        }
        const char *q = p + used;
        double a[8];
        int n, k = r.count;
        if (k >= 64)
            fail_msg("too many pieces");
        assert_int_equal(sscanf(q, " 0 0 %d%n", &n, &used), 1);
        q += used;
        for (int i = 0; i < n; i++) {
            assert_int_equal(sscanf(q, " %lf%n", &a[i], &used), 1);
            q += used;
        }
        snprintf(r.modifier[k], sizeof r.modifier[k], "%s", mod);
        if (!strcmp(type, "ring")) {
            assert_int_equal(n, 8);
            r.z0[k] = r.z1[k] = a[2], r.r0[k] = a[6], r.r1[k] = a[7];
            r.rings++;
        } else if (n == 7) {
            r.z0[k] = a[2], r.z1[k] = a[5], r.r0[k] = r.r1[k] = a[6];
            r.cylinders += !strcmp(type, "cylinder");
            r.tubes += !strcmp(type, "tube");
        } else {
            assert_int_equal(n, 8);
            r.z0[k] = a[2], r.z1[k] = a[5], r.r0[k] = a[6], r.r1[k] = a[7];
            r.cones += !strcmp(type, "cone");
            r.cups += !strcmp(type, "cup");
        }
        r.count++;
    }
    return r;
}

static void genrev_torus_is_closed_and_faces_out(void **state)
{
    (void)state;
    icg_gen_text t = run_ok("genrev striped torus sin(2*PI*t) 2+cos(2*PI*t) 32");
    rev_pieces r = rev_profile(t.text);
    assert_int_equal(r.count, 32);
    assert_int_equal(r.texfuncs, 0);
    /* each piece starts where the last ended, and the last ends at the first's start */
    for (int k = 0; k < r.count; k++) {
        int next = (k + 1) % r.count;
        assert_float_equal(r.z1[k], r.z0[next], 1e-9);
        assert_float_equal(r.r1[k], r.r0[next], 1e-9);
        assert_string_equal(r.modifier[k], "striped");
    }
    /* z rises on the outer half (cones, normal outward) and falls on the
       inner half (cups, normal inward): both face away from the tube's core */
    assert_int_equal(r.cones + r.cups, 32);
    assert_true(r.cones > 0 && r.cups > 0);
    for (int k = 0; k < r.count; k++) {
        double rmid = (r.r0[k] + r.r1[k]) / 2;
        if (r.z1[k] > r.z0[k])
            assert_true(rmid > 2 - 1e-9);
        else
            assert_true(rmid < 2 + 1e-9);
    }
    icg_gen_text_free(&t);
    /* -s: a Phong texfunc before every piece, which takes it as modifier */
    t = run_ok("genrev striped torus sin(2*PI*t) 2+cos(2*PI*t) 32 -s");
    r = rev_profile(t.text);
    assert_int_equal(r.count, 32);
    assert_int_equal(r.texfuncs, 32);
    assert_string_equal(r.modifier[5], "Phong");
    assert_non_null(strstr(t.text, "\nstriped texfunc Phong\n4 rev_dx rev_dy rev_dz rev.cal\n0\n4\n"));
    icg_gen_text_free(&t);
}

static void genrev_pieces_take_the_shape_of_the_profile(void **state)
{
    (void)state;
    icg_gen_text t = run_ok("genrev m n 0 1-t 4 -e k=2");
    rev_pieces r = rev_profile(t.text);
    assert_int_equal(r.rings, 4); /* a disc: z fixed, r falls */
    icg_gen_text_free(&t);
    t = run_ok("genrev m n 1-t 1 2*3");
    r = rev_profile(t.text);
    assert_int_equal(r.tubes, 6); /* nseg is an expression; z falls: facing in */
    icg_gen_text_free(&t);
    t = run_ok("genrev m n if(t-.5,.5,t) 1 4");
    r = rev_profile(t.text);
    assert_int_equal(r.count, 2); /* the pieces with no extent are left out */
    assert_non_null(strstr(t.text, "m cylinder n.2\n"));
    assert_null(strstr(t.text, "n.3"));
    icg_gen_text_free(&t);
}

static void gensurf_plane_faces_as_the_right_hand_rule_says(void **state)
{
    (void)state;
    const double below[3] = {0.5, 0.5, -1};
    icg_gen_text t = run_ok("gensurf m p s t 0 3 2");
    polygon_stats p = polygons(t.text, below);
    assert_int_equal(p.polygons, 6); /* flat: one quadrilateral per cell */
    assert_int_equal(p.outward, 6);  /* ds x dt = x x y = +z */
    assert_float_equal(p.lo[0], 0, 1e-12);
    assert_float_equal(p.hi[1], 1, 1e-12);
    icg_gen_text_free(&t);
    t = run_ok("gensurf m p s t 0 3 2 -i");
    assert_int_equal(polygons(t.text, below).inward, 6);
    icg_gen_text_free(&t);
    /* swapping s and t swaps the side */
    t = run_ok("gensurf m p t s 0 3 2");
    assert_int_equal(polygons(t.text, below).inward, 6);
    icg_gen_text_free(&t);
    /* a curved surface: two triangles per cell, all facing up */
    t = run_ok("gensurf m p s t s*t 4 4");
    p = polygons(t.text, below);
    assert_true(p.polygons > 16);
    assert_int_equal(p.outward, p.polygons);
    icg_gen_text_free(&t);
    /* valid(s,t) <= 0 leaves points out */
    t = run_ok("gensurf m p s t 0 4 4 -e valid(s,t)=s-.3");
    assert_true(polygons(t.text, below).polygons < 16);
    icg_gen_text_free(&t);
    /* -s: a texfunc Phong with surf.cal before each polygon */
    t = run_ok("gensurf m p s t s*t 2 2 -s");
    assert_non_null(strstr(t.text, "\nm texfunc Phong\n4 surf_dx surf_dy surf_dz surf.cal\n0\n13\t2\n"));
    assert_non_null(strstr(t.text, "\nPhong polygon p.1\n"));
    icg_gen_text_free(&t);
}

static void gensurf_reads_heights_and_triplets_from_the_given_folder(void **state)
{
    (void)state;
    assert_int_equal(scratch_make("gensurf"), 0);
    char path[512];
    snprintf(path, sizeof path, "%s/h.dat", dir);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs("0 0 0\n0 0 0\n", fp); /* 3 x 2 heights: m = 2, n = 1 */
    fclose(fp);
    snprintf(path, sizeof path, "%s/p.dat", dir);
    fp = fopen(path, "w");
    assert_non_null(fp);
    fputs("0 0 0  1 0 0\n0 1 0  1 1 0\n", fp); /* 2 x 2 triplets: m = n = 1 */
    fclose(fp);
    icg_gen_text a = {0}, b = {0}, c = run_ok("gensurf m p s t 0 2 1"), e = run_ok("gensurf m p s t 0 1 1");
    icg_error err;
    assert_int_equal(run_in("gensurf m p s t h.dat 2 1", dir, &a, &err), ICG_OK);
    assert_string_equal(strchr(a.text, '\n'), strchr(c.text, '\n'));
    assert_int_equal(run_in("gensurf m p p.dat p.dat p.dat 1 1", dir, &b, &err), ICG_OK);
    assert_string_equal(strchr(b.text, '\n'), strchr(e.text, '\n'));
    icg_gen_text_free(&a);
    /* the wrong count of values */
    assert_int_equal(run_in("gensurf m p s t h.dat 3 3", dir, &a, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "bad number of data points"));
    assert_int_equal(a.len, 0);
    icg_gen_text_free(&a), icg_gen_text_free(&b), icg_gen_text_free(&c), icg_gen_text_free(&e);
    scratch_remove();
}

static void genworm_cones_touch_their_spheres(void **state)
{
    (void)state;
    icg_gen_text t = run_ok("genworm m w t t*t 0 .05+.2*t 5");
    int spheres = 0, cones = 0;
    double c[8][4];
    for (const char *p = t.text; (p = strstr(p, " sphere w.s")); p++) {
        const char *q = strstr(p, "\n4 ");
        assert_non_null(q);
        assert_int_equal(sscanf(q + 3, "%lf %lf %lf %lf", &c[spheres][0], &c[spheres][1], &c[spheres][2],
                                &c[spheres][3]), 4);
        spheres++;
    }
    assert_int_equal(spheres, 6);
    for (const char *p = t.text; (p = strstr(p, " cone w.c")); p++) {
        int k = atoi(p + strlen(" cone w.c"));
        assert_true(k >= 1 && k <= 5);
        const char *q = strstr(p, "\n8\n");
        double a[8];
        assert_int_equal(sscanf(q + 3, "%lf %lf %lf %lf %lf %lf %lf %lf", &a[0], &a[1], &a[2], &a[3], &a[4], &a[5],
                                &a[6], &a[7]), 8);
        /* each end circle lies on the sphere at that end */
        for (int e = 0; e < 2; e++) {
            const double *s = c[k - 1 + e];
            double d2 = 0;
            for (int i = 0; i < 3; i++)
                d2 += (a[3 * e + i] - s[i]) * (a[3 * e + i] - s[i]);
            assert_float_equal(d2 + a[6 + e] * a[6 + e], s[3] * s[3], 1e-9);
        }
        cones++;
    }
    assert_int_equal(cones, 5);
    icg_gen_text_free(&t);
    t = run_ok("genworm m w t 0 0 .1 3");
    assert_non_null(strstr(t.text, "m cylinder w.c3\n"));
    icg_gen_text_free(&t);
}

static void function_generators_refuse_bad_expressions_with_the_place(void **state)
{
    (void)state;
    static const struct {
        const char *words, *message;
    } bad[] = {
        {"genrev m n sin(t 1 4", "genrev: z(t):1: expected ')'"},
        {"genrev m n t 1 4 -e a=(", "genrev: -e (argument 7):1: "},
        {"genrev m n bar 1 4", "undefined name 'bar'"},
        {"genrev m n t 1 4 -f no_such_file.cal", "cannot find function file 'no_such_file.cal'"},
        {"genrev m n t sqrt(-1-t) 4", "genrev: evaluating r(t) at t = 0 hit a domain"},
        {"genrev m n t 1 1e300", "the number of segments '1e300'"},
        {"genrev m n t 1 1/0", "genrev: nseg"},
        {"genrev m n t 1 nan", "undefined name 'nan'"},
        {"genrev m n t 1 2147483647", "from 1 to 1000000"},
        {"genworm m w t 0 0 .1 -1", "genworm: the number of segments"},
        {"genworm m w t 0 0 .1 4 -x", "genworm: unknown option"},
        {"gensurf m s s t 0 1 1 -o", "gensurf: -o writes a Wavefront"},
        {"gensurf m s s t - 1 1", "standard input"},
        {"gensurf m s s t 0 100000 100000", "more than 250000"},
        {"gensurf m s s t 1/(s-t) 2 2", "gensurf: evaluating z(s,t) at s = 0, t = 0"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        icg_gen_text out = {0};
        icg_error err;
        icg_status st = run_in(bad[k].words, NULL, &out, &err);
        if (st != ICG_ERR_INPUT)
            fail_msg("%s: status %d, expected ICG_ERR_INPUT (%s)", bad[k].words, st, err.message);
        if (!strstr(err.message, bad[k].message))
            fail_msg("%s: message '%s' lacks '%s'", bad[k].words, err.message, bad[k].message);
        assert_int_equal(out.len, 0);
        icg_gen_text_free(&out);
    }
}

static void known_names_are_the_eight_generators(void **state)
{
    (void)state;
    assert_true(icg_gen_known("genbox"));
    assert_true(icg_gen_known("gendaylit"));
    assert_true(icg_gen_known("/usr/local/bin/gensky"));
    assert_true(icg_gen_known("genrev"));
    assert_true(icg_gen_known("genworm"));
    assert_true(icg_gen_known("gensurf"));
    assert_false(icg_gen_known("xform"));
    assert_false(icg_gen_known("genbeads"));
    assert_false(icg_gen_known(""));
    assert_false(icg_gen_known(NULL));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(genbox_faces_face_outward),
        cmocka_unit_test(genbox_i_turns_every_face_inward),
        cmocka_unit_test(genbox_spans_its_size_from_the_origin),
        cmocka_unit_test(bad_arguments_are_refused_with_a_message_naming_the_generator),
        cmocka_unit_test(an_error_leaves_the_buffer_as_it_was),
        cmocka_unit_test(huge_counts_and_non_numbers_are_refused_not_attempted),
        cmocka_unit_test(runs_append_and_the_buffer_grows),
        cmocka_unit_test(genprism_reads_its_point_file_from_the_given_folder),
        cmocka_unit_test(gensky_time_zone_sets_the_meridian_and_overrides_m),
        cmocka_unit_test(gensky_noon_sun_is_high_and_its_direction_a_unit_vector),
        cmocka_unit_test(gendaylit_prints_the_error_sky_when_the_sun_is_down),
        cmocka_unit_test(genblinds_makes_one_polygon_per_facet_of_every_slat),
        cmocka_unit_test(genrev_torus_is_closed_and_faces_out),
        cmocka_unit_test(genrev_pieces_take_the_shape_of_the_profile),
        cmocka_unit_test(gensurf_plane_faces_as_the_right_hand_rule_says),
        cmocka_unit_test(gensurf_reads_heights_and_triplets_from_the_given_folder),
        cmocka_unit_test(genworm_cones_touch_their_spheres),
        cmocka_unit_test(function_generators_refuse_bad_expressions_with_the_place),
        cmocka_unit_test(known_names_are_the_eight_generators),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
