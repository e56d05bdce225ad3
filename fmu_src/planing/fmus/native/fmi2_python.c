/* The FMI 2.0 co-simulation binary of every FMU of this project: it runs the FMU's Python slave
 * (resources/<module>.py, a pythonfmu Fmi2Slave subclass) through the adapter
 * resources/planing_fmi2.py, in the host's Python or in one it starts itself.
 *
 * Why our own binary, not pythonfmu 0.7's export library (the reasons were found in its source,
 * NTNU-IHB/PythonFMU src/pythonfmu/PyState.hpp and PySlaveInstance.cpp):
 *  - that library keeps the interpreter in a static object whose destructor, run when the host
 *    unloads the library or exits, finalises Python from a worker thread while the process is
 *    being torn down (exit crashes in a C host);
 *  - its class look-up releases a borrowed reference (the slave module's __dict__) once per
 *    instantiation, so the dictionary is freed while the module still uses it: a heap corruption
 *    that shows as an abort at exit in Python hosts too ("corrupted double-linked list");
 *  - it links libpython at the builder's path, and reports errors only as fmi2Fatal with logging on.
 *
 * What this binary does instead:
 *  - The interpreter: inside a host that already runs Python (fmpy, libcosimpy, ecospy) it uses
 *    that interpreter.  Otherwise it loads libpython itself (dlopen, RTLD_GLOBAL, never unloaded)
 *    of the Python named by PLANING_FMU_PYTHON (an executable), else by the user's file
 *    $XDG_CONFIG_HOME/planing/fmu-python (default ~/.config), else of the Python that built the FMU
 *    (resources/python.txt).  No libpython is linked: any CPython >= 3.11 works.  It initialises
 *    Python without signal handlers and NEVER finalises it: nothing of ours runs at unload or exit.
 *  - Every Python call holds the GIL (PyGILState_Ensure), from whichever thread the host calls.
 *  - Statuses: the adapter returns the FMI status of each call (a refused value is fmi2Error from
 *    the call that sets it); messages of status warning and above always reach the host's logger,
 *    debug messages only with logging on.  A failed instantiation returns NULL and logs why.
 *  - Only symbols of CPython's stable ABI are used, found with dlsym at run time.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <limits.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define EXPORT __attribute__((visibility("default")))

/* ---- FMI 2.0 types (fmi2TypesPlatform.h, fmi2FunctionTypes.h) ---------------------------------- */
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

/* ---- the CPython functions used (stable ABI), found at run time ------------------------------- */
typedef struct _object PyObject;
typedef long Py_ssize_t_;
static struct {
    int (*IsInitialized)(void);
    void (*InitializeEx)(int);
    int (*GILState_Ensure)(void);
    void (*GILState_Release)(int);
    void *(*Eval_SaveThread)(void);
    PyObject *(*Import_ImportModule)(const char *);
    PyObject *(*Object_GetAttrString)(PyObject *, const char *);
    PyObject *(*Object_CallMethod)(PyObject *, const char *, const char *, ...);
    PyObject *(*Bytes_FromStringAndSize)(const char *, Py_ssize_t_);
    int (*Bytes_AsStringAndSize)(PyObject *, char **, Py_ssize_t_ *);
    PyObject *(*MemoryView_FromMemory)(char *, Py_ssize_t_, int);
    long (*Long_AsLong)(PyObject *);
    void (*DecRef)(PyObject *);
    PyObject *(*Err_Occurred)(void);
    void (*Err_Fetch)(PyObject **, PyObject **, PyObject **);
    void (*Err_Clear)(void);
    PyObject *(*Object_Str)(PyObject *);
    const char *(*Unicode_AsUTF8AndSize)(PyObject *, Py_ssize_t_ *);
    void (*Err_Print)(void);
    int (*Run_SimpleString)(const char *);
    void (*Err_SetInterrupt)(void);
} py;
static int py_ready = 0;
static pthread_mutex_t py_lock = PTHREAD_MUTEX_INITIALIZER;

#define PyBUF_READ 0x100
#define PyBUF_WRITE 0x200

/* ---- one instance --------------------------------------------------------------------------------- */
typedef struct {
    PyObject *adapter;      /* planing_fmi2.Instance */
    char *name;
    fmi2CallbackFunctions cb;
    int logging_on;
    char *strings;          /* the strings of the last fmi2GetString (valid until the next call) */
    const char **string_ptrs;
    size_t n_string_ptrs;
    char *blob;             /* the last serialised state */
    size_t blob_size;
} Instance;

