/* mlp: the network's forward and backward passes, batched through the plugin's own small
 * products (mlp_gemm.c) or, with kernels = blas, CBLAS: the same bits either way. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mlp.h"

const char *const mlp_activation_names[] = { "tanh", "relu", "silu", NULL };

int mlp_net_alloc(mlp_net *net, int nl, const int *size, int act)
{
    memset(net, 0, sizeof *net);
    if (nl < 1 || nl > MLP_MAX_LAYERS)
        return TN_ERR_INVALID;
    net->nl = nl;
    net->act = act;
    long off = 0;
    for (int l = 0; l <= nl; l++) {
        if (size[l] < 1)
            return TN_ERR_INVALID;
        net->size[l] = size[l];
    }
    for (int l = 1; l <= nl; l++) {
        net->woff[l] = off;
        off += (long)size[l] * size[l - 1];
        net->boff[l] = off;
        off += size[l];
    }
    net->np = off;
    net->p = calloc((size_t)off, sizeof(double));
    return net->p ? 0 : TN_ERR_NOMEM;
}

void mlp_net_free(mlp_net *net)
{
    free(net->p);
    memset(net, 0, sizeof *net);
}

int mlp_work_alloc(mlp_work *w, const mlp_net *net, int cap)
{
    memset(w, 0, sizeof *w);
    w->cap = cap;
    int widest = 0;
    for (int l = 0; l <= net->nl; l++)
        if (net->size[l] > widest)
            widest = net->size[l];
    for (int l = 1; l <= net->nl; l++) {
        w->z[l] = malloc(sizeof(double) * (size_t)cap * (size_t)net->size[l]);
        if (!w->z[l])
            goto fail;
        if (l < net->nl) {
            w->a[l] = malloc(sizeof(double) * (size_t)cap * (size_t)net->size[l]);
            if (!w->a[l])
                goto fail;
        } else {
            w->a[l] = w->z[l];
        }
    }
    w->d0 = malloc(sizeof(double) * (size_t)cap * (size_t)widest);
    w->d1 = malloc(sizeof(double) * (size_t)cap * (size_t)widest);
    w->wt = malloc(sizeof(double) * (size_t)widest * (size_t)widest);
    if (!w->d0 || !w->d1 || !w->wt)
        goto fail;
    return 0;
fail:
    mlp_work_free(w);
    return TN_ERR_NOMEM;
}

void mlp_work_free(mlp_work *w)
{
    for (int l = 1; l <= MLP_MAX_LAYERS; l++) {
        if (w->a[l] && w->a[l] != w->z[l])
            free(w->a[l]);
        free(w->z[l]);
    }
    free(w->d0);
    free(w->d1);
    free(w->wt);
    memset(w, 0, sizeof *w);
}

/* The element-wise loops in AVX-512 or AVX2 too where the processor has them, chosen at load
 * time; no contraction into fused multiply-adds (C11 mode), so the same bits at any width. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define WIDE __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define WIDE
#endif

/* z += b (a row of m per point), then a = act(z); a may be NULL (the linear output layer).
 * exp has a loop of its own (mlp_exp, libm's bits), so that the arithmetic around it
 * vectorises. */
WIDE void mlp_bias_activate(int act, int blas, int B, int m, const double *b, double *z,
                               double *a)
{
    for (int i = 0; i < B; i++) {
        double *zr = z + (long)i * m;
        for (int j = 0; j < m; j++)
            zr[j] += b[j];
    }
    if (!a)
        return;
    const long n = (long)B * m;
    switch (act) {
    case MLP_RELU:
        for (long i = 0; i < n; i++)
            a[i] = z[i] > 0 ? z[i] : 0;
        break;
    case MLP_SILU:
        for (long i = 0; i < n; i++)
            a[i] = -z[i];
        (blas ? mlp_exp_libm : mlp_exp)(n, a, a);
        for (long i = 0; i < n; i++)
            a[i] = z[i] / (1.0 + a[i]);
        break;
    default:
        /* tanh through exp: within 4e-16 of libm's tanh and about ten times faster */
        for (long i = 0; i < n; i++)
            a[i] = 2.0 * z[i];
        (blas ? mlp_exp_libm : mlp_exp)(n, a, a);
        for (long i = 0; i < n; i++)
            a[i] = 1.0 - 2.0 / (a[i] + 1.0);
        break;
    }
}

