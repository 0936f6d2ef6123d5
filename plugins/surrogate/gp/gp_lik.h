/* gp: kernels and the log marginal likelihood of a Gaussian process with a constant mean (its
 * generalised-least-squares estimate, profiled out) and a nugget. Private to the plugin (and
 * compiled into test_gp for its gradient check).
 *
 * Hyperparameters theta, all in logs: theta[0..d) = log length scales, theta[d] = log signal
 * variance, theta[d+1] = log noise variance (the nugget). */
#ifndef TN_GP_LIK_H
#define TN_GP_LIK_H

enum { GP_SQEXP = 0, GP_MATERN52 = 1 };

/* The kernel between two points and its radial factor g, such that dk/dlog(l_d) = g s_d and
 * dk/dx_d = -g (x_d - x'_d) / l_d^2, where s_d = ((x_d - x'_d) / l_d)^2. inv_l2 holds 1/l_d^2
 * and sf2 the signal variance. */
double gp_kernel(int kernel, int d, const double *a, const double *b, const double *inv_l2,
                 double sf2, double *g);

/* Workspace for n points: n x n and 2n doubles. */
typedef struct gp_ws {
    int n;
    double *K, *rhs;
} gp_ws;

int gp_ws_alloc(gp_ws *ws, int n);
void gp_ws_free(gp_ws *ws);

/* The log marginal likelihood of y (n) at the points x (n x d) for theta (d + 2 entries), with
 * its gradient w.r.t. theta in grad (d + 2 entries) if grad is not NULL, and the estimated
 * constant mean in *mean if mean is not NULL. -INFINITY if the covariance is not positive
 * definite. */
double gp_loglik(int kernel, int n, int d, const double *x, const double *y, const double *theta,
                 double *grad, double *mean, gp_ws *ws);

/* The fitted quantities for theta: the Cholesky factor L of the covariance (n x n, row-major,
 * lower triangle), alpha = K^-1 (y - mean) and the mean. 0, or -1 if K is not positive
 * definite. */
int gp_factor(int kernel, int n, int d, const double *x, const double *y, const double *theta,
              double *L, double *alpha, double *mean);

/* Only the Cholesky factor for theta (as gp_factor, without y). */
int gp_cholesky(int kernel, int n, int d, const double *x, const double *theta, double *L);

#endif
