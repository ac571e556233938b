/* The readers of Radiance's binary scene files (src/radfile) on files made
 * by Radiance 6.0 and kept in tests/data/radfile: tiny.octf (oconv -f
 * tiny.rad) gives every primitive of tiny.rad, in order, with its arguments;
 * unfrozen.oct (oconv without -f) is refused naming tiny.rad; tiny.rtm
 * (obj2mesh -a tiny_mats.rad tiny.obj) gives tiny.obj's geometry, normals,
 * (u,v) and materials; /work/shared/radiance-tests' porsche.octf and
 * woman.rtm when present; and every truncation, corrupted bytes and absurd
 * counts fail with a message naming the file instead of crashing. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "radfile/radfile.h"
#include "scratch_dir.h"

#define SHARED "/work/shared/radiance-tests/"

static char data_dir[512];

static const char *data(const char *name)
{
    static char path[4][700];
    static int k;
    k = (k + 1) % 4;
    snprintf(path[k], sizeof path[k], "%s/%s", data_dir, name);
    return path[k];
}

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        fail_msg("cannot open %s", path);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc((size_t)n + 1);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
    buf[n] = '\0';
    fclose(f);
    *len = (size_t)n;
    return buf;
}

static void spill(const char *path, const void *bytes, size_t len)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(bytes, 1, len, f), len);
    fclose(f);
}

/* The words of a Radiance text: blanks separate, "..." quotes, # comments. */
typedef struct {
    char *w[512];
    int n;
} words;

static void split(char *text, words *t)
{
    t->n = 0;
    char *p = text;
    while (*p) {
        while (*p == ' ' || *p == '\t' || *p == '\n')
            p++;
        if (*p == '#') {
            p += strcspn(p, "\n");
            continue;
        }
        if (!*p)
            break;
        assert_true(t->n < 512);
        if (*p == '"') {
            t->w[t->n++] = ++p;
            p += strcspn(p, "\"");
        } else {
            t->w[t->n++] = p;
            p += strcspn(p, " \t\n");
        }
        if (*p)
            *p++ = '\0';
    }
}

static int same_real(double a, double b)
{
    return fabs(a - b) <= 1e-8 * fmax(1.0, fmax(fabs(a), fabs(b)));
}

/* Every primitive of the text, in order, against what the octree gave. */
static void check_against_text(const icg_octree_scene *s, const char *rad)
{
    size_t len;
    char *text = slurp(rad, &len);
    words t;
    split(text, &t);
    int i = 0;
    size_t k = 0;
    while (i < t.n) {
        assert_true(k < s->prim_count);
        const icg_octree_prim *p = &s->prims[k];
        assert_string_equal(p->type, t.w[i + 1]);
        assert_string_equal(p->name, t.w[i + 2]);
        if (!strcmp(t.w[i + 1], "alias")) {
            assert_string_equal(p->modifier, t.w[i]);
            assert_int_equal(p->nstr, 1);
            assert_string_equal(p->strs[0], t.w[i + 3]);
            assert_int_equal(p->nint + p->nreal, 0);
            i += 4;
            k++;
            continue;
        }
        assert_string_equal(p->modifier, t.w[i]);
        i += 3;
        int ns = atoi(t.w[i++]);
        assert_int_equal(p->nstr, ns);
        for (int j = 0; j < ns; j++)
            assert_string_equal(p->strs[j], t.w[i++]);
        assert_int_equal(p->nint, atoi(t.w[i++]));
        int nr = atoi(t.w[i++]);
        assert_int_equal(p->nreal, nr);
        for (int j = 0; j < nr; j++, i++)
            if (!same_real(p->reals[j], atof(t.w[i])))
                fail_msg("%s %s real %d: %.17g, the text says %s", p->type, p->name, j, p->reals[j], t.w[i]);
        k++;
    }
    assert_int_equal(k, s->prim_count);
    free(text);
}

