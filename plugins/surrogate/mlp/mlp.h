/* mlp: private declarations shared by the plugin's files. */
#ifndef TN_MLP_H
#define TN_MLP_H

#include <stdio.h>
#include <stdlib.h>

#include <tentacle/surrogate.h>

#define MLP_MAX_HIDDEN 8
#define MLP_MAX_LAYERS (MLP_MAX_HIDDEN + 1) /* weight layers */
#define MLP_GEMM_MAX_K 256 /* OpenBLAS splits longer sums (its GEMM_Q): mlp_gemm.c */

enum { MLP_TANH = 0, MLP_RELU = 1, MLP_SILU = 2 };

/* A fitted network: nl weight layers, size[0] inputs .. size[nl] outputs; the parameters of
 * layer l (1-based) are W_l (size[l] x size[l-1], row-major) at woff[l] and b_l at boff[l]. */
typedef struct mlp_net {
    int nl;
    int size[MLP_MAX_LAYERS + 1];
    int act;
    long woff[MLP_MAX_LAYERS + 1], boff[MLP_MAX_LAYERS + 1];
    long np;
    double *p;
} mlp_net;

/* Buffers for batches of up to cap rows; blas: the products through CBLAS and exp through
 * libm's scalar calls rather than mlp_gemm and mlp_exp (set by the caller after
 * mlp_work_alloc; the same bits either way). */
typedef struct mlp_work {
    int cap;
    int blas;
    double *z[MLP_MAX_LAYERS + 1];  /* pre-activations of layers 1..nl */
    double *a[MLP_MAX_LAYERS + 1];  /* activations (a[nl] aliases z[nl]; a[0] is the input) */
    double *d0, *d1;                /* back-propagated deltas, cap x the widest layer */
    double *wt;                     /* a layer's weights transposed, the widest squared */
} mlp_work;

/* C (M x N, rows ldc apart) = [C +] A B, where A(i,k) = A[i ars + k acs] and B(k,j) =
 * B[k ldb + j]: each element one sum over k in ascending order by fused multiply-adds from
 * zero, then added to C (add) or to zero, as OpenBLAS's Haswell dgemm kernel does. */
void mlp_gemm(int M, int N, int K, const double *A, long ars, long acs, const double *B,
              long ldb, double *C, long ldc, int add);

/* The network's products with the bits of cblas_dgemm (alpha 1), through mlp_gemm except the
 * odd last row and the sums of over 256 terms OpenBLAS orders otherwise, or all through CBLAS
 * if blas: z (B x m) = in (B x k) W^T (wt: m k doubles of scratch); g (m x k) += dz^T
 * (m x B) in (B x k); da (B x k) = dz (B x m) W (m x k). */
void mlp_prod_forward(int blas, int B, int m, int k, const double *in, const double *W,
                      double *wt, double *z);
void mlp_prod_wgrad(int blas, int m, int k, int B, const double *dz, const double *in,
                    double *g);
void mlp_prod_back(int blas, int B, int k, int m, const double *dz, const double *W,
                   double *da);

/* Rows u0..u1 of the weight gradient of mlp_prod_wgrad (g, m x k, += dz^T in), with the
 * bits mlp_prod_wgrad gives them; B <= MLP_GEMM_MAX_K and not blas. */
void mlp_prod_wgrad_rows(int m, int u0, int u1, int k, int B, const double *dz,
                         const double *in, double *g);

/* wt (k x m) = W (m x k, row-major) transposed. */
void mlp_transpose(int m, int k, const double *W, double *wt);

/* C = the sums of mlp_gemm continued from C0 (M x N, rows ldc apart, may be C): each element's
 * fused multiply-adds over k in ascending order start from C0's value rather than zero, so that
 * a sum split over k in two calls, the first from zeros, has the bits of one; fin: the last
 * part, stored plus 0.0 as mlp_gemm stores. */
void mlp_gemm_from(int M, int N, int K, const double *A, long ars, long acs, const double *B,
                   long ldb, const double *C0, double *C, long ldc, int fin);

/* The kernel mlp_gemm uses on this processor: "avx512", "avx2" or "scalar". */
const char *mlp_gemm_kernel(void);

