/*
 * A minimal FMI 3.0 Co-Simulation master, the FMI 3.0 twin of fmi2_master.c
 * (tests/tests/platforms.rs builds it natively with zig cc, for aarch64 with
 * aarch64-linux-gnu-gcc run under qemu-user, and with mingw-w64 run under Wine): loads the
 * plant's and the controller's library from the unzipped FMI 3.0 FMUs' binaries/<platform
 * tuple>/ folders (LoadLibrary and GetProcAddress on Windows, dlopen and dlsym elsewhere)
 * and runs the same closed loop as fmi2_master.c, with the same Gauss-Seidel exchange
 * order: in Initialization Mode and after it, the controller reads the plant's outputs,
 * then the plant reads the controller's; at each communication point t_i = 0 + i*h both
 * step (plant first), then exchange. The exchange and the recording go through FMI 3.0
 * arrays: one value reference per array (q, nu1, nu2, delta, delta_dot_cmd), its elements
 * in one call. Recorded rows (plant Float64 outputs, controller Float64 outputs, controller
 * Boolean outputs as 0/1) are printed as the hex bits of the doubles, one row per line, as
 * fmi2_master.c prints them:
 *
 *   R <t bits> <value bits>...
 *
 * usage: fmi3_master PLANT_LIB PLANT_TOKEN PLANT_RES CTRL_LIB CTRL_TOKEN CTRL_RES STEPS
 *                    H_BITS RECORD_EVERY P_OUT C_IN C_OUT P_IN P_REC C_REC C_BREC
 * (TOKEN: the instantiationToken; RES: the resources folder as a native path ending in a
 * separator; H_BITS: the bits of h in hex; the variable lists: comma-separated VR:N, the
 * value reference of a variable and its number of elements, N = 1 when left out.)
 * Exit status 0 on success, 1 on any non-OK status or flag, 2 on bad arguments.
 *
 * The FMI 3.0 types are declared in fmi3_types.h, the function types here (no header of the
 * standard).
 */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _WIN32
