/* tentacle: one simulation: a model, a waveform and an integrator, instantiated from the
 * runtime for one thread, run on design points. */
#ifndef TENTACLE_SIM_H
#define TENTACLE_SIM_H

#include <stdio.h>

#include "tentacle/model.h"
#include "tentacle/host/runtime.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Wall-time limit (study->sim_timeout) and interrupts are checked every 64 right-hand-side
 * calls; an exceeded limit fails the simulation with TN_ERR_TIMEOUT, a non-finite output
 * with TN_ERR_NONFINITE. */
typedef struct tn_sim_result {
    int status;                         /* 0, or the failure's status */
    char message[512];                  /* the failure's reason; empty on success */
    int n_outputs;
    double outputs[TN_MAX_OUTPUTS];     /* in the model's order; NaN on failure */
    long steps, rhs_evals, jac_evals;
    double wall_s;
    double t_reached;
} tn_sim_result;

typedef struct tn_sim tn_sim;

/** Instantiates the runtime's model, waveform and integrator for one thread. The simulator
 * uses ctx for its errors; give each thread its own. */
TN_API int tn_sim_new(const tn_runtime *rt, tn_context *ctx, tn_sim **out);

/** As tn_sim_new, with a named integrator plugin (NULL: the configured one) configured from
 * [integrator] where that section selects it (else at its defaults), then the kv overrides
 * (pairs of key and value, NULL-terminated; may be NULL). For benchmarks and tests. */
TN_API int tn_sim_new_with(const tn_runtime *rt, tn_context *ctx, const char *integrator,
                           const char *const *kv, tn_sim **out);

/** Frees a simulator. NULL is allowed. */
TN_API void tn_sim_free(tn_sim *sim);

/** The model's outputs (names, units, objectives). */
TN_API const tn_output_desc *tn_sim_outputs(const tn_sim *sim, int *n);

/** Simulates one design (space order and units). A failure is not an error of the call: it
 * is described in res (status, message, t_reached) and the call returns res->status. */
TN_API int tn_sim_run(tn_sim *sim, const double *design, tn_sim_result *res);

/** As tn_sim_run, also writing a CSV time series of npoints rows on a uniform grid from t0 to
 * t1 (npoints <= 0: 60,000 per minute of simulated time): the column t [s], then the model's
 * series columns. TN_ERR_UNSUPPORTED if the model has no series op. */
TN_API int tn_sim_series(tn_sim *sim, const double *design, int npoints, FILE *csv,
                         tn_sim_result *res);

#ifdef __cplusplus
}
#endif
#endif
