/* plot.c: BFM (or the flicker index) against frame as a PNG, drawn by
 * gnuplot (like thesis Figure 5.3): the data go to a temporary file, the script down a pipe, the picture
 * to an atomic output (a temporary renamed into place once gnuplot succeeded, or a device written
 * through). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "base/atomicfile.h"
#include "eval.h"

/* A gnuplot single-quoted string: quotes are doubled. */
static void put_quoted(FILE *fp, const char *s)
{
    fputc('\'', fp);
    for (; *s; s++) {
        if (*s == '\'')
            fputc('\'', fp);
        fputc(*s, fp);
    }
    fputc('\'', fp);
}

static icg_status write_data(const icg_plot_series *series, int count, char *path, size_t size, icg_error *err)
{
    snprintf(path, size, "%s/icgrid-plot-XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    int fd = mkstemp(path);
    FILE *fp = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!fp) {
        if (fd >= 0)
            close(fd);
        return icg_error_set(err, ICG_ERR_IO, "cannot make a temporary file for the plot's data");
    }
    for (int s = 0; s < count; s++) { /* one gnuplot data block a series */
        for (int t = 0; t < series[s].count; t++)
            fprintf(fp, "%.9g %.9g\n", series[s].frames[t], series[s].values[t]);
        fprintf(fp, "\n\n");
    }
    if (fclose(fp)) {
        unlink(path);
        return icg_error_set(err, ICG_ERR_IO, "cannot write the plot's data to %s", path);
    }
    return ICG_OK;
}

icg_status icg_plot_lines_to(const icg_plot_series *series, int count, const char *title, const char *ylabel,
                             icg_atomic_file *af, icg_error *err)
{
    char data[4096];
    icg_status st = write_data(series, count, data, sizeof data, err);
    if (st)
        return st;
    /* gnuplot opens the picture by name: the temporary, or the device */
    fflush(af->fp);
    FILE *gp = popen("gnuplot 2>/dev/null", "w");
    if (!gp) {
        unlink(data);
        return icg_error_set(err, ICG_ERR_IO, "cannot run gnuplot (install gnuplot-nox: scripts/deps.sh)");
    }
    fprintf(gp, "set terminal pngcairo size 960,480 font 'sans,10'\nset output ");
    put_quoted(gp, icg_atomic_write_path(af));
    fprintf(gp, "\nset title ");
    put_quoted(gp, title);
    fprintf(gp, "\nset xlabel 'frame'\nset ylabel ");
    put_quoted(gp, ylabel);
    fprintf(gp, "\nset grid\nset key top right\nset format y '%%.1e'\nplot ");
    for (int s = 0; s < count; s++) {
        fprintf(gp, "%s", s ? ", " : "");
        put_quoted(gp, data);
        fprintf(gp, " index %d with lines lw 1.5 title ", s);
        put_quoted(gp, series[s].name);
        fprintf(gp, " noenhanced"); /* series are named after folders: an _ is no subscript there */
    }
    fprintf(gp, "\n");
    int rc = pclose(gp);
    unlink(data);
    if (rc != 0)
        return icg_error_set(err, ICG_ERR_IO, "gnuplot failed drawing %s (is gnuplot with pngcairo installed? "
                                              "scripts/deps.sh installs gnuplot-nox)", af->path);
    return ICG_OK;
}

icg_status icg_plot_lines(const icg_plot_series *series, int count, const char *title, const char *ylabel,
                          const char *path, icg_error *err)
{
    icg_atomic_file af;
    icg_status st = icg_atomic_open(&af, path, err);
    if (!st)
        st = icg_plot_lines_to(series, count, title, ylabel, &af, err);
    if (st) {
        icg_atomic_abort(&af);
        return st;
    }
    return icg_atomic_commit(&af, err);
}
