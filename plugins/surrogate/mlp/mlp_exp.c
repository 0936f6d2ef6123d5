/* mlp: exp over arrays with libm's bits, for the activations. glibc (2.28 on) computes exp(x)
 * for 2^-54 <= |x| < 512 as 2^(k/128) exp(r): k = round(x 128/ln2), r = x - k ln2/128 in two
 * parts, a polynomial of degree 5 in r and a table of 2^(i/128) (mlp_exp_table.h, computed by
 * exp_table.py); its FMA build, the one glibc picks on a processor with AVX2 and FMA, rounds
 * after each of the fused multiply-adds below. The same operations four or eight lanes wide
 * give the same bits (the table read by gathers four lanes wide, by 128-bit pairs eight lanes
 * wide); the other arguments go to libm. At load the vector code is checked
 * against libm's exp on arguments that reach every table entry, and libm's exp is used alone
 * if a single bit differs (another libm, another processor). */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "mlp.h"
#include "mlp_exp_table.h"

void mlp_exp_libm(long n, const double *x, double *y)
{
    for (long i = 0; i < n; i++)
        y[i] = exp(x[i]);
}

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>

#define InvLn2N 0x1.71547652b82fep7
#define NegLn2hiN -0x1.62e42fefa0000p-8
#define NegLn2loN -0x1.cf79abc9e3b3ap-47
#define Shift 0x1.8p52
#define C2 0x1.ffffffffffdbdp-2
#define C3 0x1.555555555543cp-3
#define C4 0x1.55555cf172b91p-5
#define C5 0x1.1111167a4d017p-7

/* The arguments of the fast path: 2^-54 <= |x| < 512 (the top 12 bits, sign off). */
#define EXP_LO 0x3c9
#define EXP_SPAN 0x3f

#define EXP_BODY(V, W, SET1, FMA, ADD, MUL, SUB, CAST_I, CAST_D, AND, SLLI, ADDI, LOOKUP)      \
    V kd = FMA(xv, SET1(InvLn2N), SET1(Shift));                                               \
    W ki = CAST_I(kd);                                                                         \
    kd = SUB(kd, SET1(Shift));                                                                 \
    V r = FMA(kd, SET1(NegLn2hiN), xv);                                                        \
    r = FMA(kd, SET1(NegLn2loN), r);                                                           \
    V p23 = FMA(r, SET1(C3), SET1(C2));                                                        \
    W idx = SLLI(AND(ki, 127), 1);                                                             \
    W top = SLLI(ki, 45);                                                                      \
    V tail;                                                                                    \
    W sbits;                                                                                   \
    LOOKUP(idx, tail, sbits);                                                                  \
    sbits = ADDI(sbits, top);                                                                  \
    V t = ADD(r, tail);                                                                        \
    V r2 = MUL(r, r);                                                                          \
    V p45 = FMA(r, SET1(C5), SET1(C4));                                                        \
    V t1 = FMA(p23, r2, t);                                                                    \
    V r4 = MUL(r2, r2);                                                                        \
    V tmp = FMA(r4, p45, t1);                                                                  \
    V scale = CAST_D(sbits);                                                                   \
    V res = FMA(scale, tmp, scale);

#define AND4(v, c) _mm256_and_si256(v, _mm256_set1_epi64x(c))
#define AND8(v, c) _mm512_and_si512(v, _mm512_set1_epi64(c))
#define G4(idx, o) _mm256_i64gather_epi64((const long long *)(mlp_exp_table + (o)), idx, 8)
/* The table's tail and scale bits at the four indices idx (even: entry 2i) by two gathers. */
#define LOOKUP4(idx, tail, sbits)                                                              \
    do {                                                                                       \
        tail = _mm256_castsi256_pd(G4(idx, 0));                                                \
        sbits = G4(idx, 1);                                                                    \
    } while (0)
/* The same at eight indices, the pairs (tail, scale bits) loaded 128 bits at a time through
 * the indices in memory and split by two permutations (faster than two gathers). */
#define PAIR(ix, l) _mm_castsi128_ps(_mm_loadu_si128((const __m128i *)(mlp_exp_table + (ix)[l])))
#define LOOKUP8(idx, tail, sbits)                                                              \
    do {                                                                                       \
        long long ix[8] __attribute__((aligned(64)));                                          \
        _mm512_store_si512(ix, idx);                                                           \
        __m512 q0 = _mm512_castps128_ps512(PAIR(ix, 0));                                       \
        __m512 q1 = _mm512_castps128_ps512(PAIR(ix, 4));                                       \
        q0 = _mm512_insertf32x4(q0, PAIR(ix, 1), 1);                                           \
        q1 = _mm512_insertf32x4(q1, PAIR(ix, 5), 1);                                           \
        q0 = _mm512_insertf32x4(q0, PAIR(ix, 2), 2);                                           \
        q1 = _mm512_insertf32x4(q1, PAIR(ix, 6), 2);                                           \
        q0 = _mm512_insertf32x4(q0, PAIR(ix, 3), 3);                                           \
        q1 = _mm512_insertf32x4(q1, PAIR(ix, 7), 3);                                           \
        const __m512i even = _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0);                      \
        tail = _mm512_permutex2var_pd(_mm512_castps_pd(q0), even, _mm512_castps_pd(q1));       \
        sbits = _mm512_permutex2var_epi64(_mm512_castps_si512(q0),                             \
                                          _mm512_add_epi64(even, _mm512_set1_epi64(1)),        \
                                          _mm512_castps_si512(q1));                            \
    } while (0)

