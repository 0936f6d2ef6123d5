/* mlp: the paper's recipe in float32 arithmetic ([surrogate.mlp] precision = single). The
 * same split, shuffles and initial weights as the double fit (the same draws from the rng, the
 * weights rounded to float), the same Adam and early stopping, through the kernels of
 * mlp_single_kern.c; the element-wise loops vectorised by the compiler, the loss sums taken in
 * double. The kept weights are handed back as doubles (each a float's exact value), so that
 * prediction, the model file and warm starts are the double network's. One thread; the results
 * are not those of the double fit, and depend only on the data, the options and the seed on a
 * given processor and libm. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mlp.h"

/* The element-wise loops in AVX-512 or AVX2 too, chosen at load time. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define WIDE __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define WIDE
#endif

/* ---- the network in float ---- */

typedef struct snet {
    const mlp_net *lay; /* the layout (sizes, offsets) */
    int cap;
    float *p, *g, *m1, *m2, *best;
    float *z[MLP_MAX_LAYERS + 1], *a[MLP_MAX_LAYERS + 1];
    float *d0, *d1, *ts, *wt, *bx, *by;
} snet;

static void snet_free(snet *s)
{
    free(s->p);
    free(s->g);
    free(s->m1);
    free(s->m2);
    free(s->best);
    for (int l = 1; l <= MLP_MAX_LAYERS; l++) {
        free(s->z[l]);
        free(s->a[l]);
    }
    free(s->d0);
    free(s->d1);
    free(s->ts);
    free(s->wt);
    free(s->bx);
    free(s->by);
    memset(s, 0, sizeof *s);
}

static float *fl(size_t n)
{
    return malloc(sizeof(float) * (n ? n : 1));
}

static int snet_alloc(snet *s, const mlp_net *lay, int cap)
{
    memset(s, 0, sizeof *s);
    s->lay = lay;
    s->cap = cap;
    size_t np = (size_t)lay->np, widest = 0;
    for (int l = 0; l <= lay->nl; l++)
        if ((size_t)lay->size[l] > widest)
            widest = (size_t)lay->size[l];
    s->p = fl(np);
    s->g = fl(np);
    s->m1 = calloc(np, sizeof(float));
    s->m2 = calloc(np, sizeof(float));
    s->best = fl(np);
    int bad = !s->p || !s->g || !s->m1 || !s->m2 || !s->best;
    for (int l = 1; l <= lay->nl && !bad; l++) {
        s->z[l] = fl((size_t)cap * (size_t)lay->size[l]);
        s->a[l] = fl((size_t)cap * (size_t)lay->size[l]);
        bad = !s->z[l] || !s->a[l];
    }
    s->d0 = fl((size_t)cap * widest);
    s->d1 = fl((size_t)cap * widest);
    s->wt = fl(widest * widest);
    s->bx = fl((size_t)cap * (size_t)lay->size[0]);
    s->by = fl((size_t)cap * (size_t)lay->size[lay->nl]);
    s->ts = fl((size_t)cap * widest);
    if (bad || !s->d0 || !s->d1 || !s->ts || !s->wt || !s->bx || !s->by) {
        snet_free(s);
        return TN_ERR_NOMEM;
    }
    return 0;
}

WIDE static void gather(const snet *s, int B, const int *idx, const double *x, const double *y)
{
    const int din = s->lay->size[0], dout = s->lay->size[s->lay->nl];
    for (int i = 0; i < B; i++) {
        for (int d = 0; d < din; d++)
            s->bx[(long)i * din + d] = (float)x[(long)idx[i] * din + d];
        for (int d = 0; d < dout; d++)
            s->by[(long)i * dout + d] = (float)y[(long)idx[i] * dout + d];
    }
}

/* a = act(z + b) for B rows of m (a NULL: z += b only, the linear output layer). */
WIDE static void bias_act(int act, int B, int m, const float *b, float *z, float *a)
{
    for (int i = 0; i < B; i++)
        for (int j = 0; j < m; j++)
            z[(long)i * m + j] += b[j];
    if (!a)
        return;
    const long n = (long)B * m;
    switch (act) {
    case MLP_RELU:
        for (long i = 0; i < n; i++)
            a[i] = z[i] > 0 ? z[i] : 0.0f;
        break;
    case MLP_SILU:
        for (long i = 0; i < n; i++)
            a[i] = -z[i];
        mlp_vexpf(n, a, a);
        for (long i = 0; i < n; i++)
            a[i] = z[i] / (1.0f + a[i]);
        break;
    default:
        mlp_vtanhf(n, z, a);
        break;
    }
}

