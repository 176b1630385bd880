/* Nanoseconds per call through the C library, in a plain loop: the method of
 * scripts/pydy_maarco.py --time (which runs this beside PyDy's C and the Rust call,
 * `--ours`). Reads q[6], u[6], the inputs and the parameters of model maarco
 * (`maarco models` order) from stdin; prints one line per way of calling:
 *
 *   workspace            maarco_workspace_eval, configuration cached (q, u, T2 move)
 *   workspace_moving_M   maarco_workspace_eval, theta_A moves every call (M rebuilt)
 *   eval                 maarco_eval from the parameters (rho and theta_A move), as PyDy's C
 *
 *   cc -O2 -I bindings/c/include bindings/c/examples/timing.c \
 *      target/release/libmaarco_c.a -lm -lpthread -ldl -o timing
 *   ./timing [ITERS [REPS [MODE]]] < state.txt      (MODE: one of the three; default all)
 */
#define _POSIX_C_SOURCE 199309L /* clock_gettime under -std=c99 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "maarco.h"

#define MAX 64

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e9 + ts.tv_nsec;
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv) {
    const maarco_model *m = maarco_model_find("maarco");
    size_t np = maarco_param_count(m), nw = maarco_input_count(m), i;
    long iters = argc > 1 ? atol(argv[1]) : 100000;
    int reps = argc > 2 ? atoi(argv[2]) : 31, mode, k, err = 0;
    int t2 = maarco_input_index(m, "T2"), ta = maarco_input_index(m, "theta_A");
    double q0[6], u0[6], w0[MAX], p0[MAX], q[6], u[6], w[MAX], p[MAX], M[36], f[6], qd[6];
    double *times = malloc(sizeof(double) * (size_t)reps);
    const char *names[3] = {"workspace", "workspace_moving_M", "eval"};
    volatile double sink = 0.0;
    maarco_workspace *ws;
    for (i = 0; i < 6; i++) if (scanf("%lf", &q0[i]) != 1) return 2;
    for (i = 0; i < 6; i++) if (scanf("%lf", &u0[i]) != 1) return 2;
    for (i = 0; i < nw; i++) if (scanf("%lf", &w0[i]) != 1) return 2;
    for (i = 0; i < np; i++) if (scanf("%lf", &p0[i]) != 1) return 2;
    ws = maarco_workspace_new(m, p0, &err);
    if (!ws) { fprintf(stderr, "%s\n", maarco_error_message(err)); return 1; }
    for (i = 0; i < 6; i++) { q[i] = q0[i]; u[i] = u0[i]; }
    for (i = 0; i < nw; i++) w[i] = w0[i];
    for (i = 0; i < np; i++) p[i] = p0[i];
    err = maarco_workspace_eval(ws, q, u, w, M, f, qd);
    if (err) { fprintf(stderr, "%s\n", maarco_error_message(err)); return 1; }
    printf("values");
    for (i = 0; i < 36; i++) printf(" %.17g", M[i]);
    for (i = 0; i < 6; i++) printf(" %.17g", f[i]);
    for (i = 0; i < 6; i++) printf(" %.17g", qd[i]);
    printf("\n");
    for (mode = 0; mode < 3; mode++) {
        if (argc > 3 && strcmp(argv[3], names[mode]) != 0) continue;
        for (k = 0; k < reps; k++) {
            double t0 = now();
            long it;
            for (it = 0; it < iters; it++) {
                /* vary the state slightly: nothing can be hoisted */
                double e = (double)(it & 15) * 1e-9;
                q[3] = q0[3] + e;
                u[0] = u0[0] + e;
                if (mode == 0) {
                    w[t2] = w0[t2] + e;
                    err |= maarco_workspace_eval(ws, q, u, w, M, f, qd);
                } else if (mode == 1) {
                    w[ta] = w0[ta] + e;
                    err |= maarco_workspace_eval(ws, q, u, w, M, f, qd);
                } else {
                    w[ta] = w0[ta] + e;
                    p[0] = p0[0] + e;
                    err |= maarco_eval(m, p, q, u, w, M, f, qd);
                }
                sink += M[0] + f[5] + qd[5];
            }
            times[k] = (now() - t0) / (double)iters;
        }
        qsort(times, (size_t)reps, sizeof(double), cmp);
        printf("%s: median %.1f, min %.1f, max %.1f ns over %d x %ld\n", names[mode],
               times[reps / 2], times[0], times[reps - 1], reps, iters);
        w[ta] = w0[ta];
    }
    maarco_workspace_free(ws);
    free(times);
    if (err) { fprintf(stderr, "%s\n", maarco_error_message(err)); return 1; }
    return sink == 12345.678;
}
