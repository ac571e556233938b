/* data.c: Radiance's data files (brightdata, colordata, mixdata, light
 * distributions such as IES fixtures turned into .dat): a grid of values
 * over up to ICG_DATA_MAX_DIMS coordinates, regular or with the points
 * listed, interpolated linearly between grid points. Past the grid's end
 * the value extrapolates for one more division and then tapers to zero
 * harmonically, as Radiance's does, so a distribution never blows up. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/input.h"
#include "pattern_internal.h"

#define MAX_DATA_VALUES (64L << 20) /* 256 MiB of floats: a data file, not a disk */

typedef icg_word_reader reader;

/* The next number of a data file. */
static icg_status next_number(reader *r, double *v, const char *what, icg_error *err)
{
    char word[ICG_WORD_MAX];
    bool at_end;
    icg_status st = icg_next_word(r, word, &at_end, what, err);
    if (st)
        return st;
    if (at_end)
        return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: the file ends where %s was expected", r->path, r->line,
                             what);
    char *end;
    *v = strtod(word, &end);
    if (*end || end == word || !isfinite(*v))
        return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: expected %s, got '%s'", r->path, r->line, what, word);
    return ICG_OK;
}

static icg_status read_dimension(reader *r, icg_data_dim *d, int k, long *total, icg_error *err)
{
    double beg, end, count;
    icg_status st;
    if ((st = next_number(r, &beg, "the start of a dimension", err)) ||
        (st = next_number(r, &end, "the end of a dimension", err)) ||
        (st = next_number(r, &count, "the number of points of a dimension", err)))
        return st;
    if (count != floor(count) || count < 2 || count > MAX_DATA_VALUES)
        return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: dimension %d needs at least 2 points, got %g", r->path,
                             r->line, k + 1, count);
    d->count = (int)count;
    if (*total > MAX_DATA_VALUES / d->count)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: more than %ld values", r->path, MAX_DATA_VALUES);
    *total *= d->count;
    d->points = NULL;
    if (beg != end) {
        d->origin = beg;
        d->size = end - beg;
        return ICG_OK;
    }
    /* `0 0 n` and then the n points, rising or falling */
    if (!(d->points = malloc((size_t)d->count * sizeof *d->points)))
        return icg_error_set(err, ICG_ERR_NOMEM, "out of memory reading %s", r->path);
    for (int j = 0; j < d->count; j++)
        if ((st = next_number(r, &d->points[j], "a point of a dimension", err)))
            return st;
    for (int j = 1; j < d->count; j++)
        if ((d->points[j] > d->points[j - 1]) != (d->points[1] > d->points[0]) || d->points[j] == d->points[j - 1])
            return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: the points of dimension %d must rise or fall",
                                 r->path, r->line, k + 1);
    d->origin = d->points[0];
    d->size = d->points[d->count - 1] - d->points[0];
    return ICG_OK;
}

icg_status icg_data_load(const char *path, icg_data **out, icg_error *err)
{
    *out = NULL;
    reader r = {.path = path, .line = 1};
    icg_status opened = icg_input_open(path, "r", "data file", &r.fp, NULL, err);
    if (opened)
        return opened;
    icg_data *d = calloc(1, sizeof *d);
    icg_status st = d ? ICG_OK : icg_error_set(err, ICG_ERR_NOMEM, "out of memory");
    double dims = 0;
    if (!st)
        st = next_number(&r, &dims, "the number of dimensions", err);
    if (!st && (dims != floor(dims) || dims < 1 || dims > ICG_DATA_MAX_DIMS))
        st = icg_error_set(err, ICG_ERR_INPUT, "%s:%d: a data file has 1 to %d dimensions, got %g", path, r.line,
                           ICG_DATA_MAX_DIMS, dims);
    long total = 1;
    if (!st)
        d->dims = (int)dims;
    for (int k = 0; !st && k < d->dims; k++)
        st = read_dimension(&r, &d->dim[k], k, &total, err);
    if (!st && !(d->values = malloc((size_t)total * sizeof *d->values)))
        st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the %ld values of %s", total, path);
    for (long i = 0; !st && i < total; i++) {
        double v;
        if (!(st = next_number(&r, &v, "a data value", err)))
            d->values[i] = (float)v;
    }
    fclose(r.fp);
    if (st) {
        icg_data_free(d);
        return st;
    }
    d->value_count = total;
    *out = d;
    return ICG_OK;
}