static void host_log(const fmi2CallbackFunctions *cb, void *env, const char *name, fmi2Status st,
                     const char *category, const char *msg) {
    if (cb == NULL || cb->logger == NULL) {
        if (st >= fmi2Warning) fprintf(stderr, "[%s] %s\n", name ? name : "FMU", msg);
        return;
    }
    /* the message is a printf format for the host: a '%' of the text is written '%%' */
    size_t n = strlen(msg), pct = 0;
    for (size_t i = 0; i < n; i++) pct += msg[i] == '%';
    if (pct == 0) { cb->logger(env, name, st, category, msg); return; }
    char *esc = malloc(n + pct + 1);
    if (esc == NULL) { cb->logger(env, name, st, category, "(a message too large to log)"); return; }
    size_t j = 0;
    for (size_t i = 0; i < n; i++) { esc[j++] = msg[i]; if (msg[i] == '%') esc[j++] = '%'; }
    esc[j] = 0;
    cb->logger(env, name, st, category, esc);
    free(esc);
}

static void logf_(Instance *c, fmi2Status st, const char *fmt, ...) {
    char buf[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (st >= fmi2Warning || c->logging_on) host_log(&c->cb, c->cb.componentEnvironment, c->name, st, "logAll", buf);
}

/* ---- finding and starting Python --------------------------------------------------------------- */
static int resolve(void *h, char *why, size_t nwhy) {
#define SYM(field, name) do { *(void **)&py.field = dlsym(h, name); \
        if (py.field == NULL) { snprintf(why, nwhy, "the Python library has no %s", name); return 0; } } while (0)
    SYM(IsInitialized, "Py_IsInitialized");
    SYM(InitializeEx, "Py_InitializeEx");
    SYM(GILState_Ensure, "PyGILState_Ensure");
    SYM(GILState_Release, "PyGILState_Release");
    SYM(Eval_SaveThread, "PyEval_SaveThread");
    SYM(Import_ImportModule, "PyImport_ImportModule");
    SYM(Object_GetAttrString, "PyObject_GetAttrString");
    SYM(Object_CallMethod, "PyObject_CallMethod");
    SYM(Bytes_FromStringAndSize, "PyBytes_FromStringAndSize");
    SYM(Bytes_AsStringAndSize, "PyBytes_AsStringAndSize");
    SYM(MemoryView_FromMemory, "PyMemoryView_FromMemory");
    SYM(Long_AsLong, "PyLong_AsLong");
    SYM(DecRef, "Py_DecRef");
    SYM(Err_Occurred, "PyErr_Occurred");
    SYM(Err_Fetch, "PyErr_Fetch");
    SYM(Err_Clear, "PyErr_Clear");
    SYM(Object_Str, "PyObject_Str");
    SYM(Unicode_AsUTF8AndSize, "PyUnicode_AsUTF8AndSize");
    SYM(Err_Print, "PyErr_Print");
    SYM(Run_SimpleString, "PyRun_SimpleString");
    SYM(Err_SetInterrupt, "PyErr_SetInterrupt");
#undef SYM
    return 1;
}

/* A Python's description: the lines "key=value" of resources/python.txt, or of the query below. */
typedef struct {
    char libpython[PATH_MAX], home[PATH_MAX], executable[PATH_MAX], version[32];
    char *bootstrap;   /* Python source run after the start: the site directories and sys.executable */
} PyInfo;

static void pyquote(char *dst, size_t n, const char *s) {   /* a Python bytes-free str literal */
    size_t j = 0;
    if (n < 4) { if (n) dst[0] = 0; return; }
    dst[j++] = 'r'; dst[j++] = '"';
    for (; *s && j + 3 < n; s++) if (*s != '"' && *s != '\n') dst[j++] = *s;
    dst[j++] = '"'; dst[j] = 0;
}

static int parse_info(FILE *f, PyInfo *info, char *why, size_t nwhy) {
    char line[PATH_MAX + 32];
    size_t cap = 1 << 14, len = 0;
    memset(info, 0, sizeof *info - sizeof info->bootstrap);
    info->bootstrap = malloc(cap);
    if (!info->bootstrap) { snprintf(why, nwhy, "out of memory"); return 0; }
    len += snprintf(info->bootstrap, cap, "import sys, site\nsys.path[:] = []\n");
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\r\n")] = 0;
        char *eq = strchr(line, '=');
        if (!eq) continue;
        *eq = 0;
        const char *k = line, *v = eq + 1;
        char q[PATH_MAX + 8], stmt[2 * PATH_MAX + 96];
        stmt[0] = 0;
        if (!strcmp(k, "libpython")) snprintf(info->libpython, sizeof info->libpython, "%s", v);
        else if (!strcmp(k, "home")) snprintf(info->home, sizeof info->home, "%s", v);
        else if (!strcmp(k, "version")) snprintf(info->version, sizeof info->version, "%s", v);
        else if (!strcmp(k, "executable")) {
            snprintf(info->executable, sizeof info->executable, "%s", v);
            pyquote(q, sizeof q, v);
            snprintf(stmt, sizeof stmt, "sys.executable = %s\n", q);
        } else if (!strcmp(k, "sitedir")) {
            pyquote(q, sizeof q, v);
            snprintf(stmt, sizeof stmt, "site.addsitedir(%s)\n", q);
        } else if (!strcmp(k, "path")) {
            pyquote(q, sizeof q, v);
            snprintf(stmt, sizeof stmt, "sys.path.append(%s)\n", q);
        }
        size_t sl = strlen(stmt);
        if (len + sl + 1 > cap) {
            char *b = realloc(info->bootstrap, cap *= 2);
            if (!b) { snprintf(why, nwhy, "out of memory"); return 0; }
            info->bootstrap = b;
        }
        memcpy(info->bootstrap + len, stmt, sl + 1);
        len += sl;
    }
    if (!info->libpython[0]) { snprintf(why, nwhy, "no libpython named"); return 0; }
    return 1;
}

