/* mlp: a multi-layer perceptron surrogate, the paper's recipe: two hidden layers, MSE loss,
 * Adam (learning rate 1e-3), early stopping on a seeded 10% validation split with the best
 * weights restored. The products run through the plugin's kernels with CBLAS's bits
 * (mlp_gemm.c) or CBLAS itself (kernels = blas); fit and predict set OpenBLAS to one thread
 * and restore the caller's setting, so that the result depends only on the data, the options
 * and the seed. threads = 2 splits each layer by its units (mlp_mp.c), other counts each
 * product by output element (mlp_par.c), over a pool (mlp_pool.c), with the bits of one
 * thread; on one thread, lookahead computes the validation loss and the shuffles beside it
 * (mlp_ahead.c); warm_start starts a fit from the last one's weights. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <pthread.h>
#include <unistd.h>
#include <stdlib.h>
#include <string.h>

#include <cblas.h>

#include "../blas_one.h"
#include "mlp.h"
#include "mlp_pick.h"

typedef struct mlp {
    /* options */
    tn_dlist hidden;
    int activation;
    double learning_rate, beta1, beta2, epsilon;
    int batch_size;
    double validation;
    int patience, max_epochs;
    int kernels;
    int threads;
    int warm_start;
    int precision;
    int lookahead;
    /* the fitted network and the last fit's losses */
    mlp_net net;
    double *train_loss, *val_loss;
    /* threads = 0: what the last fit learnt of the two ways (mlp_pick.h), for the next */
    double pick_row_sec[2]; /* an epoch's seconds per training row on one thread, on two */
    int pick_gap;           /* epochs between tries of the slower way; 0: nothing learnt */
} mlp;

static const char *const mlp_kernel_names[] = { "fused", "blas", NULL };
enum { MLP_KERNELS_FUSED = 0, MLP_KERNELS_BLAS = 1 };
static const char *const mlp_precision_names[] = { "double", "single", NULL };
enum { MLP_DOUBLE = 0, MLP_SINGLE = 1 };

static const tn_option mlp_options[] = {
    TN_OPT_DLIST_(mlp, hidden, "hidden", "64 64", 1, 4096, 1, MLP_MAX_HIDDEN, NULL,
                  "units of each hidden layer"),
    TN_OPT_ENUM_(mlp, activation, "activation", "tanh", mlp_activation_names,
                 "activation of the hidden layers"),
    TN_OPT_DOUBLE_(mlp, learning_rate, "learning_rate", "1e-3", 1e-8, 1, NULL,
                   "Adam's step size"),
    TN_OPT_DOUBLE_(mlp, beta1, "beta1", "0.9", 0, 0.999999, NULL, "Adam's first-moment decay"),
    TN_OPT_DOUBLE_(mlp, beta2, "beta2", "0.999", 0, 0.99999999, NULL,
                   "Adam's second-moment decay"),
    TN_OPT_DOUBLE_(mlp, epsilon, "epsilon", "1e-8", 1e-300, 1, NULL, "Adam's denominator guard"),
    TN_OPT_INT_(mlp, batch_size, "batch_size", "64", 1, 1000000, "samples per Adam step"),
    TN_OPT_DOUBLE_(mlp, validation, "validation", "0.1", 0, 0.5, NULL,
                   "fraction held out (seeded) for early stopping; 0: no early stopping"),
    TN_OPT_INT_(mlp, patience, "patience", "50", 1, 1000000,
                "epochs without a better validation loss before stopping"),
    TN_OPT_INT_(mlp, max_epochs, "max_epochs", "2000", 1, 10000000, "epochs at most"),
    TN_OPT_ENUM_(mlp, kernels, "kernels", "fused", mlp_kernel_names,
                 "the products and exp: the plugin's own (AVX-512 or AVX2 where the processor "
                 "has them) or CBLAS and libm's scalar exp; the same bits where OpenBLAS uses its "
                 "Haswell kernel"),
    TN_OPT_INT_(mlp, threads, "threads", "0", 0, MLP_POOL_MAX,
                "threads of a fit, the same bits for any number: 2 split each layer by its "
                "units where every layer is even and there are two hidden layers or more, else "
                "each product by output element, as do 3 or more; 0: where that split applies "
                "and the caller grants two ([study] threads, or the cores), each epoch on 2 "
                "or 1, whichever has been faster lately, else 1"),
    TN_OPT_BOOL_(mlp, warm_start, "warm_start", "false",
                 "start each fit from the last fit's weights (or the model file's) when the "
                 "layout is the same, rather than from seeded random ones; a study keeps each "
                 "iteration's weights in its store, so that --resume continues exactly"),
    TN_OPT_ENUM_(mlp, precision, "precision", "double", mlp_precision_names,
                 "the training's arithmetic: double (the paper's, the same bits as CBLAS), or "
                 "single (float32 on one thread, AVX-512 tiles and libmvec's tanh: faster, other "
                 "bits); the fitted model predicts in double either way"),
    TN_OPT_BOOL_(mlp, lookahead, "lookahead", "true",
                 "a second thread computes each epoch's validation loss and draws the next "
                 "epoch's order of the rows while the fit trains on (the same bits; off: all on "
                 "the fit's thread); where the fit runs on one thread and two are granted"),
    TN_OPT_END
};

