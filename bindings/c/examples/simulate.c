/* The paper's forward-thrust case (runtime/cli/scenarios/forward_thrust.toml: 10 N on
 * each helical drive, the sliding masses' weight cancelled by the ballast, 20 s from
 * rest) through maarco.h: the library gives the state derivative, this program
 * integrates it with its own fixed-step RK4 and prints the final state.
 *
 *   cc -std=c99 -I bindings/c/include bindings/c/examples/simulate.c \
 *      target/release/libmaarco_c.a -lm -lpthread -ldl -o simulate && ./simulate
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "maarco.h"

#define N 13 /* y = [x, y, z, qw, qx, qy, qz, u1..u6] */

static int set_input(const maarco_model *m, double *w, const char *name, double v) {
    int i = maarco_input_index(m, name);
    if (i < 0) { fprintf(stderr, "no input %s\n", name); return 0; }
    w[i] = v;
    return 1;
}

int main(int argc, char **argv) {
    const maarco_model *m = maarco_model_find("maarco");
    size_t np = maarco_param_count(m), nw = maarco_input_count(m), i, k;
    double *params = malloc(np * sizeof *params), *w = malloc(nw * sizeof *w);
    double y[N] = {0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0}, k1[N], k2[N], k3[N], k4[N], t[N];
    double duration = 20.0, h;
    long steps = argc > 1 ? atol(argv[1]) : 4000, s;
    int err = 0;
    maarco_workspace *ws;
    for (i = 0; i < np; i++) params[i] = NAN; /* every parameter at its default */
    for (i = 0; i < nw; i++) w[i] = maarco_input_default(m, i);
    if (!(set_input(m, w, "T2", 10) && set_input(m, w, "T5", 10) &&
          set_input(m, w, "B2", 4.905) && set_input(m, w, "B5", 4.905))) return 1;
    ws = maarco_workspace_new(m, params, &err);
    if (!ws) { fprintf(stderr, "%s\n", maarco_error_message(err)); return 1; }
    h = duration / (double)steps;
    for (s = 0; s < steps && !err; s++) {
        err = maarco_workspace_derivative(ws, y, w, k1);
        for (k = 0; k < N; k++) t[k] = y[k] + 0.5 * h * k1[k];
        if (!err) err = maarco_workspace_derivative(ws, t, w, k2);
        for (k = 0; k < N; k++) t[k] = y[k] + 0.5 * h * k2[k];
        if (!err) err = maarco_workspace_derivative(ws, t, w, k3);
        for (k = 0; k < N; k++) t[k] = y[k] + h * k3[k];
        if (!err) err = maarco_workspace_derivative(ws, t, w, k4);
        for (k = 0; k < N; k++) y[k] += h / 6.0 * (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k]);
    }
    if (err) { fprintf(stderr, "step %ld: %s\n", s, maarco_error_message(err)); return 1; }
    printf("t %.17g\n", duration);
    printf("position %.17g %.17g %.17g\n", y[0], y[1], y[2]);
    printf("quaternion %.17g %.17g %.17g %.17g\n", y[3], y[4], y[5], y[6]);
    printf("speeds %.17g %.17g %.17g %.17g %.17g %.17g\n", y[7], y[8], y[9], y[10], y[11], y[12]);
    maarco_workspace_free(ws);
    free(params);
    free(w);
    return 0;
}
