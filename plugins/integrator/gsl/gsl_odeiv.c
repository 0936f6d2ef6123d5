/* GSL odeiv2 integrators: gsl-msbdf (variable-order BDF, stiff, Newton with the Jacobian),
 * gsl-bsimp (Bader-Deuflhard semi-implicit extrapolation, stiff, with the Jacobian), gsl-rk8pd
 * (Prince-Dormand 8(9)) and gsl-rkf45 (Runge-Kutta-Fehlberg 4(5)), both explicit. The options
 * are the sundials family's: rtol, atol, atol_quadrature (the model's quadratures get their own
 * absolute tolerance through a scaled control), max_step (capped by the model's own largest
 * step) and max_steps (a budget for the whole solve); the implicit methods also take jacobian
 * (the model's analytic one, or forward differences of the right-hand side). A failure is
 * reported with GSL's status and its text. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <tentacle/integrator.h>

enum { JAC_ANALYTIC = 0, JAC_DQ = 1, JAC_AUTO = 2 };
static const char *const jac_choices[] = { "analytic", "dq-dense", "auto", NULL };

typedef struct godeiv {
    /* options */
    double rtol, atol, atol_q, max_step;
    int max_steps, jacobian;
    /* set by the descriptor's init */
    const char *name;
    const gsl_odeiv2_step_type *type;
    /* the current solve */
    const tn_ode *ode;
    int kind, rhs_status;
    long rhs_evals, jac_evals;
    double *scale, *f0, *f1, *yp, *J; /* neq, neq, neq, neq, neq x neq */
    int cap;                           /* neq the buffers hold */
} godeiv;

#define COMMON_OPTS                                                                         \
    TN_OPT_DOUBLE_(godeiv, rtol, "rtol", "1e-4", 1e-14, 1, NULL, "relative tolerance"),      \
    TN_OPT_DOUBLE_(godeiv, atol, "atol", "1e-6", 1e-300, 1e10, NULL, "absolute tolerance"),  \
    TN_OPT_DOUBLE_(godeiv, atol_q, "atol_quadrature", "0", 0, 1e10, NULL,                    \
                   "absolute tolerance of the model's quadratures, the integrals its means " \
                   "come from; 0: atol"),                                                    \
    TN_OPT_DOUBLE_(godeiv, max_step, "max_step", "0", 0, INFINITY, "s",                      \
                   "largest step; 0: no limit (the model's own cap still applies)"),         \
    TN_OPT_INT_(godeiv, max_steps, "max_steps", "1000000", 1, 2000000000,                    \
                "budget of steps for one whole solve")

static const tn_option explicit_opts[] = { COMMON_OPTS, TN_OPT_END };
static const tn_option implicit_opts[] = {
    COMMON_OPTS,
    TN_OPT_ENUM_(godeiv, jacobian, "jacobian", "auto", jac_choices,
                 "the Jacobian of the Newton (msbdf) or semi-implicit (bsimp) iteration: the "
                 "model's analytic one (dense), forward differences of the right-hand side, or "
                 "auto: analytic when the model has one, else dq-dense. df/dt is a forward "
                 "difference in either case"),
    TN_OPT_END };

/* A model's status as GSL wants it: success, a failure GSL retries with a smaller step, or
 * GSL_EBADFUNC, which stops the solve (the model's status is kept for the message). */
static int to_gsl(godeiv *s, int r) {
    if (r == 0) return GSL_SUCCESS;
    if (r > 0) return GSL_FAILURE;
    s->rhs_status = r;
    return GSL_EBADFUNC;
}

static int call_rhs(godeiv *s, double t, const double *y, double *f) {
    s->rhs_evals++;
    return to_gsl(s, s->ode->rhs(s->ode->user, t, y, f));
}

static int g_rhs(double t, const double y[], double f[], void *user) { return call_rhs(user, t, y, f); }