/* d *= act'(z) (a = act(z); t: n floats of scratch for silu). */
WIDE static void act_grad(int act, long n, const float *z, const float *a, float *d, float *t)
{
    switch (act) {
    case MLP_RELU:
        for (long i = 0; i < n; i++)
            if (!(z[i] > 0))
                d[i] = 0.0f;
        break;
    case MLP_SILU:
        for (long i = 0; i < n; i++)
            t[i] = -z[i];
        mlp_vexpf(n, t, t);
        for (long i = 0; i < n; i++) {
            float sg = 1.0f / (1.0f + t[i]);
            d[i] *= sg * (1.0f + z[i] * (1.0f - sg));
        }
        break;
    default:
        for (long i = 0; i < n; i++)
            d[i] *= 1.0f - a[i] * a[i];
        break;
    }
}



/* db = the column sums of dz (B x m), row after row. */
WIDE static void col_sums(int B, int m, const float *dz, float *db)
{
    for (int j = 0; j < m; j++)
        db[j] = 0.0f;
    for (int i = 0; i < B; i++)
        for (int j = 0; j < m; j++)
            db[j] += dz[(long)i * m + j];
}

/* The forward pass of the B rows in s->bx; the output is s->z[nl]. */
static void forward(snet *s, int B)
{
    const mlp_net *L = s->lay;
    const float *in = s->bx;
    for (int l = 1; l <= L->nl; l++) {
        const int m = L->size[l], k = L->size[l - 1];
        mlp_stranspose(m, k, s->p + L->woff[l], s->wt);
        mlp_sgemm(B, m, k, in, k, 1, s->wt, m, s->z[l], m, 0);
        bias_act(L->act, B, m, s->p + L->boff[l], s->z[l], l < L->nl ? s->a[l] : NULL);
        in = s->a[l];
    }
}

/* The gradient of the batch (the output deltas in s->d0) into s->g. */
static void backward(snet *s, int B)
{
    const mlp_net *L = s->lay;
    float *dz = s->d0, *da = s->d1;
    for (int l = L->nl; l >= 1; l--) {
        const int m = L->size[l], k = L->size[l - 1];
        const float *in = l > 1 ? s->a[l - 1] : s->bx;
        float *gw = s->g + L->woff[l], *gb = s->g + L->boff[l];
        if (k < 16 && m >= 16) {
            /* a narrow input (the first layer's few variables): g^T (k x m) = in^T dz, whole
             * vectors of units rather than a few lanes of inputs */
            mlp_sgemm(k, m, B, in, 1, k, dz, m, s->wt, m, 0);
            mlp_stranspose(k, m, s->wt, gw);
        } else {
            mlp_sgemm(m, k, B, dz, 1, m, in, k, gw, k, 0);
        }
        col_sums(B, m, dz, gb);
        if (l == 1)
            break;
        mlp_sgemm(B, k, m, dz, m, 1, s->p + L->woff[l], k, da, k, 0);
        act_grad(L->act, (long)B * k, s->z[l - 1], s->a[l - 1], da, s->ts);
        float *tmp = dz;
        dz = da;
        da = tmp;
    }
}

/* d = scale (out - y) for n outputs; returns the sum of (out - y)^2 in double. */
WIDE static double out_deltas(long n, const float *out, const float *y, float scale, float *d)
{
    double sum = 0;
    for (long i = 0; i < n; i++) {
        float e = out[i] - y[i];
        sum += (double)e * e;
        d[i] = scale * e;
    }
    return sum;
}

/* One Adam update of np parameters in float (the double fit's formula). */
WIDE static void adam_step(long np, const float *g, float *m1, float *m2, float *p, float lr,
                           float b1, float b2, float eps, float c1, float c2)
{
    for (long k = 0; k < np; k++) {
        float gk = g[k];
        m1[k] = b1 * m1[k] + (1.0f - b1) * gk;
        m2[k] = b2 * m2[k] + (1.0f - b2) * gk * gk;
        p[k] -= lr * (m1[k] * c1) / (sqrtf(m2[k] * c2) + eps);
    }
}

