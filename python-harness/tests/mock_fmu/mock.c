/* Small stand-in FMUs for testing the master without the real ones.
 * Compiled with -DMOCK_PLANT or -DMOCK_CONTROLLER. A point-mass vehicle with a
 * crude clutch and engine, and a speed-following controller that walks the
 * E-to-H mode sequence 1 -> 2..6 -> 7 at a speed threshold and back to 1 near
 * standstill. Only the interface (names, types, step order) is meant to match
 * the project's FMUs; the physics are deliberately simple. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

typedef struct {
    double r[64];
    int i[16];
    int b[8];
    double time;
    int state; /* 0 instantiated, 1 init, 2 step, 3 error */
    const fmi2CallbackFunctions *cb;
    char name[64];
    double aux[8];
} Model;

#define NR 64
#define I0 100
#define B0 200

static void logf_(Model *m, fmi2Status st, const char *msg) {
    if (m->cb && m->cb->logger) m->cb->logger(m->cb->componentEnvironment, m->name, st, "log", "%s", msg);
}

static const double i1 = 1.644, i2 = 2.024, ig = 1.553, i0g = 3.941, rw = 0.371, pmax = 1.2e6;
static double road(const double *p, double v) {
    return (v > 1e-6 ? p[3] * p[5] * p[0] : 0.0) + 0.5 * p[4] * p[1] * p[2] * v * v;
}

#ifdef MOCK_PLANT
/* reals: outputs 0..26 (the Real outputs of modelDescription/DhtPlant.xml in its order, without the *_meas
 * copies: build.py numbers them), inputs 30..34, params 40..45 (m Cd A f rho g) */
static void init_model(Model *m) {
    m->r[40] = 1889; m->r[41] = 0.395; m->r[42] = 2.705; m->r[43] = 0.014; m->r[44] = 1.2; m->r[45] = 9.81;
}
static void step_model(Model *m, double h) {
    double *r = m->r;
    double p[6] = {r[40], r[41], r[42], r[43], r[44], r[45]};
    int n = (int)(h / 0.001 + 0.5);
    double dt = h / n;
    for (int k = 0; k < n; k++) {
        double v = r[0];
        r[15] += (r[33] - r[15]) * dt / 0.03;                       /* pressure lag */
        double w_in = v / rw * i0g * ig, w_eng = r[3];
        double cap = 0.12 * r[15] * 8e-3 * 0.085 * 6;
        double Te;
        if (m->i[2] == 2) { r[10] += (r[30] - r[10]) * dt / 0.1; Te = r[10]; }
        else { Te = w_eng > 0.1 ? -12.0 : 0.0; r[10] = Te; }
        double Tc = 0.0;
        if (m->i[0] == 2 && r[15] > 0.05 * pmax) { Tc = Te; w_eng = w_in; }
        else if (r[15] > 1e3) {
            double dw = w_eng - w_in;
            Tc = dw > 0 ? cap : -cap;
            w_eng += (Te - Tc) / 0.165 * dt;
            if (w_eng < 0) w_eng = 0;
            if ((dw > 0) != (w_eng - w_in > 0) || fabs(w_eng - w_in) < 1.0) { m->i[0] = 2; w_eng = w_in; }
            else m->i[0] = 1;
        } else { m->i[0] = 0; w_eng += Te / 0.165 * dt; if (w_eng < 0) w_eng = 0; }
        if (r[15] < 0.02 * pmax && m->i[0] == 2) m->i[0] = 0;
        if (m->b[0] && w_eng > 751 * M_PI / 30) m->i[2] = 2;
        else if (!m->b[0]) m->i[2] = w_eng > 0.1 ? 1 : 0;
        else if (m->i[2] != 2) m->i[2] = w_eng > 0.1 ? 1 : 0;
        r[11] += (r[31] - r[11]) * dt / 0.01;
        r[12] += (r[32] - r[12]) * dt / 0.01;
        r[13] = r[34] > 0 ? r[34] : 0;
        double Tw = r[12] * i2 * i0g + (r[11] * i1 + Tc) * ig * i0g;
        double F = Tw / rw - (v > 0.01 ? r[13] / rw : 0) - road(p, v);
        double a = F / p[0];
        if (v <= 0 && a < 0) a = 0;
        r[0] = v + a * dt; if (r[0] < 0) r[0] = 0;
        r[1] = a; r[2] += r[0] * dt; r[3] = w_eng;
        r[16] += Te * w_eng * dt; r[17] += r[11] * i1 * w_in * dt; r[18] += r[12] * r[8] * dt;
        r[20] += road(p, r[0]) * r[0] * dt; r[21] += r[13] / rw * r[0] * dt;
        r[22] += fabs(Tc * (w_eng - w_in)) * dt;
        r[9] = Tc;
    }
    r[4] = r[0] / rw * i0g * ig; r[5] = r[0] / rw * i0g; r[6] = r[0] / rw;
    r[7] = i1 * r[4]; r[8] = i2 * r[5]; r[14] = r[12] * i2 * i0g;
    r[19] = 0.5 * r[40] * r[0] * r[0];
    m->i[1] = m->i[10];
}
#endif

#ifdef MOCK_CONTROLLER
/* reals: inputs 0..7 (v_target v_veh a_veh w_eng w_in w_out p_clutch T_eng), outputs 10..16,
 * params 20 (p_start fraction of p_max), 21 (v_switch m/s). ints: inputs 100..102, outputs 110 sync_cmd, 111 mode. */
