/* A plain C FMI 2.0 co-simulation host: dlopen the FMU's binary, instantiate, set up, initialise,
   step, read one Real, free, dlclose, exit.  Usage: fmi2_host BINARY.so RESOURCE_URI GUID VR STEP N [VR_SET VALUE]...
   Prints the Real after each step as "t value".  Exit 1 on any status other than OK. */
#include "fmi2_host.h"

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
