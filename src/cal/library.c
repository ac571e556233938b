/* library.c: the function library every Radiance scene may use (the names
 * Radiance's rayinit.cal documents: the real arguments A1..A10, PI and
 * DEGREE, bounds, logic as signs, rounding, interpolation, noise sums, the
 * local frame of *func materials), written for icgrid from their documented
 * meanings. It stands in for rayinit.cal when RAYPATH has none, so a scene
 * renders the same on a machine without Radiance. */
#include <string.h>

#include "cal/cal_internal.h"

/* Truth is a positive value, as `if` reads it. */
const char icg_cal_library[] =
    "AC = arg(0);\n"
    "A1 = arg(1); A2 = arg(2); A3 = arg(3); A4 = arg(4); A5 = arg(5);\n"
    "A6 = arg(6); A7 = arg(7); A8 = arg(8); A9 = arg(9); A10 = arg(10);\n"
    "noise3a(x, y, z) : noise3x(x, y, z);\n"
    "noise3b(x, y, z) : noise3y(x, y, z);\n"
    "noise3c(x, y, z) : noise3z(x, y, z);\n"
    "D(i) = select(i, Dx, Dy, Dz);\n"
    "N(i) = select(i, Nx, Ny, Nz);\n"
    "P(i) = select(i, Px, Py, Pz);\n"
    "noise3d(i, x, y, z) : select(i, noise3x(x, y, z), noise3y(x, y, z), noise3z(x, y, z));\n"
    /* clamped versions of the functions that fail outside a domain */
    "bound(lo, x, hi) : if(lo - x, lo, if(x - hi, hi, x));\n"
    "Acos(x) : acos(bound(-1, x, 1));\n"
    "Asin(x) : asin(bound(-1, x, 1));\n"
    "Atan2(y, x) : if(x*x + y*y, atan2(y, x), 0);\n"
    "Exp(x) : if(-x - 100, 0, exp(x));\n"
    "Sqrt(x) : if(x, sqrt(x), 0);\n"
    "PI : 3.14159265358979323846;\n"
    "DEGREE : PI/180;\n"
    "FTINY : 1e-7;\n"
    "and(a, b) : if(a, b, a);\n"
    "or(a, b) : if(a, a, b);\n"
    "not(a) : if(a, -1, 1);\n"
    "xor(a, b) : if(a, not(b), b);\n"
    "abs(x) : if(x, x, -x);\n"
    "sgn(x) : if(x, 1, if(-x, -1, 0));\n"
    "sq(x) : x*x;\n"
    "inside(lo, x, hi) : and(x - lo, hi - x);\n"
    "frac(x) : x - floor(x);\n"
    "mod(n, d) : n - floor(n/d)*d;\n"
    "tri(n, d) : abs(d - mod(n - d, 2*d));\n"
    "linterp(t, a, b) : (1 - t)*a + t*b;\n"
    "noop(v) : v;\n"
    "clip(v) : bound(0, v, 1);\n"
    "noneg(v) : if(v, v, 0);\n"
    "red(r, g, b) : if(r, r, 0);\n"
    "green(r, g, b) : if(g, g, 0);\n"
    "blue(r, g, b) : if(b, b, 0);\n"
    /* luminance from Radiance's RGB primaries, never negative */
    "grey(r, g, b) : noneg(.265074126*r + .670114631*g + .064811243*b);\n"
    "clip_r(r, g, b) : bound(0, r, 1);\n"
    "clip_g(r, g, b) : bound(0, g, 1);\n"
    "clip_b(r, g, b) : bound(0, b, 1);\n"
    "clipgrey(r, g, b) : min(grey(r, g, b), 1);\n"
    "dot(u, v) : u(1)*v(1) + u(2)*v(2) + u(3)*v(3);\n"
    "cross(i, u, v) : select(i, u(2)*v(3) - u(3)*v(2), u(3)*v(1) - u(1)*v(3), u(1)*v(2) - u(2)*v(1));\n"
    /* near_val close by, far_val far away, falling off with the square of the distance */
    "fade(near_val, far_val, dist) : far_val + if(16 - dist, (near_val - far_val)/(1 + dist*dist), 0);\n"
    /* cubic Hermite, Bezier and uniform B-spline segments at t in [0, 1] */
    "hermite(p0, p1, r0, r1, t) : p0*((2*t - 3)*t*t + 1) + p1*(-2*t + 3)*t*t + r0*(((t - 2)*t + 1)*t)"
    " + r1*((t - 1)*t*t);\n"
    "bezier(p1, p2, p3, p4, t) : p1*(1 - t)*(1 - t)*(1 - t) + p2*3*t*(1 - t)*(1 - t) + p3*3*t*t*(1 - t)"
    " + p4*t*t*t;\n"
    "bspline(pp, p0, p1, pn, t) : pp*(1 - t)*(1 - t)*(1 - t)/6 + p0*(2/3 + t*t*(t/2 - 1))"
    " + p1*(1/6 + t*(1/2 + t*(1/2 - t/2))) + pn*t*t*t/6;\n"
    /* sums of noise over octaves, finest last, until the scale s reaches 1 */
    "turbulence(x, y, z, s) : if(s - 1.01, 0, abs(noise3(x/s, y/s, z/s)*s) + turbulence(x, y, z, 2*s));\n"
    "turbulencex(x, y, z, s) : if(s - 1.01, 0, sgn(noise3(x/s, y/s, z/s))*noise3x(x/s, y/s, z/s)"
    " + turbulencex(x, y, z, 2*s));\n"
    "turbulencey(x, y, z, s) : if(s - 1.01, 0, sgn(noise3(x/s, y/s, z/s))*noise3y(x/s, y/s, z/s)"
    " + turbulencey(x, y, z, 2*s));\n"
    "turbulencez(x, y, z, s) : if(s - 1.01, 0, sgn(noise3(x/s, y/s, z/s))*noise3z(x/s, y/s, z/s)"
    " + turbulencez(x, y, z, 2*s));\n"
    /* a normal deviate from a uniform one: a rational approximation of the inverse of the normal
       distribution (Abramowitz and Stegun 26.2.23) */
    "norm_tail`lib(t) : t - (2.515517 + t*(.802853 + t*.010328))/(1 + t*(1.432788 + t*(.189269 + t*.001308)));\n"
    "norm_upper`lib(p) : norm_tail`lib(sqrt(-2*log(p)));\n"
    "unif2norm(p) : if(.5 - p, -norm_upper`lib(p), norm_upper`lib(1 - p));\n"
    "nrand(x) = unif2norm(rand(x));\n"
    /* (U, V): coordinates in the plane of a planar surface, N = U x V */
    "cross_len`lib = Nx*Nx + Ny*Ny;\n"
    "U = if(cross_len`lib - FTINY, (Py*Nx - Px*Ny)/cross_len`lib, Px);\n"
    "V = if(cross_len`lib - FTINY, Pz - Nz*(Px*Nx + Py*Ny)/cross_len`lib, Py);\n"
    /* the local frame of *func and *data materials: the last three real arguments are the
       (unnormalised) up vector; Ldx, Ldy, Ldz give a direction in it */
    "up_x`lib = arg(AC - 1)*NzP - arg(AC)*NyP;\n"
    "up_y`lib = arg(AC)*NxP - arg(AC - 2)*NzP;\n"
    "up_z`lib = arg(AC - 2)*NyP - arg(AC - 1)*NxP;\n"
    "up_inv`lib = 1/sqrt(up_x`lib*up_x`lib + up_y`lib*up_y`lib + up_z`lib*up_z`lib);\n"
    "vx`lib = up_x`lib*up_inv`lib;\n"
    "vy`lib = up_y`lib*up_inv`lib;\n"
    "vz`lib = up_z`lib*up_inv`lib;\n"
    "ux`lib = NyP*vz`lib - NzP*vy`lib;\n"
    "uy`lib = NzP*vx`lib - NxP*vz`lib;\n"
    "uz`lib = NxP*vy`lib - NyP*vx`lib;\n"
    "Ldx(dx, dy, dz) = dx*ux`lib + dy*uy`lib + dz*uz`lib;\n"
    "Ldy(dx, dy, dz) = dx*vx`lib + dy*vy`lib + dz*vz`lib;\n"
    "Ldz(dx, dy, dz) = dx*NxP + dy*NyP + dz*NzP;\n"
    "Idx = Ldx(-Dx, -Dy, -Dz);\n"
    "Idy = Ldy(-Dx, -Dy, -Dz);\n"
    "Idz = RdotP;\n";

