/* genrev: a surface of revolution about the z axis, Radiance's `genrev
 * material name 'z(t)' 'r(t)' nseg [-e expr] [-f file] [-s]`.  The profile
 * (z(t), r(t)) for t from 0 to 1 is cut into nseg pieces; each becomes a
 * cone or cup (z and r change), a cylinder or tube (only z), or a ring
 * (only r), facing outward where z increases and inward where it decreases,
 * named name.1 ... name.nseg; pieces where neither changes are left out.
 * -s smooths the normals with a texfunc Phong (rev.cal) before each piece,
 * which then takes Phong as its modifier.  nseg is an expression too. */
#include "gen/gen_internal.h"

#include <math.h>
#include <string.h>

#define PROG "genrev"
#define MAX_SEGMENTS 1000000L
#define FLAT 1e-9 /* a change in z or r below this is no change */

enum { OUT = 1, IN = 2, UP = 4, DOWN = 8 };

static const char synopsis[] = "genrev material name z(t) r(t) nseg [-e expr] [-f file] [-s]";

static icg_status usage(const char *msg, const char *word, icg_error *err)
{
    return icg_gen_usage(synopsis, msg, word, err);
}

/* The unit normal of the profile from (z0, r0) to (z1, r1), in (z, r);
 * NaN for a piece of no length, which only smoothing would print. */
static void profile_normal(double z0, double r0, double z1, double r1, double *nz, double *nr)
{
    double dz = r0 - r1, dr = z1 - z0;
    double len = sqrt(dr * dr + dz * dz);
    *nz = dz / len;
    *nr = dr / len;
}

typedef struct {
    icg_gen_cal g;
    icg_cal_expr zf, rf;
} profile;

static icg_status at(profile *p, double t, double *z, double *r, icg_error *err)
{
    icg_status st = icg_gen_cal_value(&p->g, p->zf, &t, 1, "z(t)", z, err);
    return st ? st : icg_gen_cal_value(&p->g, p->rf, &t, 1, "r(t)", r, err);
}

/* One line of the Phong texfunc: slope and intercept of a normal component
 * along z or r, or the constant component of a piece that only goes one way. */
static icg_status phong_line(bool varies, double next, double last, double x, double lastx, int sign,
                             const char *name, long i, icg_gen_text *out, icg_error *err)
{
    if (!varies)
        return icg_gen_printf(out, err, "\t0\t%d\n", sign);
    double m = (next - last) / (x - lastx);
    double v[2] = {m, last - m * lastx};
    if (!isfinite(v[0]) || !isfinite(v[1]))
        return icg_error_set(err, ICG_ERR_INPUT,
                             PROG ": -s cannot smooth %s.%ld: a neighbouring piece of the profile has no length, "
                             "so its normal is undefined (Radiance would print nan)",
                             name, i);
    return icg_gen_printf(out, err, "\t%18.12g\t%18.12g\n", v[0], v[1]);
}

