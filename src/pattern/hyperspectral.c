/* hyperspectral.c: Radiance 6's hyperspectral pictures (.hsr), for
 * specpict: a Radiance header (lines up to an empty one; FORMAT=
 * Radiance_spectra, NCOMP=N, WAVELENGTH_SPLITS= four wavelengths, longest
 * first, of which the first and last bound the bands; PIXASPECT= any
 * number of times), the resolution line "-Y rows +X columns" (top row
 * first), then rows x columns pixels of N+1 bytes, not run-length encoded:
 * N mantissas and their common exponent e, each band (m + 0.5) 2^(e-136),
 * 0 where e is 0. The grid is laid out as Radiance's getspec lays it. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/input.h"
#include "pattern.h"

#define MAX_VALUES (64L << 20) /* as data files: 256 MiB of floats */
#define MAX_LINE 4096

/* One header line into buf, without its newline; false at the end of the file. */
static bool read_line(FILE *fp, char *buf, size_t size, bool *too_long)
{
    size_t n = 0;
    int c;
    *too_long = false;
    while ((c = getc(fp)) != EOF && c != '\n') {
        if (n + 1 < size)
            buf[n++] = (char)c;
        else
            *too_long = true;
    }
    buf[n] = '\0';
    return c != EOF || n > 0;
}

static icg_status parse_header(FILE *fp, const char *path, int *nc, double wl[2], double *aspect, int *line,
                               icg_error *err)
{
    char buf[MAX_LINE];
    bool too_long, have_format = false, have_splits = false;
    *nc = 0;
    *aspect = 1;
    for (*line = 1;; ++*line) {
        if (!read_line(fp, buf, sizeof buf, &too_long))
            return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: the file ends in its header", path, *line);
        if (*line == 1 && strncmp(buf, "#?", 2) != 0)
            return icg_error_set(err, ICG_ERR_INPUT, "%s:1: not a Radiance picture (it does not start with #?)",
                                 path);
        if (!buf[0])
            break;
        if (too_long)
            continue; /* a long command line: nothing of ours */
        char *end;
        if (!strncmp(buf, "FORMAT=", 7)) {
            char *f = buf + 7;
            while (*f == ' ' || *f == '\t')
                f++;
            size_t n = strlen(f);
            while (n && (f[n - 1] == ' ' || f[n - 1] == '\t' || f[n - 1] == '\r'))
                f[--n] = '\0';
            if (strcmp(f, "Radiance_spectra") != 0)
                return icg_error_set(err, ICG_ERR_INPUT,
                                     "%s:%d: FORMAT=%s: a hyperspectral picture is FORMAT=Radiance_spectra", path,
                                     *line, f);
            have_format = true;
        } else if (!strncmp(buf, "NCOMP=", 6)) {
            long v = strtol(buf + 6, &end, 10);
            if (end == buf + 6 || v < 4 || v > ICG_SPECTRUM_MAX_BANDS)
                return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: %s: a hyperspectral picture has 4 to %d bands",
                                     path, *line, buf, ICG_SPECTRUM_MAX_BANDS);
            *nc = (int)v;
        } else if (!strncmp(buf, "WAVELENGTH_SPLITS=", 18)) {
            double w[4];
            const char *at = buf + 18;
            for (int k = 0; k < 4; k++) {
                w[k] = strtod(at, &end);
                if (end == at || !isfinite(w[k]))
                    return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: %s: expected four wavelengths", path, *line,
                                         buf);
                at = end;
            }
            if (!(w[0] > w[3] && w[3] >= 1))
                return icg_error_set(err, ICG_ERR_INPUT,
                                     "%s:%d: %s: the wavelengths run from the longest to the shortest, above 1 nm",
                                     path, *line, buf);
            wl[0] = w[0];
            wl[1] = w[3];
            have_splits = true;
        } else if (!strncmp(buf, "PIXASPECT=", 10)) {
            double a = strtod(buf + 10, &end);
            if (end == buf + 10 || !(a > 0) || !isfinite(a))
                return icg_error_set(err, ICG_ERR_INPUT, "%s:%d: %s: expected a positive pixel aspect", path,
                                     *line, buf);
            *aspect *= a;
        }
    }
    if (!have_format)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: no FORMAT=Radiance_spectra in its header: not a hyperspectral "
                             "picture", path);
    if (!*nc)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: no NCOMP= (the number of bands) in its header", path);
    if (!have_splits)
        return icg_error_set(err, ICG_ERR_INPUT, "%s: no WAVELENGTH_SPLITS= in its header", path);
    return ICG_OK;
}

