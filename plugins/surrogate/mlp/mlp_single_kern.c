/* mlp: the float32 fit's kernels (precision = single, mlp_single.c): the products in AVX-512
 * register tiles of up to 8 x 32 floats, or AVX2 tiles of 4 x 16 (narrow ones through masked
 * lanes); tanh and exp from glibc's libmvec sixteen or eight lanes wide where the build found
 * it; the weights' transposes by 8 x 8 blocks in AVX registers; portable loops elsewhere; all
 * chosen at load time. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mlp.h"

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define SGL_X86 1
#define AVX512 __attribute__((target("avx512f,avx2,fma")))
#define AVX2 __attribute__((target("avx2,fma")))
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

typedef void stile_fn(int, int, __mmask16, int, const float *, long, long, const float *, long,
                      float *, long, int);
/* The tiles of 8, 4 and 1 rows, one vector of columns wide and two. */
static stile_fn *const tiles[2][3] = { { stile8_1, stile4_1, stile1_1 },
                                       { stile8_2, stile4_2, stile1_2 } };

AVX512 static void sgemm_avx512(int M, int N, int K, const float *A, long ars, long acs,
                                const float *B, long ldb, float *C, long ldc, int add)
{
    for (int j = 0; j < N; j += 32) {
        int rest = N - j, w = rest > 16 ? 2 : 1, last = rest - 16 * (w - 1);
        __mmask16 ml = last >= 16 ? (__mmask16)0xffff : (__mmask16)((1u << last) - 1u);
        stile_fn *const *t = tiles[w - 1];
        int i = 0;
        for (; i + 8 <= M; i += 8)
            t[0](i, j, ml, K, A, ars, acs, B, ldb, C, ldc, add);
        for (; i + 4 <= M; i += 4)
            t[1](i, j, ml, K, A, ars, acs, B, ldb, C, ldc, add);
        for (; i < M; i++)
            t[2](i, j, ml, K, A, ars, acs, B, ldb, C, ldc, add);
    }
}

/* The AVX2 tiles: R rows of C from row i, columns j .. j + 8 W (W = 1 or 2 vectors of 8; the
 * last one's lanes masked by ml, -1 in a lane kept). */
#define STILE2(R, W)                                                                           \
    AVX2 static void s2tile##R##_##W(int i, int j, __m256i ml, int K, const float *A, long ars, \
                                     long acs, const float *B, long ldb, float *C, long ldc,  \
                                     int add)                                                 \
    {                                                                                          \
        __m256 c[R][W];                                                                        \
        __m256i mk[W];                                                                         \
        _Pragma("GCC unroll 2") for (int v = 0; v < W; v++)                                    \
            mk[v] = v == W - 1 ? ml : _mm256_set1_epi32(-1);                                   \
        _Pragma("GCC unroll 8") for (int r = 0; r < R; r++)                                    \
            _Pragma("GCC unroll 2") for (int v = 0; v < W; v++)                                \
                c[r][v] = _mm256_setzero_ps();                                                 \
        const float *b = B + j, *a = A + i * ars;                                              \
        for (int k = 0; k < K; k++, b += ldb, a += acs) {                                      \
            __m256 bv[W];                                                                      \
            _Pragma("GCC unroll 2") for (int v = 0; v < W; v++)                                \
                bv[v] = _mm256_maskload_ps(b + 8 * v, mk[v]);                                  \
            _Pragma("GCC unroll 8") for (int r = 0; r < R; r++) {                              \
                __m256 x = _mm256_set1_ps(a[r * ars]);                                         \
                _Pragma("GCC unroll 2") for (int v = 0; v < W; v++)                            \
                    c[r][v] = _mm256_fmadd_ps(x, bv[v], c[r][v]);                              \
            }                                                                                  \
        }                                                                                      \
        _Pragma("GCC unroll 8") for (int r = 0; r < R; r++)                                    \
            _Pragma("GCC unroll 2") for (int v = 0; v < W; v++) {                              \
                float *cp = C + (i + r) * ldc + j + 8 * v;                                     \
                __m256 o = c[r][v];                                                            \
                if (add)                                                                       \
                    o = _mm256_add_ps(o, _mm256_maskload_ps(cp, mk[v]));                       \
                _mm256_maskstore_ps(cp, mk[v], o);                                             \
            }                                                                                  \
    }
