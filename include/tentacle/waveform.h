/* tentacle: the waveform kind. A waveform gives the base angle, its rate and its acceleration
 * at any time, analytically, from its design variables (f and A, and any of its own). */
#ifndef TENTACLE_WAVEFORM_H
#define TENTACLE_WAVEFORM_H

#include "tentacle/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tn_waveform_ops {
    size_t struct_size; /* sizeof(tn_waveform_ops) as the plugin was built */
    /* ---- REQUIRED (2.0): the loader refuses a NULL one, naming it ---- */
    /** Prepares for one design. vars holds the waveform's design variables in the order of
     * its descriptor's design table, in the configuration's units (Hz, deg, ...). 0 or a
     * negative status with tn_error (the simulation is recorded as failed with it). */
    int (*setup)(void *self, tn_context *ctx, const double *vars);
    /** Writes the angle [rad], rate [rad/s] and acceleration [rad/s^2] at t [s] into out.
     * Reads self only: a function of t and of what setup set (the core remembers the last
     * t's values). */
    void (*eval)(const void *self, double t, double out[3]);
    /* ---- OPTIONAL: none in 2.0; ops appended later are read only through TN_HAS_OP ---- */
} tn_waveform_ops;

/* The smallest waveform ops table the core accepts: the 2.0 layout, frozen. */
#define TN_WAVEFORM_OPS_MIN_SIZE TN_SIZE_THROUGH(tn_waveform_ops, eval)

/** A waveform instance as a model sees it. */
typedef struct tn_waveform_ref {
    const tn_waveform_ops *ops;
    const void *self;
} tn_waveform_ref;

#ifdef __cplusplus
}
#endif
#endif