static void mlp_fini(void *state)
{
    mlp *m = state;
    mlp_net_free(&m->net);
    free(m->train_loss);
    free(m->val_loss);
    m->train_loss = m->val_loss = NULL;
}

/* Mean squared error of the network over rows idx of the data, in chunks of w->cap. */
static double eval_mse(const mlp_net *net, mlp_work *w, int n, const int *idx, const double *x,
                       const double *y, double *bx, double *by)
{
    const int din = net->size[0], dout = net->size[net->nl];
    double s = 0;
    for (int start = 0; start < n; start += w->cap) {
        int B = n - start < w->cap ? n - start : w->cap;
        mlp_gather(B, idx + start, din, dout, x, y, bx, by);
        mlp_forward(net, w, B, bx);
        const double *out = w->a[net->nl];
        for (long i = 0; i < (long)B * dout; i++) {
            double e = out[i] - by[i];
            s += e * e;
        }
    }
    return s / ((double)n * dout);
}

/* The validation loss of a fit's weights: net.p on the buffers w, bx, by (the fit's own, or
 * the lookahead thread's), or through the fit's pool. */
typedef struct val_job {
    struct fit_buf *b;
    mlp_net net;
    mlp_work *w;
    double *bx, *by;
    int n;
    const int *idx;
    const double *x, *y;
} val_job;

typedef struct fit_buf {
    int *idx;
    double *bx, *by, *g, *m1, *m2, *best;
    mlp_work w;
    mlp_pool *pool;
    mlp_par par;
    mlp_mp *mp;   /* threads = 2: each layer split by units */
    int pick;     /* threads = 0 with mp: each epoch on the faster of two threads or one */
    int pooled;   /* this epoch (and its validation) on the pool */
    mlp_pick pk;  /* pick: the epochs' times and the next try of the slower way */
    mlp_net prev; /* the last fit's network, for warm_start */
    mlp_ahead *ah;
    mlp_work vw;  /* lookahead: the helper's buffers and its copy of the weights */
    double *vbx, *vby, *snap;
    val_job vj, vnow;
} fit_buf;

static void fit_buf_free(fit_buf *b)
{
    mlp_ahead_free(b->ah); /* first: its thread reads the buffers below */
    b->ah = NULL;
    free(b->idx);
    free(b->bx);
    free(b->by);
    free(b->g);
    free(b->m1);
    free(b->m2);
    free(b->best);
    mlp_work_free(&b->w);
    mlp_pool_free(b->pool);
    mlp_par_free(&b->par);
    mlp_mp_free(b->mp);
    mlp_net_free(&b->prev);
    mlp_work_free(&b->vw);
    free(b->vbx);
    free(b->vby);
    free(b->snap);
}

