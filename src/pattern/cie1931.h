/* cie1931.h: the CIE 1931 2-degree standard observer at 1 nm (generated
 * into cie1931.c by scripts/gen-cie1931.py), private to src/pattern. */
#ifndef ICG_CIE1931_H
#define ICG_CIE1931_H

#define ICG_CIE_FIRST 360 /* nm of row 0 */
#define ICG_CIE_COUNT 471 /* rows: 360 .. 830 nm */

/* x, y, z at 360 + i nm */
extern const double icg_cie1931_cmf[ICG_CIE_COUNT][3];

#endif