/* 1 where the top 12 bits of x (sign off) are outside the fast path's range. */
static int exp_slow(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return ((u >> 52) & 0x7ff) - EXP_LO >= EXP_SPAN;
}

__attribute__((target("avx2,fma"))) static void exp_avx2(long n, const double *x, double *y)
{
    long i = 0;
    for (; i + 4 <= n; i += 4) {
        __m256d xv = _mm256_loadu_pd(x + i);
        EXP_BODY(__m256d, __m256i, _mm256_set1_pd, _mm256_fmadd_pd, _mm256_add_pd,
                 _mm256_mul_pd, _mm256_sub_pd, _mm256_castpd_si256, _mm256_castsi256_pd,
                 AND4, _mm256_slli_epi64, _mm256_add_epi64, LOOKUP4)
        double xs[4];
        _mm256_storeu_pd(xs, xv);
        _mm256_storeu_pd(y + i, res);
        for (int l = 0; l < 4; l++)
            if (exp_slow(xs[l]))
                y[i + l] = exp(xs[l]);
    }
    for (; i < n; i++)
        y[i] = exp(x[i]);
}

__attribute__((target("avx512f,avx2,fma"))) static void exp_avx512(long n, const double *x,
                                                                   double *y)
{
    long i = 0;
    for (; i + 8 <= n; i += 8) {
        __m512d xv = _mm512_loadu_pd(x + i);
        EXP_BODY(__m512d, __m512i, _mm512_set1_pd, _mm512_fmadd_pd, _mm512_add_pd,
                 _mm512_mul_pd, _mm512_sub_pd, _mm512_castpd_si512, _mm512_castsi512_pd,
                 AND8, _mm512_slli_epi64, _mm512_add_epi64, LOOKUP8)
        __m512i top12 = _mm512_and_si512(_mm512_srli_epi64(_mm512_castpd_si512(xv), 52),
                                         _mm512_set1_epi64(0x7ff));
        __mmask8 slow = _mm512_cmp_epu64_mask(_mm512_sub_epi64(top12, _mm512_set1_epi64(EXP_LO)),
                                              _mm512_set1_epi64(EXP_SPAN), _MM_CMPINT_NLT);
        if (slow) {
            double xs[8];
            _mm512_storeu_pd(xs, xv);
            _mm512_storeu_pd(y + i, res);
            for (int l = 0; l < 8; l++)
                if (exp_slow(xs[l]))
                    y[i + l] = exp(xs[l]);
        } else {
            _mm512_storeu_pd(y + i, res);
        }
    }
    exp_avx2(n - i, x + i, y + i);
}

typedef void exp_fn(long, const double *, double *);
static exp_fn *exp_impl = mlp_exp_libm;

/* 1 if f gives libm's bits on arguments reaching every table entry from both sides of zero,
 * tiny, large and special ones included. */
static int exp_agrees(exp_fn *f)
{
    enum { NX = 2048 };
    double x[NX], y[NX];
    for (int i = 0; i < NX - 8; i++) {
        double u = (i * 0.6180339887498949) - floor(i * 0.6180339887498949);
        x[i] = (i % 2 ? -1 : 1) * (u * 40 + i * 0x1p-7 * 0.6931471805599453);
    }
    const double odd[8] = { 0, 0x1p-60, -0x1p-55, 700, -745.5, 1e-300, INFINITY, 511.9 };
    memcpy(x + NX - 8, odd, sizeof odd);
    f(NX, x, y);
    for (int i = 0; i < NX; i++) {
        double e = exp(x[i]);
        if (memcmp(&e, y + i, sizeof e))
            return 0;
    }
    return 1;
}

__attribute__((constructor)) static void exp_select(void)
{
    __builtin_cpu_init();
    if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma"))
        return;
    if (__builtin_cpu_supports("avx512f") && exp_agrees(exp_avx512))
        exp_impl = exp_avx512;
    else if (exp_agrees(exp_avx2))
        exp_impl = exp_avx2;
}

void mlp_exp(long n, const double *x, double *y)
{
    exp_impl(n, x, y);
}

const char *mlp_exp_kernel(void)
{
    return exp_impl == exp_avx512 ? "avx512" : exp_impl == exp_avx2 ? "avx2" : "libm";
}

#else

void mlp_exp(long n, const double *x, double *y)
{
    mlp_exp_libm(n, x, y);
}

const char *mlp_exp_kernel(void)
{
    return "libm";
}

#endif
