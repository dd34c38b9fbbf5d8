/* C ABI smoke test of the FMI 3.0 exports of the avalanche_simsol FMU.
 *
 * Compiled against the standard's fmi3Functions.h (the copy FMPy ships; the exports' signatures
 * are checked against it by tests/python/test_fmu_c_abi.py). The program loads the shared library
 * with dlopen, resolves every function into the standard's function types, steps Fig. 4 with h = 0.01 s in Co-Simulation, replays
 * a serialized state in a second instance, and runs the Model Exchange start: the time event of
 * the series hand-over and finite derivatives at t = 0.
 *
 * usage: fmi3_smoke LIBRARY TOKEN and the 7 value references of smoke_common.h
 * prints lines "name value" and exits 0 when every check passed. */

#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"
#include "smoke_common.h"

_Static_assert(sizeof(fmi3Status) == sizeof(int), "fmi3Status is an int-sized enum");

#define LOAD(name) LOAD_AS(name##TYPE, name)

static int n_errors_logged = 0;

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env;
    fprintf(stderr, "[%s] (status %d): %s\n", category, (int)status, message);
    if (status >= fmi3Error) n_errors_logged++;
}

int main(int argc, char **argv) {
    struct smoke_args args;
    if (smoke_args(argc, argv, &args)) return 2;

    LOAD(fmi3GetVersion)
    LOAD(fmi3InstantiateModelExchange)
    LOAD(fmi3InstantiateCoSimulation)
    LOAD(fmi3FreeInstance)
    LOAD(fmi3EnterInitializationMode)
    LOAD(fmi3ExitInitializationMode)
    LOAD(fmi3Terminate)
    LOAD(fmi3GetFloat64)
    LOAD(fmi3GetInt64)
    LOAD(fmi3SetFloat64)
    LOAD(fmi3GetFMUState)
    LOAD(fmi3SetFMUState)
    LOAD(fmi3FreeFMUState)
    LOAD(fmi3SerializedFMUStateSize)
    LOAD(fmi3SerializeFMUState)
    LOAD(fmi3DeserializeFMUState)
    LOAD(fmi3UpdateDiscreteStates)
    LOAD(fmi3EnterContinuousTimeMode)
    LOAD(fmi3GetContinuousStateDerivatives)
    LOAD(fmi3GetNumberOfContinuousStates)
    LOAD(fmi3DoStep)

    CHECK(strcmp(p_fmi3GetVersion(), "3.0") == 0);

    /* Refusals: wrong token, Event Mode in Co-Simulation. */
    CHECK(p_fmi3InstantiateCoSimulation("bad", "{not-the-token}", NULL, false, false, false, false, NULL, 0, NULL,
                                        logger, NULL) == NULL);
    CHECK(p_fmi3InstantiateCoSimulation("ev", args.token, NULL, false, false, true, false, NULL, 0, NULL, logger, NULL) ==
          NULL);
    CHECK(n_errors_logged == 2);

    fmi3Instance a = p_fmi3InstantiateCoSimulation("a", args.token, NULL, false, false, false, false, NULL, 0, NULL,
                                                   logger, NULL);
    CHECK(a != NULL);
    fmi3Float64 par[3] = FIG4_PARAMETERS;
    CHECK(p_fmi3SetFloat64(a, args.par_vr, 3, par, 3) == fmi3OK);
    CHECK(p_fmi3EnterInitializationMode(a, false, 0.0, 0.0, false, 0.0) == fmi3OK);
    CHECK(p_fmi3ExitInitializationMode(a) == fmi3OK);

    const double h = FIG4_H, t_end = FIG4_T_END;
    double t = 0.0, t_saved = 0.0;
    int steps = 0;
    fmi3FMUState saved = NULL;
    while (t + h <= t_end) {
        fmi3Boolean event = true, terminate = true, early = true;
        fmi3Float64 last = -1.0;
        CHECK(p_fmi3DoStep(a, t, h, false, &event, &terminate, &early, &last) == fmi3OK);
        CHECK(!event && !terminate && !early && last == t + h);
        t += h;
        steps++;
        if (steps == 1000) {
            CHECK(p_fmi3GetFMUState(a, &saved) == fmi3OK);
            t_saved = t;
        }
    }
    fmi3Float64 out[3];
    fmi3Int64 mode;
    CHECK(p_fmi3GetFloat64(a, args.out_vr, 3, out, 3) == fmi3OK);
    CHECK(p_fmi3GetInt64(a, &args.out_vr[3], 1, &mode, 1) == fmi3OK);
    printf("steps %d\nt %.17g\nx_c %.17g\nu_c %.17g\nsemi_length %.17g\nmode %lld\n", steps, t, out[0], out[1],
           out[2], (long long)mode);

    size_t size = 0;
    CHECK(p_fmi3SerializedFMUStateSize(a, saved, &size) == fmi3OK);
    fmi3Byte *bytes = malloc(size);
    CHECK(bytes != NULL);
    CHECK(p_fmi3SerializeFMUState(a, saved, bytes, size) == fmi3OK);
    CHECK(p_fmi3FreeFMUState(a, &saved) == fmi3OK && saved == NULL);
    fmi3Instance b = p_fmi3InstantiateCoSimulation("b", args.token, NULL, false, false, false, false, NULL, 0, NULL,
                                                   logger, NULL);
    CHECK(b != NULL);
    fmi3FMUState restored = NULL;
    CHECK(p_fmi3DeserializeFMUState(b, bytes, size, &restored) == fmi3OK);
    CHECK(p_fmi3SetFMUState(b, restored) == fmi3OK);
    CHECK(p_fmi3FreeFMUState(b, &restored) == fmi3OK);
    free(bytes);
    double tb = t_saved;
    while (tb + h <= t_end) {
        fmi3Boolean event, terminate, early;
        fmi3Float64 last;
        CHECK(p_fmi3DoStep(b, tb, h, false, &event, &terminate, &early, &last) == fmi3OK);
        tb += h;
    }
    fmi3Float64 out_b[3];
    CHECK(p_fmi3GetFloat64(b, args.out_vr, 3, out_b, 3) == fmi3OK);
    CHECK(memcmp(out, out_b, sizeof out) == 0);
    printf("replay bit-exact\n");
    CHECK(p_fmi3Terminate(a) == fmi3OK);
    p_fmi3FreeInstance(a);
    p_fmi3FreeInstance(b);

    /* Model Exchange: six states, the series' hand-over as a time event, finite derivatives at t = 0. */
    fmi3Instance m = p_fmi3InstantiateModelExchange("m", args.token, NULL, false, false, NULL, logger);
    CHECK(m != NULL);
    size_t nx = 0;
    CHECK(p_fmi3GetNumberOfContinuousStates(m, &nx) == fmi3OK && nx == 6);
    CHECK(p_fmi3EnterInitializationMode(m, false, 0.0, 0.0, false, 0.0) == fmi3OK);
    CHECK(p_fmi3ExitInitializationMode(m) == fmi3OK);
    fmi3Boolean need, term, nominals, values, defined;
    fmi3Float64 next = 0.0;
    CHECK(p_fmi3UpdateDiscreteStates(m, &need, &term, &nominals, &values, &defined, &next) == fmi3OK);
    CHECK(!need && !term && defined && next > 0.0);
    CHECK(p_fmi3EnterContinuousTimeMode(m) == fmi3OK);
    fmi3Float64 dx[6];
    CHECK(p_fmi3GetContinuousStateDerivatives(m, dx, 6) == fmi3OK);
    for (int i = 0; i < 6; i++) CHECK(isfinite(dx[i]));
    CHECK(dx[1] > 0.0);
    printf("handover %.17g\n", next);
    p_fmi3FreeInstance(m);
    dlclose(args.lib);
    return 0;
}
