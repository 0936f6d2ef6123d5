/* The `tentacle-legacy` model of the tentacle family (family.h): MODEL.md's reproduction of the public Python code. The
 * ODE has no hydrodynamic moment and no swimmer; thrust and velocity are post-processed on a
 * uniform grid of `samples` points (60,000 per minute by default) observed from the solver. */
#include <math.h>
#include <stdlib.h>

#include <tentacle/model.h>

#include "family.h"
#include "legacy_eqs.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct legacy {
    leg_params p;
    double t_end, average_from, max_step;
    int samples;
    leg_eqs e;
    tn_waveform_ref wave;
    double *tobs;
    int tobs_cap;
    double dt, v, sum_T, sum_v, last_T;
    long count;
    int seen_end;
} legacy;

static const tn_option legacy_opts[] = {
    TENT_OPTS_MATERIALS(legacy, "Young's modulus of the stiff silicone",
                        "Young's modulus of the soft silicone"),
    TENT_OPTS_GEOMETRY(legacy),
    TENT_OPT_T_END(legacy),
    TN_OPT_DOUBLE_(legacy, average_from, "average_from", "0", 0, 1e6, "s",
                   "samples before this time are left out of the means"),
    TN_OPT_INT_(legacy, samples, "samples", "60000", 2, 100000000,
                "points of the uniform post-processing grid over [0, t_end]"),
    TN_OPT_DOUBLE_(legacy, max_step, "max_step", "1e-3", 0, 1e6, "s",
                   "the largest integration step, as the Python code's solve_ivp(max_step=1e-3); 0: none"),
    TN_OPT_END };

static int legacy_init(void *self, tn_context *ctx) {
    const legacy *m = self;
    return tent_check_window(ctx, m->average_from, m->t_end);
}

static void legacy_fini(void *self) {
    legacy *m = self;
    leg_free(&m->e);
    free(m->tobs);
    m->tobs = NULL;
}

static int legacy_setup(void *self, tn_context *ctx, const double *vars, tn_waveform_ref wave,
                        tn_ode_shape *shape) {
    legacy *m = self;
    double l = vars[0], c = vars[1];
    int rc = tent_check_design(ctx, "tentacle-legacy", l, c, m->p.segment);
    if (rc) return rc;
    if (leg_build(&m->e, &m->p, l, c))
        return tn_error(ctx, TN_ERR_NOMEM, "tentacle-legacy: no memory");
    int N = m->samples;
    if (N - 1 > m->tobs_cap) {
        double *t = realloc(m->tobs, (size_t)(N - 1) * sizeof(double));
        if (!t) return tn_error(ctx, TN_ERR_NOMEM, "tentacle-legacy: no memory for %d samples", N);
        m->tobs = t;
        m->tobs_cap = N - 1;
    }
    for (int k = 1; k < N; k++) m->tobs[k - 1] = m->t_end * k / (N - 1);
    m->dt = m->tobs[0];
    m->wave = wave;
    shape->neq = 2 * m->e.n;
    shape->t0 = 0;
    shape->t1 = m->t_end;
    shape->nobs = N - 1;
    shape->tobs = m->tobs;
    shape->jac_mu = 2; /* exact: the Jacobian is this band */
    shape->jac_ml = 3;
    shape->max_step = m->max_step;
    shape->mean_from = m->average_from;
    return 0;
}

static void sample(legacy *m, int k, double t, const double *y) {
    double T = leg_thrust(&m->e, y);
    if (k > 0) m->v = leg_velocity_step(&m->e, m->v, T, m->dt);
    m->last_T = T;
    if (t >= m->average_from) {
        m->sum_T += T;
        m->sum_v += m->v;
        m->count++;
    }
}

static int legacy_initial(void *self, double *y0) {
    legacy *m = self;
    for (int i = 0; i < 2 * m->e.n; i++) y0[i] = 0;
    m->v = m->sum_T = m->sum_v = 0;
    m->count = 0;
    m->seen_end = 0;
    sample(m, 0, 0.0, y0);
    return 0;
}

