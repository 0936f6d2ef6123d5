/* The `tentacle` model (MODEL.md) of the tentacle family (family.h): options, the ODE's shape,
 * the observations of the quadratures and the outputs. The equations are in tentacle_eqs.c,
 * the actuation outputs' accumulation in actuation.c, the motor-limited servo in servo.c. */
#include <math.h>
#include <stdlib.h>

#include <tentacle/model.h>

#include "actuation.h"
#include "base_torque.h"
#include "family.h"
#include "servo.h"
#include "tentacle_eqs.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct model {
    tent_params p;
    double t_end, average_from;
    tent_eqs e;
    tn_waveform_ref wave;
    int nobs;
    double tobs[2];
    double qa[2], qe[2]; /* (Q_T, Q_v) at t_a and at t_end */
    int seen_end;
    double *scratch;     /* 2 neq: the series' thrust, the servo Jacobian's differences */
    int scratch_n;
    tent_servo servo;    /* options max_torque, max_speed, motor_inertia; wn from servo_hz */
    double servo_hz;
    int off;             /* 2 when the servo's base angle and rate lead the state, else 0 */
    tent_act act;        /* the actuation outputs' accumulation */
} model;

static const char *const thrust_choices[] = { "all", "drag", "added_mass", NULL };

static const tn_option model_opts[] = {
    TENT_OPTS_MATERIALS(model, "Young's modulus of the stiff silicone (Dragon Skin)",
                        "Young's modulus of the soft silicone (Ecoflex)"),
    TN_OPT_DOUBLE_(model, p.ca, "ca", "1.0", 0, 100, NULL, "added-mass coefficient (cylinder, normal motion)"),
    TENT_OPTS_GEOMETRY(model),
    TN_OPT_DOUBLE_(model, p.body_mass, "body_mass", "0.5", 0, 1e6, "kg", "swimmer body mass, besides the tentacle"),
    TN_OPT_DOUBLE_(model, p.body_cda, "body_cda", "0.01", 0, 1e3, "m^2", "swimmer body drag coefficient times frontal area"),
    TENT_OPT_T_END(model),
    TN_OPT_DOUBLE_(model, average_from, "average_from", "0", 0, 1e6, "s", "start of the averaging window"),
    TN_OPT_ENUM_(model, p.thrust_terms, "thrust_terms", "all", thrust_choices,
                 "forces counted in the thrust: all, or drag / added_mass alone (for checks)"),
    TN_OPT_DOUBLE_(model, servo.max_torque, "max_torque", "0", 0, 1e6, "N m",
                   "motor torque limit; with max_speed > 0 as well or alone, the base is a "
                   "saturating servo (docs/model.md); 0: ideal motor"),
    TN_OPT_DOUBLE_(model, servo.max_speed, "max_speed", "0", 0, 1e6, "rad/s",
                   "motor speed limit of the servo; 0: none"),
    TN_OPT_DOUBLE_(model, servo.inertia, "motor_inertia", "1e-5", 1e-9, 1e3, "kg m^2",
                   "the servo's rotor and gearbox inertia at the base (with a limit set)"),
    TN_OPT_DOUBLE_(model, servo_hz, "servo_bandwidth", "20", 0.01, 1e4, "Hz",
                   "the servo's tracking bandwidth wn / (2 pi), critically damped"),
    TN_OPT_END };

static int model_init(void *self, tn_context *ctx) {
    const model *m = self;
    return tent_check_window(ctx, m->average_from, m->t_end);
}

static void model_fini(void *self) {
    model *m = self;
    tent_free(&m->e);
    free(m->scratch);
    m->scratch = NULL;
}

static int model_setup(void *self, tn_context *ctx, const double *vars, tn_waveform_ref wave,
                       tn_ode_shape *shape) {
    model *m = self;
    double l = vars[0], c = vars[1];
    int rc = tent_check_design(ctx, "tentacle", l, c, m->p.segment);
    if (rc) return rc;
    if (tent_build(&m->e, &m->p, l, c))
        return tn_error(ctx, TN_ERR_NOMEM, "tentacle: no memory for %d segments",
                        tent_segments(l, m->p.segment));
    m->servo.wn = 2.0 * M_PI * m->servo_hz;
    m->off = tent_servo_on(&m->servo) ? 2 : 0;
    int n = m->e.n, neq = 2 * n + 3 + m->off;
    if (2 * neq > m->scratch_n) {
        double *s = realloc(m->scratch, (size_t)(2 * neq) * sizeof(double));
        if (!s) return tn_error(ctx, TN_ERR_NOMEM, "tentacle: no memory");
        m->scratch = s;
        m->scratch_n = 2 * neq;
    }
    m->wave = wave;
    m->nobs = 0;
    if (m->average_from > 0) m->tobs[m->nobs++] = m->average_from;
    m->tobs[m->nobs++] = m->t_end;
    m->qa[0] = m->qa[1] = m->qe[0] = m->qe[1] = 0;
    m->seen_end = 0;
    tent_act_start(&m->act, m->nobs == 2 ? m->average_from : 0.0, m->t_end);
    shape->neq = neq;
    shape->t0 = 0;
    shape->t1 = m->t_end;
    shape->nobs = m->nobs;
    shape->tobs = m->tobs;
    /* the band of the springs and dampers (the servo's base is one more pair of them, first);
     * the hydrodynamic couplings to earlier segments and the thrust's dependence on the
     * tentacle (rows v and Q_T) lie outside it */
    shape->jac_mu = 2;
    shape->jac_ml = 3;
    shape->nquad = 2; /* Q_T [N s], Q_v [m] */
    shape->mean_from = m->nobs == 2 ? m->average_from : 0.0;
    return 0;
}

