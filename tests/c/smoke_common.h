/* What the two C ABI smoke programs (smoke.c, fmi3_smoke.c) share: CHECK, loading a symbol,
 * the command line with the library opened, and the Fig. 4 run they step.
 *
 * The command line: LIBRARY TOKEN VR_X_C VR_U_C VR_SEMI_LENGTH VR_MODE VR_SEMI_LENGTH_PARAM
 *                   VR_HEIGHT_PARAM VR_XI_INPUT (TOKEN: the GUID or the instantiation token). */

#ifndef SMOKE_COMMON_H
#define SMOKE_COMMON_H

#include <dlfcn.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

/* Leaves main with 1 when `cond` does not hold. */
#define CHECK(cond)                                                         \
    if (!(cond)) {                                                          \
        fprintf(stderr, "check failed, line %d: %s\n", __LINE__, #cond);    \
        return 1;                                                           \
    }

/* Declares `p_name`, the symbol `name` of the library `args.lib` as a `type *`, or leaves main
 * with 2. */
#define LOAD_AS(type, name)                                                 \
    type *p_##name = (type *)dlsym(args.lib, #name);                        \
    if (!p_##name) {                                                        \
        fprintf(stderr, "missing symbol %s\n", #name);                      \
        return 2;                                                           \
    }

struct smoke_args {
    void *lib;
    const char *token;
    uint32_t out_vr[4]; /* x_c, u_c, semi_length, mode */
    uint32_t par_vr[3]; /* release_semi_length, release_height, voellmy_xi: set to FIG4_PARAMETERS */
};

/* Reads the command line into `args` and opens the library: 0, or 2 after a message. */
static int smoke_args(int argc, char **argv, struct smoke_args *a) {
    if (argc != 10) {
        fprintf(stderr, "usage: %s LIBRARY TOKEN and 7 value references\n", argv[0]);
        return 2;
    }
    a->lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!a->lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 2;
    }
    a->token = argv[2];
    for (int i = 0; i < 4; i++) a->out_vr[i] = (uint32_t)strtoul(argv[3 + i], NULL, 10);
    for (int i = 0; i < 3; i++) a->par_vr[i] = (uint32_t)strtoul(argv[7 + i], NULL, 10);
    return 0;
}

/* Fig. 4: eps_x = 0.5 (L_x = 100 m, H = 50 m), Xi = 10 (xi = Xi g / eps_x), for par_vr; stepped
 * with h = 0.01 s over ten time scales sqrt(L_x / g). */
#define FIG4_PARAMETERS {100.0, 50.0, 10.0 * 9.81 / 0.5}
#define FIG4_H 0.01
#define FIG4_T_END (10.0 * sqrt(100.0 / 9.81))

#endif
