/* mlp: the network's small matrix products, in the arithmetic of OpenBLAS's Haswell dgemm
 * kernel: each element of the product is one sum over k in ascending order, one fused
 * multiply-add a term, then added to C (or to zero). The same bits as cblas_dgemm with
 * alpha = 1 on a processor where OpenBLAS picks that kernel (tests/test_mlp.c compares both),
 * without its per-call packing. AVX-512 or AVX2 register tiles where the processor has them
 * (chosen at load time), else the same sums one element at a time through fma(). With
 * AVX-512 the columns that do not fill a tile of 16 (the narrow products: 2 or 4 columns) are
 * summed eight rows a vector, A's columns loaded as they lie or transposed by blocks of 8 x 8,
 * so that 16 sums advance together rather than 4. The forward product's transposed weights
 * are copied by blocks of 8 x 8 through AVX-512 registers too.
 * OpenBLAS sums the last column of an odd-width (column-major) product in another order, and
 * splits sums of more than 256 terms (its GEMM_Q): the network's three products leave that
 * one row, and products of such depth, to CBLAS. */


#include <math.h>

#include <cblas.h>

#include "mlp.h"

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define MLP_HAVE_AVX2 1
#define AVX2 __attribute__((target("avx2,fma")))
#define AVX512 __attribute__((target("avx512f,avx2,fma")))
#endif

/* The portable kernel: the same sums, one element at a time. */
static void gemm_scalar(int M, int N, int K, const double *A, long ars, long acs,
                        const double *B, long ldb, double *C, long ldc, int add)
{
    for (int i = 0; i < M; i++) {
        const double *a = A + i * ars;
        double *c = C + i * ldc;
        for (int j = 0; j < N; j++) {
            double s = 0;
            for (int k = 0; k < K; k++)
                s = fma(a[k * acs], B[k * ldb + j], s);
            c[j] = add ? s + c[j] : s + 0.0;
        }
    }
}

/* wt (k x m) = W^T, W (m x k) row-major, one element at a time. */
static void transpose_scalar(int m, int k, const double *W, double *wt)
{
    for (int c = 0; c < k; c++)
        for (int j = 0; j < m; j++)
            wt[(long)c * m + j] = W[(long)j * k + c];
}

#ifdef MLP_HAVE_AVX2

/* The tail columns j0..N of rows i0..i0+R of C, one element at a time (fma() is one
 * instruction here), four rows at once so that four sums advance together. */
AVX2 static void tail_cols(int i0, int R, int j0, int N, int K, const double *A, long ars,
                           long acs, const double *B, long ldb, double *C, long ldc, int add)
{
    int i = i0;
    for (; i + 4 <= i0 + R; i += 4) {
        const double *a = A + i * ars;
        for (int j = j0; j < N; j++) {
            double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
            for (int k = 0; k < K; k++) {
                double b = B[k * ldb + j];
                long o = k * acs;
                s0 = fma(a[o], b, s0);
                s1 = fma(a[o + ars], b, s1);
                s2 = fma(a[o + 2 * ars], b, s2);
                s3 = fma(a[o + 3 * ars], b, s3);
            }
            double *c = C + i * ldc + j;
            c[0] = add ? s0 + c[0] : s0 + 0.0;
            c[ldc] = add ? s1 + c[ldc] : s1 + 0.0;
            c[2 * ldc] = add ? s2 + c[2 * ldc] : s2 + 0.0;
            c[3 * ldc] = add ? s3 + c[3 * ldc] : s3 + 0.0;
        }
    }
    for (; i < i0 + R; i++) {
        const double *a = A + i * ars;
        double *c = C + i * ldc;
        for (int j = j0; j < N; j++) {
            double s = 0;
            for (int k = 0; k < K; k++)
                s = fma(a[k * acs], B[k * ldb + j], s);
            c[j] = add ? s + c[j] : s + 0.0;
        }
    }
}

AVX2 static inline void store4(double *c, __m256d s, int add)
{
    _mm256_storeu_pd(c, _mm256_add_pd(s, add ? _mm256_loadu_pd(c) : _mm256_setzero_pd()));
}

