/* tentacle: the study: the output folder, the design of experiments, and the active-learning
 * loop of the paper's section 4. */
#ifndef TENTACLE_STUDY_H
#define TENTACLE_STUDY_H

#include "tentacle/host/evaluator.h"
#include "tentacle/host/runtime.h"
#include "tentacle/host/store.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Prepares an output folder: creates it, refuses one holding another configuration (compared
 * with its study.ini, ignoring [study] threads, progress and output), refuses an existing study
 * without resume when require_new is set, writes study.ini (atomically) and opens the store.
 * Nothing is written before every check has passed. */
TN_API int tn_outdir_open(const tn_runtime *rt, tn_context *ctx, const char *dir, int resume,
                          int require_new, const tn_output_desc *outputs, int nout, tn_store **st);

/** Writes text to DIR/name through a temporary file and a rename: never half-written. */
TN_API int tn_write_file_atomic(tn_context *ctx, const char *dir, const char *name, const char *text);

/** The design of experiments: the configured sampler's points mapped to the design bounds,
 * seeded by [study] seed. *x (n x dim) is malloc'd. */
TN_API int tn_doe_points(const tn_runtime *rt, tn_context *ctx, double **x, int *n);

/** Chooses batch designs spread along a front of nf points (x: nf x dim; f: nf x m objectives)
 * and perturbs each variable with Gaussian noise of standard deviation sigma[i], clipped to
 * the bounds; out is batch x dim. A front smaller than the batch is used several times over,
 * each time with fresh noise. */
TN_API int tn_study_select(const tn_space *s, int nf, const double *x, const double *f, int m,
                           int batch, const double *sigma, tn_rng *rng, double *out);

/** The stopping rule: nonzero when each of the last patience changes |hv[i] - hv[i-1]| of the
 * n hypervolumes is below tol. */
TN_API int tn_study_should_stop(int n, const double *hv, double tol, int patience);

/** Runs the whole study (design of experiments, then active learning, then verification) in
 * dir; resume continues a killed study. Writes the files of the output folder. */
TN_API int tn_study_run(const tn_runtime *rt, tn_context *ctx, const char *dir, int resume);

#ifdef __cplusplus
}
#endif
#endif