static icg_status revolve(profile *p, const char *const *argv, long nseg, bool smooth, icg_gen_text *out,
                          icg_error *err)
{
    const char *mat = argv[1], *name = argv[2];
    const char *mod = smooth ? "Phong" : mat;
    double lastz, lastr, z, r, nextz = 0, nextr = 0;
    double lastnz = 0, lastnr = 0, nz, nr, nextnz, nextnr;
    icg_status st = at(p, 0.0, &lastz, &lastr, err);
    if (!st)
        st = at(p, 1.0 / nseg, &z, &r, err);
    if (st)
        return st;
    profile_normal(lastz, lastr, z, r, &nz, &nr);
    for (long i = 1; i <= nseg && !st; i++) {
        if (i < nseg) {
            if ((st = at(p, (double)(i + 1) / nseg, &nextz, &nextr, err)))
                return st;
            profile_normal(z, r, nextz, nextr, &nextnz, &nextnr);
        } else {
            nextnz = nextnr = 0.0;
        }
        int orient = 0;
        if (z < lastz - FLAT)
            orient |= DOWN;
        else if (z > lastz + FLAT)
            orient |= UP;
        if (r < lastr - FLAT)
            orient |= IN;
        else if (r > lastr + FLAT)
            orient |= OUT;
        if (orient && smooth) {
            st = icg_gen_printf(out, err, "\n%s texfunc Phong\n4 rev_dx rev_dy rev_dz rev.cal\n0\n4\n", mat);
            if (!st)
                st = phong_line(orient & (UP | DOWN), nextnz, lastnz, z, lastz, orient & IN ? 1 : -1, name, i, out, err);
            if (!st)
                st = phong_line(orient & (OUT | IN), nextnr, lastnr, r, lastr, orient & UP ? 1 : -1, name, i, out, err);
        }
        if (!orient || st) {
            /* a piece of no extent: nothing */
        } else if (!(orient & (IN | OUT))) {
            st = icg_gen_printf(out, err, "\n%s %s %s.%ld\n0\n0\n7\n\t0\t0\t%18.12g\n\t0\t0\t%18.12g\n\t%18.12g\n",
                                mod, orient & DOWN ? "tube" : "cylinder", name, i, lastz, z, r);
        } else if (!(orient & (UP | DOWN))) {
            st = icg_gen_printf(out, err, "\n%s ring %s.%ld\n0\n0\n8\n\t0\t0\t%18.12g\n\t0\t0\t%18.12g\n"
                                "\t%18.12g\t%18.12g\n",
                                mod, name, i, z, orient & IN ? 1.0 : -1.0, lastr, r);
        } else {
            st = icg_gen_printf(out, err, "\n%s %s %s.%ld\n0\n0\n8\n\t0\t0\t%18.12g\n\t0\t0\t%18.12g\n"
                                "\t%18.12g\t%18.12g\n",
                                mod, orient & DOWN ? "cup" : "cone", name, i, lastz, z, lastr, r);
        }
        lastz = z, lastr = r;
        z = nextz, r = nextr;
        lastnz = nz, lastnr = nr;
        nz = nextnz, nr = nextnr;
    }
    return st;
}

static icg_status run(profile *p, int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                      icg_error *err)
{
    bool smooth = false;
    icg_status st;
    for (int i = 6; i < argc; i++) {
        bool taken;
        if ((st = icg_gen_cal_option(&p->g, argc, argv, &i, dir, &taken, err)))
            return st;
        if (taken)
            continue;
        if (!strcmp(argv[i], "-s"))
            smooth = true;
        else
            return usage("unknown option", argv[i], err);
    }
    icg_cal_expr count;
    if ((st = icg_gen_cal_function(&p->g, "Z`SYS", "t", argv[3], "z(t)", &p->zf, err)) ||
        (st = icg_gen_cal_function(&p->g, "R`SYS", "t", argv[4], "r(t)", &p->rf, err)) ||
        (st = icg_gen_cal_compile(&p->g, argv[5], "nseg", &count, err)) || (st = icg_gen_cal_finalize(&p->g, err)))
        return st;
    long nseg;
    if ((st = icg_gen_cal_count(&p->g, count, "the number of segments", argv[5], MAX_SEGMENTS, &nseg, err)))
        return st;
    if ((st = icg_gen_print_command(out, argc, argv, err)))
        return st;
    return revolve(p, argv, nseg, smooth, out, err);
}

icg_status icg_gen_genrev(int argc, const char *const *argv, const char *dir, icg_gen_text *out, icg_error *err)
{
    if (argc < 6)
        return usage("needs a material, a name, z(t), r(t) and the number of segments", NULL, err);
    profile p;
    icg_status st = icg_gen_cal_open(&p.g, PROG, err);
    if (st)
        return st;
    st = run(&p, argc, argv, dir, out, err);
    icg_gen_cal_close(&p.g);
    return st;
}