static void tiny_octree_gives_every_primitive_of_its_text(void **state)
{
    (void)state;
    icg_octree_scene s;
    icg_error err;
    if (icg_octree_read(data("tiny.octf"), &s, &err) != ICG_OK)
        fail_msg("%s", err.message);
    assert_int_equal(s.prim_count, 23);
    check_against_text(&s, data("tiny.rad"));
    /* "green tile" uses the second red (green), by position */
    const icg_octree_prim *tile = &s.prims[15];
    assert_string_equal(tile->name, "green tile");
    assert_true(tile->modifier_index == 14);
    assert_true(same_real(s.prims[tile->modifier_index].reals[1], 0.9));
    assert_true(s.prims[6].modifier_index == 0);   /* floor: the first red */
    /* the cube holds the floor's corners */
    assert_true(s.size > 4);
    for (int i = 0; i < 3; i++) {
        assert_true(s.origin[i] <= -2 + 1e-9 || i == 2);
        assert_true(s.origin[i] + s.size >= 2);
    }
    assert_non_null(strstr(s.header, "oconv -f tiny.rad"));
    icg_octree_scene_free(&s);
    icg_octree_scene_free(&s);   /* a freed scene may be freed again */
}

static void octree_without_f_is_refused_naming_its_files(void **state)
{
    (void)state;
    icg_octree_scene s;
    icg_error err;
    assert_int_equal(icg_octree_read(data("unfrozen.oct"), &s, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "unfrozen.oct"));
    assert_non_null(strstr(err.message, "oconv -f"));
    assert_non_null(strstr(err.message, "(tiny.rad)"));
    assert_null(s.prims);
}

static void wrong_kinds_of_file_are_named(void **state)
{
    (void)state;
    icg_octree_scene s;
    icg_rtm m;
    icg_error err;
    assert_int_equal(icg_octree_read(data("tiny.rtm"), &s, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "Radiance_tmesh"));
    assert_int_equal(icg_rtm_read(data("tiny.octf"), &m, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "Radiance_octree"));
    assert_int_equal(icg_rtm_read(data("tiny.rad"), &m, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "#?"));
    /* a missing file is the user's mistake (exit status 2), as for every input */
    assert_int_equal(icg_octree_read(data("no such file"), &s, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "no such file"));
}

static int near(const double a[3], const double b[3])
{
    return fabs(a[0] - b[0]) < 1e-6 && fabs(a[1] - b[1]) < 1e-6 && fabs(a[2] - b[2]) < 1e-6;
}

