/* Compiled serial N_Vector and band matrix kernels for CVODE (cvode_fast.h; the band LU is
 * in cvode_band.c). Each vector operation keeps SUNDIALS' semantics, including the aliasing
 * it allows (the output may be any of the inputs): every element is read before it is
 * written. */
#include "cvode_fast.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_band.h>

/* The element-wise kernels in AVX2 too where the processor has it, chosen at load time
 * (GCC's function multiversioning). Element-wise sums and products round the same at any
 * width, and no FMA is enabled, so the results do not depend on the processor. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define WIDE __attribute__((target_clones("avx2", "default")))
#else
#define WIDE
#endif

#define D(v) NV_DATA_S(v)
#define N(v) NV_LENGTH_S(v)

/* ---- N_Vector (serial) ---- */

WIDE static void v_linearsum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
    const realtype *xd = D(x), *yd = D(y);
    realtype *zd = D(z);
    sunindextype n = N(x);
    if (b == 1.0) {
        if (a == 1.0) for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] + yd[i];
        else if (a == -1.0) for (sunindextype i = 0; i < n; i++) zd[i] = yd[i] - xd[i];
        else for (sunindextype i = 0; i < n; i++) zd[i] = a * xd[i] + yd[i];
    } else if (a == 1.0) {
        if (b == -1.0) for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] - yd[i];
        else for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] + b * yd[i];
    } else {
        for (sunindextype i = 0; i < n; i++) zd[i] = a * xd[i] + b * yd[i];
    }
}

WIDE static void v_const(realtype c, N_Vector z) {
    realtype *zd = D(z);
    for (sunindextype i = 0, n = N(z); i < n; i++) zd[i] = c;
}

WIDE static void v_prod(N_Vector x, N_Vector y, N_Vector z) {
    const realtype *xd = D(x), *yd = D(y);
    realtype *zd = D(z);
    for (sunindextype i = 0, n = N(x); i < n; i++) zd[i] = xd[i] * yd[i];
}

WIDE static void v_div(N_Vector x, N_Vector y, N_Vector z) {
    const realtype *xd = D(x), *yd = D(y);
    realtype *zd = D(z);
    for (sunindextype i = 0, n = N(x); i < n; i++) zd[i] = xd[i] / yd[i];
}

WIDE static void v_scale(realtype c, N_Vector x, N_Vector z) {
    const realtype *xd = D(x);
    realtype *zd = D(z);
    sunindextype n = N(x);
    if (c == 1.0) {
        if (xd != zd) memcpy(zd, xd, (size_t)n * sizeof *zd);
    } else if (c == -1.0) {
        for (sunindextype i = 0; i < n; i++) zd[i] = -xd[i];
    } else {
        for (sunindextype i = 0; i < n; i++) zd[i] = c * xd[i];
    }
}

WIDE static void v_abs(N_Vector x, N_Vector z) {
    const realtype *xd = D(x);
    realtype *zd = D(z);
    for (sunindextype i = 0, n = N(x); i < n; i++) zd[i] = fabs(xd[i]);
}

WIDE static void v_inv(N_Vector x, N_Vector z) {
    const realtype *xd = D(x);
    realtype *zd = D(z);
    for (sunindextype i = 0, n = N(x); i < n; i++) zd[i] = 1.0 / xd[i];
}

WIDE static void v_addconst(N_Vector x, realtype b, N_Vector z) {
    const realtype *xd = D(x);
    realtype *zd = D(z);
    for (sunindextype i = 0, n = N(x); i < n; i++) zd[i] = xd[i] + b;
}

static realtype v_maxnorm(N_Vector x) {
    const realtype *xd = D(x);
    realtype m = 0.0;
    for (sunindextype i = 0, n = N(x); i < n; i++) {
        realtype a = fabs(xd[i]);
        if (a > m) m = a;
    }
    return m;
}

/* Four partial sums: a single one makes every element wait for the last addition, and the
 * norms are taken several times per step (error test, Newton convergence). */
