/* tentacle: the variation operators of real-coded evolutionary optimizers, the bounded forms of
 * Deb's reference code: simulated binary crossover (Deb and Agrawal 1995) and polynomial
 * mutation (Deb and Goyal 1996). Every random number comes from the stream passed in, in a
 * fixed order, so the same stream gives the same children bit for bit. Points are dim
 * doubles inside the box [lo, hi]. */
#ifndef TENTACLE_VARIATION_H
#define TENTACLE_VARIATION_H

#include "tentacle/export.h"
#include "tentacle/rng.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Simulated binary crossover of the parents a and b into the children c1 and c2 (dim each;
 * they must not overlap the parents): with probability 1 - prob (one draw) the children are
 * copies of a and b; otherwise each variable is crossed with probability 1/2 (one draw; parents
 * closer than 1e-14 are copied) by a spread of distribution index eta (one draw) kept inside
 * [lo, hi], and the two values are swapped between the children with probability 1/2 (one
 * draw). */
TN_API void tn_sbx(tn_rng *rng, int dim, const double *lo, const double *hi, double prob,
                   double eta, const double *a, const double *b, double *c1, double *c2);

/** Polynomial mutation of x (dim) in place: each variable is mutated with probability prob
 * (one draw each; a variable with hi <= lo is left alone) by a perturbation of distribution
 * index eta (one draw) scaled to its range and kept inside [lo, hi]. */
TN_API void tn_polynomial_mutation(tn_rng *rng, int dim, const double *lo, const double *hi,
                                   double prob, double eta, double *x);

#ifdef __cplusplus
}
#endif
#endif