static void shell_quote(char *dst, size_t n, const char *s) {   /* 'single-quoted' for sh */
    size_t j = 0;
    dst[j++] = '\'';
    for (; *s && j + 6 < n; s++) {
        if (*s == '\'') { memcpy(dst + j, "'\\''", 4); j += 4; } else dst[j++] = *s;
    }
    dst[j++] = '\'';
    dst[j] = 0;
}

/* A configuration file opened for reading only if it is a regular file of at most 64 KiB: a FIFO, a
   device or a link loop is never waited on or read (opened non-blocking, its type checked first). */
static FILE *open_regular(const char *path) {
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) return NULL;
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size > 65536) {
        close(fd);
        errno = EINVAL;       /* (not a regular file of at most 64 KiB) */
        return NULL;
    }
    int flags = fcntl(fd, F_GETFL);
    if (flags >= 0) fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    FILE *f = fdopen(fd, "r");
    if (!f) close(fd);
    return f;
}

/* The Python to start: PLANING_FMU_PYTHON, the user's file, or the builder's (resources/python.txt). */
static int find_python(const char *resources, PyInfo *info, char *source, size_t nsource, char *why, size_t nwhy) {
    char exe[PATH_MAX] = "", path[PATH_MAX];
    const char *env = getenv("PLANING_FMU_PYTHON");
    if (env && *env) {
        snprintf(exe, sizeof exe, "%s", env);
        snprintf(source, nsource, "PLANING_FMU_PYTHON=%s", env);
    } else {
        const char *xdg = getenv("XDG_CONFIG_HOME"), *home = getenv("HOME");
        if (xdg && *xdg) snprintf(path, sizeof path, "%s/planing/fmu-python", xdg);
        else snprintf(path, sizeof path, "%s/.config/planing/fmu-python", home ? home : "");
        FILE *f = open_regular(path);
        if (f) {
            if (fgets(exe, sizeof exe, f)) exe[strcspn(exe, "\r\n")] = 0;
            fclose(f);
            if (exe[0]) snprintf(source, nsource, "%s (%s)", path, exe);
        }
    }
    if (exe[0]) {
        /* ask that Python where its library, home and packages are (it runs once, isolated: -I) */
        char cmd[4 * PATH_MAX], qexe[2 * PATH_MAX], qres[2 * PATH_MAX];
        shell_quote(qexe, sizeof qexe, exe);
        shell_quote(qres, sizeof qres, resources);
        snprintf(cmd, sizeof cmd, "%s -I %s/planing_python_query.py 2>/dev/null", qexe, qres);
        FILE *p = popen(cmd, "r");
        int ok = p && parse_info(p, info, why, nwhy);
        int rc = p ? pclose(p) : -1;
        if (!ok || rc != 0) {
            char inner[512];
            snprintf(inner, sizeof inner, "%s", ok ? "it exits with an error" : why);
            snprintf(why, nwhy, "%.2048s is not a Python that answers (%s)", exe, inner);
            return 0;
        }
        return 1;
    }
    snprintf(path, sizeof path, "%s/python.txt", resources);
    FILE *f = open_regular(path);
    if (!f) { snprintf(why, nwhy, "%.2048s cannot be read (%s)", path, strerror(errno)); return 0; }
    int ok = parse_info(f, info, why, nwhy);
    fclose(f);
    snprintf(source, nsource, "the Python that built the FMU (resources/python.txt)");
    return ok;
}

/* Make sure an initialised interpreter is there; 1 on success, else the reason in why. */
static int ensure_python(const char *resources, char *why, size_t nwhy) {
    pthread_mutex_lock(&py_lock);
    if (py_ready) { pthread_mutex_unlock(&py_lock); return 1; }
    int ok = 0;
    /* a Python already in the process (a Python host, or an FMU that started one) */
    if (dlsym(RTLD_DEFAULT, "Py_IsInitialized") && resolve(RTLD_DEFAULT, why, nwhy) && py.IsInitialized()) {
        py_ready = ok = 1;
        pthread_mutex_unlock(&py_lock);
        return ok;
    }
    PyInfo info;
    char source[PATH_MAX + 64] = "";
    memset(&info, 0, sizeof info);
    if (!find_python(resources, &info, source, sizeof source, why, nwhy)) goto out;
    void *h = dlopen(info.libpython, RTLD_NOW | RTLD_GLOBAL | RTLD_NODELETE);
    if (!h) {
        snprintf(why, nwhy, "cannot load the Python library %s named by %s: %s", info.libpython, source, dlerror());
        goto out;
    }
    if (!resolve(h, why, nwhy)) goto out;
    if (!py.IsInitialized()) {
        /* the standard library of that Python: PYTHONHOME during the start only (the host's own
           value is put back), no signal handlers (the host keeps its own) */
        const char *old = getenv("PYTHONHOME");
        char *saved = old ? strdup(old) : NULL;
        if (info.home[0]) setenv("PYTHONHOME", info.home, 1);
        py.InitializeEx(0);
        if (saved) { setenv("PYTHONHOME", saved, 1); free(saved); } else unsetenv("PYTHONHOME");
        if (!py.IsInitialized()) { snprintf(why, nwhy, "Python (%s) did not start", source); goto out; }
        if (py.Run_SimpleString(info.bootstrap) != 0) {
            snprintf(why, nwhy, "the site directories of %s could not be added", source);
            goto out;
        }
        py.Eval_SaveThread();   /* release the GIL: every call takes it from its own thread */
    }
    py_ready = ok = 1;
out:
    free(info.bootstrap);
    pthread_mutex_unlock(&py_lock);
    return ok;
}