icg_status icg_hyperspectral_load(const char *path, icg_data **out, double wl[2], icg_error *err)
{
    *out = NULL;
    FILE *fp;
    icg_status opened = icg_input_open(path, "rb", "hyperspectral picture", &fp, NULL, err);
    if (opened)
        return opened;
    int nc, line;
    double aspect;
    icg_status st = parse_header(fp, path, &nc, wl, &aspect, &line, err);
    char buf[MAX_LINE];
    bool too_long;
    long rows = 0, cols = 0;
    if (!st) {
        line++;
        char tail;
        if (!read_line(fp, buf, sizeof buf, &too_long) || too_long ||
            sscanf(buf, "-Y %ld +X %ld %c", &rows, &cols, &tail) != 2)
            st = icg_error_set(err, ICG_ERR_INPUT, "%s:%d: expected the resolution \"-Y rows +X columns\", got '%.60s'",
                               path, line, buf);
        else if (rows < 2 || cols < 2 || rows > MAX_VALUES / cols / nc)
            st = icg_error_set(err, ICG_ERR_INPUT, "%s:%d: %ld x %ld pixels: a picture for specpict has 2 x 2 to "
                               "%ld values", path, line, cols, rows, MAX_VALUES);
    }
    icg_data *d = NULL;
    unsigned char *scan = NULL;
    if (!st) {
        d = calloc(1, sizeof *d);
        scan = malloc((size_t)cols * (nc + 1));
        if (d)
            d->values = malloc((size_t)rows * cols * nc * sizeof *d->values);
        if (!d || !scan || !d->values)
            st = icg_error_set(err, ICG_ERR_NOMEM, "out of memory for the picture %s", path);
    }
    for (long y = rows - 1; !st && y >= 0; y--) { /* the file's first row is the top */
        if (fread(scan, (size_t)(nc + 1), (size_t)cols, fp) != (size_t)cols) {
            st = icg_error_set(err, ICG_ERR_INPUT, "%s: the file ends after %ld of its %ld rows of pixels", path,
                               rows - 1 - y, rows);
            break;
        }
        for (long x = 0; x < cols; x++) {
            const unsigned char *px = scan + x * (nc + 1);
            double f = px[nc] ? ldexp(1.0, px[nc] - 136) : 0;
            float *v = d->values + ((size_t)y * cols + x) * nc;
            for (int k = 0; k < nc; k++)
                v[k] = (float)((px[k] + 0.5) * f);
        }
    }
    fclose(fp);
    free(scan);
    if (st) {
        icg_data_free(d);
        return st;
    }
    d->dims = 3;
    double ysize = 1, xsize = 1;
    if (cols <= rows * aspect)
        ysize = aspect * rows / cols;
    else
        xsize = cols / (rows * aspect);
    d->dim[0] = (icg_data_dim){.origin = 0, .size = ysize, .count = (int)rows};
    d->dim[1] = (icg_data_dim){.origin = 0, .size = xsize, .count = (int)cols};
    double span = wl[1] - wl[0]; /* negative: from the longest */
    d->dim[2] = (icg_data_dim){.origin = wl[0] + 0.5 * span / nc, .size = span * (nc - 1) / nc, .count = nc};
    d->value_count = rows * cols * nc;
    *out = d;
    return ICG_OK;
}
