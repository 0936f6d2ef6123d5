/* tentacle: the model kind. A model turns a design point and a waveform into an ODE: its size,
 * initial state and right-hand side, an optional Jacobian, and the outputs at the end. */
#ifndef TENTACLE_MODEL_H
#define TENTACLE_MODEL_H

#include "tentacle/plugin.h"
#include "tentacle/waveform.h"

#ifdef __cplusplus
extern "C" {
#endif

/** An output of a simulation. objective: +1 to maximise, -1 to minimise, 0 reported only. */
typedef struct tn_output_desc {
    const char *name;  /* "thrust_mN" */
    const char *unit;  /* "mN" */
    int objective;
} tn_output_desc;

#define TN_MAX_OUTPUTS 8

/** What setup tells the integrator: the size, the span, the times at which the model wants to
 * observe the state (strictly increasing, within (t0, t1]), and the Jacobian's band. */
typedef struct tn_ode_shape {
    int neq;
    double t0, t1;
    int nobs;            /* number of observation times */
    const double *tobs;  /* owned by the model, valid until the next setup */
    int jac_mu, jac_ml;  /* the Jacobian's upper and lower bandwidths; -1 if dense */
    double max_step;     /* the largest step the model's numerics call for; 0: none (the
                          * legacy model reproduces a code that capped it at 1 ms) */
    int nquad;           /* ABI 1.1: the last nquad components are quadratures (integrals the
                          * outputs come from), for an integrator's own absolute tolerance */
    double mean_from;    /* ABI 1.2: the start [s] of the window the outputs average over (its
                          * end is t1). The core presets NaN before setup; a model that leaves
                          * it says nothing (the figures then take the whole run). */
} tn_ode_shape;

typedef struct tn_model_ops {
    size_t struct_size; /* sizeof(tn_model_ops) */
    const tn_output_desc *outputs; /* n_outputs entries */
    int n_outputs;
    /** Prepares for one design: vars holds the model's design variables in the order of its
     * descriptor's design table. Fills shape. */
    int (*setup)(void *self, tn_context *ctx, const double *vars, tn_waveform_ref wave,
                 tn_ode_shape *shape);
    /** The initial state at shape.t0. */
    int (*initial)(void *self, double *y0);
    /** dy/dt. 0, TN_RETRY (positive: recoverable, the integrator retries a smaller step) or a
     * negative status. Hot path: no allocation, no error formatting on success. */
    int (*rhs)(void *self, double t, const double *y, double *ydot);
    /** Optional (NULL): the Jacobian df/dy, written by the model into a column-major dense
     * matrix J with leading dimension ld (ld >= neq); zero it first is the caller's job. */
    int (*jac)(void *self, double t, const double *y, const double *f, double *J, int ld);
    /** Called at each observation time with the state. */
    int (*observe)(void *self, int k, double t, const double *y);
    /** The outputs (n_outputs values) after the last observation. */
    int (*finish)(void *self, tn_context *ctx, double *outputs);
    /** Optional: the columns of a time-series row (ends with NULL) and a row at (t, y). */
    const char *const *series_columns;
    int (*series)(void *self, double t, const double *y, double *row);
    /* ---- ABI 1.2: the body's shape, for figures and animations (optional) ---- */
    /** Optional (NULL): the names of the body's materials, NULL-terminated (at most 8); the
     * shape op's material codes index it. Static storage, owned by the plugin. */
    const char *const *shape_materials;
    /** Optional (NULL): the body's points in the plane for the state y at time t, for drawing:
     * writes min(count, max_points) points as x, y pairs [m] into xy (2 max_points doubles)
     * from the base, which is at the origin, and into material (max_points ints; may be NULL)
     * the material of the stretch ending at each point (material[0]: the first stretch's),
     * an index into shape_materials. Returns count (>= 2, the same for every state of one
     * design), or a negative status. max_points = 0 (xy and material NULL) asks for the
     * count only. The caller owns the buffers. Called between setup and the next setup, from
     * the simulation's thread, possibly inside a solve (an observer's call): it reads self
     * and y only and changes nothing the simulation uses. */
    int (*shape)(void *self, double t, const double *y, int max_points, double *xy,
                 int *material);
} tn_model_ops;

#ifdef __cplusplus
}
#endif
#endif
