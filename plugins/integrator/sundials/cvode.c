/* CVODE integrators: cvode-bdf (variable-order BDF, for stiff problems: the default) and
 * cvode-adams (Adams-Moulton). Both solve their implicit equations by Newton's method with a
 * dense or banded direct solver; the Jacobian is a difference quotient (dense or banded) or
 * the model's analytic one. The vector operations, the band matrix operations and the band LU
 * are this plugin's own (cvode_fast.c, cvode_band.c), written when the distribution's
 * SUNDIALS, built without optimisation, was all there was (scripts/build-sundials now builds
 * it with -O2). One SUNContext and one CVODE memory per instance, re-initialised
 * (CVodeReInit) from one solve to the next of the same size and kind. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <tentacle/integrator.h>

#include "sun_glue.h"

#include "cvode_fast.h"

typedef struct cv {
    tn_sun_glue g; /* first: the SUNDIALS user data is the state */
    /* options */
    double rtol, atol, atol_q, max_step;
    int max_steps, jacobian, max_order;
    /* set by the descriptor's init */
    int lmm;
    const char *name;
    /* SUNDIALS objects, kept across solves */
    SUNContext sun;
    void *mem;
    N_Vector y;
    SUNMatrix A;
    SUNLinearSolver LS;
} cv;

static const tn_option cv_opts[] = {
    TN_SUN_COMMON_OPTS(cv),
    TN_OPT_ENUM_(cv, jacobian, "jacobian", "auto", tn_sun_jac_choices,
                 TN_SUN_JAC_HELP),
    TN_OPT_INT_(cv, max_order, "max_order", "0", 0, 12,
                "largest method order; 0: CVODE's (5 for BDF, 12 for Adams)"),
    TN_OPT_END };

static void cv_release(cv *s) {
    if (s->mem) CVodeFree(&s->mem);
    s->mem = NULL;
    tn_sun_release(&s->g, &s->LS, &s->A, &s->y);
}

static int init_common(cv *s, tn_context *ctx, int lmm, const char *name) {
    s->lmm = lmm;
    s->name = name;
    return tn_sun_context(ctx, name, &s->sun);
}
static int bdf_init(void *self, tn_context *ctx) { return init_common(self, ctx, CV_BDF, "cvode-bdf"); }
static int adams_init(void *self, tn_context *ctx) { return init_common(self, ctx, CV_ADAMS, "cvode-adams"); }

static void cv_fini(void *self) {
    cv *s = self;
    cv_release(s);
    if (s->sun) SUNContext_Free(&s->sun);
}

/* Creates the CVODE memory for this ODE's size and Newton matrix (kind, band mu and ml). */
static int cv_create(cv *s, tn_context *ctx, const tn_ode *ode, int kind, int mu, int ml,
                     double t0, const double *y0) {
    int r = tn_sun_check_jac(ctx, s->name, kind, ode);
    if (r) return r;
    cv_release(s);
    s->y = N_VNew_Serial(ode->neq, s->sun);
    if (!s->y) return tn_error(ctx, TN_ERR_NOMEM, "%s: no memory for %d equations", s->name, ode->neq);
    memcpy(NV_DATA_S(s->y), y0, (size_t)ode->neq * sizeof(double));
    cvf_fast_vector_ops(s->y); /* CVODE's vectors are clones of y */
    s->mem = CVodeCreate(s->lmm, s->sun);
    if (!s->mem) return tn_error(ctx, TN_ERR_NOMEM, "%s: CVodeCreate failed", s->name);
    CVodeSetErrHandlerFn(s->mem, tn_sun_errh, s);
    int f = CVodeInit(s->mem, tn_sun_rhs, t0, s->y);
    N_Vector av = f ? NULL : tn_sun_abstol(ode, s->y, s->atol, s->atol_q);
    if (!f) f = av ? CVodeSVtolerances(s->mem, s->rtol, av) : CVodeSStolerances(s->mem, s->rtol, s->atol);
    if (av) N_VDestroy(av);
    if (!f) f = CVodeSetUserData(s->mem, s);
    if (kind == JAC_DQ_BAND || kind == JAC_ANALYTIC_BAND) {
        s->A = SUNBandMatrix(ode->neq, mu, ml, s->sun);
        if (s->A) {
            cvf_fast_band_ops(s->A);
            s->LS = cvf_band_solver(s->A, s->sun);
        }
    } else {
        s->A = SUNDenseMatrix(ode->neq, ode->neq, s->sun);
        s->LS = s->A ? SUNLinSol_Dense(s->y, s->A, s->sun) : NULL;
    }
    if (!s->LS) return tn_error(ctx, TN_ERR_NOMEM, "%s: no memory for the linear solver", s->name);
    if (!f) f = CVodeSetLinearSolver(s->mem, s->LS, s->A);
    if (!f && kind == JAC_ANALYTIC) f = CVodeSetJacFn(s->mem, tn_sun_jac_dense);
    if (!f && kind == JAC_ANALYTIC_BAND) {
        s->g.scratch = malloc((size_t)ode->neq * (size_t)ode->neq * sizeof(double));
        if (!s->g.scratch) return tn_error(ctx, TN_ERR_NOMEM, "%s: no memory for the Jacobian", s->name);
        f = CVodeSetJacFn(s->mem, tn_sun_jac_band);
    }
    if (!f && s->max_order > 0) f = CVodeSetMaxOrd(s->mem, s->max_order);
    if (f) {
        char *nm = CVodeGetReturnFlagName(f);
        r = tn_error(ctx, TN_ERR_SOLVER, "%s: setting up CVODE failed with %s: %s", s->name,
                     nm ? nm : "?", s->g.msg);
        free(nm);
        cv_release(s);
        return r;
    }
    tn_sun_made(&s->g, ode, kind, mu, ml);
    return 0;
}