/* y[i] = exp(x[i]) for i < n, libm's bits (y may be x); mlp_exp_libm calls libm's exp for
 * each. */
void mlp_exp(long n, const double *x, double *y);
void mlp_exp_libm(long n, const double *x, double *y);

/* The code mlp_exp uses: "avx512", "avx2" (vector code checked against libm at load) or
 * "libm". */
const char *mlp_exp_kernel(void);

/* Lays out a network of the given sizes and allocates its parameters (zeroed). */
int mlp_net_alloc(mlp_net *net, int nl, const int *size, int act);
void mlp_net_free(mlp_net *net);

int mlp_work_alloc(mlp_work *w, const mlp_net *net, int cap);
void mlp_work_free(mlp_work *w);

/* Forward pass of B rows of x (B x size[0]); the output is w->a[nl] (B x size[nl]). */
void mlp_forward(const mlp_net *net, mlp_work *w, int B, const double *x);

/* Back-propagates dout (B x size[nl], in w->d0 on entry, the gradient of the loss w.r.t. the
 * outputs) after mlp_forward: adds the parameter gradient to g (np entries) if g is not NULL,
 * and writes the input gradient (B x size[0]) to dx if dx is not NULL. */
void mlp_backward(const mlp_net *net, mlp_work *w, int B, const double *x, double *g,
                  double *dx);

/* mlp_activate_grad in two steps, the same bits: f from z and a (its factors: for relu z
 * itself), then d *= those factors (relu: d = 0 where !(z > 0)). */
void mlp_activate_factor(int act, long n, const double *z, const double *a, double *f);
void mlp_activate_apply(int act, long n, const double *f, double *d);

/* z (B x m) += b (a row of m per point), then a = act(z) unless a is NULL. */
void mlp_bias_activate(int act, int blas, int B, int m, const double *b, double *z, double *a);

/* d *= act'(z) for n elements (a = act(z)). */
void mlp_activate_grad(int act, long n, const double *z, const double *a, double *d);

/* db[j] += the column sums of dz (B x m) for j in [j0, j1), row after row. */
void mlp_bias_grad_cols(int B, int m, int j0, int j1, const double *dz, double *db);

typedef struct mlp_adam mlp_adam;

/* One training step on B rows idx of x and y (gathered into bx, by): the forward pass, the
 * errors' squares added to sum (returned), the gradient into g and the Adam update of net's
 * parameters with the moments m1, m2. */
double mlp_step(const mlp_net *net, mlp_work *w, int B, const int *idx, const double *x,
                const double *y, double *bx, double *by, double *g, double *m1, double *m2,
                const mlp_adam *ad, double sum);

/* Glorot (tanh, and the linear output layer) or He (relu, silu) uniform initial weights, zero
 * biases. */
void mlp_net_init(mlp_net *net, tn_rng *rng);

int mlp_net_save(const mlp_net *net, tn_context *ctx, FILE *f);
int mlp_net_load(mlp_net *net, tn_context *ctx, FILE *f);

extern const char *const mlp_activation_names[];

/* Gathers rows idx[0..B) of x (din wide) and y (dout wide) into bx and by. */
void mlp_gather(int B, const int *idx, int din, int dout, const double *x, const double *y,
                double *bx, double *by);

/* Adam's step size, decays, denominator guard and bias corrections of one update. */
struct mlp_adam {
    double lr, b1, b2, eps, c1, c2;
};

/* a with the bias corrections c1, c2 of Adam's step t (1, 2, ...). */
mlp_adam mlp_adam_at(const mlp_adam *a, long t);

/* One Adam update of np parameters p from the gradient g and the moments m1, m2; element-wise,
 * so the same bits for any range it is applied to. */
void mlp_adam_step(long np, const double *g, double *m1, double *m2, double *p,
                   const mlp_adam *a);

/* The same update written to `to` (may be p) rather than to p. */
void mlp_adam_step_to(long np, const double *g, double *m1, double *m2, const double *p,
                      double *to, const mlp_adam *a);

/* A fit's threads (mlp_pool.c): mlp_pool_run(p, fn, arg) calls fn(arg, t, T) on each of the
 * T threads (t = 0 on the caller) and returns when all have returned; p NULL: fn(arg, 0, 1).
 * mlp_pool_new makes T - 1 workers (*out NULL for T < 2, or if none could be started). */
