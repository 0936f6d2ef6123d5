/* mlp: the paper's recipe in float32 arithmetic ([surrogate.mlp] precision = single). The
 * same split, shuffles and initial weights as the double fit (the same draws from the rng, the
 * weights rounded to float), the same Adam and early stopping; the products in AVX-512 register
 * tiles of up to 8 x 32 floats (the narrow ones through masked lanes), tanh and exp from glibc's
 * libmvec sixteen lanes wide, the element-wise loops vectorised by the compiler. The loss sums
 * are taken in double. The best weights are handed back as doubles (each a float's exact value),
 * so that prediction, the model file and warm starts are the double network's. One thread; the
 * results are not those of the double fit, and do not depend on anything but the data, the
 * options and the seed on a given processor and libm. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mlp.h"

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define SGL_X86 1
#define AVX512 __attribute__((target("avx512f,avx2,fma")))
#endif

/* ---- the products ---- */

/* C (M x N, rows ldc apart) = [C +] A B with A(i,k) = A[i ars + k acs], B(k,j) = B[k ldb + j]:
 * the portable loops (j innermost, for the compiler's vectoriser). */
static void sgemm_plain(int M, int N, int K, const float *A, long ars, long acs, const float *B,
                        long ldb, float *C, long ldc, int add)
{
    for (int i = 0; i < M; i++) {
        float *c = C + i * ldc;
        if (!add)
            memset(c, 0, sizeof(float) * (size_t)N);
        for (int k = 0; k < K; k++) {
            const float a = A[i * ars + k * acs], *b = B + k * ldb;
            for (int j = 0; j < N; j++)
                c[j] += a * b[j];
        }
    }
}

#ifdef SGL_X86
/* R rows (R <= 8) of C from row i, columns j .. j + 16 W (W = 1 or 2 vectors of 16; the last
 * one's lanes masked by ml). */
#define STILE(R, W)                                                                             \
    AVX512 static void stile##R##_##W(int i, int j, __mmask16 ml, int K, const float *A,        \
                                      long ars, long acs, const float *B, long ldb, float *C,   \
                                      long ldc, int add)                                        \
    {                                                                                           \
        __m512 c[R][W];                                                                         \
        __mmask16 mk[W];                                                                        \
        _Pragma("GCC unroll 2") for (int v = 0; v < W; v++)                                     \
            mk[v] = v == W - 1 ? ml : (__mmask16)0xffff;                                        \
        _Pragma("GCC unroll 8") for (int r = 0; r < R; r++)                                     \
            _Pragma("GCC unroll 2") for (int v = 0; v < W; v++)                                 \
                c[r][v] = _mm512_setzero_ps();                                                  \
        const float *b = B + j, *a = A + i * ars;                                               \
        for (int k = 0; k < K; k++, b += ldb, a += acs) {                                       \
            __m512 bv[W];                                                                       \
            _Pragma("GCC unroll 2") for (int v = 0; v < W; v++)                                 \
                bv[v] = _mm512_maskz_loadu_ps(mk[v], b + 16 * v);                               \
            _Pragma("GCC unroll 8") for (int r = 0; r < R; r++) {                               \
                __m512 x = _mm512_set1_ps(a[r * ars]);                                          \
                _Pragma("GCC unroll 2") for (int v = 0; v < W; v++)                             \
                    c[r][v] = _mm512_fmadd_ps(x, bv[v], c[r][v]);                               \
            }                                                                                   \
        }                                                                                       \
        _Pragma("GCC unroll 8") for (int r = 0; r < R; r++)                                     \
            _Pragma("GCC unroll 2") for (int v = 0; v < W; v++) {                               \
                float *cp = C + (i + r) * ldc + j + 16 * v;                                     \
                __m512 o = c[r][v];                                                             \
                if (add)                                                                        \
                    o = _mm512_add_ps(o, _mm512_maskz_loadu_ps(mk[v], cp));                     \
                _mm512_mask_storeu_ps(cp, mk[v], o);                                            \
            }                                                                                   \
    }
STILE(8, 2)
STILE(8, 1)
STILE(4, 2)
STILE(4, 1)
STILE(1, 2)
STILE(1, 1)