STILE2(4, 2)
STILE2(4, 1)
STILE2(1, 2)
STILE2(1, 1)

typedef void s2tile_fn(int, int, __m256i, int, const float *, long, long, const float *, long,
                       float *, long, int);
/* The tiles of 4 and 1 rows, one vector of columns wide and two. */
static s2tile_fn *const tiles2[2][2] = { { s2tile4_1, s2tile1_1 }, { s2tile4_2, s2tile1_2 } };

AVX2 static void sgemm_avx2(int M, int N, int K, const float *A, long ars, long acs,
                            const float *B, long ldb, float *C, long ldc, int add)
{
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    for (int j = 0; j < N; j += 16) {
        int rest = N - j, w = rest > 8 ? 2 : 1, last = rest - 8 * (w - 1);
        __m256i ml = _mm256_cmpgt_epi32(_mm256_set1_epi32(last), lane);
        s2tile_fn *const *t = tiles2[w - 1];
        int i = 0;
        for (; i + 4 <= M; i += 4)
            t[0](i, j, ml, K, A, ars, acs, B, ldb, C, ldc, add);
        for (; i < M; i++)
            t[1](i, j, ml, K, A, ars, acs, B, ldb, C, ldc, add);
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

/* y = f(x) for n floats, sixteen at a time (the last ones masked). */
AVX512 static void vmap_avx512(__m512 (*f)(__m512), long n, const float *x, float *y)
{
    long i = 0;
    for (; i + 16 <= n; i += 16)
        _mm512_storeu_ps(y + i, f(_mm512_loadu_ps(x + i)));
    if (i < n) {
        __mmask16 m = (__mmask16)((1u << (n - i)) - 1u);
        _mm512_mask_storeu_ps(y + i, m, f(_mm512_maskz_loadu_ps(m, x + i)));
    }
}

AVX512 static void vtanh_avx512(long n, const float *x, float *y)
{
    vmap_avx512(_ZGVeN16v_tanhf, n, x, y);
}

AVX512 static void vexp_avx512(long n, const float *x, float *y)
{
    vmap_avx512(_ZGVeN16v_expf, n, x, y);
}

__m256 _ZGVdN8v_tanhf(__m256);
__m256 _ZGVdN8v_expf(__m256);

/* y = f(x) for n floats, eight at a time (the last ones masked). */
AVX2 static void vmap_avx2(__m256 (*f)(__m256), long n, const float *x, float *y)
{
    long i = 0;
    for (; i + 8 <= n; i += 8)
        _mm256_storeu_ps(y + i, f(_mm256_loadu_ps(x + i)));
    if (i < n) {
        __m256i m = _mm256_cmpgt_epi32(_mm256_set1_epi32((int)(n - i)),
                                       _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
        _mm256_maskstore_ps(y + i, m, f(_mm256_maskload_ps(x + i, m)));
    }
}

AVX2 static void vtanh_avx2(long n, const float *x, float *y)
{
    vmap_avx2(_ZGVdN8v_tanhf, n, x, y);
}

AVX2 static void vexp_avx2(long n, const float *x, float *y)
{
    vmap_avx2(_ZGVdN8v_expf, n, x, y);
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
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
        sgemm = sgemm_avx2;
#ifdef MLP_HAVE_MVEC
        vtanh = vtanh_avx2;
        vexp = vexp_avx2;
#endif
    }
    if (__builtin_cpu_supports("avx512f")) {
        sgemm = sgemm_avx512;
#ifdef MLP_HAVE_MVEC
        vtanh = vtanh_avx512;
        vexp = vexp_avx512;
#endif
    }
#endif
}

void mlp_sgemm(int M, int N, int K, const float *A, long ars, long acs, const float *B, long ldb,
               float *C, long ldc, int add)
{
    sgemm(M, N, K, A, ars, acs, B, ldb, C, ldc, add);
}

void mlp_stranspose(int m, int k, const float *W, float *wt)
{
    transpose(m, k, W, wt);
}

void mlp_vtanhf(long n, const float *x, float *y)
{
    vtanh(n, x, y);
}

void mlp_vexpf(long n, const float *x, float *y)
{
    vexp(n, x, y);
}
