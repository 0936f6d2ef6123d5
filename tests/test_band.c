/* The CVODE plugin's band LU solver (plugins/integrator/sundials/cvode_band.c) against
 * SUNDIALS' own SUNLinSol_Band, for every band shape its unrolled paths cover (ml 0..5,
 * mu 0..5), sizes from 1 to 51, matrices that need pivoting and ones that do not, and
 * repeated solves with one factorisation (as CVODE makes them). */
#include <stdlib.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include "../plugins/integrator/sundials/cvode_fast.h"
#include "testutil.h"

/* a reproducible uniform number in [-1, 1) */
static double draw(unsigned long *s) {
    *s = *s * 6364136223846793005UL + 1442695040888963407UL;
    return (double)(*s >> 11) / 4503599627370496.0 - 1.0;
}

/* A band matrix with entries in [-1, 1): diagonal dominant (no pivot needed), or plain with
 * every fourth diagonal entry a thousand times smaller (threshold pivoting swaps rows). A
 * triangular band (ml or mu 0) with small pivots is ill-conditioned whatever the solver, so
 * the plain matrices are drawn for ml, mu >= 1 only. */
static void fill(SUNMatrix A, int dominant, unsigned long *seed) {
    sunindextype n = SM_COLUMNS_B(A), ml = SM_LBAND_B(A), mu = SM_UBAND_B(A);
    SUNMatZero(A);
    for (sunindextype j = 0; j < n; j++)
        for (sunindextype i = j - mu < 0 ? 0 : j - mu; i <= j + ml && i < n; i++) {
            double v = draw(seed);
            if (i == j && dominant) v = (double)(ml + mu + 2) * (v < 0 ? v - 1 : v + 1);
            if (i == j && !dominant && j % 4 == 1) v *= 1e-3;
            SM_ELEMENT_B(A, i, j) = v;
        }
}

/* |A x - b|_inf / (|A|_inf |x|_inf + |b|_inf) */
static double residual(SUNMatrix A, N_Vector x, N_Vector b) {
    sunindextype n = SM_COLUMNS_B(A), ml = SM_LBAND_B(A), mu = SM_UBAND_B(A);
    double rmax = 0, anorm = 0, xn = 0, bn = 0;
    for (sunindextype i = 0; i < n; i++) {
        double r = -NV_Ith_S(b, i), row = 0;
        for (sunindextype j = i - ml < 0 ? 0 : i - ml; j <= i + mu && j < n; j++) {
            r += SM_ELEMENT_B(A, i, j) * NV_Ith_S(x, j);
            row += fabs(SM_ELEMENT_B(A, i, j));
        }
        rmax = fmax(rmax, fabs(r));
        anorm = fmax(anorm, row);
        xn = fmax(xn, fabs(NV_Ith_S(x, i)));
        bn = fmax(bn, fabs(NV_Ith_S(b, i)));
    }
    return rmax / (anorm * xn + bn);
}

static void check_shape(SUNContext sun, sunindextype n, sunindextype ml, sunindextype mu,
                        int dominant, unsigned long seed) {
    /* storage upper bandwidth mu + ml: room for the fill-in of pivoting */
    SUNMatrix A = SUNBandMatrixStorage(n, mu, ml, mu + ml, sun), A2 = SUNMatClone(A);
    N_Vector b = N_VNew_Serial(n, sun), x = N_VClone(b), x2 = N_VClone(b);
    ck_assert_ptr_nonnull(A);
    fill(A, dominant, &seed);
    SUNMatCopy(A, A2);
    SUNMatrix Afac = SUNMatClone(A), A2fac = SUNMatClone(A);
    SUNMatCopy(A, Afac);
    SUNMatCopy(A2, A2fac);
    SUNLinearSolver S = cvf_band_solver(Afac, sun), R = SUNLinSol_Band(b, A2fac, sun);
    ck_assert_ptr_nonnull(S);
    ck_assert_int_eq(SUNLinSolInitialize(S), 0);
    ck_assert_int_eq(SUNLinSolInitialize(R), 0);
    ck_assert_int_eq(SUNLinSolSetup(S, Afac), 0);
    ck_assert_int_eq(SUNLinSolSetup(R, A2fac), 0);
    /* three right-hand sides against one factorisation */
    for (int rep = 0; rep < 3; rep++) {
        for (sunindextype i = 0; i < n; i++) NV_Ith_S(b, i) = draw(&seed);
        ck_assert_int_eq(SUNLinSolSolve(S, Afac, x, b, 0.0), 0);
        ck_assert_int_eq(SUNLinSolSolve(R, A2fac, x2, b, 0.0), 0);
        double res = residual(A, x, b);
        ck_assert_msg(res < 1e-13, "n %ld ml %ld mu %ld %s rhs %d: residual %g",
                      (long)n, (long)ml, (long)mu, dominant ? "dominant" : "pivoting", rep, res);
        double xn = 0, d = 0;
        for (sunindextype i = 0; i < n; i++) {
            xn = fmax(xn, fabs(NV_Ith_S(x2, i)));
            d = fmax(d, fabs(NV_Ith_S(x, i) - NV_Ith_S(x2, i)));
        }
        ck_assert_msg(d <= 1e-8 * xn, "n %ld ml %ld mu %ld: |x - x_sundials| = %g of %g",
                      (long)n, (long)ml, (long)mu, d, xn);
    }
    SUNLinSolFree(S);
    SUNLinSolFree(R);
    SUNMatDestroy(A);
    SUNMatDestroy(A2);
    SUNMatDestroy(Afac);
    SUNMatDestroy(A2fac);
    N_VDestroy(b);
    N_VDestroy(x);
    N_VDestroy(x2);
}

START_TEST(every_band_shape) {
    SUNContext sun;
    ck_assert_int_eq(SUNContext_Create(NULL, &sun), 0);
    const sunindextype sizes[] = { 1, 2, 5, 17, 51 };
    unsigned long seed = 1;
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++)
        for (sunindextype ml = 0; ml <= 5; ml++)
            for (sunindextype mu = 0; mu <= 5; mu++)
                for (int dominant = 0; dominant <= 1; dominant++) {
                    sunindextype n = sizes[s];
                    if (ml > n - 1 || mu > n - 1) continue;
                    if (!dominant && (ml == 0 || mu == 0)) continue;
                    check_shape(sun, n, ml, mu, dominant, seed++);
                }
    SUNContext_Free(&sun);
}
END_TEST

/* An exactly singular matrix (a zero column) is refused with the column's number, 1-based,
 * as SUNDIALS' band solver does. */
START_TEST(singular_column) {
    SUNContext sun;
    ck_assert_int_eq(SUNContext_Create(NULL, &sun), 0);
    SUNMatrix A = SUNBandMatrixStorage(6, 2, 3, 5, sun);
    unsigned long seed = 7;
    fill(A, 1, &seed);
    for (sunindextype i = 1; i <= 5; i++) SM_ELEMENT_B(A, i, 3) = 0.0; /* rows 3 - mu .. 3 + ml */
    SUNLinearSolver S = cvf_band_solver(A, sun);
    ck_assert_ptr_nonnull(S);
    ck_assert_int_eq(SUNLinSolSetup(S, A), 4);
    ck_assert_int_eq(SUNLinSolLastFlag(S), 4);
    SUNLinSolFree(S);
    SUNMatDestroy(A);
    SUNContext_Free(&sun);
}
END_TEST

static Suite *band_suite(void) {
    Suite *s = suite_create("band");
    TCase *tc = tcase_create("band");
    tcase_add_test(tc, every_band_shape);
    tcase_add_test(tc, singular_column);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(band_suite)
