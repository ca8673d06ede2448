/*
 * Two FMI 3.0 Model Exchange masters of the plant, for the latched sign of nu2 at state
 * events (tests/python/test_me_event_masters.py builds and runs them):
 *
 * - "cvode": fmusim's scheme (the Reference FMUs' simulator: its FMICVode.c and the
 *   Model Exchange loop of fmusim_fmi3_me.c), on SUNDIALS CVODE: BDF with a dense linear
 *   solver, relative tolerance RTOL, absolute tolerance nominal * RTOL, CVodeRootInit on
 *   the event indicators; before each CVode call the states are read with
 *   fmi3GetContinuousStates, after it written back with fmi3SetContinuousStates (at a root
 *   return: the state CVODE interpolated at the root), then fmi3SetTime; at a root
 *   fmi3EnterEventMode, fmi3UpdateDiscreteStates until no update is needed,
 *   fmi3EnterContinuousTimeMode, and CVodeReInit only if the FMU reports
 *   valuesOfContinuousStatesChanged or nominalsOfContinuousStatesChanged, as fmusim does.
 *   "cvode-reinit" is the same with CVodeReInit after every event (FMPy's choice).
 * - "left": a fixed-step classic RK4 (step H) whose root finder bisects the step on the
 *   sign of the event indicators down to a bracket of ROOT_TOL seconds and returns the LEFT
 *   end of the bracket: the state just before the crossing, where the indicator still has
 *   its old sign. The master then enters Event Mode there. A crossing found in the first
 *   ROOT_TOL after an event is the same crossing (the indicator is still on its old side
 *   at the event state): it is not a new event, the step goes on.
 *
 * Inputs and parameters are start values set before fmi3EnterInitializationMode and held.
 *
 * LIB "toy" is the toy model below instead of an FMU's library (TOKEN and VR_D are then
 * ignored).
 *
 * usage: fmi3_me_master LIB TOKEN SOLVER RTOL_OR_H STOP INTERVAL VR_D VR=V[,V...]...
 *   SOLVER cvode | cvode-reinit | left; RTOL_OR_H the relative tolerance (cvode) or the
 *   step H (left); INTERVAL the output interval (CVode is stopped at every multiple);
 *   VR_D the value reference of the output d (3 elements), read after every event.
 * Prints one line per state event
 *   E <t> <the event indicators at the event state> <d[1..3] before> <d[1..3] after the event>
 * and at the end
 *   X <t> <the 17 continuous states>
 *   N <state events> <CVODE steps or RK4 steps>
 * with %.17g. Exit status 0 when STOP was reached, 1 on a failure (CVODE's flag or the
 * FMI status on stderr), 2 on bad arguments.
 *
 * The FMI 3.0 types are declared in fmi3_types.h, the function types here (no header of the
 * standard).
 */
#include <dlfcn.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "fmi3_types.h"

typedef fmi3Instance (*InstantiateModelExchangeT)(fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean,
                                                  fmi3InstanceEnvironment, fmi3LogMessageCallback);
typedef fmi3Status (*InstT)(fmi3Instance);
typedef void (*FreeInstanceT)(fmi3Instance);
typedef fmi3Status (*GetFloat64T)(fmi3Instance, const fmi3ValueReference[], size_t, fmi3Float64[], size_t);
typedef fmi3Status (*SetFloat64T)(fmi3Instance, const fmi3ValueReference[], size_t, const fmi3Float64[], size_t);
typedef fmi3Status (*UpdateDiscreteStatesT)(fmi3Instance, fmi3Boolean *, fmi3Boolean *, fmi3Boolean *,
                                            fmi3Boolean *, fmi3Boolean *, fmi3Float64 *);
typedef fmi3Status (*SetTimeT)(fmi3Instance, fmi3Float64);
typedef fmi3Status (*GetArrayT)(fmi3Instance, fmi3Float64[], size_t);
typedef fmi3Status (*SetArrayT)(fmi3Instance, const fmi3Float64[], size_t);

