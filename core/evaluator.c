/* The evaluator: batches of simulations on a pool of threads, or across MPI ranks (mpi.c).
 * Every thread has its own context and simulator. Each design's result depends only on the
 * design, so the results do not depend on the number of threads or ranks. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "evaluator_impl.h"

int tn_evaluator_new(const tn_runtime *rt, tn_context *ctx, tn_evaluator **out) {
    *out = NULL;
    tn_evaluator *ev = calloc(1, sizeof *ev);
    if (!ev) return tn_error(ctx, TN_ERR_NOMEM, "out of memory");
    ev->rt = rt;
    int threads = tn_runtime_study(rt)->threads;
    if (threads <= 0) {
        long nc = sysconf(_SC_NPROCESSORS_ONLN);
        threads = tn_mpi_size() > 1 ? 1 : (nc > 0 ? (int)nc : 1);
    }
    if (threads > TN_EVAL_MAX_THREADS) threads = TN_EVAL_MAX_THREADS;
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
    for (int i = 0; i < ev->nthreads; i++) {
        tn_sim_free(ev->sim[i]);
        tn_context_free(ev->ctx[i]);
    }
    free(ev);
}

int tn_evaluator_threads(const tn_evaluator *ev) { return ev->nthreads; }

const tn_output_desc *tn_evaluator_outputs(const tn_evaluator *ev, int *n) {
    *n = ev->nout;
    return ev->outputs;
}

/* Takes the next index to simulate, or -1 when there is none or an interrupt was asked for. */
int tn_eval_next(tn_eval_job *job) {
    pthread_mutex_lock(&job->lock);
    int i = (job->next < job->ntodo && !tn_interrupted() && !job->store_rc) ? job->todo[job->next++] : -1;
    pthread_mutex_unlock(&job->lock);
    return i;
}

/* Records one finished result: in the caller's array and, on rank 0, in the store. */
void tn_eval_finish(tn_eval_job *job, int i, const tn_sim_result *r) {
    pthread_mutex_lock(&job->lock);
    job->res[i] = *r;
    /* A simulation cut short by Ctrl-C is not a result: it is neither stored nor counted, so
     * that --resume simulates it again. */
    if (r->status == TN_ERR_INTERRUPTED) {
        pthread_mutex_unlock(&job->lock);
        return;
    }
    job->done++;
    if (r->status) job->failed++;
    if (job->st && !job->store_rc) {
        int rc = tn_store_put(job->st, job->store_ctx, job->x + (size_t)i * job->dim, r, job->iteration, NULL);
        if (rc) job->store_rc = rc;
    }
    tn_progress_update(job->progress, job->done + job->cached, job->failed);
    pthread_mutex_unlock(&job->lock);
}

typedef struct worker_arg {
    tn_eval_job *job;
    tn_sim *sim;
} worker_arg;

static void *worker(void *p) {
    worker_arg *a = p;
    int i;
    while ((i = tn_eval_next(a->job)) >= 0) {
        tn_sim_result r;
        tn_sim_run(a->sim, a->job->x + (size_t)i * a->job->dim, &r);
        tn_eval_finish(a->job, i, &r);
    }
    return NULL;
}

int tn_eval_run_threads(tn_evaluator *ev, tn_eval_job *job, int nthreads) {
    pthread_t th[TN_EVAL_MAX_THREADS];
    worker_arg args[TN_EVAL_MAX_THREADS];
    int started = 0;
    for (int t = 0; t < nthreads; t++) {
        args[t].job = job;
        args[t].sim = ev->sim[t];
        if (nthreads == 1) break;
        if (pthread_create(&th[t], NULL, worker, &args[t]) == 0) started++;
    }
    if (nthreads == 1 || started == 0) worker(&args[0]);
    for (int t = 0; t < started; t++) pthread_join(th[t], NULL);
    return 0;
}

static int same_design(const double *a, const double *b, int dim) {
    return memcmp(a, b, (size_t)dim * sizeof(double)) == 0;
}

int tn_evaluate(tn_evaluator *ev, tn_context *ctx, tn_store *st, int n, const double *x, int iteration,
                tn_sim_result *res, const char *label, tn_eval_stats *stats) {
    double t0 = tn_now();
    int dim = tn_runtime_space(ev->rt)->dim;
    tn_sim_result *own = res ? NULL : calloc((size_t)(n ? n : 1), sizeof *own);
    if (!res) res = own;
    int *todo = malloc((size_t)(n ? n : 1) * sizeof *todo);
    int *dup_of = malloc((size_t)(n ? n : 1) * sizeof *dup_of);
    if (!res || !todo || !dup_of) {
        free(own);
        free(todo);
        free(dup_of);
        return tn_error(ctx, TN_ERR_NOMEM, "out of memory for %d designs", n);
    }
    tn_eval_job job;
    memset(&job, 0, sizeof job);
    pthread_mutex_init(&job.lock, NULL);
    job.x = x;
    job.dim = dim;
    job.res = res;
    job.st = st;
    job.store_ctx = ctx;
    job.iteration = iteration;
    job.todo = todo;
    /* What to simulate: not what the store has, and each design once. */
    for (int i = 0; i < n; i++) {
        dup_of[i] = -1;
        memset(&res[i], 0, sizeof res[i]);
        if (st && tn_store_lookup(st, x + (size_t)i * dim, &res[i])) {
            job.cached++;
            if (res[i].status) job.failed++;
            continue;
        }
        for (int k = 0; k < job.ntodo; k++)
            if (same_design(x + (size_t)todo[k] * dim, x + (size_t)i * dim, dim)) {
                dup_of[i] = todo[k];
                break;
            }
        if (dup_of[i] < 0) todo[job.ntodo++] = i;
    }
    const tn_study_opts *so = tn_runtime_study(ev->rt);
    job.progress = tn_progress_new(label, n, so->progress && label != NULL);
    int rc = tn_mpi_size() > 1 ? tn_eval_run_mpi(ev, &job, n) : tn_eval_run_threads(ev, &job, ev->nthreads);
    for (int i = 0; i < n; i++)
        if (dup_of[i] >= 0) {
            res[i] = res[dup_of[i]];
            job.cached++;
        }
    tn_progress_finish(job.progress, job.done + job.cached, job.failed);
    if (!rc && job.store_rc) rc = tn_error_prefix(ctx, "storing results");
    if (!rc && tn_interrupted()) rc = tn_error(ctx, TN_ERR_INTERRUPTED, "interrupted: %ld of %d designs finished and stored", job.done + job.cached, n);
    if (stats) {
        stats->total = n;
        stats->cached = job.cached;
        stats->simulated = job.done;
        stats->failed = job.failed;
        stats->wall_s = tn_now() - t0;
    }
    pthread_mutex_destroy(&job.lock);
    free(own);
    free(todo);
    free(dup_of);
    return rc;
}
