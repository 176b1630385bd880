/* A test of the C API through maarco.h, as a C program uses it (bindings/c/tests/
 * c_programs.rs compiles it against libmaarco_c.a and runs it).
 *
 *   api_test            every error path and convention; exit 0 when all hold
 *   api_test eval FILE  evaluate the points of FILE, parameters and inputs filled by
 *                       name, and print M, f, q' and the Jacobians (the Rust test
 *                       compares them with the independent reference)
 *
 * FILE: blocks of lines "model NAME", "param NAME VALUE", "input NAME VALUE",
 * "q v1..v6", "u v1..v6", "end"; unnamed parameters are NAN (their defaults), unnamed
 * inputs their defaults.
 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "maarco.h"

static int failures = 0, checks = 0;

#define CHECK(cond, ...)                                                  \
    do {                                                                  \
        checks++;                                                         \
        if (!(cond)) {                                                    \
            failures++;                                                   \
            fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__, #cond); \
            fprintf(stderr, __VA_ARGS__);                                 \
            fprintf(stderr, "\n");                                        \
        }                                                                 \
    } while (0)

#define MAX 64

static const double Q[6] = {0.3, -0.2, 0.5, 0.1, -0.15, 0.4};
static const double U[6] = {0.4, 0.05, -0.03, 0.02, -0.04, 0.08};

static void defaults(const maarco_model *m, double *p, double *w) {
    size_t i;
    for (i = 0; i < maarco_param_count(m); i++) p[i] = NAN;
    for (i = 0; i < maarco_input_count(m); i++) w[i] = maarco_input_default(m, i);
}

static int contains(const char *s, const char *part) { return s && strstr(s, part) != NULL; }

/* The registry and the metadata. */
static void test_models(void) {
    size_t n = maarco_model_count(), i, k;
    CHECK(n >= 2, "%zu models", n);
    for (i = 0; i < n; i++) {
        const maarco_model *m = maarco_model_at(i);
        const char *name = maarco_model_name(m);
        CHECK(m != NULL && name != NULL, "model %zu", i);
        CHECK(maarco_model_find(name) == m, "find(%s) is the same handle", name);
        CHECK(maarco_model_title(m) && strlen(maarco_model_title(m)) > 0, "a title");
        CHECK(maarco_param_count(m) > 0 && maarco_param_count(m) <= MAX, "param count");
        CHECK(maarco_input_count(m) > 0 && maarco_input_count(m) <= MAX, "input count");
        for (k = 0; k < maarco_param_count(m); k++) {
            const char *pn = maarco_param_name(m, k);
            CHECK(pn && maarco_param_index(m, pn) == (int)k, "param %zu by name", k);
            CHECK(maarco_param_unit(m, k) && maarco_param_description(m, k), "unit, text");
            /* A derived parameter: NAN default and a formula; else a number, no formula. */
            CHECK(isnan(maarco_param_default(m, k)) == (maarco_param_formula(m, k) != NULL),
                  "%s: default %g, formula %s", pn, maarco_param_default(m, k),
                  maarco_param_formula(m, k) ? maarco_param_formula(m, k) : "none");
            CHECK(maarco_param_domain(m, k) >= MAARCO_DOMAIN_POSITIVE &&
                  maarco_param_domain(m, k) <= MAARCO_DOMAIN_ANY, "domain");
        }
        for (k = 0; k < maarco_input_count(m); k++) {
            const char *in = maarco_input_name(m, k);
            CHECK(in && maarco_input_index(m, in) == (int)k, "input %zu by name", k);
            CHECK(isfinite(maarco_input_default(m, k)) && maarco_input_unit(m, k), "input");
        }
        for (k = 0; k < maarco_configuration_input_count(m); k++) {
            int c = maarco_configuration_input(m, k);
            CHECK(c >= 0 && (size_t)c < maarco_input_count(m), "configuration input %zu", k);
        }
        CHECK(maarco_coordinate_name(m, 5) && !maarco_coordinate_name(m, 6), "coordinates");
        CHECK(maarco_speed_name(m, 0) && !maarco_speed_name(m, 6), "speeds");
    }
    CHECK(maarco_model_at(n) == NULL, "out of range");
    CHECK(maarco_model_find("no such model") == NULL, "unknown model");
    CHECK(maarco_model_find(NULL) == NULL, "NULL name");
    CHECK(maarco_model_name(NULL) == NULL && maarco_param_count(NULL) == 0, "NULL model");
    CHECK(maarco_input_count(NULL) == 0 && isnan(maarco_param_default(NULL, 0)), "NULL model");
    {
        const maarco_model *m = maarco_model_find("maarco");
        size_t np = maarco_param_count(m);
        CHECK(maarco_param_name(m, np) == NULL && isnan(maarco_param_default(m, np)),
              "parameter out of range");
        CHECK(maarco_param_unit(m, (size_t)-1) == NULL, "huge index");
        CHECK(maarco_input_name(m, maarco_input_count(m)) == NULL, "input out of range");
        CHECK(isnan(maarco_input_default(m, maarco_input_count(m))), "input out of range");
        CHECK(maarco_param_index(m, "no_such") == -1 && maarco_param_index(m, NULL) == -1,
              "unknown parameter name");
        CHECK(maarco_input_index(m, "no_such") == -1 && maarco_input_index(NULL, "T2") == -1,
              "unknown input name");
        CHECK(maarco_param_domain(m, np) == -1, "domain out of range");
        CHECK(maarco_configuration_input(m, 99) == -1, "configuration input out of range");
        CHECK(maarco_param_index(m, "rho") == MAARCO_MAARCO_PARAM_rho, "named constant");
        CHECK(maarco_input_index(m, "vF_y") == MAARCO_MAARCO_INPUT_vF_y, "named constant");
        CHECK(np == MAARCO_MAARCO_PARAM_COUNT, "count constant");
    }
    CHECK(strlen(maarco_version()) > 0, "version");
}