/* The text of the pending Python exception (cleared), into buf. */
static void py_error_text(char *buf, size_t n) {
    PyObject *t = NULL, *v = NULL, *tb = NULL;
    py.Err_Fetch(&t, &v, &tb);
    snprintf(buf, n, "unknown error");
    PyObject *s = v ? py.Object_Str(v) : (t ? py.Object_Str(t) : NULL);
    if (s) {
        const char *u = py.Unicode_AsUTF8AndSize(s, NULL);
        if (u) snprintf(buf, n, "%s", u);
        py.DecRef(s);
    }
    py.Err_Clear();
    if (t) py.DecRef(t);
    if (v) py.DecRef(v);
    if (tb) py.DecRef(tb);
}

/* Pass the adapter's pending messages to the host's logger (with the GIL held). */
static void drain_logs(Instance *c) {
    for (;;) {
        PyObject *r = py.Object_CallMethod(c->adapter, "pop_log", NULL);
        if (!r) { py.Err_Clear(); return; }
        char *data = NULL;
        Py_ssize_t_ n = 0;
        if (py.Bytes_AsStringAndSize(r, &data, &n) != 0 || n < 2) { py.Err_Clear(); py.DecRef(r); return; }
        fmi2Status st = (fmi2Status)(data[0] - '0');
        const char *cat = data + 1;        /* category '\0' message */
        const char *msg = cat + strlen(cat) + 1;
        if (st >= fmi2Warning || c->logging_on) host_log(&c->cb, c->cb.componentEnvironment, c->name, st, cat, msg);
        py.DecRef(r);
    }
}

/* The status of an adapter call's result (a new reference, or NULL for an exception): the adapter
   returns status + 8 when it has messages to pass on.  Consumes r. */
static long finish(Instance *c, PyObject *r, const char *call) {
    long v;
    if (r == NULL) {
        char text[2048];
        py_error_text(text, sizeof text);
        logf_(c, fmi2Error, "%s: internal error of the FMU's adapter: %s", call, text);
        return fmi2Error;
    }
    v = py.Long_AsLong(r);
    py.DecRef(r);
    if (v == -1 && py.Err_Occurred()) { py.Err_Clear(); return fmi2Error; }
    if (v >= 0 && (v & 8)) { drain_logs(c); v &= ~8L; }
    if (v >= 0 && ((v >> 40) & 1)) {   /* a KeyboardInterrupt inside the call: the host raises it on return */
        v &= ~(1L << 40);
        py.Err_SetInterrupt();
    }
    return v;
}

/* The instances this binary made and has not freed: a call on anything else (a freed instance, a
   stray pointer) is refused with the fallback status, never followed. */
#define MAX_LIVE 4096
static Instance *live[MAX_LIVE];
static size_t n_live;
static pthread_mutex_t live_lock = PTHREAD_MUTEX_INITIALIZER;

static int live_add(Instance *c) {
    pthread_mutex_lock(&live_lock);
    int ok = n_live < MAX_LIVE;
    if (ok) live[n_live++] = c;
    pthread_mutex_unlock(&live_lock);
    return ok;
}

static int live_has(const Instance *c) {
    pthread_mutex_lock(&live_lock);
    int found = 0;
    for (size_t i = 0; i < n_live && !found; i++) found = live[i] == c;
    pthread_mutex_unlock(&live_lock);
    return found;
}

static int live_remove(const Instance *c) {
    pthread_mutex_lock(&live_lock);
    int found = 0;
    for (size_t i = 0; i < n_live; i++)
        if (live[i] == c) { live[i] = live[--n_live]; found = 1; break; }
    pthread_mutex_unlock(&live_lock);
    return found;
}

/* (the interpreter may have been finalised by a host whose Python ended first: nothing is called then) */
#define ENTER(c, fallback) Instance *c = (Instance *)comp_; \
    if (c == NULL || !py_ready || !py.IsInitialized() || !live_has(c)) return fallback; \
    int gil_ = py.GILState_Ensure()
