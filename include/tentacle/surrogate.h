/* tentacle: the surrogate kind. A surrogate fits outputs to inputs and predicts means (and,
 * where it can, variances and input gradients). The core scales the inputs to [0, 1] by the
 * design bounds and standardises each output to zero mean and unit variance before fit and
 * after predict, so a plugin sees only scaled data. */
#ifndef TENTACLE_SURROGATE_H
#define TENTACLE_SURROGATE_H

#include <stdio.h>

#include "tentacle/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

/** What a fit reports: per-epoch losses (MLP) or the log-likelihood (GP). Arrays are owned by
 * the plugin and valid until the next fit. */
typedef struct tn_fit_report {
    int epochs;                /* epochs run (MLP), optimizer iterations (GP) */
    int best_epoch;
    const double *train_loss;  /* epochs entries, or NULL */
    const double *val_loss;    /* epochs entries, or NULL */
    double final_train_loss;   /* at the epoch whose weights were kept (MLP); GP: training MSE */
    double final_val_loss;     /* NaN if there is no validation split */
    double log_likelihood;     /* NaN where it does not apply */
} tn_fit_report;

typedef struct tn_surrogate_ops {
    size_t struct_size; /* sizeof(tn_surrogate_ops) */
    /** Fits n samples: x is n x din, y is n x dout, both row-major and scaled. rng is seeded
     * by the core (for splits and initial weights). */
    int (*fit)(void *self, tn_context *ctx, int n, int din, int dout, const double *x,
               const double *y, gsl_rng *rng, tn_fit_report *report);
    /** Predicts n points: mean n x dout; var (n x dout) and grad (n x dout x din) may be NULL,
     * and a plugin that cannot give them returns TN_ERR_UNSUPPORTED when asked. */
    int (*predict)(const void *self, tn_context *ctx, int n, const double *x, double *mean,
                   double *var, double *grad);
    /** Writes the fitted model to f (the core writes the header and scaling around it). */
    int (*save)(const void *self, tn_context *ctx, FILE *f);
    /** Reads what save wrote. */
    int (*load)(void *self, tn_context *ctx, FILE *f);
} tn_surrogate_ops;

/* Helpers for a plugin's save and load: tagged values in a whitespace-separated text stream,
 * doubles as C99 hex floats so that they read back to the same bits. */

/** Writes "TAG N" and the n values, four a line. Returns 0 or TN_ERR_IO. */
TN_API int tn_surr_write_doubles(FILE *f, const char *tag, int n, const double *v);

/** Reads what tn_surr_write_doubles wrote, expecting tag and exactly n values. A missing tag,
 * another count or a short stream is TN_ERR_IO naming the tag. */
TN_API int tn_surr_read_doubles(FILE *f, tn_context *ctx, const char *tag, int n, double *v);

/** Reads "TAG VALUE" with an integer value. */
TN_API int tn_surr_read_int(FILE *f, tn_context *ctx, const char *tag, int *value);

/** Reads "TAG WORD" into buf (a word has no white space). */
TN_API int tn_surr_read_word(FILE *f, tn_context *ctx, const char *tag, char *buf, size_t size);

#ifdef __cplusplus
}
#endif
#endif
