/* textmask: prints where a text pattern (src/pattern/text.c) is foreground
 * over a grid of points on a plane z = Z, for comparing with Radiance.
 *
 *   textmask [-k bright|color|mix] [-g X0 Y0 X1 Y1 NX NY] [-z Z] [-r]
 *            FONT STRING... -- REAL...
 *
 * FONT STRING... are the pattern's string arguments from the font on (a
 * text file, or `. word ...`), REAL... its real arguments. The grid has NX
 * by NY points at the middles of the cells of the rectangle; rows are
 * printed from the top (Y1) down, '#' foreground and '.' background. With
 * -r it prints instead, in the same order, one ray a line for rtrace:
 * origin (x, y, Z+1), direction (0, 0, -1). Exit status 2 on bad input. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pattern/pattern.h"

static int usage(void)
{
    fprintf(stderr, "usage: textmask [-k bright|color|mix] [-g X0 Y0 X1 Y1 NX NY] [-z Z] [-r] FONT STRING... -- "
                    "REAL...\n");
    return 2;
}

static bool number(const char *s, double *v)
{
    char *end;
    *v = strtod(s, &end);
    return end != s && !*end;
}

int main(int argc, char **argv)
{
    icg_text_kind kind = ICG_TEXT_BRIGHT;
    double g[6] = {0, 0, 1, 1, 64, 32}, z = 0;
    bool rays = false;
    int i = 1;
    for (; i < argc && argv[i][0] == '-' && argv[i][1] && strcmp(argv[i], "--"); i++) {
        if (!strcmp(argv[i], "-r")) {
            rays = true;
        } else if (!strcmp(argv[i], "-k") && i + 1 < argc) {
            const char *k = argv[++i];
            kind = !strcmp(k, "bright") ? ICG_TEXT_BRIGHT : !strcmp(k, "color") ? ICG_TEXT_COLOR : ICG_TEXT_MIX;
            if (strcmp(k, "bright") && strcmp(k, "color") && strcmp(k, "mix"))
                return usage();
        } else if (!strcmp(argv[i], "-g") && i + 6 < argc) {
            for (int k = 0; k < 6; k++)
                if (!number(argv[++i], &g[k]))
                    return usage();
        } else if (!strcmp(argv[i], "-z") && i + 1 < argc) {
            if (!number(argv[++i], &z))
                return usage();
        } else {
            return usage();
        }
    }
    int nx = (int)g[4], ny = (int)g[5];
    if (nx < 1 || ny < 1 || nx > 100000 || ny > 100000 || (double)nx != g[4] || (double)ny != g[5])
        return usage();
    int first = i, sep = i;
    while (sep < argc && strcmp(argv[sep], "--"))
        sep++;
    int nstrings = sep - first;
    if (sep >= argc || nstrings < 2)
        return usage();
    int nreals = argc - sep - 1;
    double *reals = malloc((size_t)(nreals ? nreals : 1) * sizeof *reals);
    if (!reals)
        return 2;
    for (int k = 0; k < nreals; k++)
        if (!number(argv[sep + 1 + k], &reals[k])) {
            free(reals);
            return usage();
        }
    icg_error err;
    icg_text_args args;
    icg_text *text = NULL;
    icg_status st = icg_text_args_parse(kind, reals, nreals, &args, &err);
    free(reals);
    if (!st && nstrings == 2)
        st = icg_text_from_file(argv[first], argv[first + 1], &args, &text, &err);
    else if (!st)
        st = icg_text_from_words(argv[first], (const char *const *)argv + first + 2, nstrings - 2, &args, &text,
                                 &err);
    if (st) {
        fprintf(stderr, "textmask: %s\n", err.message);
        return icg_error_exit_code(st);
    }
    char *row = malloc((size_t)nx + 2);
    if (!row) {
        icg_text_free(text);
        return 1;
    }
    for (int r = 0; r < ny; r++) {
        double y = g[3] - (r + 0.5) * (g[3] - g[1]) / ny;
        for (int c = 0; c < nx; c++) {
            double x = g[0] + (c + 0.5) * (g[2] - g[0]) / nx;
            if (rays)
                printf("%.17g %.17g %.17g 0 0 -1\n", x, y, z + 1);
            else
                row[c] = icg_text_inside(text, (double[3]){x, y, z}) ? '#' : '.';
        }
        if (!rays) {
            row[nx] = '\n';
            row[nx + 1] = '\0';
            fputs(row, stdout);
        }
    }
    free(row);
    icg_text_free(text);
    return 0;
}