#define LEAVE() py.GILState_Release(gil_)

static PyObject *view(const void *p, size_t bytes, int writable) {
    static char empty[8];
    return py.MemoryView_FromMemory(p && bytes ? (char *)p : empty, (Py_ssize_t_)bytes,
                                    writable ? PyBUF_WRITE : PyBUF_READ);
}

/* A view is made for one call and dropped after it: the adapter keeps no reference to it (it only
   unpacks from and packs into it), so the host's array is not read after the call returns. */
static void release(PyObject *mv) {
    if (mv) py.DecRef(mv);
}

/* a call with the value references and a buffer of values */
static fmi2Status values_call(fmi2Component comp_, const char *method, const fmi2ValueReference vr[], size_t nvr,
                              const void *values, size_t width, int writable) {
    ENTER(c, fmi2Error);
    if (nvr > 0 && (vr == NULL || values == NULL)) {
        logf_(c, fmi2Error, "%s: a NULL array for %zu values", method, nvr);
        LEAVE();
        return fmi2Error;
    }
    PyObject *a = view(vr, nvr * sizeof *vr, 0), *b = view(values, nvr * width, writable);
    PyObject *r = (a && b) ? py.Object_CallMethod(c->adapter, method, "OO", a, b) : NULL;
    long st = finish(c, r, method);
    release(a);
    release(b);
    LEAVE();
    return (fmi2Status)st;
}

static fmi2Status simple_call(fmi2Component comp_, const char *method) {
    ENTER(c, fmi2Error);
    long st = finish(c, py.Object_CallMethod(c->adapter, method, NULL), method);
    LEAVE();
    return (fmi2Status)st;
}

/* ---- the FMI 2.0 functions ------------------------------------------------------------------------ */
EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

/* The resource location as a local path, or NULL with the reason in why: FMI 2.0 gives it as a
   file: URI (RFC 8089); only a local one is taken (file:/path, file:///path, file://localhost/path),
   percent-decoded strictly (every % followed by two hex digits, no %00), absolute, and short enough
   for the paths made from it. */
static char *uri_to_path(const char *uri, char *why, size_t nwhy) {
    const char *p = uri;
    size_t len = strnlen(uri, PATH_MAX + 1);
    if (len > PATH_MAX) { snprintf(why, nwhy, "the resource location is longer than %d characters", PATH_MAX); return NULL; }
    if (!strncmp(p, "file://", 7)) {
        p += 7;
        if (!strncmp(p, "localhost/", 10)) p += 9;
        else if (*p != '/') {
            snprintf(why, nwhy, "the resource location %.200s names another host: only a local file: URI (file:///path "
                     "or file://localhost/path) is taken", uri);
            return NULL;
        }
    } else if (!strncmp(p, "file:/", 6)) p += 5;
    else {
        snprintf(why, nwhy, "the resource location %.200s is not a file: URI (FMI 2.0: file:///path to the FMU's "
                 "resources folder)", uri);
        return NULL;
    }
    size_t n = strlen(p);
    char *out = malloc(n + 1), *o = out;
    if (!out) { snprintf(why, nwhy, "out of memory"); return NULL; }
    for (size_t i = 0; i < n; i++) {   /* percent-decoding, strict */
        if (p[i] == '%') {
            char hex[3] = {p[i + 1], p[i + 1] ? p[i + 2] : 0, 0};
            char *end;
            long v = (hex[0] && hex[1]) ? strtol(hex, &end, 16) : -1;
            if (v < 0 || *end != 0 || hex[0] == '+' || hex[0] == '-') {
                snprintf(why, nwhy, "the resource location %.200s has a %% not followed by two hex digits", uri);
                free(out);
                return NULL;
            }
            if (v == 0) {
                snprintf(why, nwhy, "the resource location %.200s holds %%00 (a NUL in a path)", uri);
                free(out);
                return NULL;
            }
            *o++ = (char)v;
            i += 2;
            continue;
        }
        *o++ = p[i];
    }
    *o = 0;
    while (o > out + 1 && o[-1] == '/') *--o = 0;
    if (out[0] != '/' || strlen(out) > PATH_MAX - 64) {
        snprintf(why, nwhy, "the resource location %.200s is not an absolute path of at most %d characters", uri,
                 PATH_MAX - 64);
        free(out);
        return NULL;
    }
    return out;
}

