/* ARKODE integrators: arkode-erk (ERKStep, the default explicit 4th-order adaptive
 * Runge-Kutta table) and arkode-dirk (ARKStep fully implicit, its default 4th-order ESDIRK
 * table, Newton with a dense or banded direct solver). One SUNContext and one ARKODE memory
 * per instance, re-initialised from one solve to the next of the same size and kind. The step
 * budget max_steps covers a whole solve: an explicit method on a stiff design fails fast with
 * a clear message instead of taking tens of millions of steps. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <tentacle/integrator.h>

#include "sun_glue.h"

typedef struct ark {
    tn_sun_glue g; /* first: the SUNDIALS user data is the state */
    double rtol, atol, atol_q, max_step;
    int max_steps, jacobian, order;
    int implicit;
    const char *name;
    SUNContext sun;
    void *mem;
    N_Vector y;
    SUNMatrix A;
    SUNLinearSolver LS;
} ark;

static const tn_option erk_opts[] = {
    TN_SUN_COMMON_OPTS(ark),
    TN_OPT_INT_(ark, order, "order", "0", 0, 8, "method order; 0: ARKODE's default (4)"),
    TN_OPT_END };

static const tn_option dirk_opts[] = {
    TN_SUN_COMMON_OPTS(ark),
    TN_OPT_INT_(ark, order, "order", "0", 0, 5, "method order; 0: ARKODE's default (4)"),
    TN_OPT_ENUM_(ark, jacobian, "jacobian", "auto", tn_sun_jac_choices,
                 TN_SUN_JAC_HELP),
    TN_OPT_END };

static void ark_release(ark *s) {
    if (s->mem) {
        if (s->implicit) ARKStepFree(&s->mem);
        else ERKStepFree(&s->mem);
    }
    s->mem = NULL;
    tn_sun_release(&s->g, &s->LS, &s->A, &s->y);
}

static int init_common(ark *s, tn_context *ctx, int implicit, const char *name) {
    s->implicit = implicit;
    s->name = name;
    return tn_sun_context(ctx, name, &s->sun);
}
static int erk_init(void *self, tn_context *ctx) { return init_common(self, ctx, 0, "arkode-erk"); }
static int dirk_init(void *self, tn_context *ctx) { return init_common(self, ctx, 1, "arkode-dirk"); }

static void ark_fini(void *self) {
    ark *s = self;
    ark_release(s);
    if (s->sun) SUNContext_Free(&s->sun);
}

static char *flag_name(const ark *s, int f) {
    return s->implicit ? ARKStepGetReturnFlagName(f) : ERKStepGetReturnFlagName(f);
}

static int ark_create(ark *s, tn_context *ctx, const tn_ode *ode, int kind, int mu, int ml,
                      double t0, const double *y0) {
    int r = tn_sun_check_jac(ctx, s->name, kind, ode);
    if (r) return r;
    ark_release(s);
    s->y = N_VNew_Serial(ode->neq, s->sun);
    if (!s->y) return tn_error(ctx, TN_ERR_NOMEM, "%s: no memory for %d equations", s->name, ode->neq);
    memcpy(NV_DATA_S(s->y), y0, (size_t)ode->neq * sizeof(double));
    int f = 0;
    N_Vector av = NULL;
    if (s->implicit) {
        s->mem = ARKStepCreate(NULL, tn_sun_rhs, t0, s->y, s->sun);
        if (!s->mem) return tn_error(ctx, TN_ERR_NOMEM, "%s: ARKStepCreate failed", s->name);
        ARKStepSetErrHandlerFn(s->mem, tn_sun_errh, s);
        av = tn_sun_abstol(ode, s->y, s->atol, s->atol_q);
        f = av ? ARKStepSVtolerances(s->mem, s->rtol, av) : ARKStepSStolerances(s->mem, s->rtol, s->atol);
        if (av) N_VDestroy(av);
        if (!f) f = ARKStepSetUserData(s->mem, s);
        if (kind == JAC_DQ_BAND || kind == JAC_ANALYTIC_BAND) {
            s->A = SUNBandMatrix(ode->neq, mu, ml, s->sun);
            s->LS = s->A ? SUNLinSol_Band(s->y, s->A, s->sun) : NULL;
        } else {
            s->A = SUNDenseMatrix(ode->neq, ode->neq, s->sun);
            s->LS = s->A ? SUNLinSol_Dense(s->y, s->A, s->sun) : NULL;
        }
        if (!s->LS) return tn_error(ctx, TN_ERR_NOMEM, "%s: no memory for the linear solver", s->name);
        if (!f) f = ARKStepSetLinearSolver(s->mem, s->LS, s->A);
        if (!f && kind == JAC_ANALYTIC) f = ARKStepSetJacFn(s->mem, tn_sun_jac_dense);
        if (!f && kind == JAC_ANALYTIC_BAND) {
            s->g.scratch = malloc((size_t)ode->neq * (size_t)ode->neq * sizeof(double));
            if (!s->g.scratch) return tn_error(ctx, TN_ERR_NOMEM, "%s: no memory for the Jacobian", s->name);
            f = ARKStepSetJacFn(s->mem, tn_sun_jac_band);
        }
        if (!f && s->order > 0) f = ARKStepSetOrder(s->mem, s->order);
    } else {
        s->mem = ERKStepCreate(tn_sun_rhs, t0, s->y, s->sun);
        if (!s->mem) return tn_error(ctx, TN_ERR_NOMEM, "%s: ERKStepCreate failed", s->name);
        ERKStepSetErrHandlerFn(s->mem, tn_sun_errh, s);
        av = tn_sun_abstol(ode, s->y, s->atol, s->atol_q);
        f = av ? ERKStepSVtolerances(s->mem, s->rtol, av) : ERKStepSStolerances(s->mem, s->rtol, s->atol);
        if (av) N_VDestroy(av);
        if (!f) f = ERKStepSetUserData(s->mem, s);
        if (!f && s->order > 0) f = ERKStepSetOrder(s->mem, s->order);
    }
    if (f) {
        char *nm = flag_name(s, f);
        r = tn_error(ctx, TN_ERR_SOLVER, "%s: setting up ARKODE failed with %s: %s", s->name,
                     nm ? nm : "?", s->g.msg);
        free(nm);
        ark_release(s);
        return r;
    }
    tn_sun_made(&s->g, ode, kind, mu, ml);
    return 0;
}