/* The threads a fit's caller grants it (tn_context_set_threads), or the cores. */
static long granted(tn_context *ctx)
{
    int n = tn_context_threads(ctx);
    return n > 0 ? n : sysconf(_SC_NPROCESSORS_ONLN);
}

/* Whether a fit on T threads runs its epochs' other work on a second thread (mlp_ahead.c). */
static int lookahead_on(const mlp *m, tn_context *ctx, int T)
{
    return m->lookahead && (T == 1 || m->threads <= 0) && granted(ctx) >= 2;
}

/* The threads of a fit: the option; 0: two where two are granted and the layers split by
 * units (mlp_mp.c), else one; at most one per 8 rows of a batch. */
static int fit_threads(const mlp *m, tn_context *ctx, const mlp_net *net, int bs)
{
    long T = m->threads;
    if (T <= 0)
        T = granted(ctx) >= 2 && m->precision == MLP_DOUBLE &&
                    mlp_mp_eligible(net, m->kernels == MLP_KERNELS_BLAS, bs) ? 2 : 1;
    if (T > bs / 8)
        T = bs / 8;
    if (T > MLP_POOL_MAX)
        T = MLP_POOL_MAX;
    return T < 1 ? 1 : (int)T;
}

/* Whether epoch e (and the validation after the epoch before it) runs on the pool. */
static int on_pool(const fit_buf *b, int e)
{
    return b->pool && (!b->pick || mlp_pick_two(&b->pk, e));
}

/* eval_mse with each chunk's rows shared among the fit's threads: the same sum. */
static double eval_mse_par(fit_buf *b, int n, const int *idx, const double *x, const double *y)
{
    const int dout = b->par.net->size[b->par.net->nl];
    double s = 0;
    for (int start = 0; start < n; start += b->w.cap) {
        int B = n - start < b->w.cap ? n - start : b->w.cap;
        mlp_par_rows(&b->par, b->pool, B, idx + start, x, y, b->bx, b->by, 0, 0);
        for (long i = 0; i < (long)B * dout; i++)
            s += b->par.e[i] * b->par.e[i];
    }
    return s / ((double)n * dout);
}

/* The validation loss of the weights v->net.p on v's buffers (on the lookahead's thread: its
 * copy of the weights). */
static double val_loss_own(void *arg)
{
    val_job *v = arg;
    return eval_mse(&v->net, v->w, v->n, v->idx, v->x, v->y, v->bx, v->by);
}

/* The same on the fit's thread: on the pool if this epoch's validation is pooled. */
static double val_loss_of(void *arg)
{
    val_job *v = arg;
    if (v->b->pooled)
        return eval_mse_par(v->b, v->n, v->idx, v->x, v->y);
    return val_loss_own(arg);
}

/* The fit's report from what its training loop ended with. */
static void fill_report(const mlp *m, const mlp_trained *o, tn_fit_report *report)
{
    report->epochs = o->epochs;
    report->best_epoch = o->best_epoch;
    report->train_loss = m->train_loss;
    report->val_loss = m->val_loss;
    report->final_train_loss = o->best_train;
    report->final_val_loss = o->best_val;
    report->log_likelihood = NAN;
}

