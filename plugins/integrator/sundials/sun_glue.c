/* The bridge from SUNDIALS' callbacks to a tn_ode, shared by CVODE and ARKODE, and the
 * plugin's entry: one shared object for the SUNDIALS family. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "sun_glue.h"

const char *const tn_sun_jac_choices[] = { "dq-dense", "dq-band", "analytic", "analytic-band", "auto", NULL };

int tn_sun_context(tn_context *ctx, const char *name, SUNContext *sun) {
    if (SUNContext_Create(NULL, sun) != 0)
        return tn_error(ctx, TN_ERR_NOMEM, "%s: SUNContext_Create failed", name);
    return 0;
}

void tn_sun_release(tn_sun_glue *g, SUNLinearSolver *LS, SUNMatrix *A, N_Vector *y) {
    if (*LS) SUNLinSolFree(*LS);
    if (*A) SUNMatDestroy(*A);
    if (*y) N_VDestroy(*y);
    free(g->scratch);
    g->scratch = NULL;
    *LS = NULL;
    *A = NULL;
    *y = NULL;
    g->neq = 0;
}

int tn_sun_jac_kind(int option, const tn_ode *ode) {
    if (option != JAC_AUTO) return option;
    if (!ode->jac) return JAC_DQ_DENSE;
    return ode->jac_mu >= 0 && ode->jac_ml >= 0 ? JAC_ANALYTIC_BAND : JAC_ANALYTIC;
}

/* A model's status as SUNDIALS wants it: 0, 1 to retry with a smaller step, -1 to stop. */
static int to_sundials(tn_sun_glue *g, int r) {
    if (r == 0) return 0;
    if (r > 0) return 1;
    g->rhs_status = r;
    return -1;
}

int tn_sun_rhs(realtype t, N_Vector y, N_Vector ydot, void *user) {
    tn_sun_glue *g = user;
    return to_sundials(g, g->ode->rhs(g->ode->user, t, NV_DATA_S(y), NV_DATA_S(ydot)));
}

int tn_sun_jac_dense(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user, N_Vector t1,
                     N_Vector t2, N_Vector t3) {
    tn_sun_glue *g = user;
    (void)t1; (void)t2; (void)t3;
    SUNMatZero(J);
    return to_sundials(g, g->ode->jac(g->ode->user, t, NV_DATA_S(y), NV_DATA_S(fy), SUNDenseMatrix_Data(J),
                                      (int)SUNDenseMatrix_Rows(J)));
}

/* analytic-band: the model writes its dense Jacobian; the band is copied out of it. */
int tn_sun_jac_band(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user, N_Vector t1,
                    N_Vector t2, N_Vector t3) {
    tn_sun_glue *g = user;
    (void)t1; (void)t2; (void)t3;
    int n = g->neq;
    /* Only the band is copied out, so only the band needs zeroing first. */
    for (int j = 0; j < n; j++) {
        int lo = j - g->mu < 0 ? 0 : j - g->mu, hi = j + g->ml > n - 1 ? n - 1 : j + g->ml;
        memset(g->scratch + (size_t)j * n + lo, 0, (size_t)(hi - lo + 1) * sizeof(double));
    }
    int r = to_sundials(g, g->ode->jac(g->ode->user, t, NV_DATA_S(y), NV_DATA_S(fy), g->scratch, n));
    if (r) return r;
    SUNMatZero(J);
    for (int j = 0; j < n; j++) {
        int lo = j - g->mu < 0 ? 0 : j - g->mu, hi = j + g->ml > n - 1 ? n - 1 : j + g->ml;
        realtype *col = SUNBandMatrix_Column(J, j);
        for (int i = lo; i <= hi; i++) SM_COLUMN_ELEMENT_B(col, i, j) = g->scratch[(size_t)j * n + i];
    }
    return 0;
}

void tn_sun_errh(int code, const char *module, const char *function, char *msg, void *user) {
    tn_sun_glue *g = user;
    (void)code; (void)module;
    snprintf(g->msg, sizeof g->msg, "%s: %s", function, msg);
}

int tn_sun_fail(const tn_sun_glue *g, tn_context *ctx, const char *name, char *flag, int budget,
                int model_failed, double t, int max_steps) {
    int st = budget ? TN_ERR_BUDGET : model_failed && g->rhs_status < 0 ? g->rhs_status : TN_ERR_SOLVER;
    int r;
    if (budget)
        r = tn_error(ctx, st, "%s failed with %s at t = %.6g s: the budget of max_steps = %d steps is spent",
                     name, flag ? flag : "?", t, max_steps);
    else
        r = tn_error(ctx, st, "%s failed with %s at t = %.6g s: %s", name, flag ? flag : "?", t,
                     g->msg[0] ? g->msg : "no message");
    free(flag);
    return r;
}

