/* tentacle fit: one fit on a held-out split, and the folds of a cross-validation in parallel.
 * The folds are independent fits with their own surrogate, error context and rows of the
 * predictions, so running them on several threads changes no bit: a fold is the same
 * computation on any thread, and the threads only choose which fold runs when. */
#define _POSIX_C_SOURCE 200809L

#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "fit_folds.h"

#define FIT_MAX_THREADS 64

double fit_cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Fits s on the rows of perm outside [t0, t1) and predicts those inside, errors into ctx. */
static int fold_fit(tn_context *ctx, tn_surr *s, const fit_data *d, const int *perm, int t0,
                    int t1, uint64_t seed, double *pred, double *train_s, double *train_cpu,
                    tn_fit_report *rep)
{
    const int n = d->n, dim = d->dim, nout = d->nout, ntest = t1 - t0, ntrain = n - ntest;
    double *xt = malloc(sizeof(double) * (size_t)ntrain * dim);
    double *yt = malloc(sizeof(double) * (size_t)ntrain * nout);
    double *xv = malloc(sizeof(double) * (size_t)(ntest ? ntest : 1) * dim);
    int rc = 0;
    if (!xt || !yt || !xv)
        rc = tn_error(ctx, TN_ERR_NOMEM, "no memory");
    for (int i = 0, a = 0, b = 0; !rc && i < n; i++) {
        int r = perm[i];
        if (i >= t0 && i < t1) {
            memcpy(xv + (long)b++ * dim, d->x + (long)r * dim, sizeof(double) * dim);
        } else {
            memcpy(xt + (long)a * dim, d->x + (long)r * dim, sizeof(double) * dim);
            memcpy(yt + (long)a++ * nout, d->y + (long)r * nout, sizeof(double) * nout);
        }
    }
    double t = tn_now(), c = fit_cpu_now();
    if (!rc)
        rc = tn_surr_fit(s, ctx, ntrain, xt, yt, nout, d->names, seed, rep);
    *train_s = tn_now() - t;
    *train_cpu = fit_cpu_now() - c;
    if (!rc && ntest > 0)
        rc = tn_surr_predict(s, ctx, ntest, xv, pred + (long)t0 * nout, NULL, NULL);
    free(xt);
    free(yt);
    free(xv);
    return rc;
}

int fit_fold(tn_cli *cli, const fit_data *d, const int *perm, int t0, int t1, uint64_t seed,
             tn_surr **out, double *pred, double *train_s, double *train_cpu,
             tn_fit_report *rep)
{
    tn_surr *s = NULL;
    int rc = tn_surr_new_kv(cli->rt, cli->ctx, d->plugin, d->kv, &s);
    if (!rc)
        rc = fold_fit(cli->ctx, s, d, perm, t0, t1, seed, pred, train_s, train_cpu, rep);
    if (rc) {
        tn_surr_free(s);
        return rc;
    }
    *out = s;
    return 0;
}

typedef struct fold_job {
    tn_surr *s;
    tn_context *ctx;
    double train_s, train_cpu;
    int rc;
} fold_job;

typedef struct fold_pool {
    const fit_data *d;
    const int *perm;
    int folds, verbose;
    uint64_t seed;
    double *pred;
    fold_job *job;
    atomic_int next;
} fold_pool;

static void *fold_worker(void *arg)
{
    fold_pool *p = arg;
    int f;
    while ((f = atomic_fetch_add(&p->next, 1)) < p->folds) {
        fold_job *j = &p->job[f];
        const int n = p->d->n;
        int t0 = (int)((long)f * n / p->folds), t1 = (int)((long)(f + 1) * n / p->folds);
        if (p->verbose)
            fprintf(stderr, "fit: fold %d of %d...\n", f + 1, p->folds);
        tn_fit_report rep;
        memset(&rep, 0, sizeof rep);
        j->rc = fold_fit(j->ctx, j->s, p->d, p->perm, t0, t1, p->seed, p->pred, &j->train_s,
                         &j->train_cpu, &rep);
    }
    return NULL;
}

int fit_folds(tn_cli *cli, const fit_data *d, const int *perm, int folds, uint64_t seed,
              int threads, double *pred, double *fold_s, double *cpu_s, double *wall_s,
              int *used_threads)
{
    if (threads <= 0) {
        long nc = sysconf(_SC_NPROCESSORS_ONLN);
        threads = nc > 0 ? (int)nc : 1;
    }
    const int budget = threads;
    if (threads > folds)
        threads = folds;
    if (threads > FIT_MAX_THREADS)
        threads = FIT_MAX_THREADS;
    fold_pool p = { d, perm, folds, !cli->quiet && !cli->json, seed, pred, NULL, 0 };
    int rc = 0;
    if (!(p.job = calloc((size_t)folds, sizeof *p.job)))
        return tn_error(cli->ctx, TN_ERR_NOMEM, "no memory");
    /* the instances in fold order, before any thread: creating one may load the plugin */
    for (int f = 0; !rc && f < folds; f++) {
        rc = tn_surr_new_kv(cli->rt, cli->ctx, d->plugin, d->kv, &p.job[f].s);
        if (!rc && !(p.job[f].ctx = tn_context_clone(cli->ctx)))
            rc = tn_error(cli->ctx, TN_ERR_NOMEM, "no memory");
        /* the folds at once share the command's threads */
        if (!rc)
            tn_context_set_threads(p.job[f].ctx, budget / threads > 1 ? budget / threads : 1);
    }
    double t = tn_now(), c = fit_cpu_now();
    int started = 0;
    pthread_t th[FIT_MAX_THREADS];
    if (!rc) {
        atomic_init(&p.next, 0);
        for (int k = 1; k < threads; k++)
            if (pthread_create(&th[started], NULL, fold_worker, &p) == 0)
                started++;
        fold_worker(&p);
        for (int k = 0; k < started; k++)
            pthread_join(th[k], NULL);
    }
    *wall_s = tn_now() - t;
    *cpu_s = (fit_cpu_now() - c) / folds;
    *used_threads = started + 1;
    *fold_s = 0;
    for (int f = 0; f < folds; f++) {
        fold_job *j = &p.job[f];
        *fold_s += j->train_s / folds;
        if (!rc && j->rc) /* the first failing fold's error, whatever thread ran it */
            rc = tn_error(cli->ctx, j->rc, "fold %d of %d: %s", f + 1, folds,
                          tn_errmsg(j->ctx));
        tn_surr_free(j->s);
        tn_context_free(j->ctx);
    }
    free(p.job);
    return rc;
}
