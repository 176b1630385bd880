/* A second, independent FMI 3.0 importer: loads an FMU's binary with dlopen, looks up all
 * of the standard's functions, and drives Model Exchange (with its own fixed-step RK4)
 * and Co-Simulation by hand through the standard's own headers (fmi3FunctionTypes.h:
 * FMPy's copy), checking the results against expected final positions and the error
 * paths against fmi3Error plus a logged message. Run by bindings/fmi/tests/test_fmu.py:
 *
 *   importer LIBRARY TOKEN T_END VR_X VR_Y VR_Z VR_DER_X VR_U1 X Y Z [VR=VALUE ...]
 *
 * VR_X.. are the value references of the outputs x, y, z, VR_DER_X and VR_U1 those of
 * der(x) and u1, X, Y, Z the expected positions at T_END (from `maarco paper`); VR=VALUE
 * are the inputs to set. The run must stay level (d der(x) / d u1 = 1 at its end). Prints
 * one line per check, exits 0 if all pass. */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h" /* the types, and fmi3Version */

#define NX 13

static int failures = 0;
static int errors_logged = 0;
static char last_message[4096];

static void check(int ok, const char *what) {
    printf("%s: %s\n", ok ? "ok" : "FAILED", what);
    if (!ok) failures++;
}

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                   fmi3String message) {
    (void)env;
    (void)category;
    if (status == fmi3Error) errors_logged++;
    strncpy(last_message, message ? message : "", sizeof last_message - 1);
}

/* Every function of fmi3FunctionTypes.h, by name. */
static const char *const NAMES[] = {
    "fmi3GetVersion", "fmi3SetDebugLogging", "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation", "fmi3InstantiateScheduledExecution", "fmi3FreeInstance",
    "fmi3EnterInitializationMode", "fmi3ExitInitializationMode", "fmi3EnterEventMode",
    "fmi3Terminate", "fmi3Reset", "fmi3GetFloat32", "fmi3GetFloat64", "fmi3GetInt8",
    "fmi3GetUInt8", "fmi3GetInt16", "fmi3GetUInt16", "fmi3GetInt32", "fmi3GetUInt32",
    "fmi3GetInt64", "fmi3GetUInt64", "fmi3GetBoolean", "fmi3GetString", "fmi3GetBinary",
    "fmi3GetClock", "fmi3SetFloat32", "fmi3SetFloat64", "fmi3SetInt8", "fmi3SetUInt8",
    "fmi3SetInt16", "fmi3SetUInt16", "fmi3SetInt32", "fmi3SetUInt32", "fmi3SetInt64",
    "fmi3SetUInt64", "fmi3SetBoolean", "fmi3SetString", "fmi3SetBinary", "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies", "fmi3GetVariableDependencies",
    "fmi3GetFMUState", "fmi3SetFMUState", "fmi3FreeFMUState", "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState", "fmi3DeserializeFMUState", "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative", "fmi3EnterConfigurationMode", "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal", "fmi3GetIntervalFraction", "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction", "fmi3SetIntervalDecimal", "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal", "fmi3SetShiftFraction", "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates", "fmi3EnterContinuousTimeMode", "fmi3CompletedIntegratorStep",
    "fmi3SetTime", "fmi3SetContinuousStates", "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators", "fmi3GetContinuousStates", "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators", "fmi3GetNumberOfContinuousStates", "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives", "fmi3DoStep", "fmi3ActivateModelPartition",
};

static void *lib;

