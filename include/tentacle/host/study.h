/* tentacle: the study: the active-learning loop of the paper's section 4, run in an output
 * folder (outdir.h) from a design of experiments (doe.h), with the batch selection and the
 * stopping rule of study_select.h; this header includes all three. */
#ifndef TENTACLE_STUDY_H
#define TENTACLE_STUDY_H

#include "tentacle/host/doe.h"
#include "tentacle/host/evaluator.h"
#include "tentacle/host/outdir.h"
#include "tentacle/host/runtime.h"
#include "tentacle/host/store.h"
#include "tentacle/host/study_select.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Runs the whole study (design of experiments, then active learning, then verification) in
 * dir; resume continues a killed study. Writes the files of the output folder. */
TN_API int tn_study_run(const tn_runtime *rt, tn_context *ctx, const char *dir, int resume);

#ifdef __cplusplus
}
#endif
#endif