static void ark_stats(ark *s, tn_integ_stats *st) {
    long v = 0, w = 0;
    realtype h = 0, t = 0;
    if (s->implicit) {
        ARKStepGetNumSteps(s->mem, &v); st->steps = v;
        ARKStepGetNumRhsEvals(s->mem, &w, &v); ARKStepGetNumLinRhsEvals(s->mem, &w);
        st->rhs_evals = v + w;
        ARKStepGetNumJacEvals(s->mem, &v); st->jac_evals = v;
        ARKStepGetNumLinSolvSetups(s->mem, &v); st->lin_setups = v;
        ARKStepGetNumErrTestFails(s->mem, &v); st->err_fails = v;
        ARKStepGetNumNonlinSolvConvFails(s->mem, &v); st->nonlin_fails = v;
        ARKStepGetLastStep(s->mem, &h);
        ARKStepGetCurrentTime(s->mem, &t);
    } else {
        ERKStepGetNumSteps(s->mem, &v); st->steps = v;
        ERKStepGetNumRhsEvals(s->mem, &v); st->rhs_evals = v;
        st->jac_evals = st->lin_setups = st->nonlin_fails = 0;
        ERKStepGetNumErrTestFails(s->mem, &v); st->err_fails = v;
        ERKStepGetLastStep(s->mem, &h);
        ERKStepGetCurrentTime(s->mem, &t);
    }
    st->last_step = h;
    st->t_reached = t;
}

static long ark_steps(void *self) {
    ark *s = self;
    long v = 0;
    if (s->implicit) ARKStepGetNumSteps(s->mem, &v);
    else ERKStepGetNumSteps(s->mem, &v);
    return v;
}

static int ark_evolve(void *self, long budget, double tout, double *t) {
    ark *s = self;
    if (s->implicit) {
        ARKStepSetMaxNumSteps(s->mem, budget);
        return ARKStepEvolve(s->mem, tout, s->y, t, ARK_NORMAL);
    }
    ERKStepSetMaxNumSteps(s->mem, budget);
    return ERKStepEvolve(s->mem, tout, s->y, t, ARK_NORMAL);
}

static void ark_stats_of(void *self, tn_integ_stats *st) { ark_stats(self, st); }

static char *ark_flag_name(const void *self, int f) { return flag_name(self, f); }

static const tn_sun_stepper ark_stepper = { ark_steps, ark_evolve, ark_stats_of, ark_flag_name,
                                            ARK_TOO_MUCH_WORK, ARK_RHSFUNC_FAIL, ARK_LSETUP_FAIL };

static int ark_solve(void *self, tn_context *ctx, const tn_ode *ode, double t0, double *y,
                     int nout, const double *tout, tn_ode_observer observe, void *obs_user,
                     tn_integ_stats *stats) {
    ark *s = self;
    tn_sun_begin(&s->g, ode, t0, stats);
    int mu, ml, kind = s->implicit ? tn_sun_jac_kind(s->jacobian, ode) : -1;
    tn_sun_band(kind, ode, &mu, &ml);
    int r;
    if (s->mem && tn_sun_reusable(&s->g, ode, kind, mu, ml)) {
        memcpy(NV_DATA_S(s->y), y, (size_t)ode->neq * sizeof(double));
        r = s->implicit ? ARKStepReInit(s->mem, NULL, tn_sun_rhs, t0, s->y)
                        : ERKStepReInit(s->mem, tn_sun_rhs, t0, s->y);
        if (r) return tn_error(ctx, TN_ERR_SOLVER, "%s: re-initialising failed: %s", s->name, s->g.msg);
    } else if ((r = ark_create(s, ctx, ode, kind, mu, ml, t0, y)) != 0) {
        return r;
    }
    double hmax = tn_sun_hmax(s->max_step, ode);
    if (s->implicit) ARKStepSetMaxStep(s->mem, hmax);
    else ERKStepSetMaxStep(s->mem, hmax);
    return tn_sun_march(s, &ark_stepper, ctx, s->name, s->max_steps, s->y, y, nout, tout, observe,
                        obs_user, stats);
}

static const tn_integrator_ops ark_ops = { sizeof(tn_integrator_ops), ark_solve };

const tn_plugin_desc tn_arkode_erk_desc = {
    TN_PLUGIN_DESC_HEAD, .kind = TN_KIND_INTEGRATOR, .name = "arkode-erk", .version = "1.0.0",
    .summary = "ARKODE explicit adaptive Runge-Kutta (non-stiff: needs tiny steps here)",
    .options = erk_opts, .state_size = sizeof(ark), .init = erk_init, .fini = ark_fini,
    .ops = &ark_ops, .design = NULL };

const tn_plugin_desc tn_arkode_dirk_desc = {
    TN_PLUGIN_DESC_HEAD, .kind = TN_KIND_INTEGRATOR, .name = "arkode-dirk", .version = "1.0.0",
    .summary = "ARKODE diagonally implicit Runge-Kutta with Newton and a direct solver",
    .options = dirk_opts, .state_size = sizeof(ark), .init = dirk_init, .fini = ark_fini,
    .ops = &ark_ops, .design = NULL };