/* Every error path of maarco_eval and the workspace, by kind and by message. */
static void test_errors(void) {
    const maarco_model *m = maarco_model_find("maarco");
    double p[MAX], w[MAX], M[36], f[6], qd[6], q[6], r[MAX];
    int e, err = -1;
    maarco_workspace *ws;
    struct { size_t index; } fake = {0};
    const maarco_model *bogus = (const maarco_model *)(const void *)&fake;
    defaults(m, p, w);
    CHECK(maarco_eval(m, p, Q, U, w, M, f, qd) == MAARCO_OK, "the defaults evaluate");
    CHECK(strcmp(maarco_error_message(0), "no error") == 0, "message of 0");
    CHECK(maarco_error_message(123) != NULL && maarco_error_message(-5) != NULL, "no code");

    e = maarco_eval(NULL, p, Q, U, w, M, f, qd);
    CHECK(MAARCO_ERROR_KIND(e) == MAARCO_ERR_NULL_POINTER, "NULL model: %d", e);
    CHECK(contains(maarco_error_message(e), "maarco_eval: argument `m` is NULL"), "%s",
          maarco_error_message(e));
    e = maarco_eval(bogus, p, Q, U, w, M, f, qd);
    CHECK(MAARCO_ERROR_KIND(e) == MAARCO_ERR_UNKNOWN_MODEL, "a pointer that is no handle");
    CHECK(maarco_model_name(bogus) == NULL && maarco_param_count(bogus) == 0, "no handle");
    e = maarco_eval(m, NULL, Q, U, w, M, f, qd);
    CHECK(contains(maarco_error_message(e), "argument `params` is NULL"), "%s",
          maarco_error_message(e));
    e = maarco_eval(m, p, NULL, U, w, M, f, qd);
    CHECK(contains(maarco_error_message(e), "argument `q` is NULL"), "NULL q");
    e = maarco_eval(m, p, Q, U, NULL, M, f, qd);
    CHECK(contains(maarco_error_message(e), "argument `inputs` is NULL"), "NULL inputs");
    e = maarco_eval(m, p, Q, U, w, M, f, NULL);
    CHECK(contains(maarco_error_message(e), "argument `qdot` is NULL"), "NULL qdot");
    e = maarco_jacobians(m, p, Q, U, w, M, M, NULL, M, M);
    CHECK(contains(maarco_error_message(e), "maarco_jacobians: argument `df_dinputs` is NULL"),
          "%s", maarco_error_message(e));

    /* A parameter outside its domain is named; the old values stay usable. */
    p[maarco_param_index(m, "rho")] = -1.0;
    e = maarco_eval(m, p, Q, U, w, M, f, qd);
    CHECK(MAARCO_ERROR_KIND(e) == MAARCO_ERR_PARAM_DOMAIN, "rho < 0: %d", e);
    CHECK(contains(maarco_error_message(e), "parameter `rho`") &&
          contains(maarco_error_message(e), "positive"), "%s", maarco_error_message(e));
    p[maarco_param_index(m, "rho")] = INFINITY;
    CHECK(MAARCO_ERROR_KIND(maarco_eval(m, p, Q, U, w, M, f, qd)) == MAARCO_ERR_PARAM_DOMAIN,
          "an infinite parameter");
    /* A derived one, from a given one: named with its formula. */
    defaults(m, p, w);
    p[maarco_param_index(m, "rho")] = 1e300;
    p[maarco_param_index(m, "l1")] = 1e300;
    e = maarco_eval(m, p, Q, U, w, M, f, qd);
    CHECK(MAARCO_ERROR_KIND(e) == MAARCO_ERR_DERIVED_PARAM_DOMAIN, "derived: %d", e);
    CHECK(contains(maarco_error_message(e), "parameter `m1`") &&
          contains(maarco_error_message(e), "derived as"), "%s", maarco_error_message(e));
    ws = maarco_workspace_new(m, p, &err);
    CHECK(ws == NULL && err == e, "workspace_new refuses it too: %d", err);
    CHECK(maarco_workspace_new(m, p, NULL) == NULL, "err may be NULL");
    CHECK(maarco_workspace_new(NULL, p, &err) == NULL &&
          MAARCO_ERROR_KIND(err) == MAARCO_ERR_NULL_POINTER, "NULL model");

    /* NAN means the default: NAN everywhere equals the resolved defaults given. */
    defaults(m, p, w);
    CHECK(maarco_resolve_params(m, p, r) == MAARCO_OK, "resolve");
    {
        double M2[36], f2[6], qd2[6];
        size_t i;
        int same = 1;
        CHECK(maarco_eval(m, p, Q, U, w, M, f, qd) == MAARCO_OK, "NAN defaults");
        CHECK(maarco_eval(m, r, Q, U, w, M2, f2, qd2) == MAARCO_OK, "given defaults");
        for (i = 0; i < 36; i++) same &= M[i] == M2[i];
        for (i = 0; i < 6; i++) same &= f[i] == f2[i] && qd[i] == qd2[i];
        CHECK(same, "NAN is the default, bit for bit");
        for (i = 0; i < maarco_param_count(m); i++)
            CHECK(isnan(maarco_param_default(m, i)) || r[i] == maarco_param_default(m, i),
                  "resolved default %zu", i);
        CHECK(fabs(r[maarco_param_index(m, "a")] - 0.5 * r[maarco_param_index(m, "b")]) < 1e-15,
              "a derived default follows its formula");
    }

    /* A non-finite state or input is named. */
    memcpy(q, Q, sizeof q);
    q[3] = NAN;
    e = maarco_eval(m, p, q, U, w, M, f, qd);
    CHECK(MAARCO_ERROR_KIND(e) == MAARCO_ERR_NON_FINITE_STATE, "NAN phi: %d", e);
    CHECK(contains(maarco_error_message(e), "q[3] (phi)"), "%s", maarco_error_message(e));
    w[maarco_input_index(m, "T5")] = INFINITY;
    e = maarco_eval(m, p, Q, U, w, M, f, qd);
    CHECK(MAARCO_ERROR_KIND(e) == MAARCO_ERR_NON_FINITE_INPUT, "inf T5: %d", e);
    CHECK(contains(maarco_error_message(e), "input `T5`"), "%s", maarco_error_message(e));

    /* An M that is not positive definite (in the domains, beyond the factorization). */
    defaults(m, p, w);
    p[maarco_param_index(m, "m_px")] = 1e20;
    p[maarco_param_index(m, "m_rov")] = 1e-20;
    w[maarco_input_index(m, "x_p")] = 0.02;
    e = maarco_eval(m, p, Q, U, w, M, f, qd);
    CHECK(MAARCO_ERROR_KIND(e) == MAARCO_ERR_MASS_MATRIX, "indefinite M: %d", e);
    CHECK(contains(maarco_error_message(e), "mass matrix"), "%s", maarco_error_message(e));
    ws = maarco_workspace_new(m, p, &err);
    CHECK(ws != NULL && err == 0, "the parameters are in their domains");
    CHECK(maarco_workspace_eval(ws, Q, U, w, M, f, qd) == e, "the workspace refuses it too");
    defaults(m, p, w);
    CHECK(maarco_workspace_set_params(ws, p) == 0, "new parameters");
    CHECK(maarco_workspace_eval(ws, Q, U, w, M, f, qd) == 0, "and it evaluates");
    CHECK(maarco_workspace_model(ws) == m && maarco_workspace_model(NULL) == NULL, "model");
    p[0] = -1;
    CHECK(MAARCO_ERROR_KIND(maarco_workspace_set_params(ws, p)) == MAARCO_ERR_PARAM_DOMAIN,
          "refused");
    CHECK(maarco_workspace_eval(ws, Q, U, w, M, f, qd) == 0, "the old ones stay");
    CHECK(MAARCO_ERROR_KIND(maarco_workspace_eval(NULL, Q, U, w, M, f, qd)) ==
          MAARCO_ERR_NULL_POINTER, "NULL workspace");
    {
        double y[13] = {0}, yd[13];
        e = maarco_workspace_derivative(ws, y, w, yd);
        CHECK(MAARCO_ERROR_KIND(e) == MAARCO_ERR_NON_FINITE_STATE, "zero quaternion: %d", e);
        y[3] = 1.0;
        CHECK(maarco_workspace_derivative(ws, y, w, yd) == 0 && yd[3] == 0.0, "at rest");
        y[8] = NAN;
        e = maarco_workspace_derivative(ws, y, w, yd);
        CHECK(contains(maarco_error_message(e), "y[8] (u2)"), "%s", maarco_error_message(e));
    }
    maarco_workspace_free(ws);
    maarco_workspace_free(NULL);
}