EXPORT fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String guid,
                                     fmi2String resourceLocation, const fmi2CallbackFunctions *functions,
                                     fmi2Boolean visible, fmi2Boolean loggingOn) {
    const char *name = instanceName ? instanceName : "";
    char why[4096];
    fmi2CallbackFunctions cb = {0};
    if (functions) cb = *functions;
    if (fmuType != fmi2CoSimulation) {
        host_log(&cb, cb.componentEnvironment, name, fmi2Error, "logStatusError",
                 "this FMU is for co-simulation only (fmi2CoSimulation)");
        return NULL;
    }
    if (resourceLocation == NULL || guid == NULL) {
        host_log(&cb, cb.componentEnvironment, name, fmi2Error, "logStatusError",
                 "fmi2Instantiate needs the resource location and the GUID");
        return NULL;
    }
    char *resources = uri_to_path(resourceLocation, why, sizeof why);
    if (!resources) {
        char msg[4600];
        snprintf(msg, sizeof msg, "%s: fmi2Instantiate refused: %s", name, why);
        host_log(&cb, cb.componentEnvironment, name, fmi2Error, "logStatusError", msg);
        return NULL;
    }
    if (!ensure_python(resources, why, sizeof why)) {
        char msg[4600];
        snprintf(msg, sizeof msg, "%s cannot start Python: %s. Set PLANING_FMU_PYTHON to a Python (>= 3.11) with the "
                 "packages of the FMU's resources/requirements.txt", name, why);
        host_log(&cb, cb.componentEnvironment, name, fmi2Error, "logStatusError", msg);
        free(resources);
        return NULL;
    }
    Instance *c = calloc(1, sizeof *c);
    c->name = strdup(name);
    c->cb = cb;
    c->logging_on = loggingOn != 0;
    int gil = py.GILState_Ensure();
    PyObject *runpy = py.Import_ImportModule("runpy"), *ns = NULL, *factory = NULL;
    char adapter[PATH_MAX + 32];
    snprintf(adapter, sizeof adapter, "%s/planing_fmi2.py", resources);
    if (runpy) ns = py.Object_CallMethod(runpy, "run_path", "(s)", adapter);
    if (ns) factory = py.Object_CallMethod(ns, "get", "s", "Instance");
    if (factory) c->adapter = py.Object_CallMethod(factory, "__call__", "ssssii", resources, name, guid,
                                                   c->name, visible != 0, loggingOn != 0);
    if (runpy) py.DecRef(runpy);
    if (ns) py.DecRef(ns);
    if (factory) py.DecRef(factory);
    if (c->adapter == NULL) {
        py_error_text(why, sizeof why);
        py.GILState_Release(gil);
        logf_(c, fmi2Error, "%s could not be instantiated: %s", name, why);
        free(resources);
        free(c->name);
        free(c);
        return NULL;
    }
    /* the adapter says whether the slave was made (its reason logged otherwise) */
    long st = finish(c, py.Object_CallMethod(c->adapter, "status", NULL), "fmi2Instantiate");
    if (st >= fmi2Error) {
        py.DecRef(c->adapter);
        py.GILState_Release(gil);
        free(resources);
        free(c->name);
        free(c);
        return NULL;
    }
    py.GILState_Release(gil);
    free(resources);
    if (!live_add(c)) {
        logf_(c, fmi2Error, "%s: more than %d live instances of this FMU in one process", name, MAX_LIVE);
        gil = py.GILState_Ensure();
        py.DecRef(c->adapter);
        py.GILState_Release(gil);
        free(c->name);
        free(c);
        return NULL;
    }
    return c;
}

EXPORT void fmi2FreeInstance(fmi2Component comp_) {
    if (comp_ == NULL || !py_ready) return;
    Instance *c = (Instance *)comp_;
    if (!live_remove(c)) return;          /* freed already, or never ours: nothing to follow */
    if (py.IsInitialized()) {             /* (a host whose Python ended first: its objects are gone with it) */
        int gil = py.GILState_Ensure();
        PyObject *r = py.Object_CallMethod(c->adapter, "free", NULL);
        if (r) py.DecRef(r); else py.Err_Clear();
        py.DecRef(c->adapter);
        py.GILState_Release(gil);
    }
    free(c->strings);
    free(c->string_ptrs);
    free(c->blob);
    free(c->name);
    free(c);
}

EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component comp_, fmi2Boolean loggingOn, size_t n, const fmi2String cats[]) {
    ENTER(c, fmi2Error);
    c->logging_on = loggingOn != 0;
    (void)n; (void)cats;
    PyObject *r = py.Object_CallMethod(c->adapter, "set_logging", "i", loggingOn != 0);
    long st = finish(c, r, "fmi2SetDebugLogging");
    LEAVE();
    return (fmi2Status)st;
}

EXPORT fmi2Status fmi2SetupExperiment(fmi2Component comp_, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                                      fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    ENTER(c, fmi2Error);
    PyObject *r = py.Object_CallMethod(c->adapter, "setup_experiment", "iddid", toleranceDefined != 0, tolerance,
                                       startTime, stopTimeDefined != 0, stopTime);
    long st = finish(c, r, "fmi2SetupExperiment");
    LEAVE();
    return (fmi2Status)st;
}

EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return simple_call(c, "enter_initialization_mode"); }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return simple_call(c, "exit_initialization_mode"); }
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { return simple_call(c, "terminate"); }
EXPORT fmi2Status fmi2Reset(fmi2Component c) { return simple_call(c, "reset"); }

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    return values_call(c, "get_real", vr, n, v, sizeof *v, 1);
}
EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    return values_call(c, "get_integer", vr, n, v, sizeof *v, 1);
}
EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    return values_call(c, "get_boolean", vr, n, v, sizeof *v, 1);
}
EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    return values_call(c, "set_real", vr, n, v, sizeof *v, 0);
}
EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    return values_call(c, "set_integer", vr, n, v, sizeof *v, 0);
}
EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    return values_call(c, "set_boolean", vr, n, v, sizeof *v, 0);
}

