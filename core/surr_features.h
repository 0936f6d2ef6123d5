/* tentacle: the model's features as more inputs of a surrogate ([active] features, ABI 2.3's
 * tn_model_ops.features): the surrogate wrapper (surr.c) appends them to each design's scaled
 * free variables. Internal to the core. */
#ifndef TN_CORE_SURR_FEATURES_H
#define TN_CORE_SURR_FEATURES_H

#include "tentacle/host/instance.h"
#include "tentacle/host/runtime.h"
#include "tentacle/model.h"

typedef struct tn_surr_feat {
    tn_instance *model;        /* an initialised instance of the study's model, or NULL */
    const tn_model_ops *ops;
    int n;                     /* the features per design; 0: none */
} tn_surr_feat;

/** Attaches rt's model, configured as the study's: F->n its features' count. expect_model and
 * expect_n (a model file's header; NULL and -1 for a new surrogate) must match, and the op must
 * pass tn_surr_feat_probe at 33 designs. 0 or a negative status with tn_error naming the model. */
int tn_surr_feat_attach(tn_surr_feat *F, const tn_runtime *rt, tn_context *ctx,
                        const char *expect_model, int expect_n);

/** The model's name ("" without features). */
const char *tn_surr_feat_model(const tn_surr_feat *F);

/** Writes the F->n features of the design x (the space's order) into u; a value outside [0, 1]
 * or a failing op is an error naming the model and the design's first variable. */
int tn_surr_feat_eval(const tn_surr_feat *F, tn_context *ctx, const double *x, double *u);

/** Checks the attached op at `designs` designs spread over sp's box (a Kronecker sequence, its
 * corners first) with tn_surr_feat_eval: 0, or the first fault's status and message. */
int tn_surr_feat_probe(const tn_surr_feat *F, tn_context *ctx, const tn_space *sp, int designs);

/** Releases the model instance. */
void tn_surr_feat_free(tn_surr_feat *F);

#endif
