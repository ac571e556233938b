/* mesh.c: growing vertex and triangle arrays, boxes, and the PLY writer. */
#include "mesh.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void sg_mesh_free(sg_mesh *m)
{
    free(m->v);
    free(m->t);
    memset(m, 0, sizeof *m);
}

static int grow(void **p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap)
        return 0;
    size_t n = *cap ? *cap : 1024;
    while (n < need)
        n *= 2;
    void *q = realloc(*p, n * elem);
    if (!q)
        return -1;
    *p = q;
    *cap = n;
    return 0;
}

uint32_t sg_vertex(sg_mesh *m, double x, double y, double z)
{
    if (m->failed || m->nv >= UINT32_MAX || grow((void **)&m->v, &m->cap_v, m->nv + 1, 3 * sizeof(float))) {
        m->failed = 1;
        return 0;
    }
    float *p = m->v + 3 * m->nv;
    p[0] = (float)x, p[1] = (float)y, p[2] = (float)z;
    return (uint32_t)m->nv++;
}

void sg_triangle(sg_mesh *m, uint32_t a, uint32_t b, uint32_t c)
{
    if (m->failed || grow((void **)&m->t, &m->cap_t, m->nt + 1, 3 * sizeof(uint32_t))) {
        m->failed = 1;
        return;
    }
    uint32_t *p = m->t + 3 * m->nt++;
    p[0] = a, p[1] = b, p[2] = c;
}

void sg_quad(sg_mesh *m, uint32_t a, uint32_t b, uint32_t c, uint32_t d)
{
    sg_triangle(m, a, b, c);
    sg_triangle(m, a, c, d);
}

void sg_frustum(sg_mesh *m, double x0, double y0, double x1, double y1, double z0, double z1,
                double in_x0, double in_x1, double in_y0, double in_y1, int faces)
{
    /* corner index bits: 1 = x high, 2 = y high, 4 = top */
    uint32_t c[8];
    for (int i = 0; i < 8; i++) {
        int top = i & 4;
        double x = i & 1 ? x1 - (top ? in_x1 : 0) : x0 + (top ? in_x0 : 0);
        double y = i & 2 ? y1 - (top ? in_y1 : 0) : y0 + (top ? in_y0 : 0);
        c[i] = sg_vertex(m, x, y, top ? z1 : z0);
    }
    /* each face counter-clockwise seen from outside */
    if (faces & SG_XMIN) sg_quad(m, c[0], c[4], c[6], c[2]);
    if (faces & SG_XMAX) sg_quad(m, c[1], c[3], c[7], c[5]);
    if (faces & SG_YMIN) sg_quad(m, c[0], c[1], c[5], c[4]);
    if (faces & SG_YMAX) sg_quad(m, c[2], c[6], c[7], c[3]);
    if (faces & SG_ZMIN) sg_quad(m, c[0], c[2], c[3], c[1]);
    if (faces & SG_ZMAX) sg_quad(m, c[4], c[5], c[7], c[6]);
}

void sg_box(sg_mesh *m, double x0, double y0, double z0, double x1, double y1, double z1, int faces)
{
    sg_frustum(m, x0, y0, x1, y1, z0, z1, 0, 0, 0, 0, faces);
}

static void put_u32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v, p[1] = (unsigned char)(v >> 8);
    p[2] = (unsigned char)(v >> 16), p[3] = (unsigned char)(v >> 24);
}

static void put_f32(unsigned char *p, float f)
{
    uint32_t v;
    memcpy(&v, &f, sizeof v);
    put_u32(p, v);
}

/* Byte order written explicitly, so the file is little-endian on any host. */
static int write_body(FILE *fp, const sg_mesh *m, const char *comment)
{
    fprintf(fp, "ply\nformat binary_little_endian 1.0\ncomment %s\n"
                "element vertex %zu\nproperty float x\nproperty float y\nproperty float z\n"
                "element face %zu\nproperty list uchar uint vertex_indices\nend_header\n",
            comment, m->nv, m->nt);
    unsigned char buf[13];
    for (size_t i = 0; i < m->nv; i++) {
        for (size_t k = 0; k < 3; k++)
            put_f32(buf + 4 * k, m->v[3 * i + k]);
        if (fwrite(buf, 12, 1, fp) != 1)
            return -1;
    }
    buf[0] = 3;
    for (size_t i = 0; i < m->nt; i++) {
        for (size_t k = 0; k < 3; k++)
            put_u32(buf + 1 + 4 * k, m->t[3 * i + k]);
        if (fwrite(buf, 13, 1, fp) != 1)
            return -1;
    }
    return 0;
}

int sg_mesh_write_ply(const sg_mesh *m, const char *dir, const char *name, const char *comment)
{
    if (m->failed) {
        fprintf(stderr, "scenegen: out of memory building %s\n", name);
        return -1;
    }
    char path[4096], tmp[4200];
    if (snprintf(path, sizeof path, "%s/%s", dir, name) >= (int)sizeof path) {
        fprintf(stderr, "scenegen: output path too long: %s/%s\n", dir, name);
        return -1;
    }
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    FILE *fp = fopen(tmp, "wb");
    if (!fp) {
        fprintf(stderr, "scenegen: cannot create %s: %s\n", tmp, strerror(errno));
        return -1;
    }
    int bad = write_body(fp, m, comment);
    bad |= fflush(fp) != 0 || ferror(fp);
    bad |= fsync(fileno(fp)) != 0;
    bad |= fclose(fp) != 0;
    if (bad) {
        fprintf(stderr, "scenegen: cannot write %s: %s\n", tmp, strerror(errno));
        remove(tmp);
        return -1;
    }
    if (rename(tmp, path) != 0) {
        fprintf(stderr, "scenegen: cannot rename %s to %s: %s\n", tmp, path, strerror(errno));
        remove(tmp);
        return -1;
    }
    return 0;
}
