/* mlp: a training epoch on two threads that split each layer by its units (threads = 2), with
 * the bits of one thread. Every sum is one thread's whole sum in one thread's order, but for
 * the output layer's, which the first thread starts over its units of the last hidden layer
 * and the second continues from its partial sums (mlp_gemm_from). So that little crosses
 * between the cores (on a virtual machine a cache line takes a quarter of a microsecond), the
 * weights stay with the thread that updates them:
 *  - each hidden layer's units, weights, biases, deltas and Adam moments are split in two; a
 *    layer's activations are gathered whole from both halves for the layer above, its deltas
 *    for the layer below;
 *  - the weights between hidden layers are kept in two copies by the batch's parity, so that
 *    one thread's Adam update does not wait for the other to have read its rows;
 *  - the output layer's weights are split by their input columns, its bias and loss are the
 *    second thread's.
 * A batch of two hidden layers has four handovers: layer 1's activations, the output's
 * partial sums, its deltas, and layer 2's deltas. A batch of an odd number of rows (whose last
 * row the one-thread products leave to CBLAS) runs on the first thread alone. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "mlp.h"

typedef struct mp_count {
    _Alignas(64) atomic_long v;
    char pad[64 - sizeof(atomic_long)];
} mp_count;

struct mlp_mp {
    const mlp_net *net;
    mlp_work *w; /* the one-thread step's buffers (odd batches) */
    int lo[2][MLP_MAX_LAYERS + 1], n[2][MLP_MAX_LAYERS + 1]; /* each thread's units */
    double *bx[2], *by[2], *wt[2], *out[2], *dout[2], *dfull[2];
    double *zo[2][MLP_MAX_LAYERS + 1], *ao[2][MLP_MAX_LAYERS + 1], *dz[2][MLP_MAX_LAYERS + 1];
    double *fo[2][MLP_MAX_LAYERS + 1]; /* the activations' derivative factors, own units */
    double *full[2][MLP_MAX_LAYERS + 1]; /* a hidden layer's activations, gathered whole */
    double *wb[MLP_MAX_LAYERS + 1][2];   /* layers 2 .. nl-1: the weights of even, odd batches */
    mp_count cnt[2];
    long seen[2];
    int q[2];                            /* each thread's parity of the batch */
    /* the epoch's arguments */
    int ntrain, bs;
    const int *order;
    const double *x, *y;
    double *g, *m1, *m2;
    mlp_adam base; /* Adam's constants (its bias corrections per step) */
    long t;
    double sum;
};

int mlp_mp_eligible(const mlp_net *net, int blas, int bs)
{
    if (blas || bs > MLP_GEMM_MAX_K || net->nl < 3)
        return 0;
    for (int l = 0; l <= net->nl; l++)
        if (net->size[l] > MLP_GEMM_MAX_K || (l > 0 && net->size[l] % 2))
            return 0;
    return 1;
}

static double *dbl(size_t n)
{
    return malloc(sizeof(double) * (n ? n : 1));
}