/* Rows i..i+4 of C by tiles of 4 x 8, then 4 x 4. */
AVX2 static void rows4(int i, int N, int K, const double *A, long ars, long acs,
                       const double *B, long ldb, double *C, long ldc, int add)
{
    const double *a0 = A + i * ars, *a1 = a0 + ars, *a2 = a1 + ars, *a3 = a2 + ars;
    int j = 0;
    for (; j + 8 <= N; j += 8) {
        __m256d c00 = _mm256_setzero_pd(), c01 = c00, c10 = c00, c11 = c00, c20 = c00,
                c21 = c00, c30 = c00, c31 = c00;
        const double *b = B + j;
        for (int k = 0; k < K; k++, b += ldb) {
            __m256d b0 = _mm256_loadu_pd(b), b1 = _mm256_loadu_pd(b + 4);
            long o = k * acs;
            __m256d x = _mm256_broadcast_sd(a0 + o);
            c00 = _mm256_fmadd_pd(x, b0, c00);
            c01 = _mm256_fmadd_pd(x, b1, c01);
            x = _mm256_broadcast_sd(a1 + o);
            c10 = _mm256_fmadd_pd(x, b0, c10);
            c11 = _mm256_fmadd_pd(x, b1, c11);
            x = _mm256_broadcast_sd(a2 + o);
            c20 = _mm256_fmadd_pd(x, b0, c20);
            c21 = _mm256_fmadd_pd(x, b1, c21);
            x = _mm256_broadcast_sd(a3 + o);
            c30 = _mm256_fmadd_pd(x, b0, c30);
            c31 = _mm256_fmadd_pd(x, b1, c31);
        }
        double *c = C + i * ldc + j;
        store4(c, c00, add);
        store4(c + 4, c01, add);
        store4(c + ldc, c10, add);
        store4(c + ldc + 4, c11, add);
        store4(c + 2 * ldc, c20, add);
        store4(c + 2 * ldc + 4, c21, add);
        store4(c + 3 * ldc, c30, add);
        store4(c + 3 * ldc + 4, c31, add);
    }
    for (; j + 4 <= N; j += 4) {
        __m256d c0 = _mm256_setzero_pd(), c1 = c0, c2 = c0, c3 = c0;
        const double *b = B + j;
        for (int k = 0; k < K; k++, b += ldb) {
            __m256d b0 = _mm256_loadu_pd(b);
            long o = k * acs;
            c0 = _mm256_fmadd_pd(_mm256_broadcast_sd(a0 + o), b0, c0);
            c1 = _mm256_fmadd_pd(_mm256_broadcast_sd(a1 + o), b0, c1);
            c2 = _mm256_fmadd_pd(_mm256_broadcast_sd(a2 + o), b0, c2);
            c3 = _mm256_fmadd_pd(_mm256_broadcast_sd(a3 + o), b0, c3);
        }
        double *c = C + i * ldc + j;
        store4(c, c0, add);
        store4(c + ldc, c1, add);
        store4(c + 2 * ldc, c2, add);
        store4(c + 3 * ldc, c3, add);
    }
    if (j < N)
        tail_cols(i, 4, j, N, K, A, ars, acs, B, ldb, C, ldc, add);
}

/* One row i of C by 8 and 4 columns. */
AVX2 static void row1(int i, int N, int K, const double *A, long ars, long acs,
                      const double *B, long ldb, double *C, long ldc, int add)
{
    const double *a = A + i * ars;
    int j = 0;
    for (; j + 8 <= N; j += 8) {
        __m256d c0 = _mm256_setzero_pd(), c1 = c0;
        const double *b = B + j;
        for (int k = 0; k < K; k++, b += ldb) {
            __m256d x = _mm256_broadcast_sd(a + k * acs);
            c0 = _mm256_fmadd_pd(x, _mm256_loadu_pd(b), c0);
            c1 = _mm256_fmadd_pd(x, _mm256_loadu_pd(b + 4), c1);
        }
        store4(C + i * ldc + j, c0, add);
        store4(C + i * ldc + j + 4, c1, add);
    }
    for (; j + 4 <= N; j += 4) {
        __m256d c0 = _mm256_setzero_pd();
        const double *b = B + j;
        for (int k = 0; k < K; k++, b += ldb)
            c0 = _mm256_fmadd_pd(_mm256_broadcast_sd(a + k * acs), _mm256_loadu_pd(b), c0);
        store4(C + i * ldc + j, c0, add);
    }
    if (j < N)
        tail_cols(i, 1, j, N, K, A, ars, acs, B, ldb, C, ldc, add);
}