/* The symbol `name`, as the function pointer type the header gives it. */
#define LOAD(type, name) \
    type *name;          \
    *(void **)(&name) = dlsym(lib, #name)

typedef struct {
    fmi3ValueReference vr;
    double value;
} Setting;

int main(int argc, char **argv) {
    if (argc < 12) {
        fprintf(stderr, "usage: importer LIBRARY TOKEN T_END VR_X VR_Y VR_Z VR_DER_X VR_U1 X Y Z [VR=VALUE ...]\n");
        return 2;
    }
    const char *token = argv[2];
    double t_end = atof(argv[3]);
    fmi3ValueReference pos_vr[3];
    double expected[3];
    for (int i = 0; i < 3; i++) {
        pos_vr[i] = (fmi3ValueReference)strtoul(argv[4 + i], NULL, 10);
        expected[i] = atof(argv[9 + i]);
    }
    fmi3ValueReference der_x = (fmi3ValueReference)strtoul(argv[7], NULL, 10);
    fmi3ValueReference u1 = (fmi3ValueReference)strtoul(argv[8], NULL, 10);
    int n_set = argc - 12;
    Setting *set = calloc((size_t)(n_set > 0 ? n_set : 1), sizeof *set);
    for (int i = 0; i < n_set; i++) {
        char *eq = strchr(argv[12 + i], '=');
        if (!eq) {
            fprintf(stderr, "not VR=VALUE: %s\n", argv[12 + i]);
            return 2;
        }
        set[i].vr = (fmi3ValueReference)strtoul(argv[12 + i], NULL, 10);
        set[i].value = atof(eq + 1);
    }

    lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 1;
    }
    size_t n_names = sizeof NAMES / sizeof NAMES[0];
    size_t found = 0;
    for (size_t i = 0; i < n_names; i++) {
        if (dlsym(lib, NAMES[i])) {
            found++;
        } else {
            printf("missing: %s\n", NAMES[i]);
        }
    }
    check(n_names == 75 && found == n_names, "all 75 functions of fmi3FunctionTypes.h are exported");

    LOAD(fmi3GetVersionTYPE, fmi3GetVersion);
    LOAD(fmi3InstantiateModelExchangeTYPE, fmi3InstantiateModelExchange);
    LOAD(fmi3InstantiateCoSimulationTYPE, fmi3InstantiateCoSimulation);
    LOAD(fmi3FreeInstanceTYPE, fmi3FreeInstance);
    LOAD(fmi3EnterInitializationModeTYPE, fmi3EnterInitializationMode);
    LOAD(fmi3ExitInitializationModeTYPE, fmi3ExitInitializationMode);
    LOAD(fmi3EnterContinuousTimeModeTYPE, fmi3EnterContinuousTimeMode);
    LOAD(fmi3UpdateDiscreteStatesTYPE, fmi3UpdateDiscreteStates);
    LOAD(fmi3SetFloat64TYPE, fmi3SetFloat64);
    LOAD(fmi3GetFloat64TYPE, fmi3GetFloat64);
    LOAD(fmi3SetTimeTYPE, fmi3SetTime);
    LOAD(fmi3SetContinuousStatesTYPE, fmi3SetContinuousStates);
    LOAD(fmi3GetContinuousStatesTYPE, fmi3GetContinuousStates);
    LOAD(fmi3GetContinuousStateDerivativesTYPE, fmi3GetContinuousStateDerivatives);
    LOAD(fmi3GetNumberOfContinuousStatesTYPE, fmi3GetNumberOfContinuousStates);
    LOAD(fmi3CompletedIntegratorStepTYPE, fmi3CompletedIntegratorStep);
    LOAD(fmi3DoStepTYPE, fmi3DoStep);
    LOAD(fmi3GetFMUStateTYPE, fmi3GetFMUState);
    LOAD(fmi3SetFMUStateTYPE, fmi3SetFMUState);
    LOAD(fmi3FreeFMUStateTYPE, fmi3FreeFMUState);
    LOAD(fmi3SerializedFMUStateSizeTYPE, fmi3SerializedFMUStateSize);
    LOAD(fmi3SerializeFMUStateTYPE, fmi3SerializeFMUState);
    LOAD(fmi3DeserializeFMUStateTYPE, fmi3DeserializeFMUState);
    LOAD(fmi3TerminateTYPE, fmi3Terminate);
    LOAD(fmi3GetDirectionalDerivativeTYPE, fmi3GetDirectionalDerivative);
    if (found != n_names) return 1;

    check(strcmp(fmi3GetVersion(), fmi3Version) == 0, "fmi3GetVersion is the header's fmi3Version");

    /* A token that is not the binary's: NULL, and the reason logged. */
    errors_logged = 0;
    fmi3Instance bad = fmi3InstantiateModelExchange("bad", "{not-a-token}", NULL, fmi3False,
                                                    fmi3True, NULL, logger);
    check(bad == NULL && errors_logged == 1 && strstr(last_message, "instantiationToken"),
          "a foreign instantiation token gives NULL and a logged reason");

    /* ---- Model Exchange, integrated here by RK4 ---- */
    fmi3Instance me = fmi3InstantiateModelExchange("me", token, NULL, fmi3False, fmi3True,
                                                   NULL, logger);
    check(me != NULL, "Model Exchange instance");
    if (!me) return 1;
    size_t nx = 0;
    check(fmi3GetNumberOfContinuousStates(me, &nx) == fmi3OK && nx == NX, "13 continuous states");
    for (int i = 0; i < n_set; i++) {
        check(fmi3SetFloat64(me, &set[i].vr, 1, &set[i].value, 1) == fmi3OK, "an input set by value reference");
    }
    errors_logged = 0;
    double x[NX], k[4][NX], tmp[NX];
    check(fmi3GetContinuousStateDerivatives(me, x, NX) == fmi3Error && errors_logged == 1,
          "derivatives before fmi3EnterInitializationMode: fmi3Error, logged");
    check(fmi3EnterInitializationMode(me, fmi3False, 0.0, 0.0, fmi3True, t_end) == fmi3OK, "enter initialization");
    check(fmi3ExitInitializationMode(me) == fmi3OK, "exit initialization");
    fmi3Boolean need, term, nominals, values, next_defined;
    fmi3Float64 next;
    check(fmi3UpdateDiscreteStates(me, &need, &term, &nominals, &values, &next_defined, &next) == fmi3OK
              && !need && !term && !next_defined,
          "no discrete states, no events");
    check(fmi3EnterContinuousTimeMode(me) == fmi3OK, "continuous-time mode");
    check(fmi3GetContinuousStates(me, x, NX) == fmi3OK, "initial state");
    double h = 2e-3;
    long steps = (long)floor(t_end / h + 0.5);
    int ok = 1;
    for (long s = 0; s < steps && ok; s++) {
        double t = s * h;
        const double c[4] = {0.0, 0.5, 0.5, 1.0};
        for (int stage = 0; stage < 4 && ok; stage++) {
            for (int i = 0; i < NX; i++) tmp[i] = x[i] + (stage ? c[stage] * h * k[stage - 1][i] : 0.0);
            ok = fmi3SetTime(me, t + c[stage] * h) == fmi3OK
                 && fmi3SetContinuousStates(me, tmp, NX) == fmi3OK
                 && fmi3GetContinuousStateDerivatives(me, k[stage], NX) == fmi3OK;
        }
        for (int i = 0; i < NX; i++) x[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
        fmi3Boolean enter, stop;
        ok = ok && fmi3SetContinuousStates(me, x, NX) == fmi3OK
             && fmi3CompletedIntegratorStep(me, fmi3True, &enter, &stop) == fmi3OK && !enter && !stop;
    }
    check(ok, "RK4 through the Model Exchange functions");
    double pos[3];
    check(fmi3GetFloat64(me, pos_vr, 3, pos, 3) == fmi3OK, "the outputs x, y, z");
    double worst = 0.0;
    for (int i = 0; i < 3; i++) worst = fmax(worst, fabs(pos[i] - expected[i]));
    printf("Model Exchange by RK4 (h = %g): x, y, z = %.12g %.12g %.12g, largest difference %.3g m\n",
           h, pos[0], pos[1], pos[2], worst);
    check(worst <= 1e-6, "Model Exchange by RK4 ends within 1e-6 m of maarco paper");

    /* A directional derivative through all nine arguments: level, d der(x) / d u1 = 1. */
    {
        double seed = 1.0, sens = 0.0;
        check(fmi3GetDirectionalDerivative(me, &der_x, 1, &u1, 1, &seed, 1, &sens, 1) == fmi3OK
                  && fabs(sens - 1.0) < 1e-9,
              "fmi3GetDirectionalDerivative: d der(x) / d u1 = 1 at a level attitude");
    }

    /* Bad calls: fmi3Error, each with a logged message, and the instance still works. */
    errors_logged = 0;
    fmi3ValueReference nowhere = 100000;
    double v = 0.0;
    check(fmi3GetFloat64(me, &nowhere, 1, &v, 1) == fmi3Error && errors_logged == 1
              && strstr(last_message, "unknown value reference 100000"),
          "an unknown value reference: fmi3Error, named in the log");
    check(fmi3GetFloat64(me, pos_vr, 1, NULL, 1) == fmi3Error && errors_logged == 2
              && strstr(last_message, "NULL"),
          "a NULL values array: fmi3Error, logged");
    check(fmi3SetContinuousStates(me, x, 12) == fmi3Error && errors_logged == 3,
          "the wrong number of states: fmi3Error, logged");
    check(fmi3DoStep(me, 0.0, 0.1, fmi3True, &need, &term, &values, &next) == fmi3Error
              && errors_logged == 4 && strstr(last_message, "Co-Simulation"),
          "fmi3DoStep on a Model Exchange instance: fmi3Error, logged");
    check(fmi3ExitInitializationMode(NULL) == fmi3Error, "a NULL instance: fmi3Error");
    check(fmi3GetFloat64(me, pos_vr, 1, &v, 1) == fmi3OK && v == pos[0],
          "after the errors the instance still answers");
    check(fmi3Terminate(me) == fmi3OK, "terminate");
    fmi3FreeInstance(me);
    fmi3FreeInstance(NULL);

    /* ---- Co-Simulation: our integrator ---- */
    fmi3Instance cs = fmi3InstantiateCoSimulation("cs", token, NULL, fmi3False, fmi3True,
                                                  fmi3False, fmi3False, NULL, 0, NULL, logger, NULL);
    check(cs != NULL, "Co-Simulation instance");
    if (!cs) return 1;
    for (int i = 0; i < n_set; i++) fmi3SetFloat64(cs, &set[i].vr, 1, &set[i].value, 1);
    check(fmi3EnterInitializationMode(cs, fmi3True, 1e-10, 0.0, fmi3False, 0.0) == fmi3OK
              && fmi3ExitInitializationMode(cs) == fmi3OK,
          "initialization with a tolerance");
    double t = 0.0, dt = 0.05, half = t_end / 2;
    fmi3Boolean event, early;
    fmi3Float64 last;
    ok = 1;
    while (t < half - 1e-9 && ok) {
        ok = fmi3DoStep(cs, t, dt, fmi3True, &event, &term, &early, &last) == fmi3OK && last > t;
        t = last;
    }
    fmi3FMUState saved = NULL;
    check(ok && fmi3GetFMUState(cs, &saved) == fmi3OK && saved != NULL, "fmi3GetFMUState halfway");
    size_t size = 0;
    check(fmi3SerializedFMUStateSize(cs, saved, &size) == fmi3OK && size > 0, "its serialized size");
    unsigned char *bytes = malloc(size);
    check(fmi3SerializeFMUState(cs, saved, bytes, size) == fmi3OK, "serialized");
    double t_half = t;
    while (t < t_end - 1e-9 && ok) {
        ok = fmi3DoStep(cs, t, dt, fmi3True, &event, &term, &early, &last) == fmi3OK;
        t = last;
    }
    double first[3], again[3], third[3];
    check(ok && fmi3GetFloat64(cs, pos_vr, 3, first, 3) == fmi3OK, "Co-Simulation to the end");
    worst = 0.0;
    for (int i = 0; i < 3; i++) worst = fmax(worst, fabs(first[i] - expected[i]));
    printf("Co-Simulation, %g s steps: x, y, z = %.12g %.12g %.12g, largest difference %.3g m\n",
           dt, first[0], first[1], first[2], worst);
    check(worst <= 1e-6, "Co-Simulation ends within 1e-6 m of maarco paper");
    /* Back to halfway, twice: from the saved state and from its bytes. */
    for (int pass = 0; pass < 2; pass++) {
        fmi3FMUState from = saved;
        if (pass == 1) {
            from = NULL;
            check(fmi3DeserializeFMUState(cs, bytes, size, &from) == fmi3OK, "deserialized");
        }
        check(fmi3SetFMUState(cs, from) == fmi3OK, "fmi3SetFMUState");
        t = t_half;
        ok = 1;
        while (t < t_end - 1e-9 && ok) {
            ok = fmi3DoStep(cs, t, dt, fmi3True, &event, &term, &early, &last) == fmi3OK;
            t = last;
        }
        double *out = pass == 0 ? again : third;
        int same = ok && fmi3GetFloat64(cs, pos_vr, 3, out, 3) == fmi3OK;
        if (pass == 0) {
            check(same && memcmp(out, first, sizeof first) == 0,
                  "the run from the saved state repeats the first bit for bit");
        } else {
            /* A serialized state has no integrator memory: it starts afresh there. */
            double d = 0.0;
            for (int i = 0; i < 3; i++) d = fmax(d, fabs(out[i] - first[i]));
            printf("the run from the deserialized state: %.3g m from the first\n", d);
            check(same && d <= 1e-7, "the run from the deserialized state repeats it to the tolerance");
        }
        if (pass == 1) fmi3FreeFMUState(cs, &from);
    }
    errors_logged = 0;
    bytes[0] ^= 0xff;
    fmi3FMUState broken = NULL;
    check(fmi3DeserializeFMUState(cs, bytes, size, &broken) == fmi3Error && broken == NULL
              && errors_logged == 1,
          "damaged state bytes: fmi3Error, logged");
    check(fmi3DoStep(cs, t + 1.0, dt, fmi3True, &event, &term, &early, &last) == fmi3Error
              && errors_logged == 2 && strstr(last_message, "currentCommunicationPoint"),
          "a step from the wrong time: fmi3Error, logged");
    check(fmi3FreeFMUState(cs, &saved) == fmi3OK && saved == NULL, "fmi3FreeFMUState");
    check(fmi3Terminate(cs) == fmi3OK, "terminate");
    fmi3FreeInstance(cs);
    free(bytes);
    free(set);
    dlclose(lib);
    printf("%s\n", failures ? "C importer: FAILED" : "C importer: all checks passed");
    return failures ? 1 : 0;
}