EXPORT fmi2Status fmi2GetString(fmi2Component comp_, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    ENTER(c, fmi2Error);
    if (nvr > 0 && (vr == NULL || value == NULL)) { LEAVE(); return fmi2Error; }
    PyObject *a = view(vr, nvr * sizeof *vr, 0);
    long st = finish(c, a ? py.Object_CallMethod(c->adapter, "get_string", "O", a) : NULL, "fmi2GetString");
    release(a);
    if (st <= fmi2Warning) {
        /* the adapter's strings, NUL-separated, in its attribute strbuf */
        PyObject *b = py.Object_GetAttrString(c->adapter, "strbuf");
        char *data = NULL;
        Py_ssize_t_ n = 0;
        if (b && py.Bytes_AsStringAndSize(b, &data, &n) == 0) {
            char *copy = malloc((size_t)n + 1);
            const char **ptrs = malloc((nvr ? nvr : 1) * sizeof *ptrs);
            if (copy && ptrs) {
                memcpy(copy, data, (size_t)n);
                copy[n] = 0;
                free(c->strings);
                free(c->string_ptrs);
                c->strings = copy;
                c->string_ptrs = ptrs;
                char *p = copy;
                for (size_t i = 0; i < nvr; i++) {
                    ptrs[i] = p;
                    value[i] = p;
                    if (p < copy + n) p += strlen(p) + 1;
                }
            } else { free(copy); free(ptrs); st = fmi2Error; }
        } else { py.Err_Clear(); st = fmi2Error; }
        if (b) py.DecRef(b);
    }
    LEAVE();
    return (fmi2Status)st;
}

EXPORT fmi2Status fmi2SetString(fmi2Component comp_, const fmi2ValueReference vr[], size_t nvr,
                                const fmi2String value[]) {
    if (comp_ == NULL) return fmi2Error;
    if (nvr > 0 && (vr == NULL || value == NULL)) return fmi2Error;
    size_t total = 0;
    for (size_t i = 0; i < nvr; i++) total += strlen(value[i] ? value[i] : "") + 1;
    char *buf = malloc(total ? total : 1), *p = buf;
    if (!buf) return fmi2Error;
    for (size_t i = 0; i < nvr; i++) {
        size_t l = strlen(value[i] ? value[i] : "");
        memcpy(p, value[i] ? value[i] : "", l + 1);
        p += l + 1;
    }
    ENTER(c, (free(buf), fmi2Error));
    PyObject *a = view(vr, nvr * sizeof *vr, 0), *b = view(buf, total, 0);
    PyObject *r = (a && b) ? py.Object_CallMethod(c->adapter, "set_string", "OO", a, b) : NULL;
    long st = finish(c, r, "fmi2SetString");
    release(a);
    release(b);
    LEAVE();
    free(buf);
    return (fmi2Status)st;
}

EXPORT fmi2Status fmi2DoStep(fmi2Component comp_, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
    ENTER(c, fmi2Error);
    (void)noSetPrior;
    long st = finish(c, py.Object_CallMethod(c->adapter, "do_step", "dd", t, h), "fmi2DoStep");
    LEAVE();
    return (fmi2Status)st;
}

EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }

/* ---- state: the adapter keeps the states, the host holds a handle (1, 2, ...) -------------------- */
EXPORT fmi2Status fmi2GetFMUstate(fmi2Component comp_, fmi2FMUstate *state) {
    if (state == NULL) return fmi2Error;
    ENTER(c, fmi2Error);
    long handle = (long)(intptr_t)*state;
    long r = finish(c, py.Object_CallMethod(c->adapter, "get_state", "l", handle), "fmi2GetFMUstate");
    LEAVE();
    if (r >= 16) { *state = (fmi2FMUstate)(intptr_t)(r >> 4); return fmi2OK; }
    return r <= fmi2OK ? fmi2Error : (fmi2Status)r;
}

EXPORT fmi2Status fmi2SetFMUstate(fmi2Component comp_, fmi2FMUstate state) {
    ENTER(c, fmi2Error);
    long st = finish(c, py.Object_CallMethod(c->adapter, "set_state", "l", (long)(intptr_t)state), "fmi2SetFMUstate");
    LEAVE();
    return (fmi2Status)st;
}

EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component comp_, fmi2FMUstate *state) {
    if (state == NULL) return fmi2OK;
    ENTER(c, fmi2Error);
    long st = finish(c, py.Object_CallMethod(c->adapter, "free_state", "l", (long)(intptr_t)*state),
                     "fmi2FreeFMUstate");
    LEAVE();
    *state = NULL;
    return (fmi2Status)st;
}