#include <windows.h>
typedef HMODULE Lib;
static Lib lib_open(const char *path) { return LoadLibraryA(path); }
static void (*lib_sym(Lib lib, const char *name))(void) { return (void (*)(void))GetProcAddress(lib, name); }
static void lib_error(const char *path) {
    fprintf(stderr, "fmi3_master: LoadLibrary(%s) failed, error %lu\n", path, (unsigned long)GetLastError());
}
#else
#include <dlfcn.h>
typedef void *Lib;
static Lib lib_open(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void (*lib_sym(Lib lib, const char *name))(void) {
    void (*f)(void);
    void *p = dlsym(lib, name);
    memcpy(&f, &p, sizeof f); /* POSIX: a data pointer from dlsym holds a function */
    return f;
}
static void lib_error(const char *path) { fprintf(stderr, "fmi3_master: dlopen(%s) failed: %s\n", path, dlerror()); }
#endif

#include "fmi3_types.h"

typedef void (*fmi3IntermediateUpdateCallback)(fmi3InstanceEnvironment, fmi3Float64, fmi3Boolean, fmi3Boolean,
                                               fmi3Boolean, fmi3Boolean, fmi3Boolean *, fmi3Float64 *);

typedef fmi3Instance (*InstantiateCoSimulationT)(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean,
                                                 fmi3Boolean, fmi3Boolean, const fmi3ValueReference[], size_t,
                                                 fmi3InstanceEnvironment, fmi3LogMessageCallback,
                                                 fmi3IntermediateUpdateCallback);
typedef fmi3Status (*InstT)(fmi3Instance);
typedef void (*FreeInstanceT)(fmi3Instance);
typedef fmi3Status (*GetFloat64T)(fmi3Instance, const fmi3ValueReference[], size_t, fmi3Float64[], size_t);
typedef fmi3Status (*SetFloat64T)(fmi3Instance, const fmi3ValueReference[], size_t, const fmi3Float64[], size_t);
typedef fmi3Status (*GetBooleanT)(fmi3Instance, const fmi3ValueReference[], size_t, fmi3Boolean[], size_t);
typedef fmi3Status (*DoStepT)(fmi3Instance, fmi3Float64, fmi3Float64, fmi3Boolean, fmi3Boolean *, fmi3Boolean *,
                              fmi3Boolean *, fmi3Float64 *);

typedef struct {
    Lib lib;
    InstantiateCoSimulationT instantiate;
    EnterInitializationModeT enter_init;
    InstT exit_init, terminate;
    FreeInstanceT free_instance;
    GetFloat64T get_float64;
    SetFloat64T set_float64;
    GetBooleanT get_boolean;
    DoStepT do_step;
    fmi3Instance c;
    const char *name;
} Fmu;

#define MAX_VALUES 64

/* Variables (value references) and the number of values they hold together. */
typedef struct {
    size_t n;                         /* value references */
    size_t values;                    /* values: the sum of their element counts */
    fmi3ValueReference v[MAX_VALUES]; /* the value references */
} Vars;

static void log_message(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    fprintf(stderr, "[%s] status %d %s: %s\n", env != NULL ? (const char *)env : "?", (int)status,
            category ? category : "?", message ? message : "");
}

static void fail(const char *what, const char *who) {
    fprintf(stderr, "fmi3_master: %s: %s\n", who, what);
    exit(1);
}

static void check(fmi3Status st, const char *what, const Fmu *f) {
    if (st != fmi3OK) {
        fprintf(stderr, "fmi3_master: %s: %s returned status %d\n", f->name, what, (int)st);
        exit(1);
    }
}

static void (*sym(Lib lib, const char *name))(void) {
    void (*p)(void) = lib_sym(lib, name);
    if (p == NULL) {
        fail(name, "the library exports no such function");
    }
    return p;
}

static void load(Fmu *f, const char *path, const char *name) {
    f->name = name;
    f->lib = lib_open(path);
    if (f->lib == NULL) {
        lib_error(path);
        exit(1);
    }
    f->instantiate = (InstantiateCoSimulationT)sym(f->lib, "fmi3InstantiateCoSimulation");
    f->enter_init = (EnterInitializationModeT)sym(f->lib, "fmi3EnterInitializationMode");
    f->exit_init = (InstT)sym(f->lib, "fmi3ExitInitializationMode");
    f->terminate = (InstT)sym(f->lib, "fmi3Terminate");
    f->free_instance = (FreeInstanceT)sym(f->lib, "fmi3FreeInstance");
    f->get_float64 = (GetFloat64T)sym(f->lib, "fmi3GetFloat64");
    f->set_float64 = (SetFloat64T)sym(f->lib, "fmi3SetFloat64");
    f->get_boolean = (GetBooleanT)sym(f->lib, "fmi3GetBoolean");
    f->do_step = (DoStepT)sym(f->lib, "fmi3DoStep");
}

/* "VR:N,VR,VR:N" */
static Vars parse_vars(const char *s) {
    Vars r;
    r.n = 0;
    r.values = 0;
    while (*s != '\0') {
        char *end;
        unsigned long vr = strtoul(s, &end, 10);
        unsigned long len = 1;
        if (end == s || r.n == MAX_VALUES) {
            fail(s, "bad variable list");
        }
        if (*end == ':') {
            const char *at = end + 1;
            len = strtoul(at, &end, 10);
            if (end == at || len == 0) {
                fail(s, "bad element count in variable list");
            }
        }
        if (r.values + len > MAX_VALUES) {
            fail(s, "too many values in variable list");
        }
        r.v[r.n++] = (fmi3ValueReference)vr;
        r.values += len;
        if (*end != ',' && *end != '\0') {
            fail(s, "bad variable list");
        }
        s = (*end == ',') ? end + 1 : end;
    }
    return r;
}

static unsigned long long bits(double x) {
    unsigned long long b;
    memcpy(&b, &x, sizeof b);
    return b;
}

static double from_bits(unsigned long long b) {
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

/* %016llx without relying on the C runtime's printf of 64-bit integers. */
static void put_hex(unsigned long long b) {
    char s[18];
    s[0] = ' ';
    for (int i = 0; i < 16; i++) {
        s[16 - i] = "0123456789abcdef"[b & 15u];
        b >>= 4;
    }
    s[17] = '\0';
    fputs(s, stdout);
}

static double time_at(double h, size_t i) { return 0.0 + (double)i * h; }

static Fmu P, C;
static Vars p_out, c_in, c_out, p_in, p_rec, c_rec, c_brec;

static void exchange(void) {
    double y[MAX_VALUES], u[MAX_VALUES];
    check(P.get_float64(P.c, p_out.v, p_out.n, y, p_out.values), "fmi3GetFloat64 (exchange)", &P);
    check(C.set_float64(C.c, c_in.v, c_in.n, y, c_in.values), "fmi3SetFloat64 (exchange)", &C);
    check(C.get_float64(C.c, c_out.v, c_out.n, u, c_out.values), "fmi3GetFloat64 (exchange)", &C);
    check(P.set_float64(P.c, p_in.v, p_in.n, u, p_in.values), "fmi3SetFloat64 (exchange)", &P);
}

static void record(double t) {
    double a[MAX_VALUES], b[MAX_VALUES];
    fmi3Boolean z[MAX_VALUES];
    check(P.get_float64(P.c, p_rec.v, p_rec.n, a, p_rec.values), "fmi3GetFloat64 (record)", &P);
    check(C.get_float64(C.c, c_rec.v, c_rec.n, b, c_rec.values), "fmi3GetFloat64 (record)", &C);
    check(C.get_boolean(C.c, c_brec.v, c_brec.n, z, c_brec.values), "fmi3GetBoolean (record)", &C);
    fputs("R", stdout);
    put_hex(bits(t));
    for (size_t k = 0; k < p_rec.values; k++) put_hex(bits(a[k]));
    for (size_t k = 0; k < c_rec.values; k++) put_hex(bits(b[k]));
    for (size_t k = 0; k < c_brec.values; k++) put_hex(z[k] ? 1u : 0u);
    fputs("\n", stdout);
}

static void do_step(Fmu *f, double t, double h) {
    fmi3Boolean event_handling_needed = true, terminate = true, early_return = true;
    fmi3Float64 last_successful_time = -1.0;
    check(f->do_step(f->c, t, h, true, &event_handling_needed, &terminate, &early_return, &last_successful_time),
          "fmi3DoStep", f);
    if (event_handling_needed || terminate || early_return) {
        fprintf(stderr, "fmi3_master: %s: fmi3DoStep at t = %.17g: eventHandlingNeeded %d terminateSimulation %d "
                        "earlyReturn %d\n",
                f->name, t, (int)event_handling_needed, (int)terminate, (int)early_return);
        exit(1);
    }
    if (bits(last_successful_time) != bits(t + h)) {
        fprintf(stderr, "fmi3_master: %s: fmi3DoStep at t = %.17g: lastSuccessfulTime %.17g, not t + h\n", f->name, t,
                last_successful_time);
        exit(1);
    }
}

int main(int argc, char **argv) {
    if (argc != 17) {
        fprintf(stderr, "usage: fmi3_master PLANT_LIB PLANT_TOKEN PLANT_RES CTRL_LIB CTRL_TOKEN CTRL_RES STEPS H_BITS "
                        "RECORD_EVERY P_OUT C_IN C_OUT P_IN P_REC C_REC C_BREC\n");
        return 2;
    }
    size_t steps = (size_t)strtoull(argv[7], NULL, 10);
    double h = from_bits(strtoull(argv[8], NULL, 16));
    size_t every = (size_t)strtoull(argv[9], NULL, 10);
    if (every == 0) every = 1;
    p_out = parse_vars(argv[10]);
    c_in = parse_vars(argv[11]);
    c_out = parse_vars(argv[12]);
    p_in = parse_vars(argv[13]);
    p_rec = parse_vars(argv[14]);
    c_rec = parse_vars(argv[15]);
    c_brec = parse_vars(argv[16]);
    if (p_out.values != c_in.values || c_out.values != p_in.values) fail("exchange lists differ in length", "arguments");

    load(&P, argv[1], "plant");
    load(&C, argv[4], "controller");
    /* visible, loggingOn, eventModeUsed, earlyReturnAllowed: false; no intermediate
       variables, no intermediate update callback; the environment is the name (logging). */
    P.c = P.instantiate("fmi3.plant", argv[2], argv[3], false, false, false, false, NULL, 0, (void *)"fmi3.plant",
                        log_message, NULL);
    if (P.c == NULL) fail("fmi3InstantiateCoSimulation returned NULL", "plant");
    C.c = C.instantiate("fmi3.controller", argv[5], argv[6], false, false, false, false, NULL, 0,
                        (void *)"fmi3.controller", log_message, NULL);
    if (C.c == NULL) fail("fmi3InstantiateCoSimulation returned NULL", "controller");

    check(P.enter_init(P.c, false, 0.0, 0.0, false, 0.0), "fmi3EnterInitializationMode", &P);
    check(C.enter_init(C.c, false, 0.0, 0.0, false, 0.0), "fmi3EnterInitializationMode", &C);
    exchange();
    check(P.exit_init(P.c), "fmi3ExitInitializationMode", &P);
    check(C.exit_init(C.c), "fmi3ExitInitializationMode", &C);
    exchange();

    record(0.0);
    for (size_t i = 0; i < steps; i++) {
        double t = time_at(h, i);
        do_step(&P, t, h);
        do_step(&C, t, h);
        exchange();
        if ((i + 1) % every == 0 || i + 1 == steps) record(time_at(h, i + 1));
    }
    check(P.terminate(P.c), "fmi3Terminate", &P);
    check(C.terminate(C.c), "fmi3Terminate", &C);
    P.free_instance(P.c);
    C.free_instance(C.c);
    fflush(stdout);
    return 0;
}
