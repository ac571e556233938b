/* antimatter.c: Radiance's antimatter (src/rt/m_clip.c), the set of
 * materials a ray does not see while it is inside antimatter that names
 * them (see integrator.h). Radiance counts how often a ray went in through
 * surfaces of those materials by walking back up its ray tree; here the
 * count travels with the ray. */
#include "integrator.h"

static int find(const short *list, int n, int material)
{
    for (int i = 0; i < n; i++)
        if (list[i] == material)
            return i;
    return -1;
}

bool icg_clip_hides(const icg_clipset *c, int material)
{
    return find(c->material, c->count, material) >= 0;
}

void icg_clip_pass(icg_clipset *c, int material, bool front)
{
    int i = find(c->entered_material, c->tracked, material);
    if (i < 0) {
        if (c->tracked == ICG_MAX_CLIP)
            return; /* more solids than one antimatter can name: the oldest count stays */
        i = c->tracked++;
        c->entered_material[i] = (short)material;
        c->entered[i] = 0;
    }
    c->entered[i] = (signed char)(c->entered[i] + (front ? 1 : -1));
}

bool icg_clip_antimatter(icg_clipset *c, const icg_material *m, bool entering)
{
    int inside = 0;
    for (int k = 0; k < m->clip_count; k++) {
        int mat = m->clip[k], at = find(c->material, c->count, mat);
        if (entering && at < 0 && c->count < ICG_MAX_CLIP)
            c->material[c->count++] = (short)mat;
        else if (!entering && at >= 0)
            c->material[at] = c->material[--c->count];
        int e = find(c->entered_material, c->tracked, mat);
        if (e >= 0)
            inside += c->entered[e];
    }
    return m->alternate >= 0 && inside > 0;
}
