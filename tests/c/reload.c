/* A host that loads the FMU afresh for every run, as a master of a parameter study does:
 * dlopen, fmi2Instantiate (Co-Simulation), initialize, one step, fmi2FreeInstance, dlclose, and
 * again. Prints how much the process grew over the measured cycles (after a warm-up, so that
 * the C library's own caches are in place), by two measures: the resident set (RSS) and the bytes
 * the allocator holds in use (mallinfo2). Compiled against the standard's fmi2Functions.h.
 *
 * usage: reload LIBRARY GUID CYCLES
 * prints "cycles N", "rss_growth_bytes N", "heap_growth_bytes N" and exits 0, or 1 after a
 * message when a call failed. */

#include <dlfcn.h>
#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "fmi2Functions.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env;
    (void)name;
    (void)category;
    if (status >= fmi2Error) fprintf(stderr, "FMU error: %s\n", message);
}

/* The resident set in bytes. */
static long rss_bytes(void) {
    long pages = 0, resident = 0;
    FILE *f = fopen("/proc/self/statm", "r");
    if (!f) return -1;
    if (fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = -1;
    fclose(f);
    return resident * sysconf(_SC_PAGESIZE);
}

/* The bytes the allocator holds in use: small blocks and mmapped ones. */
static long heap_bytes(void) {
    struct mallinfo2 m = mallinfo2();
    return (long)(m.uordblks + m.hblkhd);
}

/* One load, run and unload; 0 when every call returned fmi2OK. */
static int cycle(const char *library, const char *guid) {
    void *lib = dlopen(library, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 1;
    }
    fmi2InstantiateTYPE *instantiate = (fmi2InstantiateTYPE *)dlsym(lib, "fmi2Instantiate");
    fmi2SetupExperimentTYPE *setup = (fmi2SetupExperimentTYPE *)dlsym(lib, "fmi2SetupExperiment");
    fmi2EnterInitializationModeTYPE *enter = (fmi2EnterInitializationModeTYPE *)dlsym(lib, "fmi2EnterInitializationMode");
    fmi2ExitInitializationModeTYPE *exit_init = (fmi2ExitInitializationModeTYPE *)dlsym(lib, "fmi2ExitInitializationMode");
    fmi2DoStepTYPE *step = (fmi2DoStepTYPE *)dlsym(lib, "fmi2DoStep");
    fmi2FreeInstanceTYPE *free_instance = (fmi2FreeInstanceTYPE *)dlsym(lib, "fmi2FreeInstance");
    if (!(instantiate && setup && enter && exit_init && step && free_instance)) {
        fprintf(stderr, "missing symbol\n");
        return 1;
    }
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("reload", fmi2CoSimulation, guid, "", &cb, fmi2False, fmi2False);
    int bad = !c;
    if (c) {
        bad |= setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK;
        bad |= enter(c) != fmi2OK;
        bad |= exit_init(c) != fmi2OK;
        bad |= step(c, 0.0, 0.5, fmi2True) != fmi2OK;
        free_instance(c);
    }
    if (dlclose(lib) != 0) {
        fprintf(stderr, "dlclose: %s\n", dlerror());
        bad = 1;
    }
    return bad;
}

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: reload LIBRARY GUID CYCLES\n");
        return 2;
    }
    const char *library = argv[1], *guid = argv[2];
    long cycles = atol(argv[3]);
    const long warm_up = 20;
    for (long k = 0; k < warm_up; k++)
        if (cycle(library, guid)) return 1;
    long rss0 = rss_bytes(), heap0 = heap_bytes();
    for (long k = 0; k < cycles; k++)
        if (cycle(library, guid)) return 1;
    printf("cycles %ld\nrss_growth_bytes %ld\nheap_growth_bytes %ld\n", cycles, rss_bytes() - rss0, heap_bytes() - heap0);
    return 0;
}