/* The workspace equals the stateless calls, bit for bit, and dM_dinputs is there. */
static void test_workspace(void) {
    size_t k, i, n;
    for (k = 0; k < maarco_model_count(); k++) {
        const maarco_model *m = maarco_model_at(k);
        double p[MAX], w[MAX], M[36], f[6], qd[6], M2[36], f2[6], qd2[6];
        double a[5][36], b[5][36], dw[6 * MAX], dw2[6 * MAX], dm[4 * 36 * 4];
        int same = 1, err = 0;
        maarco_workspace *ws;
        defaults(m, p, w);
        p[maarco_param_index(m, "m_px")] = 0.6;
        w[maarco_input_index(m, "T2")] = 7.0;
        w[maarco_input_index(m, "y_p")] = 0.03;
        ws = maarco_workspace_new(m, p, &err);
        CHECK(ws && err == 0, "workspace of %s", maarco_model_name(m));
        n = maarco_input_count(m);
        CHECK(maarco_workspace_eval(ws, Q, U, w, M, f, qd) == 0, "workspace eval");
        CHECK(maarco_eval(m, p, Q, U, w, M2, f2, qd2) == 0, "eval");
        for (i = 0; i < 36; i++) same &= M[i] == M2[i] && M[i] == M[(i % 6) * 6 + i / 6];
        for (i = 0; i < 6; i++) same &= f[i] == f2[i] && qd[i] == qd2[i];
        CHECK(same, "%s: the workspace is maarco_eval", maarco_model_name(m));
        CHECK(maarco_configuration_input_count(m) <= 4, "room for dM");
        CHECK(maarco_workspace_jacobians(ws, Q, U, w, a[0], a[1], dw, dm, a[2], a[3]) == 0, "j");
        CHECK(maarco_jacobians(m, p, Q, U, w, b[0], b[1], dw2, b[2], b[3]) == 0, "jacobians");
        for (i = 0; i < 36; i++) same &= a[0][i] == b[0][i] && a[1][i] == b[1][i] &&
                                         a[2][i] == b[2][i] && a[3][i] == b[3][i];
        for (i = 0; i < 6 * n; i++) same &= dw[i] == dw2[i];
        CHECK(same, "%s: the workspace's Jacobians are maarco_jacobians'", maarco_model_name(m));
        /* dM/dy_p: a central difference of M in y_p. */
        {
            int c = maarco_input_index(m, "y_p");
            size_t z;
            double h = 1e-6, worst = 0;
            for (z = 0; z < maarco_configuration_input_count(m); z++)
                if (maarco_configuration_input(m, z) == c) break;
            w[c] = 0.03 + h;
            maarco_eval(m, p, Q, U, w, M, f, qd);
            w[c] = 0.03 - h;
            maarco_eval(m, p, Q, U, w, M2, f2, qd2);
            for (i = 0; i < 36; i++) {
                double d = (M[i] - M2[i]) / (2 * h) - dm[z * 36 + i];
                if (fabs(d) > worst) worst = fabs(d);
            }
            CHECK(worst < 1e-6, "dM/dy_p against a central difference: %g", worst);
            w[c] = 0.03;
        }
        CHECK(maarco_workspace_jacobians(ws, Q, U, w, a[0], a[1], dw, NULL, a[2], a[3]) == 0,
              "dM_dinputs may be NULL");
        maarco_workspace_free(ws);
    }
}

