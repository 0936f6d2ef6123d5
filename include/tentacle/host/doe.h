/* tentacle: the design of experiments of a study. */
#ifndef TENTACLE_DOE_H
#define TENTACLE_DOE_H

#include "tentacle/host/runtime.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The design of experiments: the configured sampler's points mapped to the design bounds,
 * seeded by [study] seed. *x (n x dim) is malloc'd. */
TN_API int tn_doe_points(const tn_runtime *rt, tn_context *ctx, double **x, int *n);

#ifdef __cplusplus
}
#endif
#endif