#define MLP_POOL_MAX 16
typedef struct mlp_pool mlp_pool;
typedef void mlp_task(void *arg, int t, int T);
int mlp_pool_new(int T, mlp_pool **out);
int mlp_pool_threads(const mlp_pool *p);
void mlp_pool_run(mlp_pool *p, mlp_task *fn, void *arg);
void mlp_pool_free(mlp_pool *p);

/* A training step over a pool's threads, with the bits of mlp_forward and mlp_backward on one
 * (mlp_par.c). Buffers: the deltas of every layer and the errors, for w->cap rows. */
typedef struct mlp_par {
    const mlp_net *net;
    mlp_work *w;
    int T;
    double *wt[MLP_POOL_MAX];
    double *dz[MLP_MAX_LAYERS + 1];
    double *e; /* out - y of the rows of the last mlp_par_rows (B x size[nl]) */
    /* the current task's arguments */
    int B, backprop;
    const int *idx;
    const double *x, *y;
    double *bx, *by, scale, *g, *m1, *m2;
    mlp_adam adam;
} mlp_par;

/* Whether a network trains on several threads with the same bits: the plugin's kernels, no
 * layer and no batch over MLP_GEMM_MAX_K. */
int mlp_par_eligible(const mlp_net *net, int blas, int bs);
int mlp_par_init(mlp_par *s, const mlp_net *net, mlp_work *w, int T);
void mlp_par_free(mlp_par *s);

/* Rows idx[0..B) of x, y gathered into bx, by, forward through the network (w->a[nl]), the
 * errors in s->e and, if backprop, the deltas of every layer from scale * e. */
void mlp_par_rows(mlp_par *s, mlp_pool *pool, int B, const int *idx, const double *x,
                  const double *y, double *bx, double *by, int backprop, double scale);

/* After mlp_par_rows with backprop: the gradient g of the batch bx and the Adam update of the
 * network's parameters. */
void mlp_par_update(mlp_par *s, mlp_pool *pool, double *g, double *m1, double *m2,
                    const mlp_adam *adam);

/* A training epoch on two threads splitting each layer by its units (mlp_mp.c), with the bits
 * of one: eligible for the plugin's kernels, at least two hidden layers, layers of an even
 * number of units and no layer or batch over MLP_GEMM_MAX_K. */
typedef struct mlp_mp mlp_mp;
int mlp_mp_eligible(const mlp_net *net, int blas, int bs);
/* Buffers for batches of up to w->cap rows; w is the one-thread step's (odd batches). *out is
 * set even on failure, for mlp_mp_free. */
int mlp_mp_new(mlp_mp **out, const mlp_net *net, mlp_work *w);
void mlp_mp_free(mlp_mp *s);
/* Trains one epoch over the rows order[0..ntrain) in batches of bs on the pool's two threads
 * (Adam's step count *t advanced, base's c1 and c2 unused); returns the sum of the squared
 * errors, in the one-thread order. */
double mlp_mp_epoch(mlp_mp *s, mlp_pool *pool, int ntrain, int bs, const int *order,
                    const double *x, const double *y, double *g, double *m1, double *m2,
                    const mlp_adam *base, long *t);

/* Fisher-Yates shuffle of v from the rng (the fit's split and each epoch's order). */
void mlp_shuffle(int *v, int n, tn_rng *rng);

/* Early stopping's bookkeeping, shared by the double and the float fit: the best validation
 * loss so far, the training loss and the epoch (1-based) it was seen at, and the epochs since. */
typedef struct mlp_stop {
    double best, best_train;
    int best_epoch, bad;
} mlp_stop;
enum { MLP_STOP_GO = 0, MLP_STOP_BETTER = 1, MLP_STOP_DONE = 2 };

/* Starts the bookkeeping of a fit. */
void mlp_stop_init(mlp_stop *s);

/* Records epoch (0-based) with training loss tl and, if has_val, validation loss vl:
 * MLP_STOP_BETTER (a new best: keep these weights), MLP_STOP_DONE (patience epochs without
 * one), else MLP_STOP_GO; a non-finite tl is refused with its reason (TN_ERR_NONFINITE, naming
 * the learning rate lr). Without validation each epoch is the best and nothing stops. */
