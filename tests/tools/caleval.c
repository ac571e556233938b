/* caleval: evaluates .cal expressions with src/cal and prints them, for comparing with Radiance's rcalc and rtrace.
 *
 *   caleval [-r] [-f file.cal] [-e 'defs'] [-c N=value] [-a v1,v2,...] [-b count] [--] expr ...
 *
 * -r loads the ray's names and rayinit.cal (RAYPATH), -f and -e add
 * definitions in order, -c sets channel $N, -a the real arguments. Prints
 * each expression's value (%.17g) on its own line; with -b, instead
 * evaluates each expression `count` times on changing ray points (a new ray
 * each time) and prints evaluations per second. Exit status 1 when an
 * evaluation counted an error, 2 on bad input. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cal/cal.h"

static int usage(void)
{
    fprintf(stderr, "usage: caleval [-r] [-f file] [-e defs] [-c N=value] [-a v,...] [-b count] expr ...\n");
    return 2;
}

int main(int argc, char **argv)
{
    icg_cal *cal;
    icg_error err;
    double chan[64] = {0}, args[64];
    int nargs = 0;
    long bench = 0;
    if (icg_cal_create(&cal, &err)) {
        fprintf(stderr, "caleval: %s\n", err.message);
        return 2;
    }
    int i = 1, status = 0;
    for (; i < argc && argv[i][0] == '-' && argv[i][1]; i++) {
        const char *o = argv[i];
        icg_status st = ICG_OK;
        if (!strcmp(o, "--")) {
            i++;
            break;
        }
        if (!strcmp(o, "-r"))
            st = icg_cal_load_ray_names(cal, &err);
        else if (i + 1 >= argc)
            return usage();
        else if (!strcmp(o, "-f"))
            st = icg_cal_load_file(cal, argv[++i], NULL, &err);
        else if (!strcmp(o, "-e"))
            st = icg_cal_load_string(cal, argv[++i], "(-e)", &err);
        else if (!strcmp(o, "-c")) {
            int n;
            double v;
            if (sscanf(argv[++i], "%d=%lf", &n, &v) != 2 || n < 1 || n > 64)
                return usage();
            chan[n - 1] = v;
        } else if (!strcmp(o, "-a")) {
            for (char *p = argv[++i]; *p && nargs < 64;) {
                char *end;
                args[nargs++] = strtod(p, &end);
                if (end == p)
                    return usage();
                p = *end == ',' ? end + 1 : end;
            }
        } else if (!strcmp(o, "-b"))
            bench = atol(argv[++i]);
        else
            return usage();
        if (st) {
            fprintf(stderr, "caleval: %s\n", err.message);
            icg_cal_free(cal);
            return 2;
        }
    }
    int n = argc - i;
    icg_cal_expr *ex = calloc(n ? (size_t)n : 1, sizeof *ex);
    for (int k = 0; k < n; k++)
        if (icg_cal_compile(cal, argv[i + k], "(expression)", &ex[k], &err)) {
            fprintf(stderr, "caleval: %s\n", err.message);
            return 2;
        }
    if (icg_cal_finalize(cal, &err)) {
        fprintf(stderr, "caleval: %s\n", err.message);
        return 2;
    }
    icg_cal_state *s;
    if (icg_cal_state_create(cal, &s, &err)) {
        fprintf(stderr, "caleval: %s\n", err.message);
        return 2;
    }
    icg_cal_env env = {chan, 64, args, nargs};
    for (int k = 0; k < n; k++) {
        if (bench > 0) {
            struct timespec t0, t1;
            double sum = 0;
            clock_gettime(CLOCK_MONOTONIC, &t0);
            for (long j = 0; j < bench; j++) {
                chan[6] = 0.001 * (double)j, chan[7] = 0.0007 * (double)j, chan[8] = 0.3;
                icg_cal_state_new_ray(s);
                sum += icg_cal_eval(cal, ex[k], s, &env);
            }
            clock_gettime(CLOCK_MONOTONIC, &t1);
            double dt = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
            printf("%.3g evaluations/s  %s  (checksum %.6g)\n", (double)bench / dt, argv[i + k], sum);
        } else {
            icg_cal_state_new_ray(s);
            printf("%.17g\n", icg_cal_eval(cal, ex[k], s, &env));
        }
    }
    if (icg_cal_state_errors(s))
        status = 1;
    for (int k = 0; k < icg_cal_warning_count(cal); k++)
        fprintf(stderr, "caleval: warning: %s\n", icg_cal_warning(cal, k));
    icg_cal_state_free(s);
    icg_cal_free(cal);
    free(ex);
    return status;
}
