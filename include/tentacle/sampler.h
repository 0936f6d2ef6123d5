/* tentacle: the sampler kind. A sampler places n points in the design box; the same seed
 * gives the same points. */
#ifndef TENTACLE_SAMPLER_H
#define TENTACLE_SAMPLER_H

#include "tentacle/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tn_sampler_ops {
    size_t struct_size; /* sizeof(tn_sampler_ops) as the plugin was built */
    /* ---- REQUIRED (2.0): the loader refuses a NULL one, naming it ---- */
    /** The number of points the sampler makes in dim dimensions (factorial: levels^dim), or a
     * negative status if it cannot (too many). Reads self only. */
    long (*count)(const void *self, int dim);
    /** Writes count points into x (count x dim doubles, row-major, owned by the caller) in the
     * unit cube [0, 1]^dim; the core maps them to the bounds. Draws from rng only (seeded by
     * the core), so the same seed gives the same points. 0 or a negative status with
     * tn_error. Called from one thread. */
    int (*sample)(void *self, tn_context *ctx, int dim, long count, tn_rng *rng, double *x);
    /* ---- OPTIONAL: none in 2.0; ops appended later are read only through TN_HAS_OP ---- */
} tn_sampler_ops;

/* The smallest sampler ops table the core accepts: the 2.0 layout, frozen. */
#define TN_SAMPLER_OPS_MIN_SIZE TN_SIZE_THROUGH(tn_sampler_ops, sample)

#ifdef __cplusplus
}
#endif
#endif