int mlp_mp_new(mlp_mp **out, const mlp_net *net, mlp_work *w)
{
    mlp_mp *s = calloc(1, sizeof *s);
    *out = s;
    if (!s)
        return TN_ERR_NOMEM;
    s->net = net;
    s->w = w;
    const int nl = net->nl, cap = w->cap;
    size_t widest = 0;
    for (int l = 0; l <= nl; l++)
        if ((size_t)net->size[l] > widest)
            widest = (size_t)net->size[l];
    int bad = 0;
    for (int t = 0; t < 2; t++) {
        for (int l = 1; l < nl; l++) {
            int m = net->size[l], h = m / 2;
            s->lo[t][l] = t ? h : 0;
            s->n[t][l] = t ? m - h : h;
            size_t own = (size_t)cap * (size_t)s->n[t][l];
            s->zo[t][l] = dbl(own);
            s->ao[t][l] = dbl(own);
            bad |= !s->zo[t][l] || !s->ao[t][l];
            if (l < nl - 1) {
                s->full[t][l] = dbl((size_t)cap * (size_t)m);
                bad |= !s->full[t][l];
            }
            s->dz[t][l] = dbl(own);
            s->fo[t][l] = dbl(own);
            bad |= !s->dz[t][l] || !s->fo[t][l];
        }
        s->bx[t] = dbl((size_t)cap * (size_t)net->size[0]);
        s->by[t] = dbl((size_t)cap * (size_t)net->size[nl]);
        s->wt[t] = dbl(widest * widest);
        s->out[t] = dbl((size_t)cap * (size_t)net->size[nl]);
        s->dout[t] = dbl((size_t)cap * (size_t)net->size[nl]);
        s->dfull[t] = dbl((size_t)cap * widest);
        bad |= !s->bx[t] || !s->by[t] || !s->wt[t] || !s->out[t] ||
               !s->dout[t] || !s->dfull[t];
        atomic_init(&s->cnt[t].v, 0);
    }
    for (int l = 2; l < nl; l++)
        for (int q = 0; q < 2; q++) {
            s->wb[l][q] = dbl((size_t)net->size[l] * (size_t)net->size[l - 1]);
            bad |= !s->wb[l][q];
        }
    return bad ? TN_ERR_NOMEM : 0;
}

void mlp_mp_free(mlp_mp *s)
{
    if (!s)
        return;
    for (int t = 0; t < 2; t++) {
        for (int l = 0; l <= MLP_MAX_LAYERS; l++) {
            free(s->zo[t][l]);
            free(s->ao[t][l]);
            free(s->dz[t][l]);
            free(s->fo[t][l]);
            free(s->full[t][l]);
        }
        free(s->bx[t]);
        free(s->by[t]);
        free(s->wt[t]);
        free(s->out[t]);
        free(s->dout[t]);
        free(s->dfull[t]);
    }
    for (int l = 0; l <= MLP_MAX_LAYERS; l++) {
        free(s->wb[l][0]);
        free(s->wb[l][1]);
    }
    free(s);
}

static inline void relax(long *spins)
{
    /* a partner that lost its core (more threads than cores) is let back on */
    if (++*spins % 4096 == 0)
        sched_yield();
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
    __builtin_ia32_pause();
#endif
}

/* Thread t has reached its next handover point. */
static inline void post(mlp_mp *s, int t)
{
    atomic_store_explicit(&s->cnt[t].v, ++s->seen[t], memory_order_release);
}

/* Thread t waits for the other to reach the point t last posted. */
static inline void wait_other(mlp_mp *s, int t)
{
    long spins = 0;
    while (atomic_load_explicit(&s->cnt[1 - t].v, memory_order_acquire) < s->seen[t])
        relax(&spins);
}

static inline void barrier(mlp_mp *s, int t)
{
    post(s, t);
    wait_other(s, t);
}

/* full (B x m) = the two threads' halves of a layer (B x n[t] each, at columns lo[t]). */
static void gather_halves(const mlp_mp *s, int l, int B, double *const *part, double *full)
{
    const int m = s->net->size[l];
    for (int i = 0; i < B; i++)
        for (int t = 0; t < 2; t++)
            memcpy(full + (long)i * m + s->lo[t][l], part[t] + (long)i * s->n[t][l],
                   sizeof(double) * (size_t)s->n[t][l]);
}

/* Thread t's derivative factors of every hidden layer's units (work for a wait). */
static void factors(mlp_mp *s, int t, int B)
{
    for (int l = 1; l < s->net->nl; l++)
        mlp_activate_factor(s->net->act, (long)B * s->n[t][l], s->zo[t][l], s->ao[t][l],
                            s->fo[t][l]);
}