/* Threads: a workspace each, and the stateless call, all at once, all equal. */
struct job { const maarco_model *m; double f0; int ok; };

static void *worker(void *arg) {
    struct job *j = arg;
    double p[MAX], w[MAX], M[36], f[6], qd[6];
    int i, err;
    maarco_workspace *ws;
    defaults(j->m, p, w);
    ws = maarco_workspace_new(j->m, p, &err);
    j->ok = ws != NULL;
    for (i = 0; i < 20000 && j->ok; i++) {
        double u[6] = {U[0] + 1e-9 * (i & 7), U[1], U[2], U[3], U[4], U[5]};
        j->ok &= maarco_workspace_eval(ws, Q, u, w, M, f, qd) == 0;
        if ((i & 7) == 0) j->ok &= f[0] == j->f0;
        if (i % 1000 == 0) j->ok &= maarco_eval(j->m, p, Q, U, w, M, f, qd) == 0 && f[0] == j->f0;
    }
    maarco_workspace_free(ws);
    return NULL;
}

static void test_threads(void) {
    const maarco_model *m = maarco_model_find("maarco_strip");
    double p[MAX], w[MAX], M[36], f[6], qd[6];
    pthread_t t[4];
    struct job jobs[4];
    int i;
    defaults(m, p, w);
    maarco_eval(m, p, Q, U, w, M, f, qd);
    for (i = 0; i < 4; i++) {
        jobs[i].m = m;
        jobs[i].f0 = f[0];
        jobs[i].ok = 0;
        CHECK(pthread_create(&t[i], NULL, worker, &jobs[i]) == 0, "thread %d", i);
    }
    for (i = 0; i < 4; i++) {
        pthread_join(t[i], NULL);
        CHECK(jobs[i].ok, "thread %d got the single-thread result", i);
    }
}

