/* tentacle: the integrator kind. An integrator integrates an ODE from t0 to t1, stops at the
 * requested times and returns its statistics. */
#ifndef TENTACLE_INTEGRATOR_H
#define TENTACLE_INTEGRATOR_H

#include "tentacle/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The ODE as an integrator sees it. rhs and jac follow tn_model_ops. */
typedef struct tn_ode {
    int neq;
    void *user;
    int (*rhs)(void *user, double t, const double *y, double *ydot);
    int (*jac)(void *user, double t, const double *y, const double *f, double *J, int ld); /* or NULL */
    int jac_mu, jac_ml; /* -1 if dense */
    double max_step;    /* the model's cap on the step (0: none); an integrator uses the smaller
                         * of it and its own max_step option */
    int nquad;          /* the last nquad components are the model's quadratures */
} tn_ode;

/** Called at each requested output time; a nonzero return stops the integration with it. */
typedef int (*tn_ode_observer)(void *user, int k, double t, const double *y);

typedef struct tn_integ_stats {
    long steps;
    long rhs_evals;
    long jac_evals;
    long lin_setups;
    long err_fails;
    long nonlin_fails;
    double last_step;
    double t_reached;  /* where it stopped, for failures */
} tn_integ_stats;

typedef struct tn_integrator_ops {
    size_t struct_size; /* sizeof(tn_integrator_ops) as the plugin was built */
    /* ---- REQUIRED (2.0): the loader refuses a NULL one, naming it ---- */
    /** Integrates ode from t0 [s] with y (ode->neq values, overwritten with the final state)
     * through nout strictly increasing output times tout, calling observe(obs_user, k, t, y)
     * at each; a nonzero observer return stops it with that value. Fills stats (owned by the
     * caller) as far as it got. 0; TN_ERR_TIMEOUT/TN_ERR_INTERRUPTED/TN_ERR_NONFINITE as the
     * right-hand side returned them; otherwise a negative status with the solver's message
     * and the time reached (stats->t_reached). One instance is used by one thread at a time. */
    int (*solve)(void *self, tn_context *ctx, const tn_ode *ode, double t0, double *y,
                 int nout, const double *tout, tn_ode_observer observe, void *obs_user,
                 tn_integ_stats *stats);
    /* ---- OPTIONAL: none in 2.0; ops appended later are read only through TN_HAS_OP ---- */
} tn_integrator_ops;

/* The smallest integrator ops table the core accepts: the 2.0 layout, frozen. */
#define TN_INTEGRATOR_OPS_MIN_SIZE TN_SIZE_THROUGH(tn_integrator_ops, solve)

#ifdef __cplusplus
}
#endif
#endif