WIDE static realtype v_wsqrsum(N_Vector x, N_Vector w) {
    const realtype *xd = D(x), *wd = D(w);
    realtype s[4] = { 0.0, 0.0, 0.0, 0.0 };
    sunindextype n = N(x), i = 0;
    for (; i + 4 <= n; i += 4)
        for (int j = 0; j < 4; j++) {
            realtype p = xd[i + j] * wd[i + j];
            s[j] += p * p;
        }
    for (; i < n; i++) {
        realtype p = xd[i] * wd[i];
        s[0] += p * p;
    }
    return (s[0] + s[1]) + (s[2] + s[3]);
}

static realtype v_wrmsnorm(N_Vector x, N_Vector w) {
    return sqrt(v_wsqrsum(x, w) / (realtype)N(x));
}

static realtype v_wsqrsummask(N_Vector x, N_Vector w, N_Vector id) {
    const realtype *xd = D(x), *wd = D(w), *idd = D(id);
    realtype s = 0.0;
    for (sunindextype i = 0, n = N(x); i < n; i++) {
        if (idd[i] > 0.0) {
            realtype p = xd[i] * wd[i];
            s += p * p;
        }
    }
    return s;
}

static realtype v_wrmsnormmask(N_Vector x, N_Vector w, N_Vector id) {
    return sqrt(v_wsqrsummask(x, w, id) / (realtype)N(x));
}

static realtype v_min(N_Vector x) {
    const realtype *xd = D(x);
    realtype m = xd[0];
    for (sunindextype i = 1, n = N(x); i < n; i++)
        if (xd[i] < m) m = xd[i];
    return m;
}

static void v_compare(realtype c, N_Vector x, N_Vector z) {
    const realtype *xd = D(x);
    realtype *zd = D(z);
    for (sunindextype i = 0, n = N(x); i < n; i++) zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
}

static booleantype v_invtest(N_Vector x, N_Vector z) {
    const realtype *xd = D(x);
    realtype *zd = D(z);
    booleantype ok = SUNTRUE;
    for (sunindextype i = 0, n = N(x); i < n; i++) {
        if (xd[i] == 0.0) ok = SUNFALSE;
        else zd[i] = 1.0 / xd[i];
    }
    return ok;
}

/* z = sum_k c[k] X[k]; z may be any X[k]. */
WIDE static int v_linearcombination(int nv, realtype *c, N_Vector *X, N_Vector z) {
    realtype *zd = D(z);
    sunindextype n = N(z);
    if (nv < 1) return -1;
    if (nv == 1) {
        v_scale(c[0], X[0], z);
        return 0;
    }
    if (nv == 2) {
        v_linearsum(c[0], X[0], c[1], X[1], z);
        return 0;
    }
    if (nv > 16) {
        /* not seen in CVODE (at most q + 1 <= 13 vectors); kept exact by pairs */
        const realtype *x0 = D(X[0]);
        realtype *tmp = malloc((size_t)n * sizeof *tmp);
        if (!tmp) return -1;
        for (sunindextype i = 0; i < n; i++) tmp[i] = c[0] * x0[i];
        for (int k = 1; k < nv; k++) {
            const realtype *xk = D(X[k]);
            for (sunindextype i = 0; i < n; i++) tmp[i] += c[k] * xk[i];
        }
        memcpy(zd, tmp, (size_t)n * sizeof *zd);
        free(tmp);
        return 0;
    }
    const realtype *xs[16];
    for (int k = 0; k < nv; k++) xs[k] = D(X[k]);
    for (sunindextype i = 0; i < n; i++) {
        realtype s = c[0] * xs[0][i];
        for (int k = 1; k < nv; k++) s += c[k] * xs[k][i];
        zd[i] = s;
    }
    return 0;
}

/* Z[k] = a[k] x + Y[k]; Z[k] may be Y[k]. */
WIDE static int v_scaleaddmulti(int nv, realtype *a, N_Vector x, N_Vector *Y, N_Vector *Z) {
    const realtype *xd = D(x);
    sunindextype n = N(x);
    for (int k = 0; k < nv; k++) {
        const realtype *yd = D(Y[k]);
        realtype *zd = D(Z[k]);
        realtype ak = a[k];
        for (sunindextype i = 0; i < n; i++) zd[i] = ak * xd[i] + yd[i];
    }
    return 0;
}