static int fit_run(mlp *m, tn_context *ctx, int n, int din, int dout, const double *x,
                   const double *y, tn_rng *rng, tn_fit_report *report, fit_buf *b)
{
    int nval = (int)floor(m->validation * n + 0.5);
    if (m->validation > 0 && nval < 1)
        nval = 1;
    int ntrain = n - nval;
    if (ntrain < 1)
        return tn_error(ctx, TN_ERR_INVALID, "mlp: %d samples leave none to train on after a "
                        "validation fraction of %g", n, m->validation);
    int size[MLP_MAX_LAYERS + 1];
    int nl = m->hidden.n + 1;
    size[0] = din;
    for (int l = 0; l < m->hidden.n; l++)
        size[l + 1] = (int)m->hidden.v[l];
    size[nl] = dout;
    mlp_net *prev = &b->prev;
    *prev = m->net;
    memset(&m->net, 0, sizeof m->net);
    int warm = m->warm_start && prev->p && prev->nl == nl && prev->act == m->activation;
    for (int l = 0; warm && l <= nl; l++)
        warm = prev->size[l] == size[l];
    if (mlp_net_alloc(&m->net, nl, size, m->activation))
        return tn_error(ctx, TN_ERR_NOMEM, "mlp: no memory for the network");
    mlp_net *net = &m->net;
    const long np = net->np;
    int bs = m->batch_size < ntrain ? m->batch_size : ntrain;
    int cap = bs > 256 ? bs : 256;
    free(m->train_loss);
    free(m->val_loss);
    m->train_loss = malloc(sizeof(double) * (size_t)m->max_epochs);
    m->val_loss = malloc(sizeof(double) * (size_t)m->max_epochs);
    b->idx = malloc(sizeof(int) * (size_t)n);
    b->bx = malloc(sizeof(double) * (size_t)cap * (size_t)din);
    b->by = malloc(sizeof(double) * (size_t)cap * (size_t)dout);
    b->g = malloc(sizeof(double) * (size_t)np);
    b->m1 = calloc((size_t)np, sizeof(double));
    b->m2 = calloc((size_t)np, sizeof(double));
    b->best = malloc(sizeof(double) * (size_t)np);
    if (!m->train_loss || !m->val_loss || !b->idx || !b->bx || !b->by || !b->g || !b->m1 ||
        !b->m2 || !b->best || mlp_work_alloc(&b->w, net, cap))
        return tn_error(ctx, TN_ERR_NOMEM, "mlp: no memory for %d samples", n);
    b->w.blas = m->kernels == MLP_KERNELS_BLAS;
    int T = fit_threads(m, ctx, net, bs);
    if (T > 1 && mlp_par_eligible(net, b->w.blas, bs)) {
        if (mlp_pool_new(T, &b->pool))
            return tn_error(ctx, TN_ERR_NOMEM, "mlp: no memory for %d threads", T);
        if (b->pool && mlp_par_init(&b->par, net, &b->w, mlp_pool_threads(b->pool)))
            return tn_error(ctx, TN_ERR_NOMEM, "mlp: no memory for %d threads", T);
        if (b->pool && mlp_pool_threads(b->pool) == 2 && mlp_mp_eligible(net, b->w.blas, bs) &&
            mlp_mp_new(&b->mp, net, &b->w))
            return tn_error(ctx, TN_ERR_NOMEM, "mlp: no memory for %d threads", T);
        b->pick = b->mp && m->threads <= 0;
    }

    if (b->mp)
        tn_log(ctx, TN_LOG_INFO, "mlp: fitting on 2 threads, each layer split by its units%s",
               b->pick ? ", or on 1, epoch by epoch, whichever has been faster" : "");
    else if (b->pool)
        tn_log(ctx, TN_LOG_INFO, "mlp: fitting on %d threads, each product split by output "
               "element", mlp_pool_threads(b->pool));
    else
        tn_log(ctx, TN_LOG_INFO, "mlp: fitting on 1 thread%s", lookahead_on(m, ctx, 1) ?
               ", the validation loss and the shuffles on a second" : "");

    /* The seeded split, then the initial weights, both from the rng. */
    for (int i = 0; i < n; i++)
        b->idx[i] = i;
    mlp_shuffle(b->idx, n, rng);
    int *val = b->idx + ntrain, *train = b->idx;
    /* The initial weights are drawn in any case, so that the shuffles draw the same numbers
     * whether the fit starts warm or not. */
    mlp_net_init(net, rng);
    if (warm)
        memcpy(net->p, prev->p, sizeof(double) * (size_t)np);
    memcpy(b->best, net->p, sizeof(double) * (size_t)np);
    mlp_trained o;
    if (m->precision == MLP_SINGLE) {
        mlp_recipe r = { m->learning_rate, m->beta1, m->beta2, m->epsilon,
                         m->batch_size, m->patience, m->max_epochs, lookahead_on(m, ctx, 1) };
        int rc = mlp_train_single(net, &r, ctx, ntrain, nval, train, val, x, y, rng,
                                  m->train_loss, m->val_loss, &o);
        if (rc)
            return rc;
        fill_report(m, &o, report);
        return 0;
    }

    mlp_stop st;
    mlp_stop_init(&st);
    const size_t bytes = sizeof(double) * (size_t)np;
    /* lookahead: the validation loss on a copy of the weights and buffers of its own (with
     * threads = 0 on two threads, for the epochs run on one) */
    int async = lookahead_on(m, ctx, T) && (!b->pool || b->pick);
    val_job vj = { b, *net, &b->w, b->bx, b->by, nval, val, x, y };
    val_job now = vj; /* an epoch settled at once: the live weights, on the pool */
    if (async) {
        b->snap = malloc(bytes);
        b->vbx = malloc(sizeof(double) * (size_t)cap * (size_t)din);
        b->vby = malloc(sizeof(double) * (size_t)cap * (size_t)dout);
        if (!b->snap || !b->vbx || !b->vby || mlp_work_alloc(&b->vw, net, cap))
            return tn_error(ctx, TN_ERR_NOMEM, "mlp: no memory for the fit's lookahead");
        b->vw.blas = b->w.blas;
        vj.net.p = b->snap;
        vj.w = &b->vw;
        vj.bx = b->vbx;
        vj.by = b->vby;
    }
    b->vj = vj;
    b->vnow = now;
    mlp_ahead_cfg ac = { async, ntrain, train, rng, m->max_epochs,
                         async ? val_loss_own : val_loss_of, &b->vj, val_loss_of, &b->vnow,
                         net->p, b->snap, b->best, bytes, &st, nval > 0, m->patience,
                         m->learning_rate, m->train_loss, m->val_loss };
    if (mlp_ahead_new(&b->ah, &ac))
        return tn_error(ctx, TN_ERR_NOMEM, "mlp: no memory for the fit's lookahead");
    int epoch = 0, epochs = m->max_epochs;
    if (b->pick)
        mlp_pick_start(&b->pk, m->pick_row_sec, m->pick_gap, ntrain);
    long t = 0;
    const mlp_adam base = { m->learning_rate, m->beta1, m->beta2, m->epsilon, 0, 0 };
    for (epoch = 0; epoch < m->max_epochs; epoch++) {
        if (tn_interrupted())
            return tn_error(ctx, TN_ERR_INTERRUPTED, "mlp: fit interrupted at epoch %d", epoch);
        const int *order = mlp_ahead_order(b->ah, epoch);
        double sum = 0;
        b->pooled = on_pool(b, epoch);
        const double t0 = tn_now();
        if (b->mp && b->pooled) {
            sum = mlp_mp_epoch(b->mp, b->pool, ntrain, bs, order, x, y, b->g, b->m1, b->m2,
                               &base, &t);
        }
        for (int start = 0; !(b->mp && b->pooled) && start < ntrain; start += bs) {
            int B = ntrain - start < bs ? ntrain - start : bs;
            if (b->pooled) {
                const double scale = 2.0 / ((double)B * dout);
                mlp_par_rows(&b->par, b->pool, B, order + start, x, y, b->bx, b->by, 1, scale);
                for (long i = 0; i < (long)B * dout; i++)
                    sum += b->par.e[i] * b->par.e[i];
                const mlp_adam ad = mlp_adam_at(&base, ++t);
                mlp_par_update(&b->par, b->pool, b->g, b->m1, b->m2, &ad);
                continue;
            }
            const mlp_adam ad = mlp_adam_at(&base, ++t);
            sum = mlp_step(net, &b->w, B, order + start, x, y, b->bx, b->by, b->g, b->m1, b->m2,
                           &ad, sum);
        }
        if (b->pick)
            mlp_pick_timed(&b->pk, epoch, b->pooled, tn_now() - t0);
        /* the validation on the pool if the next epoch is on it (settled at once), else on
         * the lookahead's thread or this one */
        int next = on_pool(b, epoch + 1);
        b->pooled = next;
        int go = mlp_ahead_epoch(b->ah, ctx, epoch, sum / ((double)ntrain * dout), next,
                                 &epochs);
        if (go < 0)
            return go;
        if (go)
            break;
    }
    int rc = mlp_ahead_finish(b->ah, ctx);
    if (rc)
        return rc;
    if (b->pick)
        mlp_pick_keep(&b->pk, ntrain, m->pick_row_sec, &m->pick_gap);
    if (nval > 0)
        memcpy(net->p, b->best, bytes);
    o.epochs = epochs;
    o.best_epoch = st.best_epoch;
    o.best_val = nval > 0 ? st.best : NAN;
    o.best_train = st.best_train;
    fill_report(m, &o, report);
    return 0;
}

