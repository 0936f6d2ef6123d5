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
    int nquad;           /* the last nquad components are quadratures (integrals the outputs
                          * come from), for an integrator's own absolute tolerance; 0: none */
    double mean_from;    /* ABI 2.1: the start [s] of the window the outputs average over (its
                          * end is t1). The core presets NaN before setup; a model that leaves
                          * it says nothing (the figures then take the whole run). */
} tn_ode_shape;

/* Each op gets the instance's state as self (one design at a time: the core calls setup,
 * initial, then rhs/jac/observe/series during one integration, then finish). Ops on one
 * instance are never called from two threads at once; different instances may run at once.
 * Return codes: 0, or a negative status with tn_error(ctx, ...) where a ctx is given (the
 * simulation is recorded as failed with that message); rhs and jac may also return TN_RETRY. */
typedef struct tn_model_ops {
    size_t struct_size; /* sizeof(tn_model_ops) as the plugin was built */
    /* ---- REQUIRED (2.0): the loader refuses a NULL one, naming it ---- */
    const tn_output_desc *outputs; /* n_outputs entries, owned by the plugin (static) */
    int n_outputs;                 /* 1..TN_MAX_OUTPUTS */
    /** Prepares for one design: vars holds the model's design variables (units of its
     * descriptor's design table) in that table's order; wave is the waveform to follow, valid
     * until finish. Fills shape (shape->tobs stays owned by the model, valid until the next
     * setup). 0 or a negative status with tn_error. */
    int (*setup)(void *self, tn_context *ctx, const double *vars, tn_waveform_ref wave,
                 tn_ode_shape *shape);
    /** Writes the initial state at shape.t0 into y0 (shape.neq values). 0 or a negative
     * status (no ctx: the core reports the status). */
    int (*initial)(void *self, double *y0);
    /** Writes dy/dt at t [s] into ydot (neq values; y is neq values, read only). 0, TN_RETRY
     * (positive: recoverable, the integrator retries a smaller step) or a negative status.
     * Hot path: no allocation, no error formatting on success. */
    int (*rhs)(void *self, double t, const double *y, double *ydot);
    /** Called at each observation time shape.tobs[k] (k = 0..nobs-1, in order) with the
     * state y (neq values, read only). 0 or a negative status (stops the simulation). */
    int (*observe)(void *self, int k, double t, const double *y);
    /** Writes the n_outputs outputs (units of outputs[i].unit) after the last observation.
     * 0 or a negative status with tn_error (recorded as the simulation's reason). */
    int (*finish)(void *self, tn_context *ctx, double *outputs);
    /* ---- OPTIONAL (2.0): NULL if absent; the core reads them through TN_HAS_OP ---- */
    /** The Jacobian df/dy at (t, y) with f = rhs(t, y), written into the column-major dense
     * matrix J (neq x neq, leading dimension ld >= neq), which the caller has zeroed; within
     * the band (shape.jac_mu, jac_ml) if banded. `tentacle check-plugin` compares it with
     * central differences of rhs, row by row. 0, TN_RETRY or a negative status. */
    int (*jac)(void *self, double t, const double *y, const double *f, double *J, int ld);
    /** The columns of a time-series row, ended by NULL (at most 64), owned by the plugin.
     * Given together with series, or neither (the loader refuses one without the other). */
    const char *const *series_columns;
    /** Writes one time-series row at (t, y): one value per series_columns entry. 0 or a
     * negative status. */
    int (*series)(void *self, double t, const double *y, double *row);
    /* ---- appended after 2.0: read only through TN_HAS_OP ---- */
    /* ABI 2.1: the body's shape, for figures and animations (optional) */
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
    /* ABI 2.3: what a surrogate of the model may see besides the design (optional) */
    /** Optional (NULL): features of a design for a surrogate, where the outputs do not vary
     * smoothly with the design variables, each a value in [0, 1]: the phase of a length within
     * the segment it is cut into, for example, whose wrap from 1 to 0 is a step of the outputs
     * (a smooth surrogate then sees the step; `[active] features = true`). Writes
     * min(count, max) values into u for the model's design variables vars (its descriptor's
     * design table, in order) and returns count, the same for every design and at most
     * TN_MAX_FEATURES; max = 0 (u NULL) asks for the count. Or a negative status. Pure: reads
     * the instance's options (after init) and vars only, from any thread. */
    int (*features)(const void *self, const double *vars, int max, double *u);
} tn_model_ops;

/** The most features a model's features op may declare. */
#define TN_MAX_FEATURES 8

/* The smallest model ops table the core accepts: the 2.0 layout, frozen. */
#define TN_MODEL_OPS_MIN_SIZE TN_SIZE_THROUGH(tn_model_ops, series)

#ifdef __cplusplus
}
#endif
#endif