static int model_initial(void *self, double *y0) {
    model *m = self;
    double b[3];
    m->wave.ops->eval(m->wave.self, 0.0, b);
    int n = m->e.n;
    if (m->off) { /* the servo starts on the waveform */
        y0[0] = b[0];
        y0[1] = b[1];
        y0 += m->off;
    }
    for (int i = 0; i < n; i++) {
        y0[2 * i] = b[0];
        y0[2 * i + 1] = 0;
    }
    y0[2 * n] = y0[2 * n + 1] = y0[2 * n + 2] = 0;
    return 0;
}

/* The right-hand side at (t, y) into ydot, the base the tentacle sees into base (angle, rate,
 * acceleration) and the motor's torque, which it returns: the ideal motor follows the waveform
 * and applies tau_O, the torque the chain's angular-momentum balance about the pivot asks for
 * (base_torque.h); the servo is the state's first pair, and tau_O is its load. tau_O does not
 * depend on the base's acceleration, so the tentacle's equations come first. */
static double eval_at(model *m, double t, const double *y, double *ydot, double base[3], int *mode) {
    tent_eqs *e = &m->e;
    double ref[3];
    m->wave.ops->eval(m->wave.self, t, ref);
    if (!m->off) {
        base[0] = ref[0];
        base[1] = ref[1];
        base[2] = ref[2];
        if (mode) *mode = TENT_SERVO_FREE;
        tent_rhs(e, base, y, ydot);
        return tent_base_torque(e, y);
    }
    base[0] = y[0];
    base[1] = y[1];
    base[2] = 0; /* tent_rhs reads the angle and the rate only */
    tent_rhs(e, base, y + 2, ydot + 2);
    double load = tent_base_torque(e, y + 2);
    double tau = tent_servo_torque(&m->servo, ref, y[0], y[1], load, &base[2], mode);
    ydot[0] = y[1];
    ydot[1] = base[2];
    return tau;
}

static int model_rhs(void *self, double t, const double *y, double *ydot) {
    model *m = self;
    double b[3];
    double tau = eval_at(m, t, y, ydot, b, NULL);
    tent_act_sample(&m->act, t, tau, b[1]);
    return 0;
}

/* The servo's load tau_O at y (the full state), for the Jacobian's differences. */
static double load_at(model *m, double t, double *y) {
    double b[3] = { y[0], y[1], 0 };
    (void)t;
    tent_rhs(&m->e, b, y + 2, m->scratch + 2);
    return tent_base_torque(&m->e, y + 2);
}

static int model_jac(void *self, double t, const double *y, const double *f, double *J, int ld) {
    model *m = self;
    double b[3];
    int mode;
    (void)f;
    if (!m->off) {
        m->wave.ops->eval(m->wave.self, t, b);
        tent_jac(&m->e, b, y, J, ld);
        return 0;
    }
    eval_at(m, t, y, m->scratch, b, &mode);
    const double k = m->e.k[0], d = m->e.b[0], iJ = 1.0 / m->servo.inertia, wn = m->servo.wn;
    tent_jac(&m->e, b, y + 2, J + 2 * (size_t)ld + 2, ld);
#define JX(r, c) J[(size_t)(c) * (size_t)ld + (size_t)(r)]
    JX(0, 1) = 1.0;
    if (mode == TENT_SERVO_FREE) {
        JX(1, 0) = -wn * wn;
        JX(1, 1) = -2.0 * wn;
    } else if (mode == TENT_SERVO_SPEED) {
        JX(1, 1) = -2.0 * wn;
    } else { /* the torque at its limit: the base accelerates by (limit - tau_O) / J; tau_O's
              * derivatives by central differences in the base's and the segments' angles and
              * rates (it depends on the whole chain; v and the quadratures do not enter) */
        int n = m->e.n;
        double *yy = m->scratch + (size_t)m->scratch_n / 2; /* the second half: see setup */
        for (int j = 0; j < 2 * n + 2; j++) yy[j] = y[j];
        for (int j = 0; j < 2 * n + 2; j++) {
            double s = yy[j], h = 1e-7 * fmax(1.0, fabs(s));
            yy[j] = s + h;
            double lp = load_at(m, t, yy);
            yy[j] = s - h;
            double lm = load_at(m, t, yy);
            yy[j] = s;
            JX(1, j) = -iJ * (lp - lm) / (2.0 * h);
        }
    }
    /* segment 1's spring and damper to the base */
    JX(3, 0) += k / m->e.I[0];
    JX(3, 1) += d / m->e.I[0];
#undef JX
    return 0;
}