/* The sky functions gensky and gendaylit name (skybright.cal, perezlum.cal),
 * icgrid's own text from the models' published formulas, for a machine
 * without Radiance: a sky icgrid generates then renders without it. Near
 * the horizon both fade into the ground's brightness (a steep weighted
 * mean in Dz). */
static const char sky_gensky[] =
    "{ gensky's skies (icgrid): A1 the kind (1 CIE clear, 2 CIE overcast, 3 uniform, 4 CIE intermediate),\n"
    "  A2 the zenith's brightness, A3 the ground's, A4 the normalisation for the sun's place,\n"
    "  A5 A6 A7 the direction to the sun }\n"
    "sun_cos = Dx*A5 + Dy*A6 + Dz*A7;\n"
    "sun_angle = Acos(sun_cos);\n"
    "sun_zenith_angle = Acos(A7);\n"
    "zenith_angle = Acos(Dz);\n"
    "blend(wa, a, wb, b) : (wa*a + wb*b)/(wa + wb);\n"
    "skybr = blend((Dz + 1.01)^10, select(A1, clear_sky, overcast_sky, uniform_sky, intermediate_sky),\n"
    "              (Dz + 1.01)^-10, A3);\n"
    "clear_sky = A2*(.91 + 10*exp(-3*sun_angle) + .45*sun_cos*sun_cos)*if(Dz - .01, 1 - exp(-.32/Dz), 1)/A4;\n"
    "overcast_sky = A2*(1 + 2*Dz)/3;\n"
    "uniform_sky = A2;\n"
    "intermediate_sky = A2*((1.35*sin(5.631 - 3.59*zenith_angle) + 3.12)*sin(4.396 - 2.6*sun_zenith_angle)\n"
    "                   + 6.37 - zenith_angle)/2.326\n"
    "                   *exp(sun_angle*-.563*((2.629 - zenith_angle)*(1.562 - sun_zenith_angle) + .812))/A4;\n";

static const char sky_perez[] =
    "{ gendaylit's Perez all-weather sky (icgrid): A1 the diffuse normalisation, A2 the ground's\n"
    "  brightness, A3..A7 the model's coefficients a..e, A8 A9 A10 the direction to the sun }\n"
    "sun_cos = Dx*A8 + Dy*A9 + Dz*A10;\n"
    "sun_angle = Acos(sun_cos);\n"
    "blend(wa, a, wb, b) : (wa*a + wb*b)/(wa + wb);\n"
    "perez(dz) = A1*(1 + A3*Exp(A4/dz))*(1 + A5*Exp(A6*sun_angle) + A7*sun_cos*sun_cos);\n"
    "skybright = blend((Dz + 1.01)^10, perez(if(Dz - .01, Dz, .01)), (Dz + 1.01)^-10, A2);\n";

const char *icg_cal_builtin_file(const char *name)
{
    if (!strcmp(name, "skybright.cal"))
        return sky_gensky;
    if (!strcmp(name, "perezlum.cal"))
        return sky_perez;
    return NULL;
}