#define NX 17 /* the plant's continuous states and event indicators; the toy's are fewer */
#define NZ 3
#define MAX_STARTS 64

static size_t nx = NX, nz = NZ, nd = 3;

static struct {
    InstantiateModelExchangeT instantiate;
    EnterInitializationModeT enter_init;
    InstT exit_init, enter_event, enter_ct, terminate;
    FreeInstanceT free_instance;
    GetFloat64T get_f64;
    SetFloat64T set_f64;
    UpdateDiscreteStatesT update;
    SetTimeT set_time;
    GetArrayT get_x, get_dx, get_z, get_nominals;
    SetArrayT set_x;
} F;

static fmi3Instance inst;
static fmi3ValueReference vr_d;

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env;
    if (status >= fmi3Warning) fprintf(stderr, "fmu [%s] %d: %s\n", category, (int)status, message);
}

static void die(const char *what, int status) {
    fprintf(stderr, "fmi3_me_master: %s returned %d\n", what, status);
    exit(1);
}
#define CHECK(call, what)                         \
    do {                                          \
        fmi3Status s_ = (call);                   \
        if (s_ != fmi3OK) die(what, (int)s_);     \
    } while (0)

static void (*sym(void *lib, const char *name))(void) {
    void *p = dlsym(lib, name);
    void (*f)(void);
    if (!p) {
        fprintf(stderr, "fmi3_me_master: no symbol %s\n", name);
        exit(2);
    }
    memcpy(&f, &p, sizeof f); /* POSIX: a data pointer from dlsym holds a function */
    return f;
}
#define LOAD(field, T, name) F.field = (T)sym(lib, name)

/* The event iteration at the current time and state; returns whether the FMU asked for
   the continuous states or their nominals to be read again. */
static bool event_iteration(void) {
    fmi3Boolean need = true, terminate = false, nominals = false, values = false, next_defined = false;
    fmi3Float64 next = 0.0;
    bool reset = false;
    CHECK(F.enter_event(inst), "fmi3EnterEventMode");
    while (need) {
        CHECK(F.update(inst, &need, &terminate, &nominals, &values, &next_defined, &next), "fmi3UpdateDiscreteStates");
        if (terminate) die("fmi3UpdateDiscreteStates (terminateSimulation)", 0);
        reset = reset || nominals || values;
    }
    CHECK(F.enter_ct(inst), "fmi3EnterContinuousTimeMode");
    return reset;
}

/* The indicators and d at the event state before the event iteration, and d after it. */
static void before_event(double z[NZ], double d[3]) {
    CHECK(F.get_z(inst, z, nz), "fmi3GetEventIndicators");
    CHECK(F.get_f64(inst, &vr_d, 1, d, nd), "fmi3GetFloat64(d)");
}
static void print_event(double t, const double z[NZ], const double d_before[3]) {
    double d[3];
    CHECK(F.get_f64(inst, &vr_d, 1, d, nd), "fmi3GetFloat64(d)");
    printf("E %.17g", t);
    for (size_t k = 0; k < nz; k++) printf(" %.17g", z[k]);
    for (size_t k = 0; k < nd; k++) printf(" %.17g", d_before[k]);
    for (size_t k = 0; k < nd; k++) printf(" %.17g", d[k]);
    printf("\n");
}

/* ---- fmusim's CVODE scheme ----------------------------------------------------------- */

static int rhs(sunrealtype t, N_Vector x, N_Vector dx, void *user) {
    (void)user;
    if (F.set_time(inst, t) != fmi3OK) return -1;
    if (F.set_x(inst, NV_DATA_S(x), nx) != fmi3OK) return -1;
    return F.get_dx(inst, NV_DATA_S(dx), nx) == fmi3OK ? 0 : -1;
}

static int roots(sunrealtype t, N_Vector x, sunrealtype *g, void *user) {
    (void)user;
    if (F.set_time(inst, t) != fmi3OK) return -1;
    if (F.set_x(inst, NV_DATA_S(x), nx) != fmi3OK) return -1;
    return F.get_z(inst, g, nz) == fmi3OK ? 0 : -1;
}