/* dfdy (row-major, as GSL wants it) and dfdt, the latter by a forward difference in t. */
static int g_jac(double t, const double y[], double *dfdy, double dfdt[], void *user) {
    godeiv *s = user;
    const int n = s->ode->neq;
    const double sq = sqrt(DBL_EPSILON);
    int r = call_rhs(s, t, y, s->f0);
    if (r) return r;
    s->jac_evals++;
    if (s->kind == JAC_ANALYTIC) {
        memset(s->J, 0, (size_t)n * (size_t)n * sizeof(double));
        r = to_gsl(s, s->ode->jac(s->ode->user, t, y, s->f0, s->J, n));
        if (r) return r;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) dfdy[(size_t)i * n + j] = s->J[(size_t)j * n + i];
    } else {
        memcpy(s->yp, y, (size_t)n * sizeof(double));
        for (int j = 0; j < n; j++) {
            /* the typical size of y_j: its magnitude, or what its tolerance resolves */
            double inc = sq * fmax(fabs(y[j]), s->scale[j] / s->rtol);
            s->yp[j] = y[j] + inc;
            inc = s->yp[j] - y[j];
            if ((r = call_rhs(s, t, s->yp, s->f1)) != 0) return r;
            for (int i = 0; i < n; i++) dfdy[(size_t)i * n + j] = (s->f1[i] - s->f0[i]) / inc;
            s->yp[j] = y[j];
        }
    }
    double dt = sq * fmax(fabs(t), 1e-3);
    volatile double tp = t + dt;
    dt = tp - t;
    if ((r = call_rhs(s, t + dt, y, s->f1)) != 0) return r;
    for (int i = 0; i < n; i++) dfdt[i] = (s->f1[i] - s->f0[i]) / dt;
    return GSL_SUCCESS;
}

static int reserve(godeiv *s, tn_context *ctx, int n) {
    if (n <= s->cap) return 0;
    free(s->scale);
    free(s->J);
    s->scale = malloc((size_t)n * 4 * sizeof(double));
    s->J = malloc((size_t)n * (size_t)n * sizeof(double));
    if (!s->scale || !s->J) {
        free(s->scale);
        free(s->J);
        s->scale = s->J = NULL;
        s->cap = 0;
        return tn_error(ctx, TN_ERR_NOMEM, "%s: no memory for %d equations", s->name, n);
    }
    s->f0 = s->scale + n;
    s->f1 = s->scale + 2 * (size_t)n;
    s->yp = s->scale + 3 * (size_t)n;
    s->cap = n;
    return 0;
}

static int g_solve(void *self, tn_context *ctx, const tn_ode *ode, double t0, double *y,
                   int nout, const double *tout, tn_ode_observer observe, void *obs_user,
                   tn_integ_stats *stats) {
    godeiv *s = self;
    memset(stats, 0, sizeof *stats);
    stats->t_reached = t0;
    int implicit = s->type == gsl_odeiv2_step_msbdf || s->type == gsl_odeiv2_step_bsimp;
    s->kind = !implicit ? JAC_DQ : s->jacobian == JAC_AUTO ? (ode->jac ? JAC_ANALYTIC : JAC_DQ) : s->jacobian;
    if (s->kind == JAC_ANALYTIC && !ode->jac)
        return tn_error(ctx, TN_ERR_UNSUPPORTED,
                        "%s: jacobian = analytic, but the model has no Jacobian; use jacobian = dq-dense",
                        s->name);
    int r = reserve(s, ctx, ode->neq);
    if (r) return r;
    s->ode = ode;
    s->rhs_status = 0;
    s->rhs_evals = s->jac_evals = 0;
    double aq = s->atol_q > 0 ? s->atol_q : s->atol;
    for (int i = 0; i < ode->neq; i++) s->scale[i] = i < ode->neq - ode->nquad ? s->atol : aq;
    double hmax = s->max_step;
    if (ode->max_step > 0 && (hmax <= 0 || ode->max_step < hmax)) hmax = ode->max_step;
    double span = nout > 0 ? tout[nout - 1] - t0 : 0, h = 1e-6 * (span > 0 ? span : 1);
    if (hmax > 0 && h > hmax) h = hmax;
    gsl_odeiv2_system sys = { g_rhs, g_jac, (size_t)ode->neq, s };
    /* eps_abs 1 times scale_abs[i] (the component's atol) + rtol |y_i| */
    gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_scaled_new(&sys, s->type, h, 1.0, s->rtol, 1.0,
                                                              0.0, s->scale);
    if (!d) return tn_error(ctx, TN_ERR_NOMEM, "%s: no memory for GSL's stepper", s->name);
    double t = t0;
    long steps = 0;
    int st = GSL_SUCCESS, budget = 0;
    for (int k = 0; k < nout && st == GSL_SUCCESS; k++) {
        while (t < tout[k]) {
            if (steps >= s->max_steps) {
                budget = 1;
                break;
            }
            if (hmax > 0 && d->h > hmax) d->h = hmax;
            st = gsl_odeiv2_evolve_apply(d->e, d->c, d->s, &sys, &t, tout[k], &d->h, y);
            if (st != GSL_SUCCESS) break;
            steps++;
        }
        if (budget || st != GSL_SUCCESS) break;
        if (observe && (r = observe(obs_user, k, t, y)) != 0) break;
    }
    stats->steps = steps;
    stats->rhs_evals = s->rhs_evals;
    stats->jac_evals = s->jac_evals;
    stats->lin_setups = s->jac_evals;
    stats->err_fails = (long)d->e->failed_steps;
    stats->last_step = d->e->last_step;
    stats->t_reached = t;
    gsl_odeiv2_driver_free(d);
    s->ode = NULL;
    if (budget)
        return tn_error(ctx, TN_ERR_BUDGET, "%s failed at t = %.6g s: the budget of max_steps = %d steps is spent",
                        s->name, t, s->max_steps);
    if (st != GSL_SUCCESS)
        return tn_error(ctx, st == GSL_EBADFUNC && s->rhs_status < 0 ? s->rhs_status : TN_ERR_SOLVER,
                        "%s failed with GSL status %d (%s) at t = %.6g s%s", s->name, st,
                        gsl_strerror(st), t,
                        st == GSL_EBADFUNC ? ": the model's right-hand side or Jacobian failed" : "");
    return r;
}