static void tiny_mesh_gives_the_geometry_of_its_obj(void **state)
{
    (void)state;
    icg_rtm m;
    icg_error err;
    if (icg_rtm_read(data("tiny.rtm"), &m, &err) != ICG_OK)
        fail_msg("%s", err.message);
    /* tiny.obj's 9 vertices */
    static const double obj[9][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1},
                                     {1, 0, 1}, {1, 1, 1}, {0, 1, 1}, {0.5, 0.5, 1.5}};
    int used[9] = {0};
    for (size_t i = 0; i < m.vertex_count; i++) {
        int found = -1;
        for (int j = 0; j < 9; j++)
            if (near(m.pos[i], obj[j]))
                found = j;
        if (found < 0)
            fail_msg("vertex %zu (%g %g %g) is no vertex of tiny.obj", i, m.pos[i][0], m.pos[i][1], m.pos[i][2]);
        used[found] = 1;
        if (m.flags[i] & ICG_RTM_NORMAL) {
            const float *n = m.normal[i];
            assert_true(fabs(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] - 1) < 1e-5);
            assert_true(n[2] < -0.99f && n[1] == 0.0f);   /* (0 0 -1) or (.1 0 -.995) */
            assert_true(m.pos[i][2] < 1e-6);
        }
        if (m.flags[i] & ICG_RTM_UV) {   /* the y=0 face: (u,v) = (x,z) */
            assert_true(fabs(m.pos[i][1]) < 1e-6);
            assert_true(fabs(m.uv[i][0] - m.pos[i][0]) < 1e-6 && fabs(m.uv[i][1] - m.pos[i][2]) < 1e-6);
        }
    }
    for (int j = 0; j < 9; j++)
        assert_true(used[j]);
    assert_int_equal(m.triangle_count, 14);   /* 5 quads and 4 triangles */
    assert_int_equal(m.material_count, 2);
    assert_string_equal(m.materials[0].name, "red");
    assert_string_equal(m.materials[1].name, "blue");
    assert_string_equal(m.materials[1].type, "metal");
    assert_true(same_real(m.materials[1].reals[3], 0.9));
    double area = 0;
    int red = 0, normals = 0;
    for (size_t t = 0; t < m.triangle_count; t++) {
        const icg_rtm_triangle *tr = &m.triangles[t];
        const double *a = m.pos[tr->v[0]], *b = m.pos[tr->v[1]], *c = m.pos[tr->v[2]];
        double u[3], v[3], x[3];
        for (int k = 0; k < 3; k++) {
            u[k] = b[k] - a[k];
            v[k] = c[k] - a[k];
        }
        x[0] = u[1] * v[2] - u[2] * v[1];
        x[1] = u[2] * v[0] - u[0] * v[2];
        x[2] = u[0] * v[1] - u[1] * v[0];
        area += 0.5 * sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        /* red: the bottom (z=0) and front (y=0) faces */
        int bottom = a[2] < 1e-6 && b[2] < 1e-6 && c[2] < 1e-6;
        int front = fabs(a[1]) < 1e-6 && fabs(b[1]) < 1e-6 && fabs(c[1]) < 1e-6;
        assert_int_equal(tr->material, bottom || front ? 0 : 1);
        red += tr->material == 0;
        normals += (m.flags[tr->v[0]] & m.flags[tr->v[1]] & m.flags[tr->v[2]] & ICG_RTM_NORMAL) != 0;
    }
    assert_int_equal(red, 4);
    assert_true(normals >= 1);
    /* 5 unit squares and 4 triangles of base 1 and slant height sqrt(.5) */
    assert_true(fabs(area - (5 + 4 * 0.5 * sqrt(0.5))) < 1e-6);
    size_t tris = 0, verts = 0;
    for (size_t p = 0; p < m.patch_count; p++) {
        assert_int_equal(m.patches[p].first_triangle, tris);
        assert_int_equal(m.patches[p].first_vertex, verts);
        tris += m.patches[p].triangle_count;
        verts += m.patches[p].vertex_count;
    }
    assert_int_equal(tris, m.triangle_count);
    assert_int_equal(verts, m.vertex_count);
    icg_rtm_free(&m);
    icg_rtm_free(&m);
}

static void porsche_octree_holds_its_materials_and_polygons(void **state)
{
    (void)state;
    if (access(SHARED "porsche.octf", R_OK) != 0)
        skip();
    icg_octree_scene s;
    icg_error err;
    if (icg_octree_read(SHARED "porsche.octf", &s, &err) != ICG_OK)
        fail_msg("%s", err.message);
    assert_int_equal(s.prim_count, 20445);
    size_t polygons = 0, texfuncs = 0;
    const icg_octree_prim *red = NULL;
    for (size_t i = 0; i < s.prim_count; i++) {
        polygons += !strcmp(s.prims[i].type, "polygon");
        texfuncs += !strcmp(s.prims[i].type, "texfunc");
        if (!strcmp(s.prims[i].name, "red_paint"))
            red = &s.prims[i];
    }
    assert_int_equal(polygons, 10413);
    assert_int_equal(texfuncs, 10020);
    assert_non_null(red);
    assert_string_equal(red->type, "plastic");
    assert_string_equal(red->modifier, "void");
    assert_int_equal(red->nreal, 5);
    static const double want[5] = {0.7, 0.05, 0.05, 0.05, 0};
    for (int i = 0; i < 5; i++)
        assert_true(same_real(red->reals[i], want[i]));
    assert_string_equal(s.prims[2].type, "mixfunc");
    assert_int_equal(s.prims[2].nstr, 4);
    assert_string_equal(s.prims[2].strs[2], "0.04+0.96*exp(-6*Rdot)");
    assert_true(fabs(s.size - 14.030247) < 1e-9);
    icg_octree_scene_free(&s);
}