static long serialise(Instance *c, fmi2FMUstate state) {
    long st = finish(c, py.Object_CallMethod(c->adapter, "serialize_state", "l", (long)(intptr_t)state),
                     "fmi2SerializeFMUstate");
    if (st > fmi2Warning) return st;
    PyObject *b = py.Object_GetAttrString(c->adapter, "blob");
    char *data = NULL;
    Py_ssize_t_ n = 0;
    if (!b || py.Bytes_AsStringAndSize(b, &data, &n) != 0) {
        py.Err_Clear();
        if (b) py.DecRef(b);
        return fmi2Error;
    }
    char *copy = malloc((size_t)n ? (size_t)n : 1);
    if (!copy) { py.DecRef(b); return fmi2Error; }
    memcpy(copy, data, (size_t)n);
    free(c->blob);
    c->blob = copy;
    c->blob_size = (size_t)n;
    py.DecRef(b);
    return st;
}

EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp_, fmi2FMUstate state, size_t *size) {
    if (size == NULL) return fmi2Error;
    ENTER(c, fmi2Error);
    long st = serialise(c, state);
    LEAVE();
    *size = st <= fmi2Warning ? c->blob_size : 0;
    return (fmi2Status)st;
}

EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component comp_, fmi2FMUstate state, fmi2Byte out[], size_t size) {
    if (out == NULL && size > 0) return fmi2Error;
    ENTER(c, fmi2Error);
    long st = serialise(c, state);
    LEAVE();
    if (st > fmi2Warning) return (fmi2Status)st;
    if (size < c->blob_size) {
        logf_(c, fmi2Error, "fmi2SerializeFMUstate: a buffer of %zu bytes for a state of %zu", size, c->blob_size);
        return fmi2Error;
    }
    memcpy(out, c->blob, c->blob_size);
    return (fmi2Status)st;
}

EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp_, const fmi2Byte in[], size_t size,
                                          fmi2FMUstate *state) {
    if (state == NULL || (in == NULL && size > 0)) return fmi2Error;
    ENTER(c, fmi2Error);
    PyObject *b = view(in, size, 0);
    long r = finish(c, b ? py.Object_CallMethod(c->adapter, "deserialize_state", "O", b) : NULL,
                    "fmi2DeSerializeFMUstate");
    release(b);
    LEAVE();
    if (r >= 16) { *state = (fmi2FMUstate)(intptr_t)(r >> 4); return fmi2OK; }
    return r <= fmi2OK ? fmi2Error : (fmi2Status)r;
}

/* ---- what this FMU does not do (modelDescription says so) ----------------------------------------- */
EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                               const fmi2ValueReference z[], size_t nz, const fmi2Real dv[],
                                               fmi2Real dz[]) {
    (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz;
    if (c) logf_((Instance *)c, fmi2Error, "fmi2GetDirectionalDerivative: not provided by this FMU");
    return fmi2Error;
}
EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                              const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr; (void)n; (void)order; (void)value;
    if (c) logf_((Instance *)c, fmi2Error, "fmi2SetRealInputDerivatives: this FMU cannot interpolate inputs");
    return fmi2Error;
}
EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                               const fmi2Integer order[], fmi2Real value[]) {
    (void)vr; (void)n; (void)order; (void)value;
    if (c) logf_((Instance *)c, fmi2Error, "fmi2GetRealOutputDerivatives: not provided by this FMU");
    return fmi2Error;
}
EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    (void)c; (void)s; (void)value;
    return fmi2Discard;   /* no asynchronous steps */
}
EXPORT fmi2Status fmi2GetRealStatus(fmi2Component comp_, const fmi2StatusKind s, fmi2Real *value) {
    if (value == NULL || s != fmi2LastSuccessfulTime) return fmi2Discard;
    ENTER(c, fmi2Error);
    PyObject *r = py.Object_CallMethod(c->adapter, "last_successful_time", NULL);
    long st = fmi2Error;
    if (r) {
        PyObject *s_ = py.Object_Str(r);
        const char *u = s_ ? py.Unicode_AsUTF8AndSize(s_, NULL) : NULL;
        if (u) { *value = strtod(u, NULL); st = fmi2OK; }
        if (s_) py.DecRef(s_);
        py.DecRef(r);
    }
    py.Err_Clear();
    LEAVE();
    return (fmi2Status)st;
}
EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    (void)c; (void)s; (void)value;
    return fmi2Discard;
}
/* fmi2Terminated: true after a discarded step (the model left its validity: the slave cannot go on) */
EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component comp_, const fmi2StatusKind s, fmi2Boolean *value) {
    if (value == NULL || s != fmi2Terminated) return fmi2Discard;
    ENTER(c, fmi2Error);
    PyObject *r = py.Object_CallMethod(c->adapter, "terminated", NULL);
    long v = r ? py.Long_AsLong(r) : 0;
    if (r) py.DecRef(r);
    py.Err_Clear();
    LEAVE();
    *value = v > 0;
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    (void)c; (void)s; (void)value;
    return fmi2Discard;
}