static int run_cvode(double rtol, double stop, double interval, bool always_reinit) {
    SUNContext ctx;
    if (SUNContext_Create(0, &ctx) != 0) die("SUNContext_Create", -1);
    N_Vector x = N_VNew_Serial((sunindextype)nx, ctx), atol = N_VNew_Serial((sunindextype)nx, ctx);
    CHECK(F.get_x(inst, NV_DATA_S(x), nx), "fmi3GetContinuousStates");
    CHECK(F.get_nominals(inst, NV_DATA_S(atol), nx), "fmi3GetNominalsOfContinuousStates");
    for (size_t i = 0; i < nx; i++) NV_Ith_S(atol, i) *= rtol;
    void *cv = CVodeCreate(CV_BDF, ctx);
    SUNMatrix A = SUNDenseMatrix((sunindextype)nx, (sunindextype)nx, ctx);
    SUNLinearSolver LS = SUNLinSol_Dense(x, A, ctx);
    if (CVodeInit(cv, rhs, 0.0, x) < 0 || CVodeSVtolerances(cv, rtol, atol) < 0 ||
        CVodeSetLinearSolver(cv, LS, A) < 0 || CVodeRootInit(cv, (int)nz, roots) < 0)
        die("CVODE set-up", -1);
    double t = 0.0;
    long n_steps = 0, n_events = 0;
    int status = 0;
    for (;;) {
        if (t >= stop) break;
        double next = (double)(n_steps + 1) * interval;
        CHECK(F.get_x(inst, NV_DATA_S(x), nx), "fmi3GetContinuousStates");
        int flag = CVode(cv, next, x, &t, CV_NORMAL);
        CHECK(F.set_x(inst, NV_DATA_S(x), nx), "fmi3SetContinuousStates");
        if (flag < 0) {
            fprintf(stderr, "fmi3_me_master: CVode failed at t = %.17g: %s (%d)\n", t, CVodeGetReturnFlagName(flag),
                    flag);
            status = 1;
            break;
        }
        CHECK(F.set_time(inst, t), "fmi3SetTime");
        if (t == next) n_steps++;
        if (flag == CV_ROOT_RETURN) {
            double zb[NZ], db[3];
            n_events++;
            before_event(zb, db);
            bool reset = event_iteration();
            print_event(t, zb, db);
            if (reset || always_reinit) {
                CHECK(F.get_x(inst, NV_DATA_S(x), nx), "fmi3GetContinuousStates");
                if (CVodeReInit(cv, t, x) < 0) die("CVodeReInit", -1);
            }
        }
    }
    long nst = 0;
    CVodeGetNumSteps(cv, &nst);
    CHECK(F.get_x(inst, NV_DATA_S(x), nx), "fmi3GetContinuousStates");
    printf("X %.17g", t);
    for (size_t i = 0; i < nx; i++) printf(" %.17g", NV_Ith_S(x, i));
    printf("\nN %ld %ld\n", n_events, nst);
    CVodeFree(&cv);
    SUNLinSolFree(LS);
    SUNMatDestroy(A);
    N_VDestroy(x);
    N_VDestroy(atol);
    SUNContext_Free(&ctx);
    return status;
}

/* ---- fixed-step RK4, bisection to the left end --------------------------------------- */

#define ROOT_TOL 1e-12

static void deriv(double t, const double x[NX], double dx[NX]) {
    CHECK(F.set_time(inst, t), "fmi3SetTime");
    CHECK(F.set_x(inst, x, nx), "fmi3SetContinuousStates");
    CHECK(F.get_dx(inst, dx, nx), "fmi3GetContinuousStateDerivatives");
}

