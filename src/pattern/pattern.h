/* pattern: what Radiance's patterns, textures and mixtures need besides the
 * function language: data files (a grid of values interpolated over up to
 * six coordinates, for brightdata, colordata and light distributions). */
#ifndef ICG_PATTERN_H
#define ICG_PATTERN_H

#include <stdbool.h>

#include "base/error.h"

#define ICG_DATA_MAX_DIMS 6

/* One coordinate of a data grid: `count` points from origin to
 * origin + size, evenly spaced, or at `points` when the file lists them. */
typedef struct {
    double origin, size;
    int count;
    double *points; /* NULL when evenly spaced */
} icg_data_dim;

typedef struct {
    int dims;
    icg_data_dim dim[ICG_DATA_MAX_DIMS];
    float *values; /* the last coordinate changes fastest */
    long value_count;
} icg_data;

/* Reads a Radiance data file: the number of dimensions, then `begin end
 * count` for each (or `0 0 count` and the count points), then the values.
 * Errors name the file and line. */
icg_status icg_data_load(const char *path, icg_data **data, icg_error *err);
void icg_data_free(icg_data *data);

/* The value at pt (one coordinate per dimension), linear between grid
 * points; past the grid it extrapolates for one division and then falls
 * off as 1/distance, as Radiance's does. */
double icg_data_value(const icg_data *data, const double *pt);

#endif
