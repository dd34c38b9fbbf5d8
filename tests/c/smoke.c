/* C ABI smoke test of the avalanche_simsol FMU: loads the shared library with dlopen, checks
 * refusals, steps the Fig. 4 scenario with h = 0.01 s, round-trips a serialized state into a
 * second instance and prints the final outputs, so the calling test can compare them with the
 * native run. No Rust or Python in between: only the standard's fmi2Functions.h (the copy FMPy
 * ships).
 *
 * usage: smoke LIBRARY GUID and the 7 value references of smoke_common.h
 * prints lines "name value" and exits 0 when every check passed. */

#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "smoke_common.h"

#define LOAD(name) LOAD_AS(__typeof__(name), name)

static int n_errors_logged = 0;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env;
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s] %s (status %d): ", category, name, status);
    vfprintf(stderr, message, args);
    fprintf(stderr, "\n");
    va_end(args);
    if (status >= fmi2Error) n_errors_logged++;
}

int main(int argc, char **argv) {
    struct smoke_args args;
    if (smoke_args(argc, argv, &args)) return 2;

    LOAD(fmi2GetVersion)
    LOAD(fmi2GetTypesPlatform)
    LOAD(fmi2Instantiate)
    LOAD(fmi2FreeInstance)
    LOAD(fmi2SetupExperiment)
    LOAD(fmi2EnterInitializationMode)
    LOAD(fmi2ExitInitializationMode)
    LOAD(fmi2Reset)
    LOAD(fmi2SetReal)
    LOAD(fmi2GetReal)
    LOAD(fmi2GetInteger)
    LOAD(fmi2DoStep)
    LOAD(fmi2Terminate)
    LOAD(fmi2GetFMUstate)
    LOAD(fmi2FreeFMUstate)
    LOAD(fmi2SerializedFMUstateSize)
    LOAD(fmi2SerializeFMUstate)
    LOAD(fmi2DeSerializeFMUstate)
    LOAD(fmi2SetFMUstate)

    CHECK(strcmp(p_fmi2GetVersion(), "2.0") == 0);
    CHECK(strcmp(p_fmi2GetTypesPlatform(), "default") == 0);

    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};

    /* Refusals: wrong GUID, a type that is neither interface, no callbacks. */
    CHECK(p_fmi2Instantiate("bad", fmi2CoSimulation, "{not-the-guid}", NULL, &cb, fmi2False, fmi2False) == NULL);
    CHECK(p_fmi2Instantiate("me", 7, args.token, NULL, &cb, fmi2False, fmi2False) == NULL);
    CHECK(p_fmi2Instantiate("nocb", fmi2CoSimulation, args.token, NULL, NULL, fmi2False, fmi2False) == NULL);
    CHECK(n_errors_logged == 2);

    fmi2Component a = p_fmi2Instantiate("a", fmi2CoSimulation, args.token, NULL, &cb, fmi2False, fmi2False);
    CHECK(a != NULL);
    /* An illegal call: stepping before initialization. Then only reset helps. */
    CHECK(p_fmi2DoStep(a, 0.0, 0.01, fmi2True) == fmi2Error);
    CHECK(p_fmi2EnterInitializationMode(a) == fmi2Error);
    CHECK(p_fmi2Reset(a) == fmi2OK);

    fmi2Real par[3] = FIG4_PARAMETERS;
    CHECK(p_fmi2SetReal(a, args.par_vr, 3, par) == fmi2OK);
    const double h = FIG4_H, t_end = FIG4_T_END;
    CHECK(p_fmi2SetupExperiment(a, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK);
    CHECK(p_fmi2EnterInitializationMode(a) == fmi2OK);
    CHECK(p_fmi2ExitInitializationMode(a) == fmi2OK);

    double t = 0.0;
    fmi2FMUstate saved = NULL;
    double t_saved = 0.0;
    int steps = 0;
    while (t + h <= t_end) {
        CHECK(p_fmi2DoStep(a, t, h, fmi2False) == fmi2OK);
        t += h;
        steps++;
        if (steps == 1000) {
            CHECK(p_fmi2GetFMUstate(a, &saved) == fmi2OK);
            t_saved = t;
        }
    }
    fmi2Real out[3];
    fmi2Integer mode;
    CHECK(p_fmi2GetReal(a, args.out_vr, 3, out) == fmi2OK);
    CHECK(p_fmi2GetInteger(a, &args.out_vr[3], 1, &mode) == fmi2OK);
    printf("steps %d\nt %.17g\nx_c %.17g\nu_c %.17g\nsemi_length %.17g\nmode %d\n", steps, t, out[0], out[1], out[2], mode);

    /* Serialize the state after 1000 steps, restore it into a second instance, replay. */
    size_t size = 0;
    CHECK(p_fmi2SerializedFMUstateSize(a, saved, &size) == fmi2OK);
    fmi2Byte *bytes = malloc(size);
    CHECK(bytes != NULL);
    CHECK(p_fmi2SerializeFMUstate(a, saved, bytes, size) == fmi2OK);
    CHECK(p_fmi2FreeFMUstate(a, &saved) == fmi2OK && saved == NULL);

    fmi2Component b = p_fmi2Instantiate("b", fmi2CoSimulation, args.token, NULL, &cb, fmi2False, fmi2False);
    CHECK(b != NULL);
    fmi2FMUstate restored = NULL;
    CHECK(p_fmi2DeSerializeFMUstate(b, bytes, size, &restored) == fmi2OK);
    /* Truncated bytes are an error, not a crash (and put b into the error state). */
    fmi2FMUstate junk = NULL;
    int before = n_errors_logged;
    CHECK(p_fmi2DeSerializeFMUstate(b, bytes, size - 1, &junk) == fmi2Error && junk == NULL);
    CHECK(n_errors_logged == before + 1);
    /* Setting a state is allowed in the error state and leaves it. */
    CHECK(p_fmi2SetFMUstate(b, restored) == fmi2OK);
    CHECK(p_fmi2FreeFMUstate(b, &restored) == fmi2OK);
    free(bytes);
    double tb = t_saved;
    while (tb + h <= t_end) {
        CHECK(p_fmi2DoStep(b, tb, h, fmi2False) == fmi2OK);
        tb += h;
    }
    fmi2Real out_b[3];
    CHECK(p_fmi2GetReal(b, args.out_vr, 3, out_b) == fmi2OK);
    CHECK(memcmp(out, out_b, sizeof out) == 0);
    printf("replay bit-exact\n");

    CHECK(p_fmi2Terminate(a) == fmi2OK);
    CHECK(p_fmi2DoStep(a, t, h, fmi2False) == fmi2Error);
    p_fmi2FreeInstance(a);
    p_fmi2FreeInstance(b);
    dlclose(args.lib);
    return 0;
}