static void rk4(double t, const double x[NX], double h, double out[NX]) {
    double k1[NX], k2[NX], k3[NX], k4[NX], y[NX];
    deriv(t, x, k1);
    for (size_t i = 0; i < nx; i++) y[i] = x[i] + 0.5 * h * k1[i];
    deriv(t + 0.5 * h, y, k2);
    for (size_t i = 0; i < nx; i++) y[i] = x[i] + 0.5 * h * k2[i];
    deriv(t + 0.5 * h, y, k3);
    for (size_t i = 0; i < nx; i++) y[i] = x[i] + h * k3[i];
    deriv(t + h, y, k4);
    for (size_t i = 0; i < nx; i++) out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

static void indicators(double t, const double x[NX], double z[NZ]) {
    CHECK(F.set_time(inst, t), "fmi3SetTime");
    CHECK(F.set_x(inst, x, nx), "fmi3SetContinuousStates");
    CHECK(F.get_z(inst, z, nz), "fmi3GetEventIndicators");
}

static bool crossed(const double a[NZ], const double b[NZ]) {
    for (size_t k = 0; k < nz; k++)
        if ((a[k] > 0.0 && b[k] <= 0.0) || (a[k] < 0.0 && b[k] >= 0.0)) return true;
    return false;
}

static int run_left(double h, double stop, double interval) {
    double x[NX], z0[NZ], z1[NZ];
    CHECK(F.get_x(inst, x, nx), "fmi3GetContinuousStates");
    long n = (long)llround(stop / h), per_out = (long)llround(interval / h), n_events = 0;
    (void)per_out;
    double t0 = 0.0, last_event = -1.0;
    long i = 0;
    while (i < n) {
        double t_end = (double)(i + 1) * h, x1[NX];
        rk4(t0, x, t_end - t0, x1);
        indicators(t0, x, z0);
        indicators(t_end, x1, z1);
        if (crossed(z0, z1)) {
            /* bisect the step length: lo keeps the old signs, hi has a crossing */
            double lo = 0.0, hi = t_end - t0, xm[NX], zm[NZ];
            while (hi - lo > ROOT_TOL) {
                double mid = 0.5 * (lo + hi);
                rk4(t0, x, mid, xm);
                indicators(t0 + mid, xm, zm);
                if (crossed(z0, zm))
                    hi = mid;
                else
                    lo = mid;
            }
            if (!(t0 == last_event && lo == 0.0)) {
                /* the left end: the state before the crossing */
                double xl[NX];
                if (lo > 0.0)
                    rk4(t0, x, lo, xl);
                else
                    memcpy(xl, x, sizeof xl);
                t0 += lo;
                memcpy(x, xl, sizeof xl);
                CHECK(F.set_time(inst, t0), "fmi3SetTime");
                CHECK(F.set_x(inst, x, nx), "fmi3SetContinuousStates");
                double zb[NZ], db[3];
                n_events++;
                before_event(zb, db);
                event_iteration();
                print_event(t0, zb, db);
                last_event = t0;
                continue; /* the rest of step i from the event */
            }
            /* a crossing in the first ROOT_TOL after the event: the one just handled */
        }
        memcpy(x, x1, sizeof x);
        t0 = t_end;
        i++;
    }
    CHECK(F.set_time(inst, t0), "fmi3SetTime");
    CHECK(F.set_x(inst, x, nx), "fmi3SetContinuousStates");
    printf("X %.17g", t0);
    for (size_t k = 0; k < nx; k++) printf(" %.17g", x[k]);
    printf("\nN %ld %ld\n", n_events, n);
    return 0;
}

/* ---- the toy model ---------------------------------------------------------------------
 * The smallest model of the same kind, as a set of functions with the FMI 3.0 signatures
 * (LIB "toy"): an oscillator forced by a latched sign of its rate,
 *   x1' = x2,  x2' = -x1 + C_TOY s,  s = sign(x2) latched in fmi3UpdateDiscreteStates,
 * one event indicator x2, no state ever jumps (valuesOfContinuousStatesChanged false). The
 * value reference 0 reads C_TOY s. Start x = (0, 1), s = 1.
 */
#define C_TOY 0.5
static struct {
    double t, x[2], s;
} toy = {0.0, {0.0, 1.0}, 1.0};
static double toy_sign(double v) { return v > 0.0 ? 1.0 : v < 0.0 ? -1.0 : 0.0; }
static fmi3Status toy_inst_ok(fmi3Instance i) {
    (void)i;
    return fmi3OK;
}
static fmi3Status toy_enter_init(fmi3Instance i, fmi3Boolean a, fmi3Float64 b, fmi3Float64 c, fmi3Boolean d,
                                 fmi3Float64 e) {
    (void)i, (void)a, (void)b, (void)c, (void)d, (void)e;
    return fmi3OK;
}
static fmi3Status toy_update(fmi3Instance i, fmi3Boolean *need, fmi3Boolean *term, fmi3Boolean *nom,
                             fmi3Boolean *val, fmi3Boolean *def, fmi3Float64 *next) {
    (void)i, (void)next;
    toy.s = toy_sign(toy.x[1]);
    *need = *term = *nom = *val = *def = false;
    return fmi3OK;
}
static fmi3Status toy_set_time(fmi3Instance i, fmi3Float64 t) {
    (void)i;
    toy.t = t;
    return fmi3OK;
}
static fmi3Status toy_get_x(fmi3Instance i, fmi3Float64 x[], size_t n) {
    (void)i, (void)n;
    x[0] = toy.x[0], x[1] = toy.x[1];
    return fmi3OK;
}
static fmi3Status toy_set_x(fmi3Instance i, const fmi3Float64 x[], size_t n) {
    (void)i, (void)n;
    toy.x[0] = x[0], toy.x[1] = x[1];
    return fmi3OK;
}
static fmi3Status toy_get_dx(fmi3Instance i, fmi3Float64 dx[], size_t n) {
    (void)i, (void)n;
    dx[0] = toy.x[1], dx[1] = -toy.x[0] + C_TOY * toy.s;
    return fmi3OK;
}
static fmi3Status toy_get_z(fmi3Instance i, fmi3Float64 z[], size_t n) {
    (void)i, (void)n;
    z[0] = toy.x[1];
    return fmi3OK;
}
static fmi3Status toy_nominals(fmi3Instance i, fmi3Float64 x[], size_t n) {
    (void)i, (void)n;
    x[0] = x[1] = 1.0;
    return fmi3OK;
}
static fmi3Status toy_get_f64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 v[],
                              size_t n) {
    (void)i, (void)vr, (void)nvr, (void)n;
    v[0] = C_TOY * toy.s;
    return fmi3OK;
}
static fmi3Status toy_set_f64(fmi3Instance i, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 v[],
                              size_t n) {
    (void)i, (void)vr, (void)nvr, (void)v, (void)n;
    return fmi3OK;
}
static fmi3Instance toy_instantiate(fmi3String a, fmi3String b, fmi3String c, fmi3Boolean d, fmi3Boolean e,
                                    fmi3InstanceEnvironment f, fmi3LogMessageCallback g) {
    (void)a, (void)b, (void)c, (void)d, (void)e, (void)f, (void)g;
    return &toy;
}
static void toy_free(fmi3Instance i) { (void)i; }
static void load_toy(void) {
    nx = 2, nz = 1, nd = 1;
    F.instantiate = toy_instantiate;
    F.enter_init = toy_enter_init;
    F.exit_init = F.enter_event = F.enter_ct = F.terminate = toy_inst_ok;
    F.free_instance = toy_free;
    F.get_f64 = toy_get_f64;
    F.set_f64 = toy_set_f64;
    F.update = toy_update;
    F.set_time = toy_set_time;
    F.get_x = toy_get_x;
    F.get_dx = toy_get_dx;
    F.get_z = toy_get_z;
    F.get_nominals = toy_nominals;
    F.set_x = toy_set_x;
}