WIDE void mlp_activate_grad(int act, long n, const double *z, const double *a, double *d)
{
    switch (act) {
    case MLP_RELU:
        for (long i = 0; i < n; i++)
            if (!(z[i] > 0))
                d[i] = 0;
        break;
    case MLP_SILU:
        for (long i = 0; i < n; i++) {
            double s = 1.0 / (1.0 + exp(-z[i]));
            d[i] *= s * (1.0 + z[i] * (1.0 - s));
        }
        break;
    default:
        for (long i = 0; i < n; i++)
            d[i] *= 1.0 - a[i] * a[i];
        break;
    }
}

WIDE void mlp_activate_factor(int act, long n, const double *z, const double *a, double *f)
{
    switch (act) {
    case MLP_RELU:
        for (long i = 0; i < n; i++)
            f[i] = z[i];
        break;
    case MLP_SILU:
        for (long i = 0; i < n; i++) {
            double s = 1.0 / (1.0 + exp(-z[i]));
            f[i] = s * (1.0 + z[i] * (1.0 - s));
        }
        break;
    default:
        for (long i = 0; i < n; i++)
            f[i] = 1.0 - a[i] * a[i];
        break;
    }
}

WIDE void mlp_activate_apply(int act, long n, const double *f, double *d)
{
    if (act == MLP_RELU) {
        for (long i = 0; i < n; i++)
            if (!(f[i] > 0))
                d[i] = 0;
        return;
    }
    for (long i = 0; i < n; i++)
        d[i] *= f[i];
}

/* Columns j..j+W of the bias gradient summed in a local array over all the rows (registers:
 * the sums do not wait for stores and loads of db); each column's sum in row order. */
#define DB_BLOCK(W)                                                                            \
    for (; j + (W) <= j1; j += (W)) {                                                          \
        double s[W];                                                                           \
        for (int c = 0; c < (W); c++)                                                          \
            s[c] = db[j + c];                                                                  \
        for (int i = 0; i < B; i++) {                                                          \
            const double *row = dz + (long)i * m + j;                                          \
            for (int c = 0; c < (W); c++)                                                      \
                s[c] += row[c];                                                                \
        }                                                                                      \
        for (int c = 0; c < (W); c++)                                                          \
            db[j + c] = s[c];                                                                  \
    }

/* Blocks of 64, 32, 16 and 8 columns, then the last few. */
WIDE void mlp_bias_grad_cols(int B, int m, int j0, int j1, const double *dz, double *db)
{
    int j = j0;
    DB_BLOCK(64)
    DB_BLOCK(32)
    DB_BLOCK(16)
    DB_BLOCK(8)
    for (int i = 0; i < B; i++) {
        const double *row = dz + (long)i * m;
        for (int c = j; c < j1; c++)
            db[c] += row[c];
    }
}

void mlp_forward(const mlp_net *net, mlp_work *w, int B, const double *x)
{
    const double *in = x;
    for (int l = 1; l <= net->nl; l++) {
        const int m = net->size[l], k = net->size[l - 1];
        const double *W = net->p + net->woff[l], *b = net->p + net->boff[l];
        double *z = w->z[l];
        /* z (B x m) = in (B x k) W^T (k x m), then the bias and the activation */
        mlp_prod_forward(w->blas, B, m, k, in, W, w->wt, z);
        mlp_bias_activate(net->act, w->blas, B, m, b, z, l < net->nl ? w->a[l] : NULL);
        in = w->a[l];
    }
}

void mlp_backward(const mlp_net *net, mlp_work *w, int B, const double *x, double *g, double *dx)
{
    double *dz = w->d0, *da = w->d1;
    for (int l = net->nl; l >= 1; l--) {
        const int m = net->size[l], k = net->size[l - 1];
        const double *W = net->p + net->woff[l];
        const double *in = l > 1 ? w->a[l - 1] : x;
        if (g) {
            /* dW (m x k) += dz^T (m x B) in (B x k); db += the column sums of dz */
            mlp_prod_wgrad(w->blas, m, k, B, dz, in, g + net->woff[l]);
            mlp_bias_grad_cols(B, m, 0, m, dz, g + net->boff[l]);
        }
        if (l == 1 && !dx)
            break;
        /* da (B x k) = dz (B x m) W (m x k) */
        double *target = l == 1 ? dx : da;
        mlp_prod_back(w->blas, B, k, m, dz, W, target);
        if (l == 1)
            break;
        mlp_activate_grad(net->act, (long)B * k, w->z[l - 1], w->a[l - 1], da);
        double *t = dz;
        dz = da;
        da = t;
    }
}

