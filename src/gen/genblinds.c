/* genblinds: Venetian blinds, Radiance's `genblinds mat name depth width
 * height nslats angle [-r|+r rcurv]`: nslats slats of the given depth (x)
 * and width (y), stacked evenly over the height (z), tilted by angle
 * degrees; -r curves them up with radius rcurv, +r down, cut into facets
 * that each span at most 3 degrees of the arc. */
#include "gen/gen_internal.h"

#include <math.h>
#include <string.h>

#define MAX_FACETS 180 /* a curve spans at most 180 degrees: 60 facets of 3 */
#define MAX_POLYGONS 1000000 /* about 200 MB of text: a blind of any sense is far below */

typedef struct {
    double p[4][3];
} facet;

/* A flat slat of width w and depth d tilted by angle a (radians), corner at the origin. */
static void flat(double w, double d, double a, facet *f)
{
    double h = d * sin(a);
    d *= cos(a);
    const double p[4][3] = {{0.0, 0.0, 0.0}, {0.0, w, 0.0}, {d, w, h}, {d, 0.0, h}};
    memcpy(f->p, p, sizeof p);
}

static const char synopsis[] = "genblinds mat name depth width height nslats angle [-r|+r rcurv]";

static icg_status usage(const char *msg, icg_error *err)
{
    return icg_gen_usage(synopsis, msg, NULL, err);
}

icg_status icg_gen_genblinds(int argc, const char *const *argv, const char *dir, icg_gen_text *out,
                             icg_error *err)
{
    (void)dir;
    if (argc != 8 && argc != 10)
        return usage(argc < 8 ? "needs material, name, depth, width, height, nslats and angle"
                              : "too many arguments",
                     err);
    const char *material = argv[1], *name = argv[2];
    double depth, width, height, angle, rcurv = 0.0;
    long nslats;
    icg_status st;
    if ((st = icg_gen_real("genblinds", "depth", argv[3], &depth, err)) ||
        (st = icg_gen_real("genblinds", "width", argv[4], &width, err)) ||
        (st = icg_gen_real("genblinds", "height", argv[5], &height, err)) ||
        (st = icg_gen_int("genblinds", "nslats", argv[6], 0, 100000, &nslats, err)) ||
        (st = icg_gen_real("genblinds", "angle", argv[7], &angle, err)))
        return st;
    if (argc == 10) {
        if (strcmp(argv[8], "-r") && strcmp(argv[8], "+r"))
            return usage("the ninth argument must be -r or +r", err);
        if ((st = icg_gen_real("genblinds", "rcurv", argv[9], &rcurv, err)))
            return st;
        if (argv[8][0] == '+')
            rcurv = -rcurv;
    }
    facet f[MAX_FACETS];
    int nsurf = 1;
    if (rcurv != 0.0) {
        const double deg = ICG_GEN_PI / 180.0, r = fabs(rcurv);
        if (!(depth <= 2 * r) || depth < 0)
            return icg_error_set(err, ICG_ERR_INPUT,
                                 "genblinds: a slat of depth %g cannot bend to radius %g (the depth must be "
                                 "from 0 to twice the radius)",
                                 depth, rcurv);
        double theta = 2.0 * asin(depth / (2.0 * r)); /* the arc the slat spans */
        nsurf = (int)(theta / (deg * 3.0) + 0.99999);
        if (nsurf < 1)
            return icg_error_set(err, ICG_ERR_INPUT, "genblinds: a curved slat needs a depth above 0");
        double delta = (180.0 / ICG_GEN_PI) * theta / nsurf; /* degrees per facet */
        double delem = 2.0 * r * sin(deg * (delta / 2.0));
        double beta = (ICG_GEN_PI - theta) / 2.0, gamma = beta - deg * angle;
        double A[3];
        if (rcurv < 0) {
            A[0] = -(r * cos(gamma));
            A[1] = 0.0;
            A[2] = r * sin(gamma);
        } else {
            A[0] = r * cos(gamma + theta);
            A[1] = 0.0;
            A[2] = -(r * sin(gamma + theta));
        }
        for (int k = 0; k < nsurf; k++) {
            double chi, X[3];
            if (rcurv < 0)
                chi = deg * ((180.0 - delta) / 2.0) - (gamma + (k * deg * delta));
            else
                chi = (ICG_GEN_PI - (gamma + theta) + (k * deg * delta)) - deg * ((180.0 - delta) / 2.0);
            flat(width, delem, chi, &f[k]);
            if (rcurv < 0) {
                X[0] = (-r) * cos(gamma + (k * deg * delta)) - A[0];
                X[1] = 0.0;
                X[2] = r * sin(gamma + (k * deg * delta)) - A[2];
            } else {
                X[0] = r * cos(gamma + theta - (k * deg * delta)) - A[0];
                X[1] = 0.0;
                X[2] = (-r) * sin(gamma + theta - (k * deg * delta)) - A[2];
            }
            for (int i = 0; i < 4; i++)
                for (int j = 0; j < 3; j++)
                    f[k].p[i][j] += X[j];
        }
    } else {
        flat(width, depth, angle * (ICG_GEN_PI / 180.0), &f[0]);
    }
    if (nslats * nsurf > MAX_POLYGONS)
        return icg_error_set(err, ICG_ERR_INPUT,
                             "genblinds: %ld slats of %d facets is more than %d polygons; use fewer slats", nslats,
                             nsurf, MAX_POLYGONS);
    if ((st = icg_gen_print_command(out, argc, argv, err)))
        return st;
    for (long n = 1; n <= nslats; n++)
        for (int k = 0; k < nsurf; k++) {
            if ((st = icg_gen_printf(out, err, "\n%s polygon %s.%ld.%d\n0\n0\n12\n", material, name, n, k)))
                return st;
            for (int i = 0; i < 4; i++) {
                const double q[3] = {f[k].p[i][0], f[k].p[i][1], f[k].p[i][2] + height * (n - .5) / nslats};
                if ((st = icg_gen_finite("genblinds", q, 3, err)) ||
                    (st = icg_gen_printf(out, err, "\t%18.12g\t%18.12g\t%18.12g\n", q[0], q[1], q[2])))
                    return st;
            }
        }
    return ICG_OK;
}