static int mlp_fit(void *self, tn_context *ctx, int n, int din, int dout, const double *x,
                   const double *y, tn_rng *rng, tn_fit_report *report)
{
    mlp *m = self;
    fit_buf b;
    memset(&b, 0, sizeof b);
    /* One OpenBLAS thread: small products gain nothing from threads, and the fit must not
     * depend on their number (blas_one.h: the caller's setting is restored). */
    tn_blas_one_begin();
    int rc = fit_run(m, ctx, n, din, dout, x, y, rng, report, &b);
    tn_blas_one_end();
    fit_buf_free(&b);
    if (rc)
        mlp_net_free(&m->net);
    return rc;
}

#define MLP_CHUNK 128 /* rows per pass: small buffers stay in cache and on the heap */

/* Predicts the chunks first, first + step, ... of n points (chunks of cap rows, the same
 * whatever the number of threads, so that the results are too). */
typedef struct pred_job {
    const mlp_net *net;
    int blas;
    int n, cap, first, step;
    const double *x;
    double *mean, *grad;
    int rc;
} pred_job;

static void *predict_chunks(void *arg) {
    pred_job *j = arg;
    const mlp_net *net = j->net;
    const int din = net->size[0], dout = net->size[net->nl];
    mlp_work w;
    double *dx = j->grad ? malloc(sizeof(double) * (size_t)j->cap * (size_t)din) : NULL;
    if (mlp_work_alloc(&w, net, j->cap) || (j->grad && !dx)) {
        free(dx);
        j->rc = TN_ERR_NOMEM;
        return NULL;
    }
    w.blas = j->blas;
    for (int start = j->first * j->cap; start < j->n; start += j->step * j->cap) {
        int B = j->n - start < j->cap ? j->n - start : j->cap;
        const double *bx = j->x + (long)start * din;
        mlp_forward(net, &w, B, bx);
        memcpy(j->mean + (long)start * dout, w.a[net->nl], sizeof(double) * (size_t)B * dout);
        if (!j->grad)
            continue;
        for (int o = 0; o < dout; o++) {
            memset(w.d0, 0, sizeof(double) * (size_t)B * dout);
            for (int i = 0; i < B; i++)
                w.d0[(long)i * dout + o] = 1.0;
            mlp_backward(net, &w, B, bx, NULL, dx);
            for (int i = 0; i < B; i++)
                memcpy(j->grad + (((long)start + i) * dout + o) * din, dx + (long)i * din,
                       sizeof(double) * (size_t)din);
        }
    }
    mlp_work_free(&w);
    free(dx);
    return NULL;
}