static int init_as(godeiv *s, const char *name, const gsl_odeiv2_step_type *type) {
    s->name = name;
    s->type = type;
    /* GSL's default handler aborts the process; its statuses are reported instead */
    gsl_set_error_handler_off();
    return 0;
}
static int msbdf_init(void *self, tn_context *ctx) { (void)ctx; return init_as(self, "gsl-msbdf", gsl_odeiv2_step_msbdf); }
static int bsimp_init(void *self, tn_context *ctx) { (void)ctx; return init_as(self, "gsl-bsimp", gsl_odeiv2_step_bsimp); }
static int rk8pd_init(void *self, tn_context *ctx) { (void)ctx; return init_as(self, "gsl-rk8pd", gsl_odeiv2_step_rk8pd); }
static int rkf45_init(void *self, tn_context *ctx) { (void)ctx; return init_as(self, "gsl-rkf45", gsl_odeiv2_step_rkf45); }

static void g_fini(void *self) {
    godeiv *s = self;
    free(s->scale);
    free(s->J);
}

static const tn_integrator_ops g_ops = { sizeof(tn_integrator_ops), g_solve };

#define GSL_DESC(var, nm, sum, opts, ini)                                                     \
    static const tn_plugin_desc var = {                                                       \
        TN_PLUGIN_DESC_HEAD, .kind = TN_KIND_INTEGRATOR, .name = nm, .version = "1.0.0",      \
        .summary = sum, .options = opts, .state_size = sizeof(godeiv), .init = ini,           \
        .fini = g_fini, .ops = &g_ops, .design = NULL }

GSL_DESC(msbdf_desc, "gsl-msbdf", "GSL odeiv2 msbdf: variable-order BDF with Newton and the Jacobian (stiff)",
         implicit_opts, msbdf_init);
GSL_DESC(bsimp_desc, "gsl-bsimp", "GSL odeiv2 bsimp: Bader-Deuflhard semi-implicit extrapolation (stiff)",
         implicit_opts, bsimp_init);
GSL_DESC(rk8pd_desc, "gsl-rk8pd", "GSL odeiv2 rk8pd: explicit Prince-Dormand 8(9)", explicit_opts, rk8pd_init);
GSL_DESC(rkf45_desc, "gsl-rkf45", "GSL odeiv2 rkf45: explicit Runge-Kutta-Fehlberg 4(5)", explicit_opts, rkf45_init);

TN_PLUGIN_DEFINE(&msbdf_desc, &bsimp_desc, &rk8pd_desc, &rkf45_desc);
