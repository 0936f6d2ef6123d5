/* tentacle: the sampler kind. A sampler places n points in the design box; the same seed
 * gives the same points. */
#ifndef TENTACLE_SAMPLER_H
#define TENTACLE_SAMPLER_H

#include "tentacle/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tn_sampler_ops {
    size_t struct_size; /* sizeof(tn_sampler_ops) */
    /** The number of points the sampler makes in dim dimensions (factorial: levels^dim). */
    long (*count)(const void *self, int dim);
    /** Writes count points, row-major count x dim, in the unit cube [0, 1]^dim; the core maps
     * them to the bounds. Draws from rng only (seeded by the core). */
    int (*sample)(void *self, tn_context *ctx, int dim, long count, gsl_rng *rng, double *x);
} tn_sampler_ops;

#ifdef __cplusplus
}
#endif
#endif