static int legacy_rhs(void *self, double t, const double *y, double *ydot) {
    legacy *m = self;
    double b[3];
    m->wave.ops->eval(m->wave.self, t, b);
    leg_rhs(&m->e, b[0], b[1], y, ydot);
    return 0;
}

static int legacy_jac(void *self, double t, const double *y, const double *f, double *J, int ld) {
    legacy *m = self;
    (void)t; (void)f;
    leg_jac(&m->e, y, J, ld);
    return 0;
}

static int legacy_observe(void *self, int k, double t, const double *y) {
    legacy *m = self;
    sample(m, k + 1, t, y);
    if (k == m->samples - 2) m->seen_end = 1;
    return 0;
}

static int legacy_finish(void *self, tn_context *ctx, double *out) {
    legacy *m = self;
    if (!m->seen_end || m->count == 0)
        return tn_error(ctx, TN_ERR, "tentacle-legacy: the grid was not observed to t_end = %g s",
                        m->t_end);
    out[0] = 1e3 * m->sum_T / m->count;
    out[1] = 1e2 * m->sum_v / m->count;
    out[2] = out[0] * out[1] / 100.0;
    return 0;
}

/* The velocity column is the post-processing's at the latest grid point observed. */
static int legacy_series(void *self, double t, const double *y, double *row) {
    legacy *m = self;
    int n = m->e.n;
    double b[3], tip[2];
    m->wave.ops->eval(m->wave.self, t, b);
    tent_tip(n, m->e.L, y, tip);
    row[0] = b[0] * 180.0 / M_PI;
    row[1] = y[2 * (n - 1)] * 180.0 / M_PI;
    row[2] = tip[0];
    row[3] = tip[1];
    row[4] = leg_thrust(&m->e, y) * 1e3;
    row[5] = m->v * 1e2;
    return 0;
}

static const char *const shape_mats[] = { "stiff", "soft", "blended (one joint between)", NULL };

/* The n segments of length L = l / (n + 1) (the code's slip) from the base at the origin:
 * x -= L cos(theta_i), y += L sin(theta_i), as the series' tip. Segment i is stiff below
 * floor(c l / L), soft above, and the one at it has the blended spring of leg_build (when the
 * stiff length does not end on a joint). */
static int legacy_shape(void *self, double t, const double *y, int max_points, double *xy,
                        int *material) {
    const legacy *m = self;
    int n = m->e.n;
    double L = m->e.L;
    double x = m->e.c * m->e.l / L, ifull = floor(x), w = x - ifull;
    (void)t;
    if (material)
        for (int i = 0; i <= n && i < max_points; i++) {
            int seg = i > 0 ? i - 1 : 0;
            material[i] = seg < ifull ? 0 : (seg == ifull && w > 0) ? 2 : 1;
        }
    return tent_joints(n, L, y, max_points, xy);
}

static const tn_model_ops legacy_ops = {
    .struct_size = sizeof(tn_model_ops),
    .outputs = tent_outputs,
    .n_outputs = TENT_N_OUTPUTS,
    .setup = legacy_setup,
    .initial = legacy_initial,
    .rhs = legacy_rhs,
    .jac = legacy_jac,
    .observe = legacy_observe,
    .finish = legacy_finish,
    .series_columns = tent_series_cols,
    .series = legacy_series,
    .shape_materials = shape_mats,
    .shape = legacy_shape,
};

const tn_plugin_desc tent_legacy_desc = {
    TN_PLUGIN_DESC_HEAD,
    .kind = TN_KIND_MODEL,
    .name = "tentacle-legacy",
    .version = "1.0.0",
    .summary = "the public Python code's numerics, quirk for quirk (MODEL.md); for comparison only",
    .options = legacy_opts,
    .state_size = sizeof(legacy),
    .init = legacy_init,
    .fini = legacy_fini,
    .ops = &legacy_ops,
    .design = tent_design,
    .design_sigma = tent_design_sigma,
};