AVX2 static void gemm_avx2(int M, int N, int K, const double *A, long ars, long acs,
                           const double *B, long ldb, double *C, long ldc, int add)
{
    int i = 0;
    for (; i + 4 <= M; i += 4)
        rows4(i, N, K, A, ars, acs, B, ldb, C, ldc, add);
    for (; i < M; i++)
        row1(i, N, K, A, ars, acs, B, ldb, C, ldc, add);
}

/* Rows i..i+R of C, columns j0..N by tiles of W = 8 NB (AVX-512), R NB sums at once; returns
 * the first column left. */
#define TILE(R, NB, W)                                                                         \
    AVX512 static int rows##R##x##W(int i, int j0, int N, int K, const double *A, long ars,    \
                                    long acs, const double *B, long ldb, double *C, long ldc,  \
                                    int add)                                                   \
    {                                                                                          \
        int j = j0;                                                                            \
        for (; j + W <= N; j += W) {                                                           \
            __m512d c[R][NB];                                                                  \
            for (int r = 0; r < R; r++)                                                        \
                for (int q = 0; q < NB; q++)                                                   \
                    c[r][q] = _mm512_setzero_pd();                                             \
            const double *b = B + j;                                                           \
            const double *a = A + i * ars;                                                     \
            for (int k = 0; k < K; k++, b += ldb, a += acs) {                                  \
                __m512d bv[NB];                                                                \
                for (int q = 0; q < NB; q++)                                                   \
                    bv[q] = _mm512_loadu_pd(b + 8 * q);                                        \
                for (int r = 0; r < R; r++) {                                                  \
                    __m512d x = _mm512_set1_pd(a[r * ars]);                                    \
                    for (int q = 0; q < NB; q++)                                               \
                        c[r][q] = _mm512_fmadd_pd(x, bv[q], c[r][q]);                          \
                }                                                                              \
            }                                                                                  \
            for (int r = 0; r < R; r++)                                                        \
                for (int q = 0; q < NB; q++) {                                                 \
                    double *cp = C + (i + r) * ldc + j + 8 * q;                                \
                    __m512d z = add ? _mm512_loadu_pd(cp) : _mm512_setzero_pd();               \
                    _mm512_storeu_pd(cp, _mm512_add_pd(c[r][q], z));                           \
                }                                                                              \
        }                                                                                      \
        return j;                                                                              \
    }
TILE(8, 2, 16)
TILE(4, 2, 16)
TILE(2, 8, 64)
TILE(2, 2, 16)
TILE(1, 8, 64)
TILE(1, 2, 16)

/* The eight rows r[0..8) transposed in place (r[c][l] becomes the old r[l][c]). */
AVX512 static inline void transpose8(__m512d r[8])
{
    const __m512i lo = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
    const __m512i hi = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
    __m512d t[8], u[8];
    for (int p = 0; p < 4; p++) {
        t[2 * p] = _mm512_unpacklo_pd(r[2 * p], r[2 * p + 1]);
        t[2 * p + 1] = _mm512_unpackhi_pd(r[2 * p], r[2 * p + 1]);
    }
    /* u[0] u[4]: columns 0 and 4 of rows 0-3 and 4-7; u[1] u[5]: 2, 6; u[2] u[6]: 1, 5;
     * u[3] u[7]: 3, 7 */
    for (int h = 0; h < 2; h++) {
        __m512d *v = t + 4 * h, *w = u + 4 * h;
        w[0] = _mm512_permutex2var_pd(v[0], lo, v[2]);
        w[1] = _mm512_permutex2var_pd(v[0], hi, v[2]);
        w[2] = _mm512_permutex2var_pd(v[1], lo, v[3]);
        w[3] = _mm512_permutex2var_pd(v[1], hi, v[3]);
    }
    static const int col[4][2] = { { 0, 4 }, { 2, 6 }, { 1, 5 }, { 3, 7 } };
    for (int q = 0; q < 4; q++) {
        r[col[q][0]] = _mm512_shuffle_f64x2(u[q], u[q + 4], 0x44);
        r[col[q][1]] = _mm512_shuffle_f64x2(u[q], u[q + 4], 0xee);
    }
}

