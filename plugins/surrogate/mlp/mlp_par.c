/* mlp: a training step split over a fit's threads without changing a bit. Each product is
 * partitioned by output element, so that every sum is computed whole by one thread, in the
 * order one thread would: the forward pass and the back-propagated deltas by batch rows (at
 * even boundaries, so the odd last row that mlp_gemm.c leaves to CBLAS stays the last row of
 * the last part), the weight and bias gradients and the Adam update by output units of each
 * layer. The loss is summed by the caller in row order. */
#include <math.h>
#include <string.h>

#include "mlp.h"

int mlp_par_eligible(const mlp_net *net, int blas, int bs)
{
    if (blas || bs > MLP_GEMM_MAX_K)
        return 0;
    for (int l = 0; l <= net->nl; l++)
        if (net->size[l] > MLP_GEMM_MAX_K)
            return 0;
    return 1;
}

int mlp_par_init(mlp_par *s, const mlp_net *net, mlp_work *w, int T)
{
    memset(s, 0, sizeof *s);
    s->net = net;
    s->w = w;
    s->T = T;
    int widest = 0;
    for (int l = 0; l <= net->nl; l++)
        if (net->size[l] > widest)
            widest = net->size[l];
    for (int t = 0; t < T; t++)
        if (!(s->wt[t] = malloc(sizeof(double) * (size_t)widest * (size_t)widest)))
            goto fail;
    for (int l = 1; l <= net->nl; l++)
        if (!(s->dz[l] = malloc(sizeof(double) * (size_t)w->cap * (size_t)net->size[l])))
            goto fail;
    if (!(s->e = malloc(sizeof(double) * (size_t)w->cap * (size_t)net->size[net->nl])))
        goto fail;
    return 0;
fail:
    mlp_par_free(s);
    return TN_ERR_NOMEM;
}

void mlp_par_free(mlp_par *s)
{
    for (int t = 0; t < MLP_POOL_MAX; t++)
        free(s->wt[t]);
    for (int l = 0; l <= MLP_MAX_LAYERS; l++)
        free(s->dz[l]);
    free(s->e);
    memset(s, 0, sizeof *s);
}

/* The first row of part t of B rows in T parts (even, but for t = T). */
static int row_part(int B, int t, int T)
{
    return t >= T ? B : (int)(((long)B * t / T) & ~1L);
}

/* Part t: gather its rows, the forward pass, the errors (and the deltas of every layer). */
static void task_rows(void *arg, int t, int T)
{
    mlp_par *s = arg;
    const mlp_net *net = s->net;
    const mlp_work *w = s->w;
    const int nl = net->nl, din = net->size[0], dout = net->size[nl];
    const int r0 = row_part(s->B, t, T), r1 = row_part(s->B, t + 1, T), n = r1 - r0;
    if (n <= 0)
        return;
    mlp_gather(n, s->idx + r0, din, dout, s->x, s->y, s->bx + (long)r0 * din,
               s->by + (long)r0 * dout);
    mlp_work v = *w;
    for (int l = 1; l <= nl; l++) {
        v.z[l] = w->z[l] + (long)r0 * net->size[l];
        v.a[l] = l < nl ? w->a[l] + (long)r0 * net->size[l] : v.z[l];
    }
    v.wt = s->wt[t];
    mlp_forward(net, &v, n, s->bx + (long)r0 * din);
    const double *out = v.z[nl], *by = s->by + (long)r0 * dout;
    double *e = s->e + (long)r0 * dout;
    for (long i = 0; i < (long)n * dout; i++)
        e[i] = out[i] - by[i];
    if (!s->backprop)
        return;
    double *d = s->dz[nl] + (long)r0 * dout;
    for (long i = 0; i < (long)n * dout; i++)
        d[i] = s->scale * e[i];
    for (int l = nl; l >= 2; l--) {
        const int m = net->size[l], k = net->size[l - 1];
        double *da = s->dz[l - 1] + (long)r0 * k;
        mlp_prod_back(0, n, k, m, s->dz[l] + (long)r0 * m, net->p + net->woff[l], da);
        mlp_activate_grad(net->act, (long)n * k, w->z[l - 1] + (long)r0 * k,
                          w->a[l - 1] + (long)r0 * k, da);
    }
}

/* Part t: the gradients of its units of every layer from zero, then their Adam update. */
static void task_units(void *arg, int t, int T)
{
    mlp_par *s = arg;
    mlp_net *net = (mlp_net *)s->net;
    const int B = s->B;
    for (int l = 1; l <= net->nl; l++) {
        const int m = net->size[l], k = net->size[l - 1];
        const int u0 = (int)((long)m * t / T), u1 = (int)((long)m * (t + 1) / T);
        if (u1 <= u0)
            continue;
        const double *in = l > 1 ? s->w->a[l - 1] : s->bx;
        double *gw = s->g + net->woff[l], *gb = s->g + net->boff[l];
        memset(gw + (long)u0 * k, 0, sizeof(double) * (size_t)(u1 - u0) * (size_t)k);
        memset(gb + u0, 0, sizeof(double) * (size_t)(u1 - u0));
        mlp_prod_wgrad_rows(m, u0, u1, k, B, s->dz[l], in, gw);
        mlp_bias_grad_cols(B, m, u0, u1, s->dz[l], gb);
        long ow = net->woff[l] + (long)u0 * k, ob = net->boff[l] + u0;
        mlp_adam_step((long)(u1 - u0) * k, s->g + ow, s->m1 + ow, s->m2 + ow, net->p + ow,
                      &s->adam);
        mlp_adam_step(u1 - u0, s->g + ob, s->m1 + ob, s->m2 + ob, net->p + ob, &s->adam);
    }
}

void mlp_par_rows(mlp_par *s, mlp_pool *pool, int B, const int *idx, const double *x,
                  const double *y, double *bx, double *by, int backprop, double scale)
{
    s->B = B;
    s->idx = idx;
    s->x = x;
    s->y = y;
    s->bx = bx;
    s->by = by;
    s->backprop = backprop;
    s->scale = scale;
    mlp_pool_run(pool, task_rows, s);
}

void mlp_par_update(mlp_par *s, mlp_pool *pool, double *g, double *m1, double *m2,
                    const mlp_adam *adam)
{
    s->g = g;
    s->m1 = m1;
    s->m2 = m2;
    s->adam = *adam;
    mlp_pool_run(pool, task_units, s);
}
