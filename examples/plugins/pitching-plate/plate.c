/* plate: an example model plugin built against an installed tentacle. A rigid plate of chord
 * `chord` and span `span`, pitching about its leading edge at the waveform's angle, drives a
 * swimmer of mass body_mass forward against its drag. The plate's reactive thrust is Lighthill's
 * for a trailing edge of lateral speed w = chord * dtheta/dt * cos(theta) moving through water
 * at speed v: T = m/2 (w^2 - v^2 sin^2(theta)), with m = rho pi span^2 / 4 the added mass per
 * length; the body obeys M dv/dt = T - rho CdA v|v| / 2. The energy shed into the wake is
 * m/2 (w - v sin(theta))^2 v per second. Three outputs, all objectives by default:
 *   thrust_N   the mean thrust [N]
 *   speed_cms  the mean forward speed [cm/s]
 *   efficiency Froude's: the useful work over the useful work plus the wake's energy [-] */
#include <math.h>

#include <tentacle/model.h>

typedef struct plate {
    double rho, body_mass, body_cda, t_end;  /* options */
    double chord, span, ma;                  /* this design */
    tn_waveform_ref wave;
    double tobs[1];
    double y_end[5];
    int seen;
} plate;

static const tn_option plate_options[] = {
    TN_OPT_DOUBLE_(plate, rho, "rho", "1000", 1, 1e5, "kg/m^3", "water density"),
    TN_OPT_DOUBLE_(plate, body_mass, "body_mass", "0.5", 1e-6, 1e6, "kg", "the swimmer's mass"),
    TN_OPT_DOUBLE_(plate, body_cda, "body_cda", "0.01", 0, 1e3, "m^2", "the swimmer's drag coefficient times frontal area"),
    TN_OPT_DOUBLE_(plate, t_end, "t_end", "10", 1e-3, 1e6, "s", "simulated time; the outputs average over all of it"),
    TN_OPT_END };

static const tn_design_var plate_design[] = {
    { "chord", "m", 0.02, 0.20, "the plate's chord, from the pivot to the trailing edge" },
    { "span", "m", 0.02, 0.20, "the plate's span" },
    { NULL, NULL, 0, 0, NULL } };

static const tn_output_desc plate_outputs[] = {
    { "thrust_N", "N", +1 }, { "speed_cms", "cm/s", +1 }, { "efficiency", "-", +1 } };

/* y = (v, Q_v, Q_T, Q_Tv, Q_E): the speed and four quadratures. */
enum { V, QV, QT, QTV, QE, NEQ };

static int plate_setup(void *self, tn_context *ctx, const double *vars, tn_waveform_ref wave,
                       tn_ode_shape *shape) {
    plate *p = self;
    p->chord = vars[0];
    p->span = vars[1];
    if (!(p->chord > 0) || !(p->span > 0))
        return tn_error(ctx, TN_ERR_INVALID, "plate: chord = %g m and span = %g m must be positive", p->chord, p->span);
    p->ma = p->rho * 3.14159265358979323846 * p->span * p->span / 4;
    p->wave = wave;
    p->tobs[0] = p->t_end;
    p->seen = 0;
    *shape = (tn_ode_shape){ .neq = NEQ, .t0 = 0, .t1 = p->t_end, .nobs = 1, .tobs = p->tobs,
                             .jac_mu = -1, .jac_ml = -1, .nquad = 4 };
    return 0;
}

static int plate_initial(void *self, double *y0) {
    (void)self;
    for (int i = 0; i < NEQ; i++) y0[i] = 0;
    return 0;
}

static int plate_rhs(void *self, double t, const double *y, double *ydot) {
    const plate *p = self;
    double th[3];
    p->wave.ops->eval(p->wave.self, t, th);
    double v = y[V], s = sin(th[0]);
    double w = p->chord * th[1] * cos(th[0]), W = w - v * s;
    double thrust = 0.5 * p->ma * (w * w - v * v * s * s);
    ydot[V] = (thrust - 0.5 * p->rho * p->body_cda * v * fabs(v)) / p->body_mass;
    ydot[QV] = v;
    ydot[QT] = thrust;
    ydot[QTV] = thrust * v;
    ydot[QE] = 0.5 * p->ma * W * W * fabs(v);
    return 0;
}

static int plate_observe(void *self, int k, double t, const double *y) {
    plate *p = self;
    (void)k;
    (void)t;
    for (int i = 0; i < NEQ; i++) p->y_end[i] = y[i];
    p->seen = 1;
    return 0;
}

static int plate_finish(void *self, tn_context *ctx, double *out) {
    const plate *p = self;
    if (!p->seen) return tn_error(ctx, TN_ERR, "plate: the state at t_end was not observed");
    const double *y = p->y_end;
    out[0] = y[QT] / p->t_end;
    out[1] = 100 * y[QV] / p->t_end;
    double spent = y[QTV] + y[QE];
    out[2] = spent > 0 && y[QTV] > 0 ? y[QTV] / spent : 0;
    return 0;
}

static const tn_model_ops plate_ops = {
    .struct_size = sizeof(tn_model_ops),
    .outputs = plate_outputs,
    .n_outputs = 3,
    .setup = plate_setup,
    .initial = plate_initial,
    .rhs = plate_rhs,
    .observe = plate_observe,
    .finish = plate_finish,
};

static const tn_plugin_desc plate_desc = {
    TN_PLUGIN_DESC_HEAD,
    .kind = TN_KIND_MODEL,
    .name = "plate",
    .version = "1.0.0",
    .summary = "a rigid plate pitching in water drives a swimmer (Lighthill's reactive thrust); example",
    .options = plate_options,
    .state_size = sizeof(plate),
    .ops = &plate_ops,
    .design = plate_design,
};

TN_PLUGIN_DEFINE(&plate_desc);
