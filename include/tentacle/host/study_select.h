/* tentacle: the active learning's steps that need no surrogate: the batch chosen along a front
 * and perturbed, and the stopping rule. */
#ifndef TENTACLE_STUDY_SELECT_H
#define TENTACLE_STUDY_SELECT_H

#include "tentacle/host/runtime.h"
#include "tentacle/rng.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Chooses batch designs spread along a front of nf points (x: nf x dim; f: nf x m objectives)
 * and perturbs each variable with Gaussian noise of standard deviation sigma[i], clipped to
 * the bounds; out is batch x dim. A front smaller than the batch is used several times over,
 * each time with fresh noise. */
TN_API int tn_study_select(const tn_space *s, int nf, const double *x, const double *f, int m,
                           int batch, const double *sigma, tn_rng *rng, double *out);

/** As tn_study_select, also giving in from[b] (batch entries, may be NULL) the front point that
 * design b perturbs; the draws are the same. */
TN_API int tn_study_select_from(const tn_space *s, int nf, const double *x, const double *f, int m,
                                int batch, const double *sigma, tn_rng *rng, double *out,
                                int *from);

/** One perturbation of src (s->dim values): Gaussian noise of standard deviation sigma[i] on
 * each variable, clipped to the bounds, into out; the draws of tn_study_select. */
TN_API void tn_study_perturb(const tn_space *s, const double *src, const double *sigma,
                             tn_rng *rng, double *out);

/** The stopping rule: nonzero when each of the last patience changes |hv[i] - hv[i-1]| of the
 * n hypervolumes is below tol. */
TN_API int tn_study_should_stop(int n, const double *hv, double tol, int patience);

/** The stopping rule with the batches counted: iteration i (i >= 1) makes no progress when
 * |hv[i] - hv[i-1]| < tol or when the batch before it, of iteration i-1, brought added[i-1] == 0
 * new designs (its fit saw the same samples); nonzero when the last patience iterations made
 * none. added may be NULL (tn_study_should_stop); a negative entry means unknown. */
TN_API int tn_study_stalled(int n, const double *hv, const int *added, double tol, int patience);

#ifdef __cplusplus
}
#endif
#endif
