/* The evaluator: it turns a batch of designs into a job queue (jobqueue.c) of what the store
 * does not have, and runs the queue on a backend: a pool of threads (backend_threads.c) or,
 * under mpirun, the MPI ranks with rank 0's threads (backend_mpi.c). Every thread has its own
 * context and simulator. Each design's result depends only on the design and the queue stores
 * results in its own order, so the results do not depend on the backend, threads or ranks. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <tentacle/host/evaluator.h>

#include "backend_mpi.h"
#include "backend_threads.h"
#include "evaluator_serve.h"
#include "jobqueue.h"
#include "mpi_world.h"
#include "progress.h"

struct tn_evaluator {
    const tn_runtime *rt;
    int nthreads;
    tn_context *ctx[TN_BACKEND_MAX_THREADS];
    tn_sim *sim[TN_BACKEND_MAX_THREADS];
    const tn_output_desc *outputs;
    int nout;
    /* tn_evaluate's work for up to cap designs: results, duplicates, the queue's arrays */
    long cap;
    tn_sim_result *own;
    int *dup_of;
    void *qwork;
};

int tn_evaluator_threads_of(const tn_runtime *rt) {
    int threads = tn_runtime_study(rt)->threads;
    if (threads <= 0) {
        long nc = sysconf(_SC_NPROCESSORS_ONLN);
        threads = tn_mpi_size() > 1 ? 1 : (nc > 0 ? (int)nc : 1);
    }
    return threads;
}

int tn_evaluator_new(const tn_runtime *rt, tn_context *ctx, tn_evaluator **out) {
    *out = NULL;
    tn_evaluator *ev = calloc(1, sizeof *ev);
    if (!ev) return tn_error(ctx, TN_ERR_NOMEM, "out of memory");
    ev->rt = rt;
    int threads = tn_evaluator_threads_of(rt);
    if (threads > TN_BACKEND_MAX_THREADS) threads = TN_BACKEND_MAX_THREADS;
    ev->nthreads = threads;
    for (int i = 0; i < threads; i++) {
        ev->ctx[i] = tn_context_clone(ctx);
        int rc = ev->ctx[i] ? tn_sim_new(rt, ev->ctx[i], &ev->sim[i]) : TN_ERR_NOMEM;
        if (rc) {
            if (ev->ctx[i]) tn_error(ctx, rc, "%s", tn_errmsg(ev->ctx[i]));
            tn_evaluator_free(ev);
            return rc;
        }
    }
    ev->outputs = tn_sim_outputs(ev->sim[0], &ev->nout);
    *out = ev;
    return 0;
}

void tn_evaluator_free(tn_evaluator *ev) {
    if (!ev) return;
    free(ev->own);
    free(ev->dup_of);
    free(ev->qwork);
    for (int i = 0; i < ev->nthreads; i++) {
        tn_sim_free(ev->sim[i]);
        tn_context_free(ev->ctx[i]);
    }
    free(ev);
}

size_t tn_evaluate_bytes(long n) {
    if (n < 1) n = 1;
    return (size_t)n * (sizeof(tn_sim_result) + sizeof(int)) + tn_jobqueue_bytes((int)n);
}

int tn_evaluator_reserve(tn_evaluator *ev, tn_context *ctx, long n) {
    if (n < 1) n = 1;
    if (n <= ev->cap) return 0;
    tn_sim_result *own = malloc((size_t)n * sizeof *own);
    int *dup_of = malloc((size_t)n * sizeof *dup_of);
    void *qwork = malloc(tn_jobqueue_bytes((int)n));
    if (!own || !dup_of || !qwork) {
        free(own);
        free(dup_of);
        free(qwork);
        return tn_error(ctx, TN_ERR_NOMEM, "out of memory for simulating %ld designs (%.3g GB)", n,
                        (double)tn_evaluate_bytes(n) / 1e9);
    }
    free(ev->own);
    free(ev->dup_of);
    free(ev->qwork);
    ev->own = own;
    ev->dup_of = dup_of;
    ev->qwork = qwork;
    ev->cap = n;
    return 0;
}

int tn_evaluator_threads(const tn_evaluator *ev) { return ev->nthreads; }

const tn_output_desc *tn_evaluator_outputs(const tn_evaluator *ev, int *n) {
    *n = ev->nout;
    return ev->outputs;
}

int tn_evaluator_serve(tn_evaluator *ev) {
    tn_backend_mpi_serve(ev->sim[0]);
    return 0;
}

static int same_design(const double *a, const double *b, int dim) {
    return memcmp(a, b, (size_t)dim * sizeof(double)) == 0;
}

int tn_evaluate(tn_evaluator *ev, tn_context *ctx, tn_store *st, int n, const double *x, int iteration,
                tn_sim_result *res, const char *label, tn_eval_stats *stats) {
    double t0 = tn_now();
    int dim = tn_runtime_space(ev->rt)->dim;
    int rc = tn_evaluator_reserve(ev, ctx, n);
    if (rc) return rc;
    if (!res) res = ev->own;
    int *dup_of = ev->dup_of;
    tn_jobqueue q;
    tn_jobqueue_init(&q, n, dim, x, res, st, ctx, iteration, ev->qwork);
    /* What to simulate: not what the store has, and each design once. */
    for (int i = 0; i < n; i++) {
        dup_of[i] = -1;
        memset(&res[i], 0, sizeof res[i]);
        if (st && tn_store_lookup(st, x + (size_t)i * dim, &res[i])) {
            tn_jobqueue_count_cached(&q, res[i].status);
            continue;
        }
        for (int k = 0; k < q.ntodo; k++)
            if (same_design(tn_jobqueue_design(&q, q.todo[k]), x + (size_t)i * dim, dim)) {
                dup_of[i] = q.todo[k];
                break;
            }
        if (dup_of[i] < 0) tn_jobqueue_push(&q, i);
    }
    const tn_study_opts *so = tn_runtime_study(ev->rt);
    q.progress = tn_progress_new(label, n, so->progress && label != NULL);
    if (tn_mpi_size() > 1) tn_backend_mpi_run(&q, ev->sim, ev->nthreads);
    else tn_backend_threads_run(&q, ev->sim, ev->nthreads);
    tn_jobqueue_flush(&q);
    for (int i = 0; i < n; i++)
        if (dup_of[i] >= 0) {
            res[i] = res[dup_of[i]];
            q.cached++;
        }
    tn_progress_finish(q.progress, q.done + q.cached, q.failed);
    if (q.store_rc) rc = tn_error_prefix(ctx, "storing results");
    if (!rc && tn_interrupted()) rc = tn_error(ctx, TN_ERR_INTERRUPTED, "interrupted: %ld of %d designs finished and stored", q.done + q.cached, n);
    if (stats) {
        stats->total = n;
        stats->cached = q.cached;
        stats->simulated = q.done;
        stats->failed = q.failed;
        stats->wall_s = tn_now() - t0;
    }
    tn_jobqueue_free(&q);
    return rc;
}
