/* The evaluator's internals, shared by evaluator.c and mpi.c. Internal to libtentacle. */
#ifndef TENTACLE_EVALUATOR_IMPL_H
#define TENTACLE_EVALUATOR_IMPL_H

#include <pthread.h>

#include <tentacle/host/evaluator.h>

#define TN_EVAL_MAX_THREADS 256

struct tn_evaluator {
    const tn_runtime *rt;
    int nthreads;
    tn_context *ctx[TN_EVAL_MAX_THREADS];
    tn_sim *sim[TN_EVAL_MAX_THREADS];
    const tn_output_desc *outputs;
    int nout;
};

/* One batch: what to simulate, and where the results go. */
typedef struct tn_eval_job {
    pthread_mutex_t lock;
    const double *x;
    int dim;
    tn_sim_result *res;
    tn_store *st;
    tn_context *store_ctx;
    int store_rc;
    int iteration;
    int *todo;              /* indices to simulate */
    int ntodo, next;
    long done, failed, cached;
    tn_progress *progress;
} tn_eval_job;

int tn_eval_next(tn_eval_job *job);
void tn_eval_finish(tn_eval_job *job, int i, const tn_sim_result *r);
int tn_eval_run_threads(tn_evaluator *ev, tn_eval_job *job, int nthreads);
int tn_eval_run_mpi(tn_evaluator *ev, tn_eval_job *job, int n);

#endif