int mlp_stop_epoch(mlp_stop *s, tn_context *ctx, int epoch, double tl, int has_val, double vl,
                   int patience, double lr);

/* The epochs' work besides their steps, on a second thread or at once (mlp_ahead.c). */
typedef double mlp_val_fn(void *arg); /* the validation loss of the weights at snap */
typedef struct mlp_ahead_cfg {
    int async;           /* on a second thread; 0: each call does its work at once */
    int ntrain;
    int *train;          /* the training rows, reshuffled each epoch from rng (in place if not
                          * async; read once if async) */
    tn_rng *rng;
    int max_epochs;
    mlp_val_fn *val;     /* called on the helper thread if async */
    void *arg;
    mlp_val_fn *val_now; /* async: an epoch settled at once, on the caller (the weights live) */
    void *arg_now;
    const void *live;    /* the weights being trained, bytes long */
    void *snap;          /* async: receives live at each epoch's end, for val */
    void *best;          /* receives a new best epoch's weights */
    size_t bytes;
    mlp_stop *stop;      /* early stopping, with */
    int has_val, patience;
    double lr;
    double *train_loss, *val_loss; /* each settled epoch's losses */
} mlp_ahead_cfg;
typedef struct mlp_ahead mlp_ahead;

/* Starts a fit's epochs (*out is set even on failure, for mlp_ahead_free); async falls back to
 * at once if no thread can be started. */
int mlp_ahead_new(mlp_ahead **out, const mlp_ahead_cfg *cfg);

/* The order of the training rows for epoch e (0, 1, ... in turn). */
const int *mlp_ahead_order(mlp_ahead *h, int e);

/* Epoch e is trained with loss tl: settles the epoch due (e - 1, whose loss the helper computed
 * meanwhile, then e itself at once if not async or if now, else hands e over to the helper;
 * now: the next epoch needs both cores). 1 when early stopping ends the fit, with *epochs the
 * epochs it ran; 0 to go on; or mlp_stop_epoch's refusal. */
int mlp_ahead_epoch(mlp_ahead *h, tn_context *ctx, int e, double tl, int now, int *epochs);

/* After the last epoch: settles the one still handed over; 0 or a refusal. */
int mlp_ahead_finish(mlp_ahead *h, tn_context *ctx);

/* Stops the thread and frees h (NULL is allowed). */
void mlp_ahead_free(mlp_ahead *h);

/* A fit's recipe, and what its training loop ended with. */
typedef struct mlp_recipe {
    double learning_rate, beta1, beta2, epsilon;
    int batch_size, patience, max_epochs;
    int lookahead; /* the epochs' other work on a second thread (mlp_ahead.c) */
} mlp_recipe;
typedef struct mlp_trained {
    int epochs, best_epoch;
    double best_val, best_train;
} mlp_trained;

/* The training loop in float32 (mlp_single.c, precision = single): net laid out and holding
 * its initial weights (double), trained on the rows train[0..ntrain) with early stopping on
 * val[0..nval) (train is reshuffled each epoch from rng); on return net->p holds the kept
 * weights, each a float's exact value, train_loss and val_loss one entry per epoch run. 0 or a
 * negative code with the reason in ctx (net->p still holds weights of that fit). */
int mlp_train_single(mlp_net *net, const mlp_recipe *r, tn_context *ctx, int ntrain, int nval,
                     int *train, const int *val, const double *x, const double *y, tn_rng *rng,
                     double *train_loss, double *val_loss, mlp_trained *out);

/* The float fit's kernels (mlp_single_kern.c): C (M x N, rows ldc apart) = [C +] A B with
 * A(i,k) = A[i ars + k acs] and B(k,j) = B[k ldb + j]; wt (k x m) = W (m x k) transposed;
 * y = tanh(x) and y = exp(x) for n floats (y may be x). */
void mlp_sgemm(int M, int N, int K, const float *A, long ars, long acs, const float *B, long ldb,
               float *C, long ldc, int add);
void mlp_stranspose(int m, int k, const float *W, float *wt);
void mlp_vtanhf(long n, const float *x, float *y);
void mlp_vexpf(long n, const float *x, float *y);


#endif
