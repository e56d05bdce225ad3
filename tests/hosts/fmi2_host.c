/* A plain C FMI 2.0 co-simulation host: dlopen the FMU's binary, instantiate, set up, initialise,
   step, read one Real, free, dlclose, exit.  Usage: fmi2_host BINARY.so RESOURCE_URI GUID VR STEP N [VR_SET VALUE]...
   Prints the Real after each step as "t value".  Exit 1 on any status other than OK. */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Boolean;
typedef int fmi2Status;   /* 0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal */
typedef void (*fmi2CallbackLogger)(void *, const char *, fmi2Status, const char *, const char *, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

static void logger(void *env, const char *name, fmi2Status st, const char *cat, const char *msg, ...) {
    (void)env; (void)cat;
    if (st >= 2) fprintf(stderr, "[%s] status %d: %s\n", name, st, msg);
}

typedef fmi2Component (*Instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *,
                                     fmi2Boolean, fmi2Boolean);
typedef fmi2Status (*Setup)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
typedef fmi2Status (*OneArg)(fmi2Component);
typedef fmi2Status (*DoStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
typedef fmi2Status (*SetReal)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *);
typedef void (*Free)(fmi2Component);

#define LOAD(var, type, sym) type var = (type)dlsym(lib, sym); if (!var) { fprintf(stderr, "no %s\n", sym); return 1; }
#define CHECK(call) do { fmi2Status s_ = (call); if (s_ != 0) { fprintf(stderr, "%s -> %d\n", #call, s_); return 1; } } while (0)

int main(int argc, char **argv) {
    if (argc < 7) { fprintf(stderr, "usage: %s BINARY URI GUID VR STEP N [VR VALUE]...\n", argv[0]); return 2; }
    setvbuf(stdout, NULL, _IONBF, 0);
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 1; }
    LOAD(inst, Instantiate, "fmi2Instantiate")
    LOAD(setup, Setup, "fmi2SetupExperiment")
    LOAD(enter, OneArg, "fmi2EnterInitializationMode")
    LOAD(exit_, OneArg, "fmi2ExitInitializationMode")
    LOAD(dostep, DoStep, "fmi2DoStep")
    LOAD(getreal, GetReal, "fmi2GetReal")
    LOAD(setreal, SetReal, "fmi2SetReal")
    LOAD(terminate, OneArg, "fmi2Terminate")
    LOAD(freeinst, Free, "fmi2FreeInstance")
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = inst("c_host", 1 /* fmi2CoSimulation */, argv[3], argv[2], &cb, 0, 1 /* logging on */);
    if (!c) { fprintf(stderr, "fmi2Instantiate failed\n"); return 1; }
    fmi2ValueReference vr = (fmi2ValueReference)atoi(argv[4]);
    double h = atof(argv[5]);
    int n = atoi(argv[6]);
    CHECK(setup(c, 0, 0.0, 0.0, 0, 0.0));
    for (int k = 7; k + 1 < argc; k += 2) {
        fmi2ValueReference r = (fmi2ValueReference)atoi(argv[k]);
        double v = atof(argv[k + 1]);
        CHECK(setreal(c, &r, 1, &v));
    }
    CHECK(enter(c));
    CHECK(exit_(c));
    double x;
    CHECK(getreal(c, &vr, 1, &x));
    printf("%.17g %.17g\n", 0.0, x);
    for (int k = 0; k < n; k++) {
        CHECK(dostep(c, k * h, h, 1));
        CHECK(getreal(c, &vr, 1, &x));
        printf("%.17g %.17g\n", (k + 1) * h, x);
    }
    CHECK(terminate(c));
    fprintf(stderr, "terminated\n");
    freeinst(c);
    fprintf(stderr, "freed\n");
    if (dlclose(lib) != 0) { fprintf(stderr, "dlclose: %s\n", dlerror()); return 1; }
    fprintf(stderr, "closed\n");
    return 0;
}