static int model_observe(void *self, int k, double t, const double *y) {
    model *m = self;
    int n = m->e.n;
    (void)t;
    y += m->off;
    double *q = (k == m->nobs - 1) ? m->qe : m->qa;
    q[0] = y[2 * n + 1];
    q[1] = y[2 * n + 2];
    if (k == m->nobs - 1) m->seen_end = 1;
    return 0;
}

static int model_finish(void *self, tn_context *ctx, double *out) {
    model *m = self;
    if (!m->seen_end)
        return tn_error(ctx, TN_ERR, "tentacle: the state at t_end = %g s was not observed", m->t_end);
    double span = m->t_end - (m->nobs == 2 ? m->average_from : 0.0);
    out[0] = 1e3 * (m->qe[0] - m->qa[0]) / span;
    out[1] = 1e2 * (m->qe[1] - m->qa[1]) / span;
    out[2] = out[0] * out[1] / 100.0;
    double act[4];
    tent_act_finish(&m->act, act);
    if (!m->off) { /* the ideal motor's speed is the waveform's: its peak also on a uniform grid
                    * as fine as the integrator's mean step (8 times finer cost 11 % more) */
        long ng = m->act.pieces > 0 ? m->act.pieces : 1;
        double h = (m->t_end - m->act.ta) / (double)ng;
        for (long i = 0; i <= ng; i++) {
            double b[3], t = m->act.ta + h * (double)i;
            m->wave.ops->eval(m->wave.self, t, b);
            tent_act_peak_speed(&m->act, t, b[1]);
        }
        act[3] = m->act.peak_w;
    }
    out[3] = 1e3 * act[0];
    out[4] = 1e3 * act[1];
    out[5] = act[2];
    out[6] = act[3];
    /* a forward propulsive efficiency: a swimmer going backward, or pushed backward, is not
     * efficient forward */
    out[7] = out[0] > 0 && out[1] > 0 && out[4] > 0 ? out[2] / out[4] : 0.0;
    return 0;
}

static int model_series(void *self, double t, const double *y, double *row) {
    model *m = self;
    int n = m->e.n;
    double b[3], tip[2];
    eval_at(m, t, y, m->scratch, b, NULL);
    double T = m->scratch[m->off + 2 * n + 1]; /* dQ_T/dt */
    y += m->off;
    tent_tip(n, m->e.L, y, tip);
    row[0] = b[0] * 180.0 / M_PI;
    row[1] = y[2 * (n - 1)] * 180.0 / M_PI;
    row[2] = tip[0];
    row[3] = tip[1];
    row[4] = T * 1e3;
    row[5] = y[2 * n] * 1e2;
    return 0;
}

static const char *const shape_mats[] = { "stiff", "soft", NULL };

/* The joints from the base (the origin) to the tip: x -= L cos(theta_i), y += L sin(theta_i),
 * as the series' tip; a segment is stiff when its middle lies in the stiff fraction c l, as
 * tent_build decides. */
static int model_shape(void *self, double t, const double *y, int max_points, double *xy,
                       int *material) {
    const model *m = self;
    int n = m->e.n;
    double L = m->e.L;
    (void)t;
    y += m->off;
    if (material)
        for (int i = 0; i <= n && i < max_points; i++) {
            int seg = i > 0 ? i - 1 : 0;
            material[i] = (seg + 0.5) * L < m->e.c * m->e.l ? 0 : 1;
        }
    return tent_joints(n, L, y, max_points, xy);
}

/* A surrogate's features of a design (tent_features): the phase of l within its segments and
 * the stiff fraction as built (the outputs step where either changes). */
static int model_features(const void *self, const double *vars, int max, double *u) {
    const model *m = self;
    return vars ? tent_features(m->p.segment, vars[0], vars[1], max, u) : 2;
}

static const tn_model_ops model_ops = {
    .struct_size = sizeof(tn_model_ops),
    .outputs = tent_outputs,
    .n_outputs = TENT_N_OUTPUTS_ACT,
    .setup = model_setup,
    .initial = model_initial,
    .rhs = model_rhs,
    .jac = model_jac,
    .observe = model_observe,
    .finish = model_finish,
    .series_columns = tent_series_cols,
    .series = model_series,
    .shape_materials = shape_mats,
    .shape = model_shape,
    .features = model_features,
};

const tn_plugin_desc tent_tentacle_desc = {
    TN_PLUGIN_DESC_HEAD,
    .kind = TN_KIND_MODEL,
    .name = "tentacle",
    .version = "1.0.0",
    .summary = "soft passive tentacle swimmer, lumped strip theory (MODEL.md), the default",
    .options = model_opts,
    .state_size = sizeof(model),
    .init = model_init,
    .fini = model_fini,
    .ops = &model_ops,
    .design = tent_design,
    .design_sigma = tent_design_sigma,
};
