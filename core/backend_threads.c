/* The evaluator's threads backend: a pool of threads taking jobs from the queue. */
#include <pthread.h>

#include "backend_threads.h"

typedef struct worker_arg {
    tn_jobqueue *q;
    tn_sim *sim;
} worker_arg;

static void *worker(void *p) {
    worker_arg *a = p;
    int i;
    while ((i = tn_jobqueue_next(a->q)) >= 0) {
        tn_sim_result r;
        tn_sim_run(a->sim, tn_jobqueue_design(a->q, i), &r);
        tn_jobqueue_put(a->q, i, &r);
    }
    return NULL;
}

void tn_backend_threads_run(tn_jobqueue *q, tn_sim *const *sims, int nthreads) {
    pthread_t th[TN_BACKEND_MAX_THREADS];
    worker_arg args[TN_BACKEND_MAX_THREADS];
    if (nthreads > TN_BACKEND_MAX_THREADS) nthreads = TN_BACKEND_MAX_THREADS;
    if (nthreads < 1) nthreads = 1;
    int started = 0;
    for (int t = 0; t < nthreads; t++) {
        args[t].q = q;
        args[t].sim = sims[t];
        if (nthreads == 1) break;
        if (pthread_create(&th[started], NULL, worker, &args[t]) == 0) started++;
    }
    if (nthreads == 1 || started == 0) worker(&args[0]);
    for (int t = 0; t < started; t++) pthread_join(th[t], NULL);
}