/* The mean squared error over rows idx[0..n) in chunks of cap, summed in double. */
static double mse(snet *s, int n, const int *idx, const double *x, const double *y)
{
    const int dout = s->lay->size[s->lay->nl];
    double sum = 0;
    for (int start = 0; start < n; start += s->cap) {
        int B = n - start < s->cap ? n - start : s->cap;
        gather(s, B, idx + start, x, y);
        forward(s, B);
        const float *out = s->z[s->lay->nl];
        for (long i = 0; i < (long)B * dout; i++) {
            double e = (double)out[i] - (double)s->by[i];
            sum += e * e;
        }
    }
    return sum / ((double)n * dout);
}

/* The validation loss of net's weights (mlp_ahead.c's callback). */
typedef struct val_job {
    snet *net;
    int n;
    const int *idx;
    const double *x, *y;
} val_job;

static double val_loss_of(void *arg)
{
    val_job *j = arg;
    return mse(j->net, j->n, j->idx, j->x, j->y);
}

int mlp_train_single(mlp_net *net, const mlp_recipe *r, tn_context *ctx, int ntrain, int nval,
                     int *train, const int *val, const double *x, const double *y, tn_rng *rng,
                     double *train_loss, double *val_loss, mlp_trained *out)
{
    const int nl = net->nl, dout = net->size[nl];
    const long np = net->np;
    int bs = r->batch_size < ntrain ? r->batch_size : ntrain;
    snet s;
    if (snet_alloc(&s, net, bs > 256 ? bs : 256))
        return tn_error(ctx, TN_ERR_NOMEM, "mlp: no memory for a float fit of %d samples",
                        ntrain + nval);
    for (long k = 0; k < np; k++)
        s.p[k] = (float)net->p[k];
    memcpy(s.best, s.p, sizeof(float) * (size_t)np);
    mlp_stop st;
    mlp_stop_init(&st);
    /* lookahead: the validation loss on a network of its own, whose weights are the copy */
    snet v;
    memset(&v, 0, sizeof v);
    int async = r->lookahead;
    if (async && snet_alloc(&v, net, s.cap)) {
        snet_free(&s);
        return tn_error(ctx, TN_ERR_NOMEM, "mlp: no memory for the fit's lookahead");
    }
    val_job vj = { async ? &v : &s, nval, val, x, y };
    mlp_ahead_cfg ac = { async, ntrain, train, rng, r->max_epochs, val_loss_of, &vj, NULL, NULL,
                         s.p, v.p, s.best, sizeof(float) * (size_t)np, &st, nval > 0,
                         r->patience, r->learning_rate, train_loss, val_loss };
    mlp_ahead *ah;
    int rc = mlp_ahead_new(&ah, &ac) ? tn_error(ctx, TN_ERR_NOMEM, "mlp: no memory for the "
                                                "fit's lookahead") : 0;
    int epoch = 0, epochs = r->max_epochs;
    long t = 0;
    for (epoch = 0; !rc && epoch < r->max_epochs; epoch++) {
        if (tn_interrupted()) {
            rc = tn_error(ctx, TN_ERR_INTERRUPTED, "mlp: fit interrupted at epoch %d", epoch);
            break;
        }
        const int *order = mlp_ahead_order(ah, epoch);
        double sum = 0;
        for (int start = 0; start < ntrain; start += bs) {
            int B = ntrain - start < bs ? ntrain - start : bs;
            gather(&s, B, order + start, x, y);
            forward(&s, B);
            sum += out_deltas((long)B * dout, s.z[nl], s.by, (float)(2.0 / ((double)B * dout)),
                              s.d0);
            backward(&s, B);
            t++;
            adam_step(np, s.g, s.m1, s.m2, s.p, (float)r->learning_rate, (float)r->beta1,
                      (float)r->beta2, (float)r->epsilon,
                      (float)(1.0 / (1.0 - pow(r->beta1, (double)t))),
                      (float)(1.0 / (1.0 - pow(r->beta2, (double)t))));
        }
        int go = mlp_ahead_epoch(ah, ctx, epoch, sum / ((double)ntrain * dout), 0, &epochs);
        if (go < 0)
            rc = go;
        if (go)
            break;
    }
    if (!rc)
        rc = mlp_ahead_finish(ah, ctx);
    mlp_ahead_free(ah);
    snet_free(&v);
    const float *keep = nval > 0 ? s.best : s.p;
    for (long k = 0; k < np; k++)
        net->p[k] = (double)keep[k];
    out->epochs = epochs;
    out->best_epoch = st.best_epoch;
    out->best_val = nval > 0 ? st.best : NAN;
    out->best_train = st.best_train;
    snet_free(&s);
    return rc;
}