void icg_data_free(icg_data *d)
{
    if (!d)
        return;
    for (int k = 0; k < d->dims; k++)
        free(d->dim[k].points);
    free(d->values);
    free(d);
}

/* Where x falls along one dimension: the cell index i (0 .. count-2) and the
 * weights of its two ends, extrapolated and tapered past the grid. */
static void cell(const icg_data_dim *d, double x, int *index, double *w0, double *w1)
{
    double u; /* position in cells */
    int i;
    if (!d->points) {
        u = (x - d->origin) / d->size * (d->count - 1);
        i = u < 0 ? 0 : u > d->count - 2 ? d->count - 2 : (int)u;
    } else {
        bool rising = d->size > 0;
        int lo = 0, hi = d->count - 1; /* find the last point at or before x */
        if (rising ? x <= d->points[0] : x >= d->points[0]) {
            i = 0;
        } else {
            while (hi - lo > 1) {
                int mid = (lo + hi) / 2;
                if (rising ? d->points[mid] <= x : d->points[mid] >= x)
                    lo = mid;
                else
                    hi = mid;
            }
            i = lo > d->count - 2 ? d->count - 2 : lo;
        }
        u = i + (x - d->points[i]) / (d->points[i + 1] - d->points[i]);
    }
    if (u > i + 2) { /* beyond one division past the end: tapers off as 1/distance */
        *w0 = 1.0 / (i - 1 - u);
        *w1 = -2.0 * *w0;
    } else if (u < i - 1) {
        *w1 = 1.0 / (u - i);
        *w0 = -2.0 * *w1;
    } else {
        *w0 = i + 1 - u;
        *w1 = u - i;
    }
    *index = i;
}

double icg_data_value(const icg_data *d, const double *pt)
{
    /* multilinear: the sum over the 2^dims corners of the cell */
    int index[ICG_DATA_MAX_DIMS];
    double w[ICG_DATA_MAX_DIMS][2];
    for (int k = 0; k < d->dims; k++)
        cell(&d->dim[k], pt[k], &index[k], &w[k][0], &w[k][1]);
    double sum = 0;
    for (int corner = 0; corner < 1 << d->dims; corner++) {
        double weight = 1;
        long offset = 0;
        for (int k = 0; k < d->dims; k++) {
            int bit = corner >> k & 1;
            weight *= w[k][bit];
            offset = offset * d->dim[k].count + index[k] + bit; /* later dimensions change faster */
        }
        if (weight != 0)
            sum += weight * d->values[offset];
    }
    return sum;
}

void icg_data_vector(const icg_data *d, const double *pt, double *out)
{
    /* multilinear over the leading dimensions, the last one whole */
    int lead = d->dims - 1, count = d->dim[lead].count;
    int index[ICG_DATA_MAX_DIMS];
    double w[ICG_DATA_MAX_DIMS][2];
    for (int k = 0; k < lead; k++)
        cell(&d->dim[k], pt[k], &index[k], &w[k][0], &w[k][1]);
    for (int j = 0; j < count; j++)
        out[j] = 0;
    for (int corner = 0; corner < 1 << lead; corner++) {
        double weight = 1;
        long offset = 0;
        for (int k = 0; k < lead; k++) {
            int bit = corner >> k & 1;
            weight *= w[k][bit];
            offset = offset * d->dim[k].count + index[k] + bit;
        }
        if (weight == 0)
            continue;
        const float *v = d->values + offset * count;
        for (int j = 0; j < count; j++)
            out[j] += weight * v[j];
    }
}