AVX512 static void sgemm_avx512(int M, int N, int K, const float *A, long ars, long acs,
                                const float *B, long ldb, float *C, long ldc, int add)
{
    for (int j = 0; j < N; j += 32) {
        int rest = N - j, w = rest > 16 ? 2 : 1, last = rest - 16 * (w - 1);
        __mmask16 ml = last >= 16 ? (__mmask16)0xffff : (__mmask16)((1u << last) - 1u);
        int i = 0;
        if (w == 2) {
            for (; i + 8 <= M; i += 8)
                stile8_2(i, j, ml, K, A, ars, acs, B, ldb, C, ldc, add);
            for (; i + 4 <= M; i += 4)
                stile4_2(i, j, ml, K, A, ars, acs, B, ldb, C, ldc, add);
            for (; i < M; i++)
                stile1_2(i, j, ml, K, A, ars, acs, B, ldb, C, ldc, add);
        } else {
            for (; i + 8 <= M; i += 8)
                stile8_1(i, j, ml, K, A, ars, acs, B, ldb, C, ldc, add);
            for (; i + 4 <= M; i += 4)
                stile4_1(i, j, ml, K, A, ars, acs, B, ldb, C, ldc, add);
            for (; i < M; i++)
                stile1_1(i, j, ml, K, A, ars, acs, B, ldb, C, ldc, add);
        }
    }
}
#endif

typedef void sgemm_fn(int, int, int, const float *, long, long, const float *, long, float *,
                      long, int);
static sgemm_fn *sgemm = sgemm_plain;

/* ---- the activations, through libmvec where the build found it ---- */

#if defined(SGL_X86) && defined(MLP_HAVE_MVEC)
__m512 _ZGVeN16v_tanhf(__m512);
__m512 _ZGVeN16v_expf(__m512);

AVX512 static void vtanh_avx512(long n, const float *x, float *y)
{
    long i = 0;
    for (; i + 16 <= n; i += 16)
        _mm512_storeu_ps(y + i, _ZGVeN16v_tanhf(_mm512_loadu_ps(x + i)));
    if (i < n) {
        __mmask16 m = (__mmask16)((1u << (n - i)) - 1u);
        _mm512_mask_storeu_ps(y + i, m, _ZGVeN16v_tanhf(_mm512_maskz_loadu_ps(m, x + i)));
    }
}

AVX512 static void vexp_avx512(long n, const float *x, float *y)
{
    long i = 0;
    for (; i + 16 <= n; i += 16)
        _mm512_storeu_ps(y + i, _ZGVeN16v_expf(_mm512_loadu_ps(x + i)));
    if (i < n) {
        __mmask16 m = (__mmask16)((1u << (n - i)) - 1u);
        _mm512_mask_storeu_ps(y + i, m, _ZGVeN16v_expf(_mm512_maskz_loadu_ps(m, x + i)));
    }
}
#endif

/* y = tanh(x), y = exp(x) for n elements (y may be x). */
static void vtanh_plain(long n, const float *x, float *y)
{
    for (long i = 0; i < n; i++)
        y[i] = tanhf(x[i]);
}

static void vexp_plain(long n, const float *x, float *y)
{
    for (long i = 0; i < n; i++)
        y[i] = expf(x[i]);
}

typedef void vfn(long, const float *, float *);
static vfn *vtanh = vtanh_plain, *vexp = vexp_plain;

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
        vexp(n, a, a);
        for (long i = 0; i < n; i++)
            a[i] = z[i] / (1.0f + a[i]);
        break;
    default:
        vtanh(n, z, a);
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
        vexp(n, t, t);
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

/* wt (k x m) = W (m x k) transposed: the plain loops. */
static void transpose_plain(int m, int k, const float *W, float *wt)
{
    for (int c = 0; c < k; c++)
        for (int j = 0; j < m; j++)
            wt[(long)c * m + j] = W[(long)j * k + c];
}

#ifdef SGL_X86
/* The same by blocks of 8 x 8 in AVX registers (unpacks, shuffles, lane swaps), the edges by
 * the plain loops. */
__attribute__((target("avx2"))) static void transpose_avx2(int m, int k, const float *W,
                                                           float *wt)
{
    const int m8 = m & ~7, k8 = k & ~7;
    for (int j = 0; j < m8; j += 8)
        for (int c = 0; c < k8; c += 8) {
            __m256 r[8], t[8];
            for (int i = 0; i < 8; i++)
                r[i] = _mm256_loadu_ps(W + (long)(j + i) * k + c);
            for (int i = 0; i < 8; i += 2) {
                t[i] = _mm256_unpacklo_ps(r[i], r[i + 1]);
                t[i + 1] = _mm256_unpackhi_ps(r[i], r[i + 1]);
            }
            for (int i = 0; i < 8; i += 4) {
                r[i] = _mm256_shuffle_ps(t[i], t[i + 2], 0x44);
                r[i + 1] = _mm256_shuffle_ps(t[i], t[i + 2], 0xee);
                r[i + 2] = _mm256_shuffle_ps(t[i + 1], t[i + 3], 0x44);
                r[i + 3] = _mm256_shuffle_ps(t[i + 1], t[i + 3], 0xee);
            }
            for (int i = 0; i < 4; i++) {
                t[i] = _mm256_permute2f128_ps(r[i], r[i + 4], 0x20);
                t[i + 4] = _mm256_permute2f128_ps(r[i], r[i + 4], 0x31);
            }
            for (int i = 0; i < 8; i++)
                _mm256_storeu_ps(wt + (long)(c + i) * m + j, t[i]);
        }
    for (int c = 0; c < k; c++)
        for (int j = c < k8 ? m8 : 0; j < m; j++)
            wt[(long)c * m + j] = W[(long)j * k + c];
}
#endif

