/* The band LU linear solver of the CVODE plugin (cvode_fast.h): factorisation with threshold
 * partial pivoting in the SUNBandMatrix's own storage, and a packed copy of the factors for
 * the solves, which CVODE makes once per Newton iteration. */
#include "cvode_fast.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_band.h>

#define BC(A) SM_CONTENT_B(A)

/* Threshold partial pivoting: row k stays the pivot row unless an entry below it in column k
 * is larger than |a_kk| / PIV_TAU; the growth of the factors is bounded by (1 + PIV_TAU)
 * per step, as with partial pivoting (PIV_TAU = 1). Fewer swaps keep the rows of U short:
 * each row's last nonzero column is tracked, so the elimination and the solves skip the
 * storage band's empty fill-in. */
#define PIV_TAU 10.0

typedef struct lsband {
    sunindextype n, *piv, *ext; /* ext[k]: last column of U's row k */
    realtype *rdiag;            /* 1 / u_kk */
    realtype *urow;             /* U's row k right of the diagonal over u_kk, packed: s_mu per row */
    realtype *lcol;             /* L's column k below the diagonal, ml per column, zero-padded */
    realtype *work;             /* n + ml + 1: the solution, with room for the padding */
    sunindextype last_flag;
} lsband;

#define LSC(S) ((lsband *)(S)->content)

static SUNLinearSolver_Type ls_type(SUNLinearSolver S) { (void)S; return SUNLINEARSOLVER_DIRECT; }
static SUNLinearSolver_ID ls_id(SUNLinearSolver S) { (void)S; return SUNLINEARSOLVER_CUSTOM; }
static int ls_init(SUNLinearSolver S) { LSC(S)->last_flag = 0; return SUNLS_SUCCESS; }
static sunindextype ls_lastflag(SUNLinearSolver S) { return LSC(S)->last_flag; }

static int ls_space(SUNLinearSolver S, long *lrw, long *liw) {
    *lrw = (long)LSC(S)->n;
    *liw = 2 + 2 * (long)LSC(S)->n;
    return SUNLS_SUCCESS;
}

static int ls_free(SUNLinearSolver S) {
    if (!S) return SUNLS_SUCCESS;
    if (S->content) {
        free(LSC(S)->piv);
        free(LSC(S)->ext);
        free(LSC(S)->rdiag);
        free(LSC(S)->urow);
        free(LSC(S)->lcol);
        free(LSC(S)->work);
        free(S->content);
        S->content = NULL;
    }
    SUNLinSolFreeEmpty(S);
    return SUNLS_SUCCESS;
}

#if defined(__GNUC__)
#define LU_INLINE static inline __attribute__((always_inline))
#else
#define LU_INLINE static inline
#endif

/* LU of the band matrix in place: L's multipliers below the diagonal of each column (not
 * swapped by later pivots, as LAPACK's dgbtrf), U in the storage upper band s_mu = mu + ml
 * (room for every fill-in pivoting can make); piv[k] the row swapped with row k. Inlined with
 * constant bandwidths for the usual narrow bands (ls_setup), so that the compiler unrolls the
 * inner loops; the arithmetic is the same, operation for operation, whichever the bands. */
