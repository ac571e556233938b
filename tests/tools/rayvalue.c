/* rayvalue: the radiance icgrid's patterns give a light source seen
 * straight along a ray, for comparing with `rtrace -h -ab 0`: reads rays
 * "ox oy oz dx dy dz" from stdin and prints "r g b" for each, in full
 * precision, one a line:
 *
 *   rayvalue SCENE... < RAYS
 *
 * A ray that hits a light (spotlights too), glow or illum gets its colour times
 * its patterns at the hit (the chain of icg_scene_pattern_apply, as the
 * renderer evaluates it); one that hits another material gets 0 0 0 (this
 * is not a renderer: nothing is lit); one that escapes gets the glow and
 * source sky in its direction (icg_scene_background). Exit status 1 when
 * the scene does not load, 2 on bad input. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "scene/scene.h"

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: rayvalue SCENE... < RAYS (ox oy oz dx dy dz a line)\n");
        return 2;
    }
    icg_scene *scene = NULL;
    icg_error err;
    if (icg_scene_load(&scene, (const char *const *)argv + 1, argc - 1, &err) != ICG_OK) {
        fprintf(stderr, "rayvalue: %s\n", err.message);
        return 1;
    }
    icg_cal_state *cal = NULL;
    if (icg_scene_cal_state_create(scene, &cal, &err) != ICG_OK) {
        fprintf(stderr, "rayvalue: %s\n", err.message);
        icg_scene_free(scene);
        return 1;
    }
    int count;
    const icg_material *materials = icg_scene_materials(scene, &count);
    double o[3], d[3];
    int status = 0, n;
    while ((n = scanf("%lf %lf %lf %lf %lf %lf", &o[0], &o[1], &o[2], &d[0], &d[1], &d[2])) == 6) {
        double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        if (!(len > 0)) {
            fprintf(stderr, "rayvalue: a ray without a direction\n");
            status = 2;
            break;
        }
        float org[3], dir[3], rgb[3] = {0, 0, 0};
        for (int k = 0; k < 3; k++)
            org[k] = (float)o[k], dir[k] = (float)(d[k] / len);
        icg_hit hit;
        if (icg_scene_intersect(scene, org, dir, 0, INFINITY, &hit)) {
            const icg_material *m = &materials[hit.material];
            if (m->type == ICG_MAT_LIGHT || m->type == ICG_MAT_GLOW || m->type == ICG_MAT_ILLUM) {
                for (int k = 0; k < 3; k++)
                    rgb[k] = m->color[k];
                if (m->pattern >= 0) {
                    icg_pattern_ray pr = {.dist = hit.t, .uv = {hit.uv[0], hit.uv[1]}};
                    for (int k = 0; k < 3; k++) {
                        pr.pos[k] = hit.pos[k];
                        pr.dir[k] = dir[k];
                        pr.normal[k] = hit.shading_normal[k];
                    }
                    float pert[3] = {0, 0, 0};
                    icg_scene_pattern_apply(scene, m->pattern, &pr, cal, rgb, pert);
                }
            }
        } else {
            icg_scene_background(scene, dir, true, cal, rgb);
        }
        printf("%.9g %.9g %.9g\n", rgb[0], rgb[1], rgb[2]);
    }
    if (n != EOF && n != 6 && !status) {
        fprintf(stderr, "rayvalue: expected six numbers a ray\n");
        status = 2;
    }
    icg_cal_state_free(cal);
    icg_scene_free(scene);
    return status;
}
