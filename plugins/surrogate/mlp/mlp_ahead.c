/* mlp: the work of a fit's epochs that is not its training steps (lookahead). While the fit's
 * thread trains epoch e, a second thread computes epoch e-1's validation loss on a copy of
 * its weights, and draws epoch e+1's order of the rows. The draws come from the same rng in
 * the same sequence and the loss is the same sum, so the fit's bits are those of one thread;
 * early stopping learns of epoch e-1's loss after epoch e, so a stopped fit trains one epoch
 * it then drops. Without the thread (async = 0) each call does its work at once, on the
 * caller's arrays, as a one-thread fit always did. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "mlp.h"

struct mlp_ahead {
    mlp_ahead_cfg c;
    pthread_t th;
    pthread_mutex_t mu;
    pthread_cond_t go, done;
    int *order[2];  /* async: the orders of epochs k (in order[k & 1]) */
    int drawn;      /* orders drawn: epochs 0 .. drawn - 1 */
    int posted;     /* the last epoch handed over (its order is free), -1 */
    int job, job_val, settled; /* the epoch whose loss is asked and its flag; the last done */
    double vl;
    int pending;    /* the epoch posted and not yet settled, -1 */
    double ptl;     /* its training loss */
    int quit;
};

static void *helper(void *arg)
{
    mlp_ahead *h = arg;
    const mlp_ahead_cfg *c = &h->c;
    pthread_mutex_lock(&h->mu);
    for (;;) {
        if (h->quit)
            break;
        if (h->job > h->settled) {
            int e = h->job, want = h->job_val;
            pthread_mutex_unlock(&h->mu);
            double v = want ? c->val(c->arg) : NAN;
            pthread_mutex_lock(&h->mu);
            h->vl = v;
            h->settled = e;
            pthread_cond_broadcast(&h->done);
            continue;
        }
        if (h->drawn <= h->posted + 2 && h->drawn < c->max_epochs) {
            int k = h->drawn;
            pthread_mutex_unlock(&h->mu);
            int *dst = h->order[k & 1];
            memcpy(dst, k ? h->order[(k - 1) & 1] : c->train, sizeof(int) * (size_t)c->ntrain);
            mlp_shuffle(dst, c->ntrain, c->rng);
            pthread_mutex_lock(&h->mu);
            h->drawn = k + 1;
            pthread_cond_broadcast(&h->done);
            continue;
        }
        pthread_cond_wait(&h->go, &h->mu);
    }
    pthread_mutex_unlock(&h->mu);
    return NULL;
}

int mlp_ahead_new(mlp_ahead **out, const mlp_ahead_cfg *cfg)
{
    mlp_ahead *h = calloc(1, sizeof *h);
    *out = h;
    if (!h)
        return TN_ERR_NOMEM;
    h->c = *cfg;
    h->posted = h->job = h->settled = h->pending = -1;
    if (!h->c.async)
        return 0;
    h->order[0] = malloc(sizeof(int) * (size_t)(cfg->ntrain ? cfg->ntrain : 1));
    h->order[1] = malloc(sizeof(int) * (size_t)(cfg->ntrain ? cfg->ntrain : 1));
    if (!h->order[0] || !h->order[1]) {
        h->c.async = 0; /* no thread to stop */
        return TN_ERR_NOMEM;
    }
    pthread_mutex_init(&h->mu, NULL);
    pthread_cond_init(&h->go, NULL);
    pthread_cond_init(&h->done, NULL);
    if (pthread_create(&h->th, NULL, helper, h)) {
        /* no thread: the same work at once */
        pthread_mutex_destroy(&h->mu);
        pthread_cond_destroy(&h->go);
        pthread_cond_destroy(&h->done);
        h->c.async = 0;
    }
    return 0;
}

const int *mlp_ahead_order(mlp_ahead *h, int e)
{
    if (!h->c.async) {
        mlp_shuffle(h->c.train, h->c.ntrain, h->c.rng);
        return h->c.train;
    }
    pthread_mutex_lock(&h->mu);
    while (h->drawn <= e)
        pthread_cond_wait(&h->done, &h->mu);
    pthread_mutex_unlock(&h->mu);
    return h->order[e & 1];
}

/* Epoch e's loss, the records and the stopping rule; a new best's weights from w. */
static int settle(mlp_ahead *h, tn_context *ctx, int e, double tl, double vl, const void *w)
{
    const mlp_ahead_cfg *c = &h->c;
    int go = mlp_stop_epoch(c->stop, ctx, e, tl, c->has_val, vl, c->patience, c->lr);
    if (go < 0)
        return go;
    c->train_loss[e] = tl;
    c->val_loss[e] = vl;
    if (go == MLP_STOP_BETTER)
        memcpy(c->best, w, c->bytes);
    return go;
}

static double wait_job(mlp_ahead *h)
{
    pthread_mutex_lock(&h->mu);
    while (h->settled < h->job)
        pthread_cond_wait(&h->done, &h->mu);
    double vl = h->vl;
    pthread_mutex_unlock(&h->mu);
    return vl;
}

int mlp_ahead_epoch(mlp_ahead *h, tn_context *ctx, int e, double tl, int now, int *epochs)
{
    const mlp_ahead_cfg *c = &h->c;
    int want = c->has_val && isfinite(tl);
    if (h->pending >= 0) {
        double vl = wait_job(h);
        int p = h->pending;
        h->pending = -1;
        int go = settle(h, ctx, p, h->ptl, vl, c->snap);
        if (go < 0)
            return go;
        if (go == MLP_STOP_DONE) {
            *epochs = p + 1; /* epoch e is dropped */
            return 1;
        }
    }
    if (!c->async || now) {
        double vl = want ? (c->async ? c->val_now : c->val)(c->async ? c->arg_now : c->arg)
                         : NAN;
        int go = settle(h, ctx, e, tl, vl, c->live);
        if (c->async) { /* its order is free: the helper may draw on */
            pthread_mutex_lock(&h->mu);
            h->posted = e;
            pthread_cond_signal(&h->go);
            pthread_mutex_unlock(&h->mu);
        }
        if (go == MLP_STOP_DONE)
            *epochs = e + 1;
        return go < 0 ? go : go == MLP_STOP_DONE;
    }
    memcpy(c->snap, c->live, c->bytes);
    pthread_mutex_lock(&h->mu);
    h->job = e;
    h->job_val = want;
    h->posted = e;
    pthread_cond_signal(&h->go);
    pthread_mutex_unlock(&h->mu);
    h->pending = e;
    h->ptl = tl;
    return 0;
}

int mlp_ahead_finish(mlp_ahead *h, tn_context *ctx)
{
    if (!h->c.async || h->pending < 0)
        return 0;
    double vl = wait_job(h);
    int p = h->pending;
    h->pending = -1;
    int go = settle(h, ctx, p, h->ptl, vl, h->c.snap);
    return go < 0 ? go : 0;
}

void mlp_ahead_free(mlp_ahead *h)
{
    if (!h)
        return;
    if (h->c.async) {
        pthread_mutex_lock(&h->mu);
        h->quit = 1;
        pthread_cond_signal(&h->go);
        pthread_mutex_unlock(&h->mu);
        pthread_join(h->th, NULL);
        pthread_mutex_destroy(&h->mu);
        pthread_cond_destroy(&h->go);
        pthread_cond_destroy(&h->done);
    }
    free(h->order[0]);
    free(h->order[1]);
    free(h);
}