#define MLP_MAX_THREADS 16

static int mlp_predict(const void *self, tn_context *ctx, int n, const double *x, double *mean,
                       double *var, double *grad)
{
    const mlp *m = self;
    const mlp_net *net = &m->net;
    if (!net->p)
        return tn_error(ctx, TN_ERR_INVALID, "mlp: predict before fit");
    if (var)
        return TN_ERR_UNSUPPORTED;
    int cap = n < MLP_CHUNK ? n : MLP_CHUNK;
    /* Large batches (a sweep, a benchmark) are shared among the cores, chunk by chunk; the
     * optimizer's populations are too small to be worth a thread. */
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    int nchunks = cap ? (n + cap - 1) / cap : 0;
    int T = nchunks >= 8 && cores > 1 ? (int)(cores < MLP_MAX_THREADS ? cores : MLP_MAX_THREADS) : 1;
    if (T > nchunks / 4) T = nchunks / 4 > 1 ? nchunks / 4 : 1;
    pred_job jobs[MLP_MAX_THREADS];
    pthread_t th[MLP_MAX_THREADS];
    int started[MLP_MAX_THREADS] = { 0 };
    for (int t = 0; t < T; t++) {
        pred_job jb = { net, m->kernels == MLP_KERNELS_BLAS, n, cap, t, T, x, mean, grad, 0 };
        jobs[t] = jb;
    }
    /* The chunks are small products: OpenBLAS's own threads would only fight these. */
    tn_blas_one_begin();
    for (int t = 1; t < T; t++) started[t] = pthread_create(&th[t], NULL, predict_chunks, &jobs[t]) == 0;
    predict_chunks(&jobs[0]);
    int rc = jobs[0].rc;
    for (int t = 1; t < T; t++) {
        if (started[t]) pthread_join(th[t], NULL);
        else predict_chunks(&jobs[t]);
        if (!rc) rc = jobs[t].rc;
    }
    tn_blas_one_end();
    if (rc) return tn_error(ctx, rc, "mlp: no memory to predict %d points", n);
    return 0;
}