static void cv_stats(cv *s, tn_integ_stats *st) {
    long v = 0, w = 0;
    realtype h = 0, t = 0;
    CVodeGetNumSteps(s->mem, &v); st->steps = v;
    CVodeGetNumRhsEvals(s->mem, &v); CVodeGetNumLinRhsEvals(s->mem, &w); st->rhs_evals = v + w;
    CVodeGetNumJacEvals(s->mem, &v); st->jac_evals = v;
    CVodeGetNumLinSolvSetups(s->mem, &v); st->lin_setups = v;
    CVodeGetNumErrTestFails(s->mem, &v); st->err_fails = v;
    CVodeGetNumNonlinSolvConvFails(s->mem, &v); st->nonlin_fails = v;
    CVodeGetLastStep(s->mem, &h); st->last_step = h;
    CVodeGetCurrentTime(s->mem, &t); st->t_reached = t;
}

static long cv_steps(void *self) {
    long v = 0;
    CVodeGetNumSteps(((cv *)self)->mem, &v);
    return v;
}

static int cv_evolve(void *self, long budget, double tout, double *t) {
    cv *s = self;
    CVodeSetMaxNumSteps(s->mem, budget);
    return CVode(s->mem, tout, s->y, t, CV_NORMAL);
}

static void cv_stats_of(void *self, tn_integ_stats *st) { cv_stats(self, st); }

static char *cv_flag_name(const void *self, int f) {
    (void)self;
    return CVodeGetReturnFlagName(f);
}

static const tn_sun_stepper cv_stepper = { cv_steps, cv_evolve, cv_stats_of, cv_flag_name,
                                           CV_TOO_MUCH_WORK, CV_RHSFUNC_FAIL, CV_LSETUP_FAIL };

static int cv_solve(void *self, tn_context *ctx, const tn_ode *ode, double t0, double *y,
                    int nout, const double *tout, tn_ode_observer observe, void *obs_user,
                    tn_integ_stats *stats) {
    cv *s = self;
    tn_sun_begin(&s->g, ode, t0, stats);
    int mu, ml, kind = tn_sun_jac_kind(s->jacobian, ode);
    tn_sun_band(kind, ode, &mu, &ml);
    int r;
    if (s->mem && tn_sun_reusable(&s->g, ode, kind, mu, ml)) {
        memcpy(NV_DATA_S(s->y), y, (size_t)ode->neq * sizeof(double));
        r = CVodeReInit(s->mem, t0, s->y);
        if (r) return tn_error(ctx, TN_ERR_SOLVER, "%s: CVodeReInit failed: %s", s->name, s->g.msg);
    } else if ((r = cv_create(s, ctx, ode, kind, mu, ml, t0, y)) != 0) {
        return r;
    }
    CVodeSetMaxStep(s->mem, tn_sun_hmax(s->max_step, ode));
    return tn_sun_march(s, &cv_stepper, ctx, s->name, s->max_steps, s->y, y, nout, tout, observe,
                        obs_user, stats);
}

static const tn_integrator_ops cv_ops = { sizeof(tn_integrator_ops), cv_solve };

const tn_plugin_desc tn_cvode_bdf_desc = {
    TN_PLUGIN_DESC_HEAD, .kind = TN_KIND_INTEGRATOR, .name = "cvode-bdf", .version = "1.0.0",
    .summary = "CVODE variable-order BDF with Newton and a direct solver (stiff; the default)",
    .options = cv_opts, .state_size = sizeof(cv), .init = bdf_init, .fini = cv_fini,
    .ops = &cv_ops, .design = NULL };

const tn_plugin_desc tn_cvode_adams_desc = {
    TN_PLUGIN_DESC_HEAD, .kind = TN_KIND_INTEGRATOR, .name = "cvode-adams", .version = "1.0.0",
    .summary = "CVODE variable-order Adams-Moulton with Newton and a direct solver",
    .options = cv_opts, .state_size = sizeof(cv), .init = adams_init, .fini = cv_fini,
    .ops = &cv_ops, .design = NULL };