void tn_sun_begin(tn_sun_glue *g, const tn_ode *ode, double t0, tn_integ_stats *stats) {
    memset(stats, 0, sizeof *stats);
    stats->t_reached = t0;
    g->ode = ode;
    g->rhs_status = 0;
    g->msg[0] = 0;
}

static int banded(int kind) { return kind == JAC_DQ_BAND || kind == JAC_ANALYTIC_BAND; }

void tn_sun_band(int kind, const tn_ode *ode, int *mu, int *ml) {
    *mu = ode->jac_mu;
    *ml = ode->jac_ml;
    if (banded(kind) && (*mu < 0 || *ml < 0)) *mu = *ml = ode->neq - 1;
}

int tn_sun_check_jac(tn_context *ctx, const char *name, int kind, const tn_ode *ode) {
    if ((kind == JAC_ANALYTIC || kind == JAC_ANALYTIC_BAND) && !ode->jac)
        return tn_error(ctx, TN_ERR_UNSUPPORTED,
                        "%s: jacobian = analytic, but the model has no Jacobian; "
                        "use jacobian = dq-dense or dq-band", name);
    if (kind == JAC_ANALYTIC_BAND && (ode->jac_mu < 0 || ode->jac_ml < 0))
        return tn_error(ctx, TN_ERR_UNSUPPORTED,
                        "%s: jacobian = analytic-band, but the model declares no band; "
                        "use jacobian = analytic", name);
    return 0;
}

int tn_sun_reusable(const tn_sun_glue *g, const tn_ode *ode, int kind, int mu, int ml) {
    return g->neq == ode->neq && g->nquad == ode->nquad && g->kind == kind &&
           (!banded(kind) || (g->mu == mu && g->ml == ml));
}

void tn_sun_made(tn_sun_glue *g, const tn_ode *ode, int kind, int mu, int ml) {
    g->neq = ode->neq;
    g->nquad = ode->nquad;
    g->kind = kind;
    g->mu = mu;
    g->ml = ml;
}

double tn_sun_hmax(double option, const tn_ode *ode) {
    double hmax = option;
    if (ode->max_step > 0 && (hmax <= 0 || ode->max_step < hmax)) hmax = ode->max_step;
    return hmax;
}

int tn_sun_march(void *self, const tn_sun_stepper *sp, tn_context *ctx, const char *name,
                 int max_steps, N_Vector y_vec, double *y, int nout, const double *tout,
                 tn_ode_observer observe, void *obs_user, tn_integ_stats *stats) {
    const size_t bytes = (size_t)NV_LENGTH_S(y_vec) * sizeof(double);
    double t = stats->t_reached;
    for (int k = 0; k < nout; k++) {
        long done = sp->steps(self);
        int f = sp->evolve(self, max_steps - done > 0 ? max_steps - done : 1, tout[k], &t);
        if (f < 0) {
            sp->stats(self, stats);
            stats->t_reached = t;
            return tn_sun_fail(self, ctx, name, sp->flag_name(self, f), f == sp->too_much_work,
                               f == sp->rhs_fail || f == sp->lsetup_fail, t, max_steps);
        }
        if (observe) {
            int o = observe(obs_user, k, t, NV_DATA_S(y_vec));
            if (o) {
                sp->stats(self, stats);
                memcpy(y, NV_DATA_S(y_vec), bytes);
                return o;
            }
        }
    }
    sp->stats(self, stats);
    stats->t_reached = t;
    memcpy(y, NV_DATA_S(y_vec), bytes);
    return 0;
}

/* Each shared object's entry: sundials.so holds the CVODE methods, sundials_arkode.so the ARKODE
 * ones (CMakeLists.txt), so that a study with cvode-bdf does not load ARKODE. */
#if defined(TN_SUN_ARKODE)
TN_PLUGIN_DEFINE(&tn_arkode_erk_desc, &tn_arkode_dirk_desc);
#else
TN_PLUGIN_DEFINE(&tn_cvode_bdf_desc, &tn_cvode_adams_desc);
#endif

N_Vector tn_sun_abstol(const tn_ode *ode, N_Vector like, double atol, double atol_q) {
    if (!(atol_q > 0) || ode->nquad <= 0) return NULL;
    N_Vector v = N_VClone(like);
    if (!v) return NULL;
    double *d = NV_DATA_S(v);
    for (int i = 0; i < ode->neq; i++) d[i] = i < ode->neq - ode->nquad ? atol : atol_q;
    return v;
}