static void init_model(Model *m) { m->r[20] = 0.1; m->r[21] = 24.0 / 3.6; m->i[11] = 1; m->i[10] = 2; }
static void step_model(Model *m, double h) {
    double *r = m->r;
    double p[6] = {1889, 0.395, 2.705, 0.014, 1.2, 9.81};
    double vref_old = r[16];
    r[16] += (r[0] - r[16]) * h / 0.5;
    double aref = (r[16] - vref_old) / h;
    double err = r[16] - r[1];
    m->aux[0] += err * h;
    double F = p[0] * aref + road(p, r[1]) + p[0] * (1.5 * err + 0.5 * m->aux[0]);
    double Tdem = F * rw;
    r[15] = Tdem;
    int mode = m->i[11];
    m->aux[1] += h;
    switch (mode) {
    case 1: if (r[16] > r[21]) { mode = 2; m->aux[1] = 0; } break;
    case 2: if (m->i[2] == 2) { mode = 3; m->aux[1] = 0; } break;
    case 3: if (m->i[0] == 2) { mode = 4; m->aux[1] = 0; } break;
    case 4: if (m->aux[1] > 0.1) { mode = 5; m->aux[1] = 0; } break;
    case 5: if (m->aux[1] > 0.1) { mode = 6; m->aux[1] = 0; } break;
    case 6: if (m->aux[1] > 0.3) { mode = 7; m->aux[1] = 0; } break;
    case 7: if (r[16] < 1.0) { mode = 1; m->aux[1] = 0; } break;
    }
    m->i[11] = mode;
    int engine_on = mode >= 2;
    r[13] = mode == 1 ? 0.0 : (mode == 2 ? r[20] * pmax : pmax);
    m->b[0] = engine_on;
    double Te = mode >= 6 ? 40.0 : 0.0;
    r[10] = Te;
    double rest = Tdem - Te * ig * i0g;
    double Ttm = rest / (i2 * i0g);
    if (Ttm > 225) Ttm = 225;
    if (Ttm < -225) Ttm = -225;
    r[12] = Ttm;
    r[11] = 0.0;
    double left = rest - Ttm * i2 * i0g;
    r[14] = left < 0 ? -left : 0.0;
    if (left > 0) r[11] = left / (i1 * ig * i0g);
}
#endif

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) { return fmi2OK; }
fmi2Component fmi2Instantiate(fmi2String name, fmi2Type t, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *cb, fmi2Boolean vis, fmi2Boolean on) {
    Model *m = calloc(1, sizeof(Model));
    m->cb = cb;
    strncpy(m->name, name ? name : "mock", 63);
    init_model(m);
    logf_(m, fmi2OK, "instantiated");
    return m;
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean a, fmi2Real b, fmi2Real t0, fmi2Boolean d, fmi2Real e) {
    ((Model *)c)->time = t0; return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { ((Model *)c)->state = 1; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { ((Model *)c)->state = 2; return fmi2OK; }
/* like the project's FMUs: fmi2Terminate is refused after fmi2Error (state 3) */
fmi2Status fmi2Terminate(fmi2Component c) {
    Model *m = c;
    if (m->state == 3) { logf_(m, fmi2Error, "fmi2Terminate: illegal call sequence in state Error"); return fmi2Error; }
    return fmi2OK;
}
fmi2Status fmi2Reset(fmi2Component c) { return fmi2Error; }
#define CHECKVR(lo, hi) if (vr[k] < lo || vr[k] >= hi) { logf_(m, fmi2Error, "bad value reference"); return fmi2Error; }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Model *m = c; for (size_t k = 0; k < n; k++) { CHECKVR(0, NR) v[k] = m->r[vr[k]]; } return fmi2OK; }
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Model *m = c; for (size_t k = 0; k < n; k++) { CHECKVR(I0, I0 + 16) v[k] = m->i[vr[k] - I0]; } return fmi2OK; }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    Model *m = c; for (size_t k = 0; k < n; k++) { CHECKVR(B0, B0 + 8) v[k] = m->b[vr[k] - B0]; } return fmi2OK; }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) { return fmi2Error; }
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Model *m = c; for (size_t k = 0; k < n; k++) { CHECKVR(0, NR) m->r[vr[k]] = v[k]; } return fmi2OK; }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Model *m = c; for (size_t k = 0; k < n; k++) { CHECKVR(I0, I0 + 16) m->i[vr[k] - I0] = v[k]; } return fmi2OK; }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    Model *m = c; for (size_t k = 0; k < n; k++) { CHECKVR(B0, B0 + 8) m->b[vr[k] - B0] = v[k] != 0; } return fmi2OK; }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) { return fmi2Error; }
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { return fmi2Error; }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { return fmi2Error; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { return fmi2Error; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) { return fmi2Error; }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) { return fmi2Error; }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) { return fmi2Error; }
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference a[], size_t na,
    const fmi2ValueReference b[], size_t nb, const fmi2Real dv[], fmi2Real du[]) { return fmi2Error; }
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
    const fmi2Integer o[], const fmi2Real v[]) { return fmi2Error; }
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
    const fmi2Integer o[], fmi2Real v[]) { return fmi2Error; }
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean nos) {
    Model *m = c;
    if (m->state != 2 || h <= 0 || fabs(t - m->time) > 1e-9 * (1 + fabs(t))) {
        char buf[128];
        snprintf(buf, sizeof buf, "doStep refused at t = %.6f (expected %.6f, h = %g)", t, m->time, h);
        logf_(m, fmi2Error, buf);
        m->state = 3;
        return fmi2Error;
    }
#ifdef MOCK_PLANT
    if (m->r[33] < 0) { logf_(m, fmi2Error, "negative clutch pressure command"); m->state = 3; return fmi2Error; }
#endif
    step_model(m, h);
    m->time = t + h;
    return fmi2OK;
}
fmi2Status fmi2CancelStep(fmi2Component c) { return fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) { return fmi2Error; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) { return fmi2Error; }
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) { return fmi2Error; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) { return fmi2Error; }
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) { return fmi2Error; }