static int v_scalevectorarray(int nv, realtype *c, N_Vector *X, N_Vector *Z) {
    for (int k = 0; k < nv; k++) v_scale(c[k], X[k], Z[k]);
    return 0;
}

static int v_linearsumvectorarray(int nv, realtype a, N_Vector *X, realtype b, N_Vector *Y,
                                  N_Vector *Z) {
    for (int k = 0; k < nv; k++) v_linearsum(a, X[k], b, Y[k], Z[k]);
    return 0;
}

static int v_constvectorarray(int nv, realtype c, N_Vector *Z) {
    for (int k = 0; k < nv; k++) v_const(c, Z[k]);
    return 0;
}

void cvf_fast_vector_ops(N_Vector v) {
    N_Vector_Ops o = v->ops;
    o->nvlinearsum = v_linearsum;
    o->nvconst = v_const;
    o->nvprod = v_prod;
    o->nvdiv = v_div;
    o->nvscale = v_scale;
    o->nvabs = v_abs;
    o->nvinv = v_inv;
    o->nvaddconst = v_addconst;
    o->nvmaxnorm = v_maxnorm;
    o->nvmaxnormlocal = v_maxnorm;
    o->nvwrmsnorm = v_wrmsnorm;
    o->nvwrmsnormmask = v_wrmsnormmask;
    o->nvwsqrsumlocal = v_wsqrsum;
    o->nvwsqrsummasklocal = v_wsqrsummask;
    o->nvmin = v_min;
    o->nvminlocal = v_min;
    o->nvcompare = v_compare;
    o->nvinvtest = v_invtest;
    o->nvinvtestlocal = v_invtest;
    o->nvlinearcombination = v_linearcombination;
    o->nvscaleaddmulti = v_scaleaddmulti;
    o->nvscalevectorarray = v_scalevectorarray;
    o->nvlinearsumvectorarray = v_linearsumvectorarray;
    o->nvconstvectorarray = v_constvectorarray;
}

/* ---- band matrix ---- */

#define BC(A) SM_CONTENT_B(A)

static int m_zero(SUNMatrix A) {
    memset(BC(A)->data, 0, (size_t)BC(A)->ldata * sizeof(realtype));
    return 0;
}

/* B = A; B of the same shape (CVODE's saved Jacobian is a clone), else SUNDIALS' copy. */
static int m_copy(SUNMatrix A, SUNMatrix B) {
    if (BC(A)->N != BC(B)->N || BC(A)->M != BC(B)->M || BC(A)->mu != BC(B)->mu ||
        BC(A)->ml != BC(B)->ml || BC(A)->s_mu != BC(B)->s_mu)
        return SUNMatCopy_Band(A, B);
    memcpy(BC(B)->data, BC(A)->data, (size_t)BC(A)->ldata * sizeof(realtype));
    return 0;
}

/* A = c A + I on the band (rows j - mu .. j + ml of column j, as SUNDIALS does). */
static int m_scaleaddi(realtype c, SUNMatrix A) {
    sunindextype n = BC(A)->N, mu = BC(A)->mu, ml = BC(A)->ml, smu = BC(A)->s_mu;
    for (sunindextype j = 0; j < n; j++) {
        realtype *col = BC(A)->cols[j] + smu;
        for (sunindextype i = -mu; i <= ml; i++) col[i] *= c;
        col[0] += 1.0;
    }
    return 0;
}

/* A clone (CVODE's saved Jacobian) gets these operations too. */
static SUNMatrix m_clone(SUNMatrix A) {
    SUNMatrix B = SUNMatClone_Band(A);
    if (B) cvf_fast_band_ops(B);
    return B;
}

void cvf_fast_band_ops(SUNMatrix A) {
    A->ops->clone = m_clone;
    A->ops->zero = m_zero;
    A->ops->copy = m_copy;
    A->ops->scaleaddi = m_scaleaddi;
}