static void woman_mesh_counts(void **state)
{
    (void)state;
    if (access(SHARED "woman.rtm", R_OK) != 0)
        skip();
    icg_rtm m;
    icg_error err;
    if (icg_rtm_read(SHARED "woman.rtm", &m, &err) != ICG_OK)
        fail_msg("%s", err.message);
    assert_int_equal(m.vertex_count, 26391);
    assert_int_equal(m.triangle_count, 49667);
    assert_int_equal(m.patch_count, 104);
    assert_int_equal(m.material_count, 21);
    for (size_t t = 0; t < m.triangle_count; t++)
        for (int k = 0; k < 3; k++)
            assert_true(m.triangles[t].v[k] < m.vertex_count);
    for (size_t i = 0; i < m.vertex_count; i++)
        for (int k = 0; k < 3; k++)
            assert_true(m.pos[i][k] >= m.origin[k] && m.pos[i][k] <= m.origin[k] + m.size);
    icg_rtm_free(&m);
}

/* Reads path as an octree or a mesh; returns the status, checking that a
 * failure names the file and leaves the output empty. */
static icg_status read_any(const char *path, int mesh)
{
    icg_error err;
    icg_status st;
    if (mesh) {
        icg_rtm m;
        st = icg_rtm_read(path, &m, &err);
        if (st != ICG_OK)
            assert_null(m.triangles);
        icg_rtm_free(&m);
    } else {
        icg_octree_scene s;
        st = icg_octree_read(path, &s, &err);
        if (st != ICG_OK)
            assert_null(s.prims);
        icg_octree_scene_free(&s);
    }
    if (st != ICG_OK && !strstr(err.message, path))
        fail_msg("the message does not name %s: %s", path, err.message);
    return st;
}

static void every_truncation_is_refused(void **state)
{
    (void)state;
    static const char *const files[] = {"tiny.octf", "tiny.rtm", "inner.octf"};
    char path[700];
    snprintf(path, sizeof path, "%s/cut", dir);
    for (int f = 0; f < 3; f++) {
        size_t len;
        char *bytes = slurp(data(files[f]), &len);
        int mesh = strstr(files[f], ".rtm") != NULL;
        for (size_t n = 0; n < len; n++) {
            spill(path, bytes, n);
            if (read_any(path, mesh) != ICG_ERR_INPUT)
                fail_msg("%s cut to %zu of %zu bytes was accepted", files[f], n, len);
        }
        free(bytes);
    }
}

static void corrupted_bytes_never_crash(void **state)
{
    (void)state;
    static const char *const files[] = {"tiny.octf", "tiny.rtm"};
    char path[700];
    snprintf(path, sizeof path, "%s/bad", dir);
    srand(7);
    for (int f = 0; f < 2; f++) {
        size_t len;
        char *bytes = slurp(data(files[f]), &len);
        char *copy = malloc(len);
        assert_non_null(copy);
        int mesh = f == 1;
        /* every byte set to 0xff, 0x80 and 0x00 in turn, then random noise */
        static const unsigned char vals[3] = {0xff, 0x80, 0x00};
        for (size_t i = 0; i < len; i++)
            for (int v = 0; v < 3; v++) {
                memcpy(copy, bytes, len);
                copy[i] = (char)vals[v];
                spill(path, copy, len);
                read_any(path, mesh);
            }
        for (int r = 0; r < 300; r++) {
            memcpy(copy, bytes, len);
            for (int k = 0; k < 4; k++)
                copy[(size_t)rand() % len] = (char)(rand() & 0xff);
            spill(path, copy, len);
            read_any(path, mesh);
        }
        free(copy);
        free(bytes);
    }
}

