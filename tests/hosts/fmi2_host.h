/* What the test hosts of tests/hosts share: the FMI 2.0 co-simulation types and function types
   they call (the standard's own headers), a logger that prints discards, errors and fatals, and the symbol and status checks
   (LOAD from the binary's handle `lib`; CHECK returns 1 from main on any status but OK). */
#ifndef PLANING_TEST_FMI2_HOST_H
#define PLANING_TEST_FMI2_HOST_H
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

/* the FMI 2.0.1 standard's types and function types (fmu_src/planing/fmi/native/fmi2/, -I) */
#include "fmi2FunctionTypes.h"

static void logger(void *env, const char *name, fmi2Status st, const char *cat, const char *msg, ...) {
    (void)env; (void)cat;
    if (st >= 2) fprintf(stderr, "[%s] status %d: %s\n", name, st, msg);
}

typedef fmi2InstantiateTYPE *Instantiate;
typedef fmi2SetupExperimentTYPE *Setup;
typedef fmi2TerminateTYPE *OneArg;          /* (enter and exit initialisation mode, terminate: the same type) */
typedef fmi2DoStepTYPE *DoStep;
typedef fmi2GetRealTYPE *GetReal;
typedef fmi2SetRealTYPE *SetReal;
typedef fmi2FreeInstanceTYPE *Free;

#define LOAD(var, type, sym) type var = (type)dlsym(lib, sym); if (!var) { fprintf(stderr, "no %s\n", sym); return 1; }
#define CHECK(call) do { fmi2Status s_ = (call); if (s_ != 0) { fprintf(stderr, "%s -> %d\n", #call, s_); return 1; } } while (0)
#endif
