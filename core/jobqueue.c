/* One batch of simulations as a queue of jobs: handed out in order, stored in order. */
#include <stdlib.h>
#include <string.h>

#include <tentacle/context.h>

#include "jobqueue.h"

size_t tn_jobqueue_bytes(int n) {
    return (size_t)(n > 0 ? n : 1) * (2 * sizeof(int) + 1);
}

void tn_jobqueue_init(tn_jobqueue *q, int n, int dim, const double *x, tn_sim_result *res, tn_store *st,
                      tn_context *store_ctx, int iteration, void *work) {
    memset(q, 0, sizeof *q);
    pthread_mutex_init(&q->lock, NULL);
    size_t m = (size_t)(n > 0 ? n : 1);
    q->todo = work;
    q->pos = q->todo + m;
    q->ready = (unsigned char *)(q->pos + m);
    memset(q->ready, 0, m);
    q->x = x;
    q->n = n;
    q->dim = dim;
    q->res = res;
    q->st = st;
    q->store_ctx = store_ctx;
    q->iteration = iteration;
}

void tn_jobqueue_push(tn_jobqueue *q, int i) {
    q->pos[i] = q->ntodo;
    q->todo[q->ntodo++] = i;
}

void tn_jobqueue_count_cached(tn_jobqueue *q, int status) {
    q->cached++;
    if (status) q->failed++;
}

const double *tn_jobqueue_design(const tn_jobqueue *q, int i) {
    return q->x + (size_t)i * (size_t)q->dim;
}

int tn_jobqueue_next(tn_jobqueue *q) {
    pthread_mutex_lock(&q->lock);
    int i = (q->next < q->ntodo && !tn_interrupted() && !q->store_rc) ? q->todo[q->next++] : -1;
    pthread_mutex_unlock(&q->lock);
    return i;
}

/* Stores the job at position k of todo; the lock is held. */
static void store_one(tn_jobqueue *q, int k) {
    int i = q->todo[k];
    q->ready[k] = 0;
    if (q->st && !q->store_rc) {
        int rc = tn_store_put(q->st, q->store_ctx, tn_jobqueue_design(q, i), &q->res[i], q->iteration, NULL);
        if (rc) q->store_rc = rc;
    }
}

void tn_jobqueue_put(tn_jobqueue *q, int i, const tn_sim_result *r) {
    pthread_mutex_lock(&q->lock);
    q->res[i] = *r;
    if (r->status != TN_ERR_INTERRUPTED) {
        q->done++;
        if (r->status) q->failed++;
        q->ready[q->pos[i]] = 1;
        while (q->stored < q->ntodo && q->ready[q->stored]) store_one(q, q->stored++);
        tn_progress_update(q->progress, q->done + q->cached, q->failed);
    }
    pthread_mutex_unlock(&q->lock);
}

void tn_jobqueue_flush(tn_jobqueue *q) {
    pthread_mutex_lock(&q->lock);
    for (int k = q->stored; k < q->ntodo; k++)
        if (q->ready[k]) store_one(q, k);
    q->stored = q->ntodo;
    pthread_mutex_unlock(&q->lock);
}

void tn_jobqueue_free(tn_jobqueue *q) {
    pthread_mutex_destroy(&q->lock);
    q->todo = q->pos = NULL;
    q->ready = NULL;
}
