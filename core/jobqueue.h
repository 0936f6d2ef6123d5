/* One batch of simulations as a queue of jobs, shared by the evaluator's backends (threads,
 * MPI). Jobs are handed out in the order they were pushed, and results are stored in that same
 * order whatever order they finish in, so the store's rows do not depend on the backend, the
 * threads or the ranks. Internal to libtentacle-host. All functions but init/push/free may be
 * called from several threads at once. */
#ifndef TENTACLE_CORE_JOBQUEUE_H
#define TENTACLE_CORE_JOBQUEUE_H

#include <pthread.h>

#include <tentacle/host/sim.h>
#include <tentacle/host/store.h>

#include "progress.h"

typedef struct tn_jobqueue {
    pthread_mutex_t lock;
    const double *x;         /* n x dim designs, by index */
    int n, dim;
    tn_sim_result *res;      /* n results, by index */
    tn_store *st;            /* NULL: results are not stored */
    tn_context *store_ctx;   /* the store's errors */
    int store_rc;            /* the first store error; it stops the queue */
    int iteration;           /* the store's tag */
    int *todo;               /* indices to simulate, in order */
    int *pos;                /* per index: its position in todo */
    unsigned char *ready;    /* per position in todo: finished, not yet stored */
    int ntodo, next, stored; /* pushed, handed out, stored (a prefix of todo) */
    long done, failed, cached;
    tn_progress *progress;   /* may be NULL */
} tn_jobqueue;

/* The bytes of the work area a queue of n designs takes (its todo, pos and ready arrays). */
size_t tn_jobqueue_bytes(int n);

/* An empty queue for n designs x (n x dim) whose results go to res (n entries), stored in st
 * (may be NULL) with the iteration tag; its arrays are in work (tn_jobqueue_bytes(n) bytes,
 * int-aligned, the caller's: the queue allocates nothing). */
void tn_jobqueue_init(tn_jobqueue *q, int n, int dim, const double *x, tn_sim_result *res, tn_store *st,
                      tn_context *store_ctx, int iteration, void *work);

/* Appends index i (0 <= i < n) to the jobs; before any tn_jobqueue_next. */
void tn_jobqueue_push(tn_jobqueue *q, int i);

/* Counts a result found without simulating (cached), failed when status is nonzero. */
void tn_jobqueue_count_cached(tn_jobqueue *q, int status);

/* The design of index i (dim values). */
const double *tn_jobqueue_design(const tn_jobqueue *q, int i);

/* Takes the next index to simulate, or -1 when there is none, an interrupt was asked for or
 * the store failed. */
int tn_jobqueue_next(tn_jobqueue *q);

/* Records the result r of index i: in res[i] and, in the order of the jobs, in the store. A
 * simulation cut short by Ctrl-C (TN_ERR_INTERRUPTED) is neither stored nor counted, so that
 * --resume simulates it again. */
void tn_jobqueue_put(tn_jobqueue *q, int i, const tn_sim_result *r);

/* After the backend returned: stores, in order, the finished results still waiting behind one
 * that did not finish (after an interrupt). */
void tn_jobqueue_flush(tn_jobqueue *q);

/* Releases the queue's lock (not x, res, st, progress or the work area). */
void tn_jobqueue_free(tn_jobqueue *q);

#endif