/* One batch of B (even) rows idx on thread t. */
static void batch(mlp_mp *s, int t, int B, const int *idx, double scale, const mlp_adam *ad)
{
    const mlp_net *net = s->net;
    const int nl = net->nl, din = net->size[0], dout = net->size[nl], act = net->act;
    double *p = net->p, *g = s->g;
    const int q = s->q[t];
    mlp_gather(B, idx, din, dout, s->x, s->y, s->bx[t], s->by[t]);
    /* the hidden layers, this thread's units, from the whole of the layer below */
    const double *in = s->bx[t];
    for (int l = 1; l < nl; l++) {
        const int k = net->size[l - 1], lo = s->lo[t][l], n = s->n[t][l];
        const double *W = l == 1 ? p + net->woff[1] : s->wb[l][q];
        mlp_transpose(n, k, W + (long)lo * k, s->wt[t]);
        mlp_gemm(B, n, k, in, k, 1, s->wt[t], n, s->zo[t][l], n, 0);
        mlp_bias_activate(act, 0, B, n, p + net->boff[l] + lo, s->zo[t][l], s->ao[t][l]);
        if (l < nl - 1) {
            barrier(s, t);
            double *part[2] = { s->ao[0][l], s->ao[1][l] };
            gather_halves(s, l, B, part, s->full[t][l]);
            in = s->full[t][l];
        }
    }
    /* the output layer: thread 0's part of each sum, then thread 1's, its bias and the loss */
    const int kh = net->size[nl - 1], klo = s->lo[t][nl - 1], kn = s->n[t][nl - 1];
    double *Wo = p + net->woff[nl];
    for (int c = 0; c < kn; c++)
        for (int o = 0; o < dout; o++)
            s->wt[t][(long)c * dout + o] = Wo[(long)o * kh + klo + c];
    const double *ah = s->ao[t][nl - 1];
    if (t == 0) {
        memset(s->out[0], 0, sizeof(double) * (size_t)B * dout);
        mlp_gemm_from(B, dout, kn, ah, kn, 1, s->wt[0], dout, s->out[0], s->out[0], dout, 0);
        post(s, 0);
        post(s, 0);
        factors(s, 0, B);
        wait_other(s, 0);
        memcpy(s->dout[0], s->dout[1], sizeof(double) * (size_t)B * dout);
    } else {
        post(s, 1);
        factors(s, 1, B);
        wait_other(s, 1);
        mlp_gemm_from(B, dout, kn, ah, kn, 1, s->wt[1], dout, s->out[0], s->out[1], dout, 1);
        mlp_bias_activate(act, 0, B, dout, p + net->boff[nl], s->out[1], NULL);
        double sum = s->sum;
        for (long i = 0; i < (long)B * dout; i++) {
            double e = s->out[1][i] - s->by[1][i];
            sum += e * e;
            s->dout[1][i] = scale * e;
        }
        s->sum = sum;
        post(s, 1);
    }
    /* back through the output layer: its weights' columns of this thread's units */
    double *gw = g + net->woff[nl];
    for (int o = 0; o < dout; o++)
        memset(gw + (long)o * kh + klo, 0, sizeof(double) * (size_t)kn);
    mlp_gemm(dout, kn, B, s->dout[t], 1, dout, ah, kn, gw + klo, kh, 1);
    if (t == 1) {
        memset(g + net->boff[nl], 0, sizeof(double) * (size_t)dout);
        mlp_bias_grad_cols(B, dout, 0, dout, s->dout[1], g + net->boff[nl]);
    }
    mlp_gemm(B, kn, dout, s->dout[t], dout, 1, Wo + klo, kh, s->dz[t][nl - 1], kn, 0);
    mlp_activate_apply(act, (long)B * kn, s->fo[t][nl - 1], s->dz[t][nl - 1]);
    /* the hidden layers: their weights' rows of this thread's units, and the deltas below */
    for (int l = nl - 1; l >= 1; l--) {
        const int m = net->size[l], k = net->size[l - 1], lo = s->lo[t][l], n = s->n[t][l];
        const double *lin = l == 1 ? s->bx[t] : s->full[t][l - 1];
        double *gl = g + net->woff[l] + (long)lo * k, *gb = g + net->boff[l] + lo;
        memset(gl, 0, sizeof(double) * (size_t)n * k);
        mlp_gemm(n, k, B, s->dz[t][l], 1, n, lin, k, gl, k, 1);
        memset(gb, 0, sizeof(double) * (size_t)n);
        mlp_bias_grad_cols(B, n, 0, n, s->dz[t][l], gb);
        if (l == 1)
            break;
        barrier(s, t); /* both halves of the deltas */
        double *part[2] = { s->dz[0][l], s->dz[1][l] };
        gather_halves(s, l, B, part, s->dfull[t]);
        const int blo = s->lo[t][l - 1], bn = s->n[t][l - 1];
        double *d = s->dz[t][l - 1];
        mlp_gemm(B, bn, m, s->dfull[t], m, 1, s->wb[l][q] + blo, k, d, bn, 0);
        mlp_activate_apply(act, (long)B * bn, s->fo[t][l - 1], d);
    }
    /* Adam: this thread's units of the hidden layers (above the first, the weights into the
     * other batch parity's copy: the other thread may still read this one for its deltas),
     * its columns of the output */
    for (int l = 1; l < nl; l++) {
        const int k = net->size[l - 1], lo = s->lo[t][l], n = s->n[t][l];
        const long off = net->woff[l] + (long)lo * k, boff = net->boff[l] + lo;
        const double *from = l == 1 ? p + off : s->wb[l][q] + (long)lo * k;
        double *to = l == 1 ? p + off : s->wb[l][!q] + (long)lo * k;
        mlp_adam_step_to((long)n * k, g + off, s->m1 + off, s->m2 + off, from, to, ad);
        mlp_adam_step(n, g + boff, s->m1 + boff, s->m2 + boff, p + boff, ad);
    }
    for (int o = 0; o < dout; o++) {
        const long off = net->woff[nl] + (long)o * kh + klo;
        mlp_adam_step(kn, g + off, s->m1 + off, s->m2 + off, p + off, ad);
    }
    if (t == 1) {
        const long off = net->boff[nl];
        mlp_adam_step(dout, g + off, s->m1 + off, s->m2 + off, p + off, ad);
    }
    s->q[t] = !q;
}

