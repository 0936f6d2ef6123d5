/* mlp: private declarations shared by the plugin's files. */
#ifndef TN_MLP_H
#define TN_MLP_H

#include <stdio.h>

#include <tentacle/surrogate.h>

#define MLP_MAX_HIDDEN 8
#define MLP_MAX_LAYERS (MLP_MAX_HIDDEN + 1) /* weight layers */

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

/* Glorot (tanh, and the linear output layer) or He (relu, silu) uniform initial weights, zero
 * biases. */
void mlp_net_init(mlp_net *net, tn_rng *rng);

int mlp_net_save(const mlp_net *net, tn_context *ctx, FILE *f);
int mlp_net_load(mlp_net *net, tn_context *ctx, FILE *f);

extern const char *const mlp_activation_names[];

#endif
