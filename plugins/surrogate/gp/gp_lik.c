/* gp: kernels, the covariance matrix, its Cholesky factor (LAPACKE) and the log marginal
 * likelihood with its analytic gradient. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "gp_lik.h"

double gp_kernel(int kernel, int d, const double *a, const double *b, const double *inv_l2,
                 double sf2, double *g)
{
    double r2 = 0;
    for (int k = 0; k < d; k++) {
        double e = a[k] - b[k];
        r2 += e * e * inv_l2[k];
    }
    if (kernel == GP_MATERN52) {
        double q = sqrt(5.0 * r2), e = exp(-q);
        if (g)
            *g = sf2 * (5.0 / 3.0) * (1.0 + q) * e;
        return sf2 * (1.0 + q + q * q / 3.0) * e;
    }
    double k = sf2 * exp(-0.5 * r2);
    if (g)
        *g = k;
    return k;
}

int gp_ws_alloc(gp_ws *ws, int n)
{
    ws->n = n;
    ws->K = malloc(sizeof(double) * (size_t)n * (size_t)n);
    ws->rhs = malloc(sizeof(double) * 2 * (size_t)n);
    if (!ws->K || !ws->rhs) {
        gp_ws_free(ws);
        return -1;
    }
    return 0;
}

void gp_ws_free(gp_ws *ws)
{
    free(ws->K);
    free(ws->rhs);
    ws->K = ws->rhs = NULL;
}

static void unpack(int d, const double *theta, double *inv_l2, double *sf2, double *sn2)
{
    for (int k = 0; k < d; k++)
        inv_l2[k] = exp(-2.0 * theta[k]);
    *sf2 = exp(theta[d]);
    *sn2 = exp(theta[d + 1]);
}

/* The lower triangle of K + sn2 I, row-major. */
static void cov(int kernel, int n, int d, const double *x, const double *theta, double *K)
{
    double inv_l2[64], sf2, sn2;
    unpack(d, theta, inv_l2, &sf2, &sn2);
    for (int i = 0; i < n; i++) {
        const double *xi = x + (long)i * d;
        double *row = K + (long)i * n;
        for (int j = 0; j < i; j++)
            row[j] = gp_kernel(kernel, d, xi, x + (long)j * d, inv_l2, sf2, NULL);
        row[i] = sf2 + sn2;
    }
}

int gp_cholesky(int kernel, int n, int d, const double *x, const double *theta, double *L)
{
    cov(kernel, n, d, x, theta, L);
    if (LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', n, L, n) != 0)
        return -1;
    for (int i = 0; i < n; i++) /* a clean upper triangle */
        memset(L + (long)i * n + i + 1, 0, sizeof(double) * (size_t)(n - i - 1));
    return 0;
}

/* With K factored in L: solves for K^-1 1 and K^-1 y, and forms the GLS mean and alpha. */
static int solve_mean(int n, const double *L, const double *y, double *rhs, double *alpha,
                      double *mean)
{
    for (int i = 0; i < n; i++) {
        rhs[2 * i] = 1.0;
        rhs[2 * i + 1] = y[i];
    }
    if (LAPACKE_dpotrs(LAPACK_ROW_MAJOR, 'L', n, 2, L, n, rhs, 2) != 0)
        return -1;
    double s1 = 0, sy = 0;
    for (int i = 0; i < n; i++) {
        s1 += rhs[2 * i];
        sy += rhs[2 * i + 1];
    }
    double c = sy / s1;
    for (int i = 0; i < n; i++)
        alpha[i] = rhs[2 * i + 1] - c * rhs[2 * i];
    *mean = c;
    return 0;
}

int gp_factor(int kernel, int n, int d, const double *x, const double *y, const double *theta,
              double *L, double *alpha, double *mean)
{
    if (gp_cholesky(kernel, n, d, x, theta, L))
        return -1;
    double *rhs = malloc(sizeof(double) * 2 * (size_t)n);
    if (!rhs)
        return -1;
    int rc = solve_mean(n, L, y, rhs, alpha, mean);
    free(rhs);
    return rc;
}

double gp_loglik(int kernel, int n, int d, const double *x, const double *y, const double *theta,
                 double *grad, double *mean, gp_ws *ws)
{
    double *K = ws->K, *rhs = ws->rhs;
    cov(kernel, n, d, x, theta, K);
    if (LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', n, K, n) != 0)
        return -INFINITY;
    double logdet = 0;
    for (int i = 0; i < n; i++)
        logdet += log(K[(long)i * n + i]);
    double *alpha = malloc(sizeof(double) * (size_t)n);
    if (!alpha)
        return -INFINITY;
    double c = 0;
    if (solve_mean(n, K, y, rhs, alpha, &c)) {
        free(alpha);
        return -INFINITY;
    }
    double quad = 0;
    for (int i = 0; i < n; i++)
        quad += (y[i] - c) * alpha[i];
    double ll = -0.5 * quad - logdet - 0.5 * n * 1.8378770664093454836; /* log(2 pi) */
    if (mean)
        *mean = c;
    if (grad) {
        /* dL/dtheta_j = 1/2 tr((alpha alpha^T - K^-1) dK/dtheta_j); the mean's own derivative
         * vanishes at its estimate. */
        if (LAPACKE_dpotri(LAPACK_ROW_MAJOR, 'L', n, K, n) != 0) {
            free(alpha);
            return -INFINITY;
        }
        double inv_l2[64], sf2, sn2;
        unpack(d, theta, inv_l2, &sf2, &sn2);
        double gl[64] = { 0 }, gsf = 0, gsn = 0;
        for (int i = 0; i < n; i++) {
            const double *xi = x + (long)i * d;
            const double *Ki = K + (long)i * n;
            for (int j = 0; j < i; j++) {
                const double *xj = x + (long)j * d;
                double w = alpha[i] * alpha[j] - Ki[j]; /* counted twice, times 1/2 */
                double g, k = gp_kernel(kernel, d, xi, xj, inv_l2, sf2, &g);
                gsf += w * k;
                double wg = w * g;
                for (int t = 0; t < d; t++) {
                    double e = xi[t] - xj[t];
                    gl[t] += wg * e * e * inv_l2[t];
                }
            }
            double wii = alpha[i] * alpha[i] - Ki[i];
            gsf += 0.5 * wii * sf2;
            gsn += 0.5 * wii * sn2;
        }
        for (int t = 0; t < d; t++)
            grad[t] = gl[t];
        grad[d] = gsf;
        grad[d + 1] = gsn;
    }
    free(alpha);
    return ll;
}
