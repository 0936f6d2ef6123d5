/* tentacle: the waveform kind. A waveform gives the base angle, its rate and its acceleration
 * at any time, analytically, from its design variables (f and A, and any of its own). */
#ifndef TENTACLE_WAVEFORM_H
#define TENTACLE_WAVEFORM_H

#include "tentacle/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tn_waveform_ops {
    size_t struct_size; /* sizeof(tn_waveform_ops) */
    /** Prepares for one design. vars holds the waveform's design variables in the order of
     * its descriptor's design table, in the configuration's units (Hz, deg, ...). */
    int (*setup)(void *self, tn_context *ctx, const double *vars);
    /** The angle [rad], rate [rad/s] and acceleration [rad/s^2] at t [s]. Reads self only: a
     * function of t and of what setup set (a simulation remembers the last t's values). */
    void (*eval)(const void *self, double t, double out[3]);
} tn_waveform_ops;

/** A waveform instance as a model sees it. */
typedef struct tn_waveform_ref {
    const tn_waveform_ops *ops;
    const void *self;
} tn_waveform_ref;

#ifdef __cplusplus
}
#endif
#endif