/* Columns kb..kb+kn (kn <= 8) of A's rows i..i+8G, transposed into t: t[8 (kk G + g) + l] =
 * A(i + 8g + l, kb + kk); rows from nr on read as zero. */
AVX512 static inline void panel_t(int G, int nr, int kn, const double *A, long ars, int i,
                                  int kb, double *t)
{
    const __mmask8 km = (__mmask8)((1u << kn) - 1);
    for (int g = 0; g < G; g++) {
        __m512d r[8];
        for (int l = 0; l < 8; l++)
            r[l] = 8 * g + l < nr ? _mm512_maskz_loadu_pd(km, A + (i + 8 * g + l) * ars + kb)
                                  : _mm512_setzero_pd();
        transpose8(r);
        for (int kk = 0; kk < 8; kk++)
            _mm512_store_pd(t + 8 * (kk * G + g), r[kk]);
    }
}

/* Rows i..i+nr (nr <= 8G) of C's columns j0..j0+NC, eight rows a vector (the lanes are rows):
 * G NC sums at once, each the same sum over k as a tile's. A's eight rows at one k are loaded
 * as they lie (ars = 1) or, if tr (acs = 1), transposed from blocks of 8 x 8 (panel_t). */
/* c[g][j] += x[g] b[j] for the G vectors x and the NC numbers at b. */
#define LANES_FMA(NC, G, b)                                                                    \
    for (int j = 0; j < NC; j++) {                                                             \
        __m512d y = _mm512_set1_pd((b)[j]);                                                    \
        for (int g = 0; g < G; g++)                                                            \
            c[g][j] = _mm512_fmadd_pd(x[g], y, c[g][j]);                                       \
    }

#define LANES(NC, G, TR, NAME)                                                                 \
    AVX512 static void NAME(int i, int nr, int j0, int K, const double *A, long ars, long acs,  \
                            const double *B, long ldb, double *C, long ldc, int add)           \
    {                                                                                          \
        __m512d c[G][NC];                                                                      \
        for (int g = 0; g < G; g++)                                                            \
            for (int j = 0; j < NC; j++)                                                       \
                c[g][j] = _mm512_setzero_pd();                                                 \
        __mmask8 mk[G];                                                                        \
        for (int g = 0; g < G; g++) {                                                          \
            int n = nr - 8 * g;                                                                \
            mk[g] = n >= 8 ? 0xff : n > 0 ? (__mmask8)((1u << n) - 1) : 0;                     \
        }                                                                                      \
        if (TR) {                                                                              \
            double t[64 * G] __attribute__((aligned(64)));                                     \
            for (int kb = 0; kb < K; kb += 8) {                                                \
                const int kn = K - kb < 8 ? K - kb : 8;                                        \
                panel_t(G, nr, kn, A, ars, i, kb, t);                                          \
                for (int kk = 0; kk < kn; kk++) {                                              \
                    __m512d x[G];                                                              \
                    for (int g = 0; g < G; g++)                                                \
                        x[g] = _mm512_load_pd(t + 8 * (kk * G + g));                           \
                    LANES_FMA(NC, G, B + (kb + kk) * ldb + j0);                                \
                }                                                                              \
            }                                                                                  \
        } else {                                                                               \
            for (int k = 0; k < K; k++) {                                                      \
                __m512d x[G];                                                                  \
                for (int g = 0; g < G; g++)                                                    \
                    x[g] = _mm512_maskz_loadu_pd(mk[g], A + k * acs + i + 8 * g);              \
                LANES_FMA(NC, G, B + k * ldb + j0);                                            \
            }                                                                                  \
        }                                                                                      \
        const __m512i ix = _mm512_set_epi64(7 * ldc, 6 * ldc, 5 * ldc, 4 * ldc, 3 * ldc,      \
                                            2 * ldc, ldc, 0);                                  \
        _Pragma("GCC unroll 8") for (int g = 0; g < G; g++)                                    \
            _Pragma("GCC unroll 4") for (int j = 0; j < NC; j++) {                             \
                double *cp = C + (i + 8 * g) * ldc + j0 + j;                                   \
                __m512d z = add ? _mm512_mask_i64gather_pd(_mm512_setzero_pd(), mk[g], ix, cp, 8) \
                                : _mm512_setzero_pd();                                         \
                _mm512_mask_i64scatter_pd(cp, mk[g], ix, _mm512_add_pd(c[g][j], z), 8);        \
            }                                                                                  \
    }