static void absurd_counts_are_refused(void **state)
{
    (void)state;
    char path[700];
    snprintf(path, sizeof path, "%s/absurd", dir);
    icg_error err;
    /* an octree claiming 2^31-1 objects: its tree's ids or the count check fail */
    static const char head[] = "#?RADIANCE\nFORMAT=Radiance_octree\n\n";
    unsigned char buf[256];
    size_t n = sizeof head - 1;
    memcpy(buf, head, n);
    buf[n++] = 0x01;
    buf[n++] = 0x1f;   /* 287 = 283 + 4 */
    memcpy(buf + n, "0\0" "0\0" "0\0" "1\0" "\0", 9);
    n += 9;
    buf[n++] = 0x7f; buf[n++] = 0xff; buf[n++] = 0xff; buf[n++] = 0xff;
    buf[n++] = 0;      /* an empty tree */
    spill(path, buf, n);
    icg_octree_scene s;
    assert_int_equal(icg_octree_read(path, &s, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "object count"));
    /* a tree nested deeper than the file could hold */
    size_t t = n - 5;
    buf[t++] = 0; buf[t++] = 0; buf[t++] = 0; buf[t++] = 1;
    for (int i = 0; i < 100; i++)
        buf[t++] = 2;
    spill(path, buf, t);
    assert_int_equal(icg_octree_read(path, &s, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "truncated"));
    /* a leaf of 2^31-1 objects */
    t = n - 1;
    buf[t++] = 1;
    buf[t++] = 0x7f; buf[t++] = 0xff; buf[t++] = 0xff; buf[t++] = 0xff;
    spill(path, buf, t);
    assert_int_equal(icg_octree_read(path, &s, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "leaf"));
    /* a bad format number */
    buf[sizeof head - 1 + 1] = 0x30;
    spill(path, buf, n);
    assert_int_equal(icg_octree_read(path, &s, &err), ICG_ERR_INPUT);
    assert_non_null(strstr(err.message, "format number"));
}

static void a_mesh_with_huge_patch_count_is_refused(void **state)
{
    (void)state;
    size_t len;
    char *bytes = slurp(data("tiny.rtm"), &len);
    /* the patch count is the 4 bytes before the first patch's flags (01, 03,
     * 05 or 07) following the scene block's terminator (0xff) */
    char path[700];
    snprintf(path, sizeof path, "%s/huge", dir);
    int tried = 0;
    for (size_t i = 0; i + 6 < len; i++) {
        unsigned char *p = (unsigned char *)bytes + i;
        if (p[0] == 0xff && p[1] == 0 && p[2] == 0 && p[3] == 0 && p[4] >= 1 && p[4] <= 3 && (p[5] & 1)) {
            p[1] = 0x00; p[2] = 0x3f; p[3] = 0xff; p[4] = 0xff;
            spill(path, bytes, len);
            icg_rtm m;
            icg_error err;
            assert_int_equal(icg_rtm_read(path, &m, &err), ICG_ERR_INPUT);
            tried = 1;
            break;
        }
    }
    assert_true(tried);
    free(bytes);
}

static int setup(void **state)
{
    (void)state;
    snprintf(data_dir, sizeof data_dir, "%s", __FILE__);
    char *slash = strrchr(data_dir, '/');
    if (slash)
        *slash = '\0';
    else
        snprintf(data_dir, sizeof data_dir, ".");
    strncat(data_dir, "/../data/radfile", sizeof data_dir - strlen(data_dir) - 1);
    return scratch_make("radfile");
}

static int teardown(void **state)
{
    (void)state;
    return scratch_remove();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(tiny_octree_gives_every_primitive_of_its_text),
        cmocka_unit_test(octree_without_f_is_refused_naming_its_files),
        cmocka_unit_test(wrong_kinds_of_file_are_named),
        cmocka_unit_test(tiny_mesh_gives_the_geometry_of_its_obj),
        cmocka_unit_test(porsche_octree_holds_its_materials_and_polygons),
        cmocka_unit_test(woman_mesh_counts),
        cmocka_unit_test(every_truncation_is_refused),
        cmocka_unit_test(corrupted_bytes_never_crash),
        cmocka_unit_test(absurd_counts_are_refused),
        cmocka_unit_test(a_mesh_with_huge_patch_count_is_refused),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
