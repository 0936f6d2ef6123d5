/* tentacle fit: the surrogate fits of one data set, a held-out part each, alone or as the
 * folds of a cross-validation run in parallel (fit_folds.c). */
#ifndef TN_CLI_FIT_FOLDS_H
#define TN_CLI_FIT_FOLDS_H

#include <stdint.h>

#include <tentacle/host/surr.h>

#include "common.h"

#define FIT_MAX_OUT 16

typedef struct fit_data {
    const char *plugin;            /* --set surrogate.plugin, or NULL: the configured one */
    const char *kv[2 * TN_CLI_MAX_SETS + 1]; /* the other --set surrogate.K=V, as K, V pairs */
    char *kvbuf[TN_CLI_MAX_SETS];
    int nkv;
    int n, dim, nout;
    double *x, *y;                 /* n x dim (space order), n x nout (selected outputs) */
    const char *names[FIT_MAX_OUT];
} fit_data;

/** The process's CPU seconds (all threads). */
double fit_cpu_now(void);

/** Fits a new surrogate on the rows of perm outside [t0, t1) and predicts those inside into
 * pred (n x nout, row i holding the prediction of sample perm[i]); *out is the fitted
 * surrogate, *train_s and *train_cpu the fit's wall and CPU seconds. */
int fit_fold(tn_cli *cli, const fit_data *d, const int *perm, int t0, int t1, uint64_t seed,
             tn_surr **out, double *pred, double *train_s, double *train_cpu,
             tn_fit_report *rep);

/** K-fold cross-validation: fold f holds out perm's rows [f n / K, (f + 1) n / K) and fills
 * their rows of pred, the folds spread over up to `threads` threads (0: one per core). Each
 * fold is the same computation whatever the threads, so pred is the same bits; an error is
 * the first failing fold's. *fold_s is the mean wall time of a fold's training, *cpu_s the
 * CPU seconds of all of them over K, *wall_s the wall time of the whole. */
int fit_folds(tn_cli *cli, const fit_data *d, const int *perm, int folds, uint64_t seed,
              int threads, double *pred, double *fold_s, double *cpu_s, double *wall_s,
              int *used_threads);

#endif