static void epoch_task(void *arg, int t, int T)
{
    mlp_mp *s = arg;
    (void)T;
    const mlp_net *net = s->net;
    const int nl = net->nl, dout = net->size[nl];
    /* the epoch starts from the network's parameters (and moments) */
    s->q[t] = 0;
    if (t == 0)
        for (int l = 2; l < nl; l++)
            memcpy(s->wb[l][0], net->p + net->woff[l],
                   sizeof(double) * (size_t)net->size[l] * net->size[l - 1]);
    barrier(s, t);
    long step = s->t;
    for (int start = 0; start < s->ntrain; start += s->bs) {
        int B = s->ntrain - start < s->bs ? s->ntrain - start : s->bs;
        step++;
        const mlp_adam ad = mlp_adam_at(&s->base, step);
        const double scale = 2.0 / ((double)B * dout);
        if (B % 2) { /* the last batch: the whole network on thread 0 */
            barrier(s, t);
            if (t == 0) {
                for (int l = 2; l < nl; l++)
                    memcpy(net->p + net->woff[l], s->wb[l][s->q[0]],
                           sizeof(double) * (size_t)net->size[l] * net->size[l - 1]);
                s->sum = mlp_step(net, s->w, B, s->order + start, s->x, s->y, s->bx[0],
                                  s->by[0], s->g, s->m1, s->m2, &ad, s->sum);
            }
            return;
        }
        batch(s, t, B, s->order + start, scale, &ad);
    }
    /* the epoch's last weights back into the network */
    barrier(s, t);
    if (t == 0)
        for (int l = 2; l < nl; l++)
            memcpy(net->p + net->woff[l], s->wb[l][s->q[0]],
                   sizeof(double) * (size_t)net->size[l] * net->size[l - 1]);
}

double mlp_mp_epoch(mlp_mp *s, mlp_pool *pool, int ntrain, int bs, const int *order,
                    const double *x, const double *y, double *g, double *m1, double *m2,
                    const mlp_adam *base, long *t)
{
    s->ntrain = ntrain;
    s->bs = bs;
    s->order = order;
    s->x = x;
    s->y = y;
    s->g = g;
    s->m1 = m1;
    s->m2 = m2;
    s->base = *base;
    s->t = *t;
    s->sum = 0;
    mlp_pool_run(pool, epoch_task, s);
    *t += (ntrain + bs - 1) / bs;
    return s->sum;
}
