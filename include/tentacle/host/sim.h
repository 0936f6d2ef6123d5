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

#define TN_SIM_MAX_QUAD 16

/** After tn_sim_run (not tn_sim_series): the number of the model's quadratures (0 if it
 * declares none, or more than TN_SIM_MAX_QUAD), and in span the change of each over the
 * observed window (from the first to the last observation, or from the start when there is
 * one): the integrals the model's means come from, in the state's units. */
TN_API int tn_sim_quadratures(const tn_sim *sim, double *span);

/** As tn_sim_run, also writing a CSV time series of npoints rows on a uniform grid from t0 to
 * t1 (npoints <= 0: 60,000 per minute of simulated time): the column t [s], then the model's
 * series columns. TN_ERR_UNSUPPORTED if the model has no series op. */
TN_API int tn_sim_series(tn_sim *sim, const double *design, int npoints, FILE *csv,
                         tn_sim_result *res);

/** What tn_sim_trace calls at each row time: t [s], the state y and the model's series row
 * (tn_sim_series_columns; none when the model has no series op). Nonzero stops the
 * simulation, which then fails with TN_ERR_INTERRUPTED (set the reason with tn_error). */
typedef int (*tn_sim_trace_fn)(void *user, double t, const double *y, const double *row);

/** As tn_sim_series, calling fn at each of the npoints row times instead of writing a file;
 * for figures and animations. A model without a series op gives empty rows. */
TN_API int tn_sim_trace(tn_sim *sim, const double *design, int npoints, tn_sim_trace_fn fn,
                        void *user, tn_sim_result *res);

/** The model's series columns and their count (NULL and 0 without a series op). */
TN_API const char *const *tn_sim_series_columns(const tn_sim *sim, int *n);

/** The names of the model's materials (NULL-terminated) that tn_sim_shape's codes index, or
 * NULL when the model has no shape op. */
TN_API const char *const *tn_sim_shape_materials(const tn_sim *sim);

/** The body's points for a state of the current design (model.h, the shape op): the count,
 * with min(count, max_points) points in xy [m] and material; TN_ERR_UNSUPPORTED when the
 * model has no shape op (ABI 1.2). Call it from a trace function or after a run. */
TN_API int tn_sim_shape(tn_sim *sim, double t, const double *y, int max_points, double *xy,
                        int *material);

/** The last run's span [t0, t1] and the start of its averaging window (t0 when the model
 * does not say: tn_ode_shape.mean_from). */
TN_API void tn_sim_span(const tn_sim *sim, double *t0, double *t1, double *mean_from);

/** Sets the waveform up for the design and evaluates it at n times: angle [rad], rate
 * [rad/s] and acceleration [rad/s^2] into out[3i..3i+2]. 0 or the setup's status. */
TN_API int tn_sim_waveform(tn_sim *sim, const double *design, int n, const double *t,
                           double *out);

/** The name of the simulator's model, waveform or integrator plugin (a tn_kind), or NULL. */
TN_API const char *tn_sim_plugin_name(const tn_sim *sim, int kind);

#ifdef __cplusplus
}
#endif
#endif