static int mlp_save(const void *self, tn_context *ctx, FILE *f)
{
    const mlp *m = self;
    if (!m->net.p)
        return tn_error(ctx, TN_ERR_INVALID, "mlp: save before fit");
    return mlp_net_save(&m->net, ctx, f);
}

static int mlp_load(void *self, tn_context *ctx, FILE *f)
{
    mlp *m = self;
    return mlp_net_load(&m->net, ctx, f);
}

static int mlp_dims(const void *self, int *din, int *dout)
{
    const mlp *m = self;
    if (!m->net.p)
        return TN_ERR_INVALID;
    *din = m->net.size[0];
    *dout = m->net.size[m->net.nl];
    return 0;
}

/* The options' combinations: the float fit has its own kernels and one thread. */
static int mlp_init(void *state, tn_context *ctx)
{
    const mlp *m = state;
    if (m->precision == MLP_SINGLE && m->kernels == MLP_KERNELS_BLAS)
        return tn_error(ctx, TN_ERR_INVALID, "mlp: precision = single has kernels of its own; "
                        "kernels = blas applies to precision = double");
    if (m->precision == MLP_SINGLE && m->threads > 1)
        return tn_error(ctx, TN_ERR_INVALID, "mlp: precision = single fits on one thread; "
                        "threads = %d applies to precision = double", m->threads);
    return 0;
}

static const tn_surrogate_ops mlp_ops = {
    .struct_size = sizeof(tn_surrogate_ops),
    .fit = mlp_fit,
    .predict = mlp_predict,
    .save = mlp_save,
    .load = mlp_load,
    .dims = mlp_dims,
};

static const tn_plugin_desc mlp_desc = {
    TN_PLUGIN_DESC_HEAD,
    .kind = TN_KIND_SURROGATE,
    .name = "mlp",
    .version = "1.0.0",
    .summary = "multi-layer perceptron (Adam, MSE, early stopping); means and input gradients",
    .options = mlp_options,
    .state_size = sizeof(mlp),
    .init = mlp_init,
    .fini = mlp_fini,
    .ops = &mlp_ops,
};

TN_PLUGIN_DEFINE(&mlp_desc);