void mlp_gather(int B, const int *idx, int din, int dout, const double *x, const double *y,
                double *bx, double *by)
{
    /* rows of a few numbers: loops rather than calls to memcpy */
    for (int i = 0; i < B; i++) {
        const double *xr = x + (long)idx[i] * din, *yr = y + (long)idx[i] * dout;
        for (int d = 0; d < din; d++)
            bx[(long)i * din + d] = xr[d];
        for (int d = 0; d < dout; d++)
            by[(long)i * dout + d] = yr[d];
    }
}

WIDE void mlp_adam_step_to(long np, const double *g, double *m1, double *m2, const double *p,
                           double *to, const mlp_adam *a)
{
    const double lr = a->lr, b1 = a->b1, b2 = a->b2, eps = a->eps, c1 = a->c1, c2 = a->c2;
    for (long k = 0; k < np; k++) {
        double gk = g[k];
        m1[k] = b1 * m1[k] + (1.0 - b1) * gk;
        m2[k] = b2 * m2[k] + (1.0 - b2) * gk * gk;
        to[k] = p[k] - lr * (m1[k] * c1) / (sqrt(m2[k] * c2) + eps);
    }
}

void mlp_adam_step(long np, const double *g, double *m1, double *m2, double *p,
                   const mlp_adam *a)
{
    mlp_adam_step_to(np, g, m1, m2, p, p, a);
}

mlp_adam mlp_adam_at(const mlp_adam *a, long t)
{
    mlp_adam r = *a;
    r.c1 = 1.0 / (1.0 - pow(a->b1, (double)t));
    r.c2 = 1.0 / (1.0 - pow(a->b2, (double)t));
    return r;
}

double mlp_step(const mlp_net *net, mlp_work *w, int B, const int *idx, const double *x,
                const double *y, double *bx, double *by, double *g, double *m1, double *m2,
                const mlp_adam *ad, double sum)
{
    const int nl = net->nl, din = net->size[0], dout = net->size[nl];
    mlp_gather(B, idx, din, dout, x, y, bx, by);
    mlp_forward(net, w, B, bx);
    const double *out = w->a[nl];
    const double scale = 2.0 / ((double)B * dout);
    for (long i = 0; i < (long)B * dout; i++) {
        double e = out[i] - by[i];
        sum += e * e;
        w->d0[i] = scale * e;
    }
    memset(g, 0, sizeof(double) * (size_t)net->np);
    mlp_backward(net, w, B, bx, g, NULL);
    mlp_adam_step(net->np, g, m1, m2, net->p, ad);
    return sum;
}

void mlp_net_init(mlp_net *net, tn_rng *rng)
{
    for (int l = 1; l <= net->nl; l++) {
        const int m = net->size[l], k = net->size[l - 1];
        int glorot = net->act == MLP_TANH || l == net->nl;
        double lim = glorot ? sqrt(6.0 / (k + m)) : sqrt(6.0 / k);
        double *W = net->p + net->woff[l];
        for (long i = 0; i < (long)m * k; i++)
            W[i] = lim * (2.0 * tn_rng_uniform(rng) - 1.0);
        memset(net->p + net->boff[l], 0, sizeof(double) * (size_t)m);
    }
}

void mlp_shuffle(int *v, int n, tn_rng *rng)
{
    for (int i = n - 1; i > 0; i--) {
        int j = (int)tn_rng_uniform_int(rng, (unsigned long)i + 1);
        int t = v[i];
        v[i] = v[j];
        v[j] = t;
    }
}

void mlp_stop_init(mlp_stop *s)
{
    s->best = INFINITY;
    s->best_train = NAN;
    s->best_epoch = 0;
    s->bad = 0;
}

int mlp_stop_epoch(mlp_stop *s, tn_context *ctx, int epoch, double tl, int has_val, double vl,
                   int patience, double lr)
{
    if (!isfinite(tl))
        return tn_error(ctx, TN_ERR_NONFINITE, "mlp: the training loss is %g at epoch %d; "
                        "try a smaller learning_rate than %g", tl, epoch + 1, lr);
    if (!has_val || vl < s->best) {
        if (has_val)
            s->best = vl;
        s->best_train = tl;
        s->best_epoch = epoch + 1;
        s->bad = 0;
        return has_val ? MLP_STOP_BETTER : MLP_STOP_GO;
    }
    return ++s->bad >= patience ? MLP_STOP_DONE : MLP_STOP_GO;
}