LU_INLINE int lu_band(lsband *c, SUNMatrix A, const sunindextype ml, const sunindextype mu,
                      const sunindextype smu) {
    sunindextype n = BC(A)->N;
    realtype **cols = BC(A)->cols;
    sunindextype *ext = c->ext;
    /* the fill-in rows above the band start at zero */
    for (sunindextype j = 0; j < n; j++) {
        for (sunindextype r = 0; r < smu - mu; r++) cols[j][r] = 0.0;
        ext[j] = j + mu < n - 1 ? j + mu : n - 1;
    }
    for (sunindextype k = 0; k < n; k++) {
        realtype *ck = cols[k] + smu; /* ck[i - k] = A(i, k) */
        sunindextype last = k + ml < n - 1 ? k + ml : n - 1;
        sunindextype p = k;
        realtype big = fabs(ck[0]);
        for (sunindextype i = k + 1; i <= last; i++)
            if (fabs(ck[i - k]) > big) { big = fabs(ck[i - k]); p = i; }
        if (big == 0.0) return (c->last_flag = k + 1);
        if (p != k && fabs(ck[0]) * PIV_TAU >= big) p = k;
        c->piv[k] = p;
        if (p != k) {
            sunindextype e = ext[k] > ext[p] ? ext[k] : ext[p];
            for (sunindextype j = k; j <= e; j++) {
                realtype *cj = cols[j] + smu;
                realtype t = cj[k - j];
                cj[k - j] = cj[p - j];
                cj[p - j] = t;
            }
            sunindextype t = ext[k];
            ext[k] = ext[p];
            ext[p] = t;
        }
        realtype inv = 1.0 / ck[0];
        c->rdiag[k] = inv;
        sunindextype jend = ext[k];
        for (sunindextype i = k + 1; i <= last; i++) {
            realtype l = ck[i - k];
            if (l == 0.0) continue;
            l *= inv;
            ck[i - k] = l;
            for (sunindextype j = k + 1; j <= jend; j++) {
                realtype *cj = cols[j] + smu;
                cj[i - j] -= l * cj[k - j];
            }
            if (ext[i] < jend) ext[i] = jend;
        }
    }
    /* the factors, packed for the solves */
    for (sunindextype k = 0; k < n; k++) {
        realtype *u = c->urow + k * smu, *l = c->lcol + k * ml;
        const realtype *ck = cols[k] + smu;
        for (sunindextype j = k + 1; j <= ext[k]; j++) u[j - k - 1] = cols[j][smu + k - j] * c->rdiag[k];
        for (sunindextype i = 1; i <= ml; i++) l[i - 1] = k + i < n ? ck[i] : 0.0;
    }
    return (c->last_flag = SUNLS_SUCCESS);
}

static int ls_setup(SUNLinearSolver S, SUNMatrix A) {
    lsband *c = LSC(S);
    const sunindextype ml = BC(A)->ml, mu = BC(A)->mu, smu = BC(A)->s_mu;
    if (BC(A)->N != c->n) return (c->last_flag = SUNLS_ILL_INPUT);
    /* the band of the shipped models' interleaved states (mu 2, ml 3) */
    if (ml == 3 && mu == 2 && smu == 5) return lu_band(c, A, 3, 2, 5);
    return lu_band(c, A, ml, mu, smu);
}

/* The forward substitution with L's columns of ML entries, a fixed count the compiler
 * unrolls for the usual narrow bands. The ML + 1 entries of w that step k touches stay in
 * registers (r[i] = w[k + i]), so the chain from one step to the next is one multiply and
 * one subtraction, not a store and a reload; a pivot swap (rare) goes through memory. The
 * arithmetic is the textbook loop's, operation for operation. It reads b (bd, zero past its
 * end) and writes the solution's vector w, which may be b itself: each entry is read before
 * it is written, so no copy is made. */
#define FORWARD_FIXED(ML)                                                                   \
    do {                                                                                    \
        realtype r[(ML) + 1];                                                               \
        _Pragma("GCC unroll 8") for (int i = 0; i <= (ML); i++) r[i] = i < n ? bd[i] : 0.0; \
        for (sunindextype k = 0; k < n; k++) {                                              \
            const sunindextype d = piv[k] - k;                                              \
            _Pragma("GCC unroll 8") for (int i = 1; i <= (ML); i++) if (d == i) {           \
                realtype t = r[0];                                                          \
                r[0] = r[i];                                                                \
                r[i] = t;                                                                   \
            }                                                                               \
            const realtype t = r[0], *l = lcol + k * (ML);                                  \
            _Pragma("GCC unroll 8") for (int i = 0; i < (ML); i++) r[i] = r[i + 1] - l[i] * t; \
            r[(ML)] = k + 1 + (ML) < n ? bd[k + 1 + (ML)] : 0.0;                            \
            w[k] = t;                                                                       \
        }                                                                                   \
    } while (0)

#define FORWARD(ML)                                                                         \
    for (sunindextype k = 0; k < n; k++) {                                                  \
        sunindextype p = piv[k];                                                            \
        realtype t = w[p];                                                                  \
        w[p] = w[k];                                                                        \
        w[k] = t;                                                                           \
        const realtype *l = lcol + k * (ML);                                                \
        for (sunindextype i = 0; i < (ML); i++) w[k + 1 + i] -= l[i] * t;                   \
    }

/* The back substitution, x_k = w_k / u_kk - sum_j (u_kj / u_kk) x_j, with U's rows scaled by
 * their pivots when packed and the last SMU unknowns found kept in registers (q[j] =
 * x[k + 1 + j]). The terms are subtracted from the farthest to the nearest, so each unknown
 * waits for the one before it through one multiply and one subtraction only. */