#define LANES2(NC, G)                                                                          \
    LANES(NC, G, 0, lanes##NC##x##G)                                                           \
    LANES(NC, G, 1, lanes##NC##x##G##t)
LANES2(1, 8)
LANES2(2, 8)
LANES2(3, 4)
LANES2(4, 4)
LANES2(1, 1)
LANES2(2, 1)
LANES2(3, 1)
LANES2(4, 1)

/* transpose_scalar by blocks of 8 x 8 through registers (a last block of fewer columns
 * masked), the rows past the last multiple of 8 one element at a time. */
AVX512 static void transpose_avx512(int m, int k, const double *W, double *wt)
{
    int j = 0;
    for (; j + 8 <= m; j += 8)
        for (int c = 0; c < k; c += 8) {
            const int kn = k - c < 8 ? k - c : 8;
            const __mmask8 km = (__mmask8)((1u << kn) - 1);
            __m512d r[8];
            for (int l = 0; l < 8; l++)
                r[l] = _mm512_maskz_loadu_pd(km, W + (long)(j + l) * k + c);
            transpose8(r);
            for (int l = 0; l < kn; l++)
                _mm512_storeu_pd(wt + (long)(c + l) * m + j, r[l]);
        }
    for (; j < m; j++)
        for (int c = 0; c < k; c++)
            wt[(long)c * m + j] = W[(long)j * k + c];
}

typedef void lanes_fn(int, int, int, int, const double *, long, long, const double *, long,
                      double *, long, int);

/* Columns j0..N of C (fewer than 16), all rows, by LANES passes of up to four columns: blocks
 * of 8G rows, then of 8; A neither with ars = 1 nor with acs = 1 goes to the AVX2 kernel. */
AVX512 static void narrow_cols(int M, int j0, int N, int K, const double *A, long ars, long acs,
                               const double *B, long ldb, double *C, long ldc, int add)
{
    static lanes_fn *const wide[2][5] = { { NULL, lanes1x8, lanes2x8, lanes3x4, lanes4x4 },
                                          { NULL, lanes1x8t, lanes2x8t, lanes3x4t, lanes4x4t } };
    static lanes_fn *const one[2][5] = { { NULL, lanes1x1, lanes2x1, lanes3x1, lanes4x1 },
                                         { NULL, lanes1x1t, lanes2x1t, lanes3x1t, lanes4x1t } };
    static const int rows[5] = { 0, 64, 64, 32, 32 };
    const int tr = ars != 1;
    if (tr && acs != 1) {
        gemm_avx2(M, N - j0, K, A, ars, acs, B + j0, ldb, C + j0, ldc, add);
        return;
    }
    for (int j = j0; j < N; j += 4) {
        const int nc = N - j < 4 ? N - j : 4, R = rows[nc];
        int i = 0;
        for (; i + R <= M; i += R)
            wide[tr][nc](i, R, j, K, A, ars, acs, B, ldb, C, ldc, add);
        for (; i < M; i += 8)
            one[tr][nc](i, M - i < 8 ? M - i : 8, j, K, A, ars, acs, B, ldb, C, ldc, add);
    }
}

/* The AVX-512 kernel: the columns that fill tiles of 16 by tiles of 8 x 16 and 4 x 16, then
 * 2 x 64 (or 1 x 64) and 2 x 16 (1 x 16); the last N mod 16 columns by narrow_cols (the same
 * sums either way). */
AVX512 static void gemm_avx512(int M, int N, int K, const double *A, long ars, long acs,
                               const double *B, long ldb, double *C, long ldc, int add)
{
    const int n16 = N & ~15;
    int i = 0;
    for (; i + 8 <= M; i += 8)
        rows8x16(i, 0, n16, K, A, ars, acs, B, ldb, C, ldc, add);
    for (; i + 4 <= M; i += 4)
        rows4x16(i, 0, n16, K, A, ars, acs, B, ldb, C, ldc, add);
    for (; i + 2 <= M; i += 2)
        rows2x16(i, rows2x64(i, 0, n16, K, A, ars, acs, B, ldb, C, ldc, add), n16, K, A, ars,
                 acs, B, ldb, C, ldc, add);
    if (i < M)
        rows1x16(i, rows1x64(i, 0, n16, K, A, ars, acs, B, ldb, C, ldc, add), n16, K, A, ars,
                 acs, B, ldb, C, ldc, add);
    if (n16 < N)
        narrow_cols(M, n16, N, K, A, ars, acs, B, ldb, C, ldc, add);
}

typedef void gemm_fn(int, int, int, const double *, long, long, const double *, long, double *,
                     long, int);
static gemm_fn *gemm_impl = gemm_scalar;
typedef void transpose_fn(int, int, const double *, double *);
static transpose_fn *transpose_impl = transpose_scalar;

__attribute__((constructor)) static void gemm_select(void)
{
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
        gemm_impl = gemm_avx2;
    if (gemm_impl == gemm_avx2 && __builtin_cpu_supports("avx512f")) {
        gemm_impl = gemm_avx512;
        transpose_impl = transpose_avx512;
    }
}

#endif

void mlp_gemm(int M, int N, int K, const double *A, long ars, long acs, const double *B,
              long ldb, double *C, long ldc, int add)
{
#ifdef MLP_HAVE_AVX2
    gemm_impl(M, N, K, A, ars, acs, B, ldb, C, ldc, add);
#else
    gemm_scalar(M, N, K, A, ars, acs, B, ldb, C, ldc, add);
#endif
}

const char *mlp_gemm_kernel(void)
{
#ifdef MLP_HAVE_AVX2
    return gemm_impl == gemm_avx512 ? "avx512" : gemm_impl == gemm_avx2 ? "avx2" : "scalar";
#else
    return "scalar";
#endif
}

void mlp_transpose(int m, int k, const double *W, double *wt)
{
#ifdef MLP_HAVE_AVX2
    transpose_impl(m, k, W, wt);
#else
    transpose_scalar(m, k, W, wt);
#endif
}

static inline void gemm_from_body(int M, int N, int K, const double *A, long ars, long acs,
                                  const double *B, long ldb, const double *C0, double *C,
                                  long ldc, int fin)
{
    /* blocks of 8 rows x 2 columns: 16 sums advance together */
    int i = 0;
    for (; i + 8 <= M; i += 8) {
        const double *a = A + i * ars;
        int j = 0;
        for (; j + 2 <= N; j += 2) {
            double s[8][2];
            for (int r = 0; r < 8; r++) {
                s[r][0] = C0[(i + r) * ldc + j];
                s[r][1] = C0[(i + r) * ldc + j + 1];
            }
            for (int k = 0; k < K; k++) {
                const double b0 = B[k * ldb + j], b1 = B[k * ldb + j + 1];
                const long o = k * acs;
                for (int r = 0; r < 8; r++) {
                    const double x = a[o + r * ars];
                    s[r][0] = fma(x, b0, s[r][0]);
                    s[r][1] = fma(x, b1, s[r][1]);
                }
            }
            for (int r = 0; r < 8; r++) {
                double *c = C + (i + r) * ldc + j;
                c[0] = fin ? s[r][0] + 0.0 : s[r][0];
                c[1] = fin ? s[r][1] + 0.0 : s[r][1];
            }
        }
        for (; j < N; j++) {
            double s[8];
            for (int r = 0; r < 8; r++)
                s[r] = C0[(i + r) * ldc + j];
            for (int k = 0; k < K; k++) {
                const double b = B[k * ldb + j];
                for (int r = 0; r < 8; r++)
                    s[r] = fma(a[k * acs + r * ars], b, s[r]);
            }
            for (int r = 0; r < 8; r++)
                C[(i + r) * ldc + j] = fin ? s[r] + 0.0 : s[r];
        }
    }
    for (; i < M; i++) {
        const double *a = A + i * ars;
        for (int j = 0; j < N; j++) {
            double s = C0[i * ldc + j];
            for (int k = 0; k < K; k++)
                s = fma(a[k * acs], B[k * ldb + j], s);
            C[i * ldc + j] = fin ? s + 0.0 : s;
        }
    }
}

static void gemm_from_portable(int M, int N, int K, const double *A, long ars, long acs,
                               const double *B, long ldb, const double *C0, double *C, long ldc,
                               int fin)
{
    gemm_from_body(M, N, K, A, ars, acs, B, ldb, C0, C, ldc, fin);
}

#ifdef MLP_HAVE_AVX2
/* The same loops with fma() one instruction. */
AVX2 static void gemm_from_fma(int M, int N, int K, const double *A, long ars, long acs,
                               const double *B, long ldb, const double *C0, double *C, long ldc,
                               int fin)
{
    gemm_from_body(M, N, K, A, ars, acs, B, ldb, C0, C, ldc, fin);
}
#endif

void mlp_gemm_from(int M, int N, int K, const double *A, long ars, long acs, const double *B,
                   long ldb, const double *C0, double *C, long ldc, int fin)
{
#ifdef MLP_HAVE_AVX2
    if (gemm_impl != gemm_scalar) {
        gemm_from_fma(M, N, K, A, ars, acs, B, ldb, C0, C, ldc, fin);
        return;
    }
#endif
    gemm_from_portable(M, N, K, A, ars, acs, B, ldb, C0, C, ldc, fin);
}

void mlp_prod_forward(int blas, int B, int m, int k, const double *in, const double *W,
                      double *wt, double *z)
{
    int fused = blas || k > MLP_GEMM_MAX_K ? 0 : B & ~1;
    if (fused) {
#ifdef MLP_HAVE_AVX2
        transpose_impl(m, k, W, wt);
#else
        transpose_scalar(m, k, W, wt);
#endif
        mlp_gemm(fused, m, k, in, k, 1, wt, m, z, m, 0);
    }
    if (fused < B)
        cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasTrans, B - fused, m, k, 1.0,
                    in + (long)fused * k, k, W, k, 0.0, z + (long)fused * m, m);
}

void mlp_prod_wgrad(int blas, int m, int k, int B, const double *dz, const double *in, double *g)
{
    int fused = blas || B > MLP_GEMM_MAX_K ? 0 : m & ~1;
    if (fused)
        mlp_gemm(fused, k, B, dz, 1, m, in, k, g, k, 1);
    if (fused < m)
        cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, m - fused, k, B, 1.0, dz + fused, m,
                    in, k, 1.0, g + (long)fused * k, k);
}

void mlp_prod_back(int blas, int B, int k, int m, const double *dz, const double *W, double *da)
{
    int fused = blas || m > MLP_GEMM_MAX_K ? 0 : B & ~1;
    if (fused)
        mlp_gemm(fused, k, m, dz, m, 1, W, k, da, k, 0);
    if (fused < B)
        cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, B - fused, k, m, 1.0,
                    dz + (long)fused * m, m, W, k, 0.0, da + (long)fused * k, k);
}

void mlp_prod_wgrad_rows(int m, int u0, int u1, int k, int B, const double *dz,
                         const double *in, double *g)
{
    int fused = m & ~1, f1 = u1 < fused ? u1 : fused;
    if (f1 > u0)
        mlp_gemm(f1 - u0, k, B, dz + u0, 1, m, in, k, g + (long)u0 * k, k, 1);
    if (fused < m && u0 <= fused && fused < u1)
        cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, m - fused, k, B, 1.0, dz + fused, m,
                    in, k, 1.0, g + (long)fused * k, k);
}