int main(int argc, char **argv) {
    if (argc < 8) {
        fprintf(stderr, "usage: fmi3_me_master LIB TOKEN SOLVER RTOL_OR_H STOP INTERVAL VR_D VR=V[,V...]...\n");
        return 2;
    }
    if (strcmp(argv[1], "toy") == 0) {
        load_toy();
    } else {
        void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
        if (!lib) {
            fprintf(stderr, "fmi3_me_master: dlopen(%s) failed: %s\n", argv[1], dlerror());
            return 2;
        }
        LOAD(instantiate, InstantiateModelExchangeT, "fmi3InstantiateModelExchange");
        LOAD(enter_init, EnterInitializationModeT, "fmi3EnterInitializationMode");
        LOAD(exit_init, InstT, "fmi3ExitInitializationMode");
        LOAD(enter_event, InstT, "fmi3EnterEventMode");
        LOAD(enter_ct, InstT, "fmi3EnterContinuousTimeMode");
        LOAD(terminate, InstT, "fmi3Terminate");
        LOAD(free_instance, FreeInstanceT, "fmi3FreeInstance");
        LOAD(get_f64, GetFloat64T, "fmi3GetFloat64");
        LOAD(set_f64, SetFloat64T, "fmi3SetFloat64");
        LOAD(update, UpdateDiscreteStatesT, "fmi3UpdateDiscreteStates");
        LOAD(set_time, SetTimeT, "fmi3SetTime");
        LOAD(get_x, GetArrayT, "fmi3GetContinuousStates");
        LOAD(get_dx, GetArrayT, "fmi3GetContinuousStateDerivatives");
        LOAD(get_z, GetArrayT, "fmi3GetEventIndicators");
        LOAD(get_nominals, GetArrayT, "fmi3GetNominalsOfContinuousStates");
        LOAD(set_x, SetArrayT, "fmi3SetContinuousStates");
    }
    const char *solver = argv[3];
    double tol_or_h = strtod(argv[4], NULL), stop = strtod(argv[5], NULL), interval = strtod(argv[6], NULL);
    vr_d = (fmi3ValueReference)strtoul(argv[7], NULL, 10);
    bool cvode = strcmp(solver, "cvode") == 0, reinit = strcmp(solver, "cvode-reinit") == 0,
         left = strcmp(solver, "left") == 0;
    if (!(cvode || reinit || left) || !(tol_or_h > 0) || !(stop > 0) || !(interval > 0)) {
        fprintf(stderr, "fmi3_me_master: bad arguments\n");
        return 2;
    }
    inst = F.instantiate("plant", argv[2], NULL, false, false, NULL, logger);
    if (!inst) {
        fprintf(stderr, "fmi3_me_master: fmi3InstantiateModelExchange failed\n");
        return 1;
    }
    for (int a = 8; a < argc; a++) {
        char *end;
        fmi3ValueReference vr = (fmi3ValueReference)strtoul(argv[a], &end, 10);
        double v[MAX_STARTS];
        size_t nv = 0;
        if (*end != '=') return 2;
        do {
            if (nv == MAX_STARTS) return 2;
            v[nv++] = strtod(end + 1, &end);
        } while (*end == ',');
        CHECK(F.set_f64(inst, &vr, 1, v, nv), "fmi3SetFloat64 (start value)");
    }
    CHECK(F.enter_init(inst, !left, left ? 0.0 : tol_or_h, 0.0, false, 0.0), "fmi3EnterInitializationMode");
    CHECK(F.exit_init(inst), "fmi3ExitInitializationMode");
    {
        fmi3Boolean need = true, terminate = false, nominals = false, values = false, next_defined = false;
        fmi3Float64 next = 0.0;
        while (need) CHECK(F.update(inst, &need, &terminate, &nominals, &values, &next_defined, &next), "update");
        CHECK(F.enter_ct(inst), "fmi3EnterContinuousTimeMode");
    }
    int status = left ? run_left(tol_or_h, stop, interval) : run_cvode(tol_or_h, stop, interval, reinit);
    if (status == 0) CHECK(F.terminate(inst), "fmi3Terminate");
    F.free_instance(inst);
    return status;
}
