/* number: numbers from command-line words and view files, the whole word or
 * nothing ("12x" and "" are not numbers). */
#ifndef ICG_NUMBER_H
#define ICG_NUMBER_H

#include <stdbool.h>

/* A whole number in [lo, hi]. */
bool icg_parse_long(const char *s, long lo, long hi, long *out);

/* A finite real number. */
bool icg_parse_double(const char *s, double *out);

#endif