typedef void transpose_fn(int, int, const float *, float *);
static transpose_fn *transpose = transpose_plain;

__attribute__((constructor)) static void single_select(void)
{
#ifdef SGL_X86
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2"))
        transpose = transpose_avx2;
    if (__builtin_cpu_supports("avx512f")) {
        sgemm = sgemm_avx512;
#ifdef MLP_HAVE_MVEC
        vtanh = vtanh_avx512;
        vexp = vexp_avx512;
#endif
    }
#endif
}

const char *mlp_single_kernel(void)
{
#ifdef SGL_X86
    if (sgemm == sgemm_avx512)
        return vtanh == vtanh_plain ? "avx512, libm's tanhf" : "avx512, libmvec";
#endif
    return "plain loops, libm's tanhf";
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
        transpose(m, k, s->p + L->woff[l], s->wt);
        sgemm(B, m, k, in, k, 1, s->wt, m, s->z[l], m, 0);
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
            sgemm(k, m, B, in, 1, k, dz, m, s->wt, m, 0);
            transpose(k, m, s->wt, gw);
        } else {
            sgemm(m, k, B, dz, 1, m, in, k, gw, k, 0);
        }
        col_sums(B, m, dz, gb);
        if (l == 1)
            break;
        sgemm(B, k, m, dz, m, 1, s->p + L->woff[l], k, da, k, 0);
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

WIDE static void adam(long np, const float *g, float *m1, float *m2, float *p, float lr, float b1,
                 float b2, float eps, float c1, float c2)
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
    double best = INFINITY, best_train = NAN;
    int best_epoch = 0, bad = 0, epoch = 0, rc = 0;
    long t = 0;
    for (epoch = 0; epoch < r->max_epochs; epoch++) {
        if (tn_interrupted()) {
            rc = tn_error(ctx, TN_ERR_INTERRUPTED, "mlp: fit interrupted at epoch %d", epoch);
            break;
        }
        mlp_shuffle(train, ntrain, rng);
        double sum = 0;
        for (int start = 0; start < ntrain; start += bs) {
            int B = ntrain - start < bs ? ntrain - start : bs;
            gather(&s, B, train + start, x, y);
            forward(&s, B);
            sum += out_deltas((long)B * dout, s.z[nl], s.by, (float)(2.0 / ((double)B * dout)),
                              s.d0);
            backward(&s, B);
            t++;
            adam(np, s.g, s.m1, s.m2, s.p, (float)r->learning_rate, (float)r->beta1,
                 (float)r->beta2, (float)r->epsilon, (float)(1.0 / (1.0 - pow(r->beta1, (double)t))),
                 (float)(1.0 / (1.0 - pow(r->beta2, (double)t))));
        }
        double tl = sum / ((double)ntrain * dout);
        if (!isfinite(tl)) {
            rc = tn_error(ctx, TN_ERR_NONFINITE, "mlp: the training loss is %g at epoch %d; try a "
                          "smaller learning_rate than %g", tl, epoch + 1, r->learning_rate);
            break;
        }
        train_loss[epoch] = tl;
        if (nval > 0) {
            double vl = mse(&s, nval, val, x, y);
            val_loss[epoch] = vl;
            if (vl < best) {
                best = vl;
                best_train = tl;
                best_epoch = epoch + 1;
                bad = 0;
                memcpy(s.best, s.p, sizeof(float) * (size_t)np);
            } else if (++bad >= r->patience) {
                epoch++;
                break;
            }
        } else {
            val_loss[epoch] = NAN;
            best_train = tl;
            best_epoch = epoch + 1;
        }
    }
    const float *keep = nval > 0 ? s.best : s.p;
    for (long k = 0; k < np; k++)
        net->p[k] = (double)keep[k];
    out->epochs = epoch;
    out->best_epoch = best_epoch;
    out->best_val = nval > 0 ? best : NAN;
    out->best_train = best_train;
    snet_free(&s);
    return rc;
}
