/* radcmp: compares two Radiance scene texts primitive by primitive:
 * `radcmp A B`.  Modifier, type, name, string and integer arguments must be
 * equal; real arguments agree within 1e-6, absolute or relative to the
 * larger value, whichever is looser.  Comments (#) are ignored; a command
 * line (!...) must match word for word.  Prints "same: N primitives" and
 * exits 0, or prints the first difference and exits 1; 2 for a file that
 * cannot be read or parsed. */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TOLERANCE 1e-6

typedef struct {
    char **w;
    size_t n, cap;
    const char *file;
} words;

static void push(words *t, const char *s, size_t len)
{
    if (t->n == t->cap) {
        t->cap = t->cap ? 2 * t->cap : 1024;
        t->w = realloc(t->w, t->cap * sizeof *t->w);
        if (!t->w) {
            fprintf(stderr, "radcmp: out of memory\n");
            exit(2);
        }
    }
    char *c = malloc(len + 1);
    if (!c) {
        fprintf(stderr, "radcmp: out of memory\n");
        exit(2);
    }
    memcpy(c, s, len);
    c[len] = '\0';
    t->w[t->n++] = c;
}

/* The file's words; a comment runs from '#' to the end of its line, and a
 * command line "!..." is kept as one word. */
static void read_words(const char *file, words *t)
{
    FILE *fp = fopen(file, "r");
    if (!fp) {
        fprintf(stderr, "radcmp: cannot open %s: %s\n", file, strerror(errno));
        exit(2);
    }
    t->file = file;
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    while ((len = getline(&line, &cap, fp)) >= 0) {
        char *p = line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '!') {
            size_t n = strcspn(p, "\r\n");
            push(t, p, n);
            continue;
        }
        for (;;) {
            p += strspn(p, " \t\r\n");
            if (!*p || *p == '#')
                break;
            size_t n = strcspn(p, " \t\r\n");
            push(t, p, n);
            p += n;
        }
    }
    free(line);
    fclose(fp);
}

static long count(const words *t, size_t at, const char *what, size_t prim)
{
    char *end;
    if (at >= t->n) {
        fprintf(stderr, "radcmp: %s: primitive %zu ends before its %s count\n", t->file, prim, what);
        exit(2);
    }
    long v = strtol(t->w[at], &end, 10);
    if (*end || v < 0) {
        fprintf(stderr, "radcmp: %s: primitive %zu: %s count '%s' is no count\n", t->file, prim, what, t->w[at]);
        exit(2);
    }
    if ((size_t)v > t->n - at - 1) {
        fprintf(stderr, "radcmp: %s: primitive %zu: %ld %s arguments, file ends first\n", t->file, prim, v, what);
        exit(2);
    }
    return v;
}

static bool close_enough(double a, double b)
{
    double scale = fmax(1.0, fmax(fabs(a), fabs(b)));
    /* a hair of slack for the decimal rounding of the printed values */
    return fabs(a - b) <= TOLERANCE * scale * (1 + 1e-9);
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: radcmp A.rad B.rad\n");
        return 2;
    }
    words a = {0}, b = {0};
    read_words(argv[1], &a);
    read_words(argv[2], &b);
    size_t i = 0, j = 0, prim = 0;
    int differ = 0;
    while (!differ && (i < a.n || j < b.n)) {
        prim++;
        if (i >= a.n || j >= b.n) {
            const words *more = i < a.n ? &a : &b;
            size_t k = i < a.n ? i : j;
            printf("primitive %zu: only %s has more, starting '%s%s%s'\n", prim, more->file, more->w[k],
                   k + 2 < more->n ? " ... " : "", k + 2 < more->n ? more->w[k + 2] : "");
            differ = 1;
            break;
        }
        if (a.w[i][0] == '!' || b.w[j][0] == '!') {
            if (strcmp(a.w[i], b.w[j])) {
                printf("primitive %zu: command '%s' vs '%s'\n", prim, a.w[i], b.w[j]);
                differ = 1;
            }
            i++, j++;
            continue;
        }
        if (i + 3 > a.n || j + 3 > b.n) {
            printf("primitive %zu: a file ends inside the header\n", prim);
            differ = 1;
            break;
        }
        char head[3][512];
        static const char *const part[3] = {"modifier", "type", "name"};
        for (int k = 0; k < 3 && !differ; k++) {
            snprintf(head[k], sizeof head[k], "%s", a.w[i + k]);
            if (strcmp(a.w[i + k], b.w[j + k])) {
                printf("primitive %zu: %s '%s' vs '%s'\n", prim, part[k], a.w[i + k], b.w[j + k]);
                differ = 1;
            }
        }
        if (differ)
            break;
        i += 3, j += 3;
        static const char *const kind[3] = {"string", "integer", "real"};
        for (int k = 0; k < 3 && !differ; k++) {
            long na = count(&a, i, kind[k], prim), nb = count(&b, j, kind[k], prim);
            if (na != nb) {
                printf("primitive %zu (%s %s %s): %ld vs %ld %s arguments\n", prim, head[0], head[1], head[2], na, nb,
                       kind[k]);
                differ = 1;
                break;
            }
            i++, j++;
            for (long m = 0; m < na; m++, i++, j++) {
                const char *x = a.w[i], *y = b.w[j];
                bool same;
                if (k < 2) {
                    same = !strcmp(x, y);
                } else {
                    char *ex, *ey;
                    double vx = strtod(x, &ex), vy = strtod(y, &ey);
                    same = !*ex && !*ey ? close_enough(vx, vy) || (isnan(vx) && isnan(vy)) : !strcmp(x, y);
                }
                if (!same) {
                    printf("primitive %zu (%s %s %s): %s argument %ld: %s vs %s\n", prim, head[0], head[1], head[2],
                           kind[k], m + 1, x, y);
                    differ = 1;
                    break;
                }
            }
        }
    }
    if (!differ)
        printf("same: %zu primitives\n", prim);
    for (size_t k = 0; k < a.n; k++)
        free(a.w[k]);
    for (size_t k = 0; k < b.n; k++)
        free(b.w[k]);
    free(a.w);
    free(b.w);
    return differ;
}