#define BACKWARD_FIXED(SMU)                                                                 \
    do {                                                                                    \
        realtype q[(SMU)];                                                                  \
        _Pragma("GCC unroll 8") for (int j = 0; j < (SMU); j++) q[j] = 0.0;                 \
        for (sunindextype k = n - 1; k >= 0; k--) {                                         \
            const realtype *u = urow + k * (SMU);                                           \
            const sunindextype m = ext[k] - k;                                              \
            realtype s = w[k] * rdiag[k];                                                   \
            _Pragma("GCC unroll 8") for (int j = (SMU) - 1; j >= 0; j--) if (j < m) s -= u[j] * q[j]; \
            _Pragma("GCC unroll 8") for (int j = (SMU) - 1; j > 0; j--) q[j] = q[j - 1];    \
            q[0] = s;                                                                       \
            w[k] = s;                                                                       \
        }                                                                                   \
    } while (0)

#define BACKWARD(SMU)                                                                       \
    for (sunindextype k = n - 1; k >= 0; k--) {                                             \
        const realtype *u = urow + k * (SMU), *wk = w + k + 1;                              \
        realtype s = w[k] * rdiag[k];                                                       \
        for (sunindextype j = ext[k] - k - 1; j >= 0; j--) s -= u[j] * wk[j];               \
        w[k] = s;                                                                           \
    }

static int ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol) {
    const lsband *c = LSC(S);
    const sunindextype n = BC(A)->N, ml = BC(A)->ml, smu = BC(A)->s_mu;
    const sunindextype *piv = c->piv, *ext = c->ext;
    const realtype *rdiag = c->rdiag, *lcol = c->lcol, *urow = c->urow;
    realtype *w = c->work;
    (void)tol;
    const realtype *bd = NV_DATA_S(b);
    switch (ml) {
    case 1: w = NV_DATA_S(x); FORWARD_FIXED(1); break;
    case 2: w = NV_DATA_S(x); FORWARD_FIXED(2); break;
    case 3: w = NV_DATA_S(x); FORWARD_FIXED(3); break;
    case 4: w = NV_DATA_S(x); FORWARD_FIXED(4); break;
    default:
        memcpy(w, bd, (size_t)n * sizeof *w);
        for (sunindextype i = 0; i <= ml; i++) w[n + i] = 0.0;
        FORWARD(ml)
    }
    switch (smu) {
    case 2: BACKWARD_FIXED(2); break;
    case 3: BACKWARD_FIXED(3); break;
    case 4: BACKWARD_FIXED(4); break;
    case 5: BACKWARD_FIXED(5); break;
    case 6: BACKWARD_FIXED(6); break;
    default: BACKWARD(smu) break;
    }
    if (w != NV_DATA_S(x)) memcpy(NV_DATA_S(x), w, (size_t)n * sizeof *w);
    return (LSC(S)->last_flag = SUNLS_SUCCESS);
}

SUNLinearSolver cvf_band_solver(SUNMatrix A, SUNContext sun) {
    if (SUNMatGetID(A) != SUNMATRIX_BAND || BC(A)->M != BC(A)->N ||
        BC(A)->s_mu < BC(A)->mu + BC(A)->ml)
        return NULL;
    SUNLinearSolver S = SUNLinSolNewEmpty(sun);
    if (!S) return NULL;
    lsband *c = calloc(1, sizeof *c);
    if (!c) { SUNLinSolFreeEmpty(S); return NULL; }
    S->content = c;
    c->n = BC(A)->N;
    c->piv = malloc((size_t)c->n * sizeof *c->piv);
    c->ext = malloc((size_t)c->n * sizeof *c->ext);
    c->rdiag = malloc((size_t)c->n * sizeof *c->rdiag);
    c->urow = malloc((size_t)c->n * (size_t)(BC(A)->s_mu > 0 ? BC(A)->s_mu : 1) * sizeof *c->urow);
    c->lcol = malloc((size_t)c->n * (size_t)(BC(A)->ml > 0 ? BC(A)->ml : 1) * sizeof *c->lcol);
    c->work = malloc((size_t)(c->n + BC(A)->ml + 1) * sizeof *c->work);
    if (!c->piv || !c->ext || !c->rdiag || !c->urow || !c->lcol || !c->work) {
        ls_free(S);
        return NULL;
    }
    S->ops->gettype = ls_type;
    S->ops->getid = ls_id;
    S->ops->initialize = ls_init;
    S->ops->setup = ls_setup;
    S->ops->solve = ls_solve;
    S->ops->lastflag = ls_lastflag;
    S->ops->space = ls_space;
    S->ops->free = ls_free;
    return S;
}
