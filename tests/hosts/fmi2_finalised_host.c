/* A C FMI 2.0 host that embeds Python and ends it before it is done with the FMU (issue 41, item 2):
   Py_Initialize, the venv's site-packages on sys.path, dlopen the FMU's binary (it finds the host's
   Python in the process and runs in it), instantiate, set up, initialise, DO_STEPS steps, then
   Py_FinalizeEx, then a step, terminate and free (each must return without calling the ended
   interpreter: a status, no crash), dlclose, exit 0.
   Usage: fmi2_finalised_host BINARY.so RESOURCE_URI GUID SITE_PACKAGES
   Prints "stepped", "finalised", the statuses after the end ("after: doStep D terminate T") and "closed". */
#include <Python.h>
#include "fmi2_host.h"

#define DO_STEPS 5

int main(int argc, char **argv) {
    if (argc < 5) { fprintf(stderr, "usage: %s BINARY URI GUID SITE_PACKAGES\n", argv[0]); return 2; }
    setvbuf(stdout, NULL, _IONBF, 0);
    Py_Initialize();
    PyObject *sys_path = PySys_GetObject("path");              /* borrowed */
    PyObject *site = PyUnicode_FromString(argv[4]);
    PyList_Insert(sys_path, 0, site);
    Py_DECREF(site);
    PyThreadState *main_state = PyEval_SaveThread();          /* the GIL free, as a host between calls */
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 1; }
    LOAD(inst, Instantiate, "fmi2Instantiate")
    LOAD(setup, Setup, "fmi2SetupExperiment")
    LOAD(enter, OneArg, "fmi2EnterInitializationMode")
    LOAD(exit_, OneArg, "fmi2ExitInitializationMode")
    LOAD(dostep, DoStep, "fmi2DoStep")
    LOAD(terminate, OneArg, "fmi2Terminate")
    LOAD(freeinst, Free, "fmi2FreeInstance")
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = inst("finalised_host", 1, argv[3], argv[2], &cb, 0, 1);
    if (!c) { fprintf(stderr, "fmi2Instantiate failed\n"); return 1; }
    CHECK(setup(c, 0, 0.0, 0.0, 0, 0.0));
    CHECK(enter(c));
    CHECK(exit_(c));
    for (int k = 0; k < DO_STEPS; k++) CHECK(dostep(c, k * 0.01, 0.01, 1));
    printf("stepped\n");
    PyEval_RestoreThread(main_state);
    if (Py_FinalizeEx() < 0) fprintf(stderr, "Py_FinalizeEx reported an error\n");
    printf("finalised\n");
    fmi2Status d = dostep(c, DO_STEPS * 0.01, 0.01, 1);
    fmi2Status t = terminate(c);
    freeinst(c);
    printf("after: doStep %d terminate %d\n", d, t);
    dlclose(lib);
    printf("closed\n");
    return 0;
}