static void print(const char *name, const double *x, size_t n) {
    size_t i;
    printf("%s", name);
    for (i = 0; i < n; i++) printf(" %.17g", x[i]);
    printf("\n");
}

/* `api_test eval FILE`. */
static int eval_file(const char *path) {
    FILE *in = fopen(path, "r");
    char line[512], name[128];
    const maarco_model *m = NULL;
    double p[MAX], w[MAX], q[6], u[6], v;
    if (!in) { perror(path); return 2; }
    while (fgets(line, sizeof line, in)) {
        if (sscanf(line, "model %127s", name) == 1) {
            m = maarco_model_find(name);
            if (!m) { fprintf(stderr, "unknown model %s\n", name); return 2; }
            defaults(m, p, w);
        } else if (m && sscanf(line, "param %127s %lf", name, &v) == 2) {
            int i = maarco_param_index(m, name);
            if (i < 0) { fprintf(stderr, "no parameter %s\n", name); return 2; }
            p[i] = v;
        } else if (m && sscanf(line, "input %127s %lf", name, &v) == 2) {
            int i = maarco_input_index(m, name);
            if (i < 0) { fprintf(stderr, "no input %s\n", name); return 2; }
            w[i] = v;
        } else if (sscanf(line, "q %lf %lf %lf %lf %lf %lf", &q[0], &q[1], &q[2], &q[3], &q[4], &q[5]) == 6) {
        } else if (sscanf(line, "u %lf %lf %lf %lf %lf %lf", &u[0], &u[1], &u[2], &u[3], &u[4], &u[5]) == 6) {
        } else if (m && strncmp(line, "end", 3) == 0) {
            double M[36], f[6], qd[6], j[4][36], dw[6 * MAX];
            int e = maarco_eval(m, p, q, u, w, M, f, qd);
            if (!e) e = maarco_jacobians(m, p, q, u, w, j[0], j[1], dw, j[2], j[3]);
            if (e) { fprintf(stderr, "%s\n", maarco_error_message(e)); return 1; }
            print("M", M, 36);
            print("f", f, 6);
            print("qdot", qd, 6);
            print("df_dq", j[0], 36);
            print("df_du", j[1], 36);
            print("df_dinputs", dw, 6 * maarco_input_count(m));
            print("dqdot_dq", j[2], 36);
            print("dqdot_du", j[3], 36);
            printf("end\n");
        } else if (line[0] != '\n' && line[0] != '#') {
            fprintf(stderr, "cannot read: %s", line);
            return 2;
        }
    }
    fclose(in);
    return 0;
}

int main(int argc, char **argv) {
    if (argc == 3 && strcmp(argv[1], "eval") == 0) return eval_file(argv[2]);
    test_models();
    test_errors();
    test_workspace();
    test_threads();
    printf("%d checks, %d failed\n", checks, failures);
    return failures != 0;
}
