/* A small FMI 2.0 Co-Simulation FMU written the way other tools write them, for the importer tests.
 *
 * x' = -k x + u, stepped exactly for an input held over the step (zero-order hold):
 *     x(t + h) = u/k + (x(t) - u/k) exp(-k h)
 * Outputs: x, y = 2 x + 3 u + n (direct feedthrough of u and n), steps (Integer), positive (Boolean).
 * Parameters fail_mode (0 none, 1 fmi2Error, 2 fmi2Discard, 3 fmi2Fatal, 4 fmi2Warning) and
 * fail_time make fmi2DoStep return that status for steps starting at or after fail_time (a
 * warning step is still taken).
 * Strict as the standard is: setting the inputs u or n before initialization mode is an error.
 * Compile-time switches: -DOMIT_CANCEL_STEP leaves out a required function, -DOMIT_GET_FMU_STATE
 * an optional one. The faults an isolated FMU must survive, in steps starting at t >= 0.5 s:
 * -DCRASH_NULL dereferences NULL, -DCRASH_ABORT calls abort(), -DCRASH_HANG loops forever;
 * -DCRASH_GET dereferences NULL in fmi2GetReal once the model's time is past 0.5 s (after the
 * step from 0.5 s), where an isolated FMU's outputs are read with its step;
 * -DCRASH_NULL_IF_K_ABOVE=K dereferences NULL in steps from 0.5 s only when k > K (a study in
 * which some runs crash).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

#define EXPORT __attribute__((visibility("default")))

typedef struct {
    double x, k, u, fail_time, time;
    int steps, fail_mode, n, positive;
} State;

typedef struct {
    State s;
    int phase; /* 0 instantiated, 1 initialization mode, 2 stepping */
    fmi2CallbackFunctions cb;
    char name[64];
    int logging_on;
} Model;

#define LOG(m, status, category, ...) \
    (m)->cb.logger((m)->cb.componentEnvironment, (m)->name, status, category, __VA_ARGS__)

static double y_of(const State *s) { return 2.0 * s->x + 3.0 * s->u + s->n; }

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }
EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)n; (void)cats;
    ((Model *)c)->logging_on = on;
    return fmi2OK;
}

static void percent_decode(const char *in, char *out, size_t size) {
    size_t o = 0;
    for (size_t i = 0; in[i] && o + 1 < size; i++) {
        if (in[i] == '%' && in[i + 1] && in[i + 2]) {
            char hex[3] = {in[i + 1], in[i + 2], 0};
            out[o++] = (char)strtol(hex, NULL, 16);
            i += 2;
        } else {
            out[o++] = in[i];
        }
    }
    out[o] = 0;
}

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String resources,
                                     const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging_on) {
    (void)visible;
    if (strcmp(guid, GUID) != 0 || type != fmi2CoSimulation) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError",
                   "wrong GUID %s, expected %s", guid, GUID);
        return NULL;
    }
    Model *m = cb->allocateMemory(1, sizeof(Model));
    m->cb = *cb;
    snprintf(m->name, sizeof m->name, "%s", name);
    m->logging_on = logging_on;
    m->s.x = 1.0;
    m->s.k = 1.0;
    m->s.fail_time = 1e300;
    /* Read resources/hello.txt through the resource URI, as FMUs with data files do. */
    if (strncmp(resources, "file:///", 8) == 0) {
        char path[4096], file[4200];
        percent_decode(resources + 7, path, sizeof path);
        snprintf(file, sizeof file, "%s/hello.txt", path);
        FILE *f = fopen(file, "r");
        char line[256] = "(no resource file)";
        if (f) {
            if (!fgets(line, sizeof line, f)) line[0] = 0;
            fclose(f);
            line[strcspn(line, "\n")] = 0;
        }
        if (m->logging_on) LOG(m, fmi2OK, "logEvents", "resource says: %s", line);
    } else {
        LOG(m, fmi2Warning, "logStatusWarning", "resource location is not a file:/// URI: %s", resources);
    }
    return m;
}

EXPORT void fmi2FreeInstance(fmi2Component c) {
    Model *m = c;
    if (m) m->cb.freeMemory(m);
}

EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_on, fmi2Real tol, fmi2Real start,
                                      fmi2Boolean stop_on, fmi2Real stop) {
    (void)tol_on; (void)tol; (void)stop_on; (void)stop;
    ((Model *)c)->s.time = start;
    return fmi2OK;
}
EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { ((Model *)c)->phase = 1; return fmi2OK; }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Model *m = c;
    m->phase = 2;
    m->s.positive = m->s.x > 0;
    if (m->s.k <= 0) {
        LOG(m, fmi2Error, "logStatusError", "k = %g must be positive", m->s.k);
        return fmi2Error;
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
EXPORT fmi2Status fmi2Reset(fmi2Component c) {
    Model *m = c;
    memset(&m->s, 0, sizeof m->s);
    m->phase = 0;
    m->s.x = 1.0; m->s.k = 1.0; m->s.fail_time = 1e300;
    return fmi2OK;
}

static double *real_ref(State *s, fmi2ValueReference vr) {
    switch (vr) {
    case 0: return &s->x;
    case 2: return &s->k;
    case 3: return &s->u;
    case 5: return &s->fail_time;
    default: return NULL;
    }
}
static int *int_ref(State *s, fmi2ValueReference vr) {
    switch (vr) {
    case 0: return &s->steps;
    case 1: return &s->fail_mode;
    case 2: return &s->n;
    default: return NULL;
    }
}

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Model *m = c;
#if defined(CRASH_GET)
    if (m->s.time > 0.5 + 1e-9) {
        volatile double *nowhere = NULL;
        m->s.x = *nowhere;
    }
#endif
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == 4) { v[i] = y_of(&m->s); continue; }
        double *p = real_ref(&m->s, vr[i]);
        if (!p) { LOG(m, fmi2Error, "logStatusError", "no Real %u", vr[i]); return fmi2Error; }
        v[i] = *p;
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        int *p = int_ref(&m->s, vr[i]);
        if (!p) return fmi2Error;
        v[i] = *p;
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != 0) return fmi2Error;
        v[i] = m->s.positive;
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    (void)c; (void)vr; (void)v;
    return n == 0 ? fmi2OK : fmi2Error;
}
EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        double *p = real_ref(&m->s, vr[i]);
        if (!p) { LOG(m, fmi2Error, "logStatusError", "cannot set Real %u", vr[i]); return fmi2Error; }
        if (vr[i] == 3 && m->phase == 0) {
            /* FMI 2.0: an input may not be set before initialization mode. */
            LOG(m, fmi2Error, "logStatusError", "u set in the instantiated state");
            return fmi2Error;
        }
        *p = v[i];
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Model *m = c;
    for (size_t i = 0; i < n; i++) {
        int *p = int_ref(&m->s, vr[i]);
        if (!p || vr[i] == 0) return fmi2Error;
        if (vr[i] == 2 && m->phase == 0) {
            LOG(m, fmi2Error, "logStatusError", "n set in the instantiated state");
            return fmi2Error;
        }
        *p = v[i];
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    (void)c; (void)vr; (void)v;
    return n == 0 ? fmi2OK : fmi2Error;
}
EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    (void)c; (void)vr; (void)v;
    return n == 0 ? fmi2OK : fmi2Error;
}

#ifndef OMIT_GET_FMU_STATE
EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) {
    Model *m = c;
    State *copy = *state ? *state : m->cb.allocateMemory(1, sizeof(State));
    *copy = m->s;
    *state = copy;
    return fmi2OK;
}
#endif
EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) {
    ((Model *)c)->s = *(State *)state;
    return fmi2OK;
}
EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state) {
    ((Model *)c)->cb.freeMemory(*state);
    *state = NULL;
    return fmi2OK;
}
EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size) {
    (void)c; (void)state;
    *size = sizeof(State);
    return fmi2OK;
}
EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
    (void)c;
    if (size != sizeof(State)) return fmi2Error;
    memcpy(bytes, state, sizeof(State));
    return fmi2OK;
}
EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size, fmi2FMUstate *state) {
    Model *m = c;
    if (size != sizeof(State)) {
        LOG(m, fmi2Error, "logStatusError", "a state has %zu bytes, not %zu", size, sizeof(State));
        return fmi2Error;
    }
    State *copy = m->cb.allocateMemory(1, sizeof(State));
    memcpy(copy, bytes, sizeof(State));
    *state = copy;
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference a[], size_t na,
                                               const fmi2ValueReference b[], size_t nb, const fmi2Real d[], fmi2Real e[]) {
    (void)c; (void)a; (void)na; (void)b; (void)nb; (void)d; (void)e;
    return fmi2Error;
}
EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                              const fmi2Integer order[], const fmi2Real v[]) {
    (void)c; (void)vr; (void)n; (void)order; (void)v;
    return fmi2Error;
}
EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                               const fmi2Integer order[], fmi2Real v[]) {
    (void)c; (void)vr; (void)n; (void)order; (void)v;
    return fmi2Error;
}

EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior) {
    (void)no_prior;
    Model *m = c;
    State *s = &m->s;
#if defined(CRASH_NULL)
    if (t >= 0.5) {
        volatile double *nowhere = NULL;
        s->x = *nowhere;
    }
#elif defined(CRASH_NULL_IF_K_ABOVE)
    if (t >= 0.5 && s->k > CRASH_NULL_IF_K_ABOVE) {
        volatile double *nowhere = NULL;
        s->x = *nowhere;
    }
#elif defined(CRASH_ABORT)
    if (t >= 0.5) abort();
#elif defined(CRASH_HANG)
    if (t >= 0.5) {
        volatile int forever = 1;
        while (forever) {}
    }
#endif
    if (s->fail_mode != 0 && t >= s->fail_time) {
        static const fmi2Status statuses[] = {fmi2OK, fmi2Error, fmi2Discard, fmi2Fatal, fmi2Warning};
        fmi2Status status = statuses[s->fail_mode % 5];
        if (status != fmi2Warning) {
            LOG(m, status, "logStatusError", "failing on purpose at t = %g", t);
            return status;
        }
        LOG(m, status, "logStatusWarning", "warning on purpose at t = %g", t);
    }
    double steady = s->u / s->k;
    s->x = steady + (s->x - steady) * exp(-s->k * h);
    s->time = t + h;
    s->steps += 1;
    s->positive = s->x > 0;
    return s->fail_mode == 4 && t >= s->fail_time ? fmi2Warning : fmi2OK;
}

#ifndef OMIT_CANCEL_STEP
EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
#endif
EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v) {
    (void)c; (void)k; *v = fmi2OK; return fmi2OK;
}
EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v) {
    *v = ((Model *)c)->s.time; (void)k; return fmi2OK;
}
EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v) {
    (void)c; (void)k; *v = 0; return fmi2Discard;
}
EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v) {
    (void)c; (void)k; *v = 0; return fmi2Discard;
}
EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v) {
    (void)c; (void)k; *v = ""; return fmi2Discard;
}
