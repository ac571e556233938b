/* radfile_dump: prints what src/radfile reads.
 *   radfile_dump FILE.octf        the frozen octree's primitives as Radiance text
 *   radfile_dump -b FILE.octf     its bounding cube: x y z size
 *   radfile_dump FILE.rtm         the mesh as Wavefront .obj (v, vn, vt, usemtl, f)
 *   radfile_dump -m FILE.rtm      the mesh's materials as Radiance text
 *   radfile_dump -s FILE.rtm      counts: vertices normals uvs triangles patches materials
 * Exits 2 with the reader's message on bad input. */
#include <stdio.h>
#include <string.h>

#include "radfile/radfile.h"

static int dump_octree(const char *path, int bounds)
{
    icg_octree_scene s;
    icg_error err;
    if (icg_octree_read(path, &s, &err) != ICG_OK) {
        fprintf(stderr, "radfile_dump: %s\n", err.message);
        return icg_error_exit_code(err.status);
    }
    if (bounds)
        printf("%.17g %.17g %.17g %.17g\n", s.origin[0], s.origin[1], s.origin[2], s.size);
    else
        for (size_t i = 0; i < s.prim_count; i++)
            icg_octree_prim_write(stdout, &s.prims[i]);
    icg_octree_scene_free(&s);
    return 0;
}

static int dump_mesh(const char *path, char what)
{
    icg_rtm m;
    icg_error err;
    if (icg_rtm_read(path, &m, &err) != ICG_OK) {
        fprintf(stderr, "radfile_dump: %s\n", err.message);
        return icg_error_exit_code(err.status);
    }
    if (what == 'm') {
        for (size_t i = 0; i < m.material_count; i++)
            icg_octree_prim_write(stdout, &m.materials[i]);
    } else if (what == 's') {
        size_t nn = 0, nuv = 0;
        for (size_t i = 0; i < m.vertex_count; i++) {
            nn += (m.flags[i] & ICG_RTM_NORMAL) != 0;
            nuv += (m.flags[i] & ICG_RTM_UV) != 0;
        }
        printf("%zu %zu %zu %zu %zu %zu\n", m.vertex_count, nn, nuv, m.triangle_count,
               m.patch_count, m.material_count);
    } else {
        /* every vertex gets a vn and a vt line (zero when it has none), so
         * one index serves all three */
        for (size_t i = 0; i < m.vertex_count; i++)
            printf("v %.17g %.17g %.17g\n", m.pos[i][0], m.pos[i][1], m.pos[i][2]);
        for (size_t i = 0; i < m.vertex_count; i++)
            printf("vn %.9g %.9g %.9g\n", m.normal[i][0], m.normal[i][1], m.normal[i][2]);
        for (size_t i = 0; i < m.vertex_count; i++)
            printf("vt %.17g %.17g\n", m.uv[i][0], m.uv[i][1]);
        int32_t mat = -2;
        for (size_t i = 0; i < m.triangle_count; i++) {
            const icg_rtm_triangle *t = &m.triangles[i];
            if (t->material != mat) {
                mat = t->material;
                printf("usemtl %s\n", mat < 0 ? "void" : m.materials[mat].name);
            }
            printf("f");
            for (int k = 0; k < 3; k++) {
                unsigned fl = m.flags[t->v[k]];
                unsigned long n = (unsigned long)t->v[k] + 1;
                if (fl & ICG_RTM_NORMAL)
                    printf((fl & ICG_RTM_UV) ? " %lu/%lu/%lu" : " %lu//%lu", n, n, n);
                else if (fl & ICG_RTM_UV)
                    printf(" %lu/%lu", n, n);
                else
                    printf(" %lu", n);
            }
            printf("\n");
        }
    }
    icg_rtm_free(&m);
    return 0;
}

int main(int argc, char **argv)
{
    char opt = 0;
    int i = 1;
    if (argc == 3 && argv[1][0] == '-' && strchr("bms", argv[1][1]) && argv[1][1] && !argv[1][2]) {
        opt = argv[1][1];
        i = 2;
    }
    if (i != argc - 1) {
        fprintf(stderr, "usage: radfile_dump [-b|-m|-s] FILE.octf|FILE.rtm\n");
        return 2;
    }
    const char *path = argv[i];
    size_t n = strlen(path);
    int mesh = n > 4 && !strcmp(path + n - 4, ".rtm");
    if (opt == 'm' || opt == 's')
        mesh = 1;
    if (opt == 'b')
        mesh = 0;
    return mesh ? dump_mesh(path, opt) : dump_octree(path, opt == 'b');
}
