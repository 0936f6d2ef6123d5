/* gp: a Gaussian-process surrogate, one process per output: a squared-exponential or Matern
 * 5/2 kernel with anisotropic length scales, a constant mean and a fitted nugget, the
 * hyperparameters by maximum likelihood (NLopt LD_LBFGS on the analytic gradient, in logs,
 * from a default start and `restarts` random ones). Predicts means, variances (of the latent
 * function) and input gradients of the mean, a whole batch in one call (cross-covariances in
 * blocks, the gradients by a BLAS product, the variances by one triangular solve a block).
 * With more than max_points samples it fits on max_points of them: a seeded random subset, or
 * (option `front`) the lowest non-dominated ranks of the outputs first and a seeded random
 * subset of the rest; with hyper_points, the likelihood is maximised on a seeded subset of
 * those and the model factored once on all of them. With warm_start, an instance starts the
 * likelihood maximisation from its previous fit's (or its loaded model's) hyperparameters,
 * with warm_restarts random starts besides. Fit and load run OpenBLAS on one thread, so that
 * the result does not depend on the number of threads. */
#define _POSIX_C_SOURCE 200809L /* strtok_r */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cblas.h>
#include <nlopt.h>

#include <tentacle/pareto.h>
#include <tentacle/surrogate.h>

#include "../blas_one.h"
#include "gp_lik.h"

#define GP_MAX_DIM 32
#define GP_PAYLOAD_VERSION 1
#define GP_CHUNK 256
#define GP_MAX_OUT 64

static const char *const gp_kernel_names[] = { "sqexp", "matern52", NULL };

typedef struct gp_out {
    double theta[GP_MAX_DIM + 2];
    double mean;
    double *alpha;  /* m */
    double *L;      /* m x m Cholesky factor, for variances */
} gp_out;

typedef struct gp {
    /* options */
    int kernel;
    int restarts, max_evals, max_points;
    double noise_min, noise_max, length_min, length_max;
    char front[TN_STR_MAX];
    double front_share;
    int warm_start, warm_restarts, hyper_points;
    /* the senses parsed from front: +1 maximise, -1 minimise, per output; nsense 0: none */
    int nsense;
    signed char sense[GP_MAX_OUT];
    /* the last fit's (or loaded model's) hyperparameters, for warm_start: nwarm outputs of
     * warm_d inputs (0: none yet) */
    int nwarm, warm_d;
    double warm[GP_MAX_OUT][GP_MAX_DIM + 2];
    /* the fitted processes */
    int fkernel, m, d, nout;
    double *x;      /* m x d training points (unit cube) */
    gp_out *out;    /* nout */
} gp;

static const tn_option gp_options[] = {
    TN_OPT_ENUM_(gp, kernel, "kernel", "matern52", gp_kernel_names, "covariance kernel"),
    TN_OPT_INT_(gp, restarts, "restarts", "2", 0, 1000,
                "random starts of the likelihood maximisation besides the default one"),
    TN_OPT_INT_(gp, max_evals, "max_evals", "200", 1, 1000000,
                "likelihood evaluations at most per start"),
    TN_OPT_INT_(gp, max_points, "max_points", "1000", 2, 100000,
                "samples the fit keeps at most (each likelihood evaluation costs O(max_points^3)); "
                "more are subsampled, seeded (see front)"),
    TN_OPT_STRING_(gp, front, "front", "",
                   "with more than max_points samples: the outputs' senses, one 'max' or 'min' "
                   "per output (e.g. 'max max'), to keep the samples of the lowest non-dominated "
                   "ranks first (front_share of max_points), then a seeded random subset of the "
                   "rest; empty: a seeded random subset of all"),
    TN_OPT_DOUBLE_(gp, front_share, "front_share", "0.5", 0, 1, NULL,
                   "the share of max_points that front keeps for the lowest ranks"),
    TN_OPT_INT_(gp, hyper_points, "hyper_points", "0", 0, 100000,
                "points the likelihood maximisation uses at most, a seeded subset of the fit's "
                "(each evaluation costs O(hyper_points^3)); the model is then factored once on "
                "all the fit's points; 0: all"),
    TN_OPT_BOOL_(gp, warm_start, "warm_start", "false",
                 "start the likelihood maximisation from the previous fit's (or the loaded "
                 "model's) hyperparameters, with warm_restarts random starts besides"),
    TN_OPT_INT_(gp, warm_restarts, "warm_restarts", "0", 0, 1000,
                "random starts besides the warm one, when warm_start has hyperparameters to "
                "start from (restarts applies to the first fit)"),
    TN_OPT_DOUBLE_(gp, noise_min, "noise_min", "1e-8", 1e-14, 10, NULL,
                   "smallest nugget (variance, standardised outputs)"),
    TN_OPT_DOUBLE_(gp, noise_max, "noise_max", "0.1", 1e-14, 10, NULL,
                   "largest nugget; equal to noise_min: a fixed nugget"),
    TN_OPT_DOUBLE_(gp, length_min, "length_min", "0.01", 1e-6, 1e6, NULL,
                   "smallest length scale (inputs scaled to [0, 1])"),
    TN_OPT_DOUBLE_(gp, length_max, "length_max", "100", 1e-6, 1e6, NULL, "largest length scale"),
    TN_OPT_END
};

static void gp_clear(gp *g)
{
    if (g->out)
        for (int o = 0; o < g->nout; o++) {
            free(g->out[o].alpha);
            free(g->out[o].L);
        }
    free(g->out);
    free(g->x);
    g->out = NULL;
    g->x = NULL;
    g->m = g->d = g->nout = 0;
}

static void gp_fini(void *state) { gp_clear(state); }

static int gp_init(void *state, tn_context *ctx)
{
    gp *g = state;
    if (g->noise_min > g->noise_max)
        return tn_error(ctx, TN_ERR_INVALID, "gp: noise_min %g is above noise_max %g",
                        g->noise_min, g->noise_max);
    if (g->length_min > g->length_max)
        return tn_error(ctx, TN_ERR_INVALID, "gp: length_min %g is above length_max %g",
                        g->length_min, g->length_max);
    g->nsense = 0;
    char buf[TN_STR_MAX];
    snprintf(buf, sizeof buf, "%s", g->front);
    for (char *save = NULL, *w = strtok_r(buf, " \t,", &save); w; w = strtok_r(NULL, " \t,", &save)) {
        if (g->nsense == GP_MAX_OUT)
            return tn_error(ctx, TN_ERR_INVALID, "gp: front = '%s': more than %d senses",
                            g->front, GP_MAX_OUT);
        if (strcmp(w, "max") && strcmp(w, "min"))
            return tn_error(ctx, TN_ERR_INVALID, "gp: front = '%s': '%s' is not 'max' or 'min'",
                            g->front, w);
        g->sense[g->nsense++] = w[1] == 'a' ? 1 : -1;
    }
    return 0;
}

/* Allocates the fitted model of m points, d inputs and nout outputs. */
static int gp_alloc(gp *g, int m, int d, int nout)
{
    gp_clear(g);
    g->x = malloc(sizeof(double) * (size_t)m * (size_t)d);
    g->out = calloc((size_t)nout, sizeof(gp_out));
    if (!g->x || !g->out)
        return -1;
    g->m = m;
    g->d = d;
    g->nout = nout;
    for (int o = 0; o < nout; o++) {
        g->out[o].alpha = malloc(sizeof(double) * (size_t)m);
        g->out[o].L = malloc(sizeof(double) * (size_t)m * (size_t)m);
        if (!g->out[o].alpha || !g->out[o].L)
            return -1;
    }
    return 0;
}

/* --- the likelihood maximisation --- */

typedef struct gp_obj {
    int kernel, n, d, np;    /* np: the optimised parameters (d + 2, or d + 1: fixed nugget) */
    const double *x, *y;
    double log_noise;        /* the fixed nugget's log, when np == d + 1 */
    gp_ws *ws;
    nlopt_opt opt;
    int evals;
    double best;
    double best_theta[GP_MAX_DIM + 2];
} gp_obj;

static double objective(unsigned np, const double *z, double *grad, void *data)
{
    gp_obj *o = data;
    double theta[GP_MAX_DIM + 2], g[GP_MAX_DIM + 2];
    memcpy(theta, z, sizeof(double) * np);
    if ((int)np == o->d + 1)
        theta[o->d + 1] = o->log_noise;
    o->evals++;
    if (tn_interrupted())
        nlopt_force_stop(o->opt);
    double ll = gp_loglik(o->kernel, o->n, o->d, o->x, o->y, theta, grad ? g : NULL, NULL, o->ws);
    if (!isfinite(ll)) {
        if (grad)
            memset(grad, 0, sizeof(double) * np);
        return -1e300;
    }
    if (grad)
        memcpy(grad, g, sizeof(double) * np);
    if (ll > o->best) {
        o->best = ll;
        memcpy(o->best_theta, theta, sizeof theta);
    }
    return ll;
}

/* Fits one output: the best hyperparameters of the starts into theta (d + 2). The first start
 * is warm (d + 2 log-hyperparameters, clamped into the bounds) if not NULL, else the default
 * one; then `restarts` random ones. */
static int fit_output(gp *g, tn_context *ctx, int n, int d, const double *x, const double *y,
                      tn_rng *rng, gp_ws *ws, const double *warm, int restarts, double *theta,
                      int *evals, double *ll)
{
    const int fixed = g->noise_min == g->noise_max;
    const int np = fixed ? d + 1 : d + 2;
    double lb[GP_MAX_DIM + 2], ub[GP_MAX_DIM + 2], z[GP_MAX_DIM + 2];
    for (int k = 0; k < d; k++) {
        lb[k] = log(g->length_min);
        ub[k] = log(g->length_max);
    }
    lb[d] = log(1e-3);
    ub[d] = log(1e3);
    lb[d + 1] = log(g->noise_min);
    ub[d + 1] = log(g->noise_max);
    gp_obj o;
    memset(&o, 0, sizeof o);
    o.kernel = g->kernel;
    o.n = n;
    o.d = d;
    o.np = np;
    o.x = x;
    o.y = y;
    o.log_noise = log(g->noise_min);
    o.ws = ws;
    o.best = -INFINITY;
    nlopt_opt opt = nlopt_create(NLOPT_LD_LBFGS, (unsigned)np);
    if (!opt)
        return tn_error(ctx, TN_ERR_NOMEM, "gp: cannot create the NLopt optimizer");
    o.opt = opt;
    nlopt_set_max_objective(opt, objective, &o);
    nlopt_set_lower_bounds(opt, lb);
    nlopt_set_upper_bounds(opt, ub);
    nlopt_set_ftol_rel(opt, 1e-9);
    nlopt_set_xtol_rel(opt, 1e-6);
    nlopt_set_maxeval(opt, g->max_evals);
    for (int s = 0; s <= restarts; s++) {
        for (int k = 0; k < d; k++) {
            double lo = log(0.05), hi = log(2.0);
            z[k] = s == 0 ? log(0.3) : lo + (hi - lo) * tn_rng_uniform(rng);
        }
        z[d] = s == 0 ? 0.0 : log(0.3) + (log(3.0) - log(0.3)) * tn_rng_uniform(rng);
        if (!fixed) {
            double lo = log(1e-8), hi = log(1e-2);
            z[d + 1] = s == 0 ? log(1e-4) : lo + (hi - lo) * tn_rng_uniform(rng);
        }
        if (s == 0 && warm)
            memcpy(z, warm, sizeof(double) * (size_t)np);
        for (int k = 0; k < np; k++)
            z[k] = z[k] < lb[k] ? lb[k] : z[k] > ub[k] ? ub[k] : z[k];
        double f = 0;
        nlopt_result r = nlopt_optimize(opt, z, &f);
        if (tn_interrupted()) {
            nlopt_destroy(opt);
            return tn_error(ctx, TN_ERR_INTERRUPTED, "gp: fit interrupted");
        }
        tn_log(ctx, TN_LOG_DEBUG, "gp: start %d: log-likelihood %.10g (nlopt %d)", s, f, (int)r);
    }
    nlopt_destroy(opt);
    *evals += o.evals;
    if (!isfinite(o.best))
        return tn_error(ctx, TN_ERR_SOLVER, "gp: the covariance is not positive definite at "
                        "any hyperparameters tried; raise noise_min (%g)", g->noise_min);
    memcpy(theta, o.best_theta, sizeof(double) * (size_t)(d + 2));
    *ll = o.best;
    return 0;
}

/* --- fit, predict, save, load --- */

static void shuffle(int *v, int n, tn_rng *rng)
{
    for (int i = n - 1; i > 0; i--) {
        int j = (int)tn_rng_uniform_int(rng, (unsigned long)i + 1);
        int t = v[i];
        v[i] = v[j];
        v[j] = t;
    }
}

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

typedef struct rank_pos {
    int rank, pos;
} rank_pos;

static int cmp_rank_pos(const void *a, const void *b)
{
    const rank_pos *p = a, *q = b;
    if (p->rank != q->rank)
        return (p->rank > q->rank) - (p->rank < q->rank);
    return (p->pos > q->pos) - (p->pos < q->pos);
}

/* Reorders the shuffled indices idx (n) so that its first m are the `keep` samples of the
 * lowest non-dominated ranks of the outputs (in the senses of g->front; ties within a rank in
 * the shuffled order) followed by the first m - keep others of the shuffled order. */
static int front_first(const gp *g, int n, int dout, const double *y, int keep, int m, int *idx)
{
    double *f = malloc(sizeof(double) * (size_t)n * (size_t)dout);
    int *rank = malloc(sizeof(int) * (size_t)n), *out = malloc(sizeof(int) * (size_t)n);
    rank_pos *rp = malloc(sizeof(rank_pos) * (size_t)n);
    unsigned char *taken = calloc((size_t)n, 1);
    int rc = (!f || !rank || !out || !rp || !taken) ? TN_ERR_NOMEM : 0;
    for (long i = 0; !rc && i < (long)n * dout; i++) /* minimisation form */
        f[i] = -g->sense[i % dout] * y[i];
    if (!rc && tn_pareto_rank(n, dout, f, rank) < 0)
        rc = TN_ERR_NOMEM;
    if (!rc) {
        for (int p = 0; p < n; p++)
            rp[p] = (rank_pos){ rank[idx[p]], p };
        qsort(rp, (size_t)n, sizeof *rp, cmp_rank_pos);
        int k = 0;
        for (; k < keep; k++) {
            out[k] = idx[rp[k].pos];
            taken[rp[k].pos] = 1;
        }
        for (int p = 0; p < n && k < m; p++)
            if (!taken[p])
                out[k++] = idx[p];
        memcpy(idx, out, sizeof(int) * (size_t)m);
    }
    free(f);
    free(rank);
    free(out);
    free(rp);
    free(taken);
    return rc;
}

/* Keeps the fitted hyperparameters for the next warm start. */
static void remember(gp *g)
{
    g->nwarm = g->nout <= GP_MAX_OUT ? g->nout : 0;
    g->warm_d = g->d;
    for (int o = 0; o < g->nwarm; o++)
        memcpy(g->warm[o], g->out[o].theta, sizeof g->warm[o]);
}

static int fit_run(gp *g, tn_context *ctx, int n, int din, int dout, const double *x,
                   const double *y, tn_rng *rng, tn_fit_report *report, int *idx, double *yo)
{
    /* The seeded subset (in sample order) when there are more than max_points samples. */
    int m = n;
    for (int i = 0; i < n; i++)
        idx[i] = i;
    if (n > g->max_points) {
        if (g->nsense && g->nsense != dout)
            return tn_error(ctx, TN_ERR_INVALID, "gp: front = '%s' gives %d senses for %d "
                            "outputs", g->front, g->nsense, dout);
        shuffle(idx, n, rng);
        m = g->max_points;
        if (g->nsense) {
            int keep = (int)lround(g->front_share * m);
            int rc = front_first(g, n, dout, y, keep, m, idx);
            if (rc)
                return tn_error(ctx, rc, "gp: no memory to rank %d samples", n);
            tn_log(ctx, TN_LOG_INFO, "gp: fitting on %d of the %d samples: the %d of the lowest "
                   "non-dominated ranks and %d at random", m, n, keep, m - keep);
        } else {
            tn_log(ctx, TN_LOG_INFO, "gp: fitting on a random subset of %d of the %d samples", m,
                   n);
        }
        qsort(idx, (size_t)m, sizeof(int), cmp_int);
    }
    if (gp_alloc(g, m, din, dout))
        return tn_error(ctx, TN_ERR_NOMEM, "gp: no memory for %d points", m);
    g->fkernel = g->kernel;
    for (int i = 0; i < m; i++)
        memcpy(g->x + (long)i * din, x + (long)idx[i] * din, sizeof(double) * (size_t)din);
    /* The likelihood's points: all m, or a seeded subset of hyper_points of them (in order). */
    const int h = g->hyper_points > 0 && g->hyper_points < m ? g->hyper_points : m;
    int *hidx = NULL;
    double *xh = g->x, *yh = yo;
    if (h < m) {
        hidx = malloc(sizeof(int) * (size_t)m);
        xh = malloc(sizeof(double) * (size_t)h * (size_t)din);
        yh = malloc(sizeof(double) * (size_t)h);
        if (!hidx || !xh || !yh) {
            free(hidx);
            free(xh);
            free(yh);
            return tn_error(ctx, TN_ERR_NOMEM, "gp: no memory for %d points", h);
        }
        for (int i = 0; i < m; i++)
            hidx[i] = i;
        shuffle(hidx, m, rng);
        qsort(hidx, (size_t)h, sizeof(int), cmp_int);
        for (int i = 0; i < h; i++)
            memcpy(xh + (long)i * din, g->x + (long)hidx[i] * din, sizeof(double) * (size_t)din);
        tn_log(ctx, TN_LOG_INFO, "gp: hyperparameters from %d of the %d points", h, m);
    }
    gp_ws ws;
    int evals = 0;
    int rc = 0;
    if (gp_ws_alloc(&ws, h))
        rc = tn_error(ctx, TN_ERR_NOMEM, "gp: no memory for a %d x %d covariance", h, h);
    double lltot = 0, mse = 0;
    for (int o = 0; o < dout && !rc; o++) {
        gp_out *out = &g->out[o];
        for (int i = 0; i < m; i++)
            yo[i] = y[(long)idx[i] * dout + o];
        for (int i = 0; hidx && i < h; i++)
            yh[i] = yo[hidx[i]];
        double ll = 0;
        const int warm = g->warm_start && g->nwarm == dout && g->warm_d == din;
        rc = fit_output(g, ctx, h, din, xh, yh, rng, &ws, warm ? g->warm[o] : NULL,
                        warm ? g->warm_restarts : g->restarts, out->theta, &evals, &ll);
        if (rc)
            break;
        if (gp_factor(g->fkernel, m, din, g->x, yo, out->theta, out->L, out->alpha, &out->mean)) {
            rc = tn_error(ctx, TN_ERR_SOLVER, "gp: the covariance of output %d is not positive "
                          "definite at its fitted hyperparameters", o);
            break;
        }
        double sn2 = exp(out->theta[din + 1]);
        for (int i = 0; i < m; i++) { /* the training residual is sn2 alpha */
            double r = sn2 * out->alpha[i];
            mse += r * r;
        }
        lltot += ll;
    }
    gp_ws_free(&ws);
    if (hidx) {
        free(hidx);
        free(xh);
        free(yh);
    }
    if (rc)
        return rc;
    remember(g);
    report->epochs = evals;
    report->best_epoch = evals;
    report->train_loss = NULL;
    report->val_loss = NULL;
    report->final_train_loss = mse / ((double)m * dout);
    report->final_val_loss = NAN;
    report->log_likelihood = lltot;
    return 0;
}

static int gp_fit(void *self, tn_context *ctx, int n, int din, int dout, const double *x,
                  const double *y, tn_rng *rng, tn_fit_report *report)
{
    gp *g = self;
    if (din > GP_MAX_DIM)
        return tn_error(ctx, TN_ERR_INVALID, "gp: %d inputs, at most %d", din, GP_MAX_DIM);
    int *idx = malloc(sizeof(int) * (size_t)n);
    double *yo = malloc(sizeof(double) * (size_t)n);
    if (!idx || !yo) {
        free(idx);
        free(yo);
        return tn_error(ctx, TN_ERR_NOMEM, "gp: no memory for %d samples", n);
    }
    tn_blas_one_begin();
    int rc = fit_run(g, ctx, n, din, dout, x, y, rng, report, idx, yo);
    tn_blas_one_end();
    free(idx);
    free(yo);
    if (rc)
        gp_clear(g);
    return rc;
}

/* Predicts in blocks of GP_CHUNK points, per output: the block's cross-covariances Ks (B x m,
 * from exact differences of coordinates, not the Gram-matrix shortcut, which loses digits near
 * the training points) with the means k . alpha summed as they are made (a separate dgemv was
 * slower: one more pass over Ks), the gradients from the weighted radial factors G (B x m) and
 * G X (dgemm), the variances sf2 - |L^-1 k|^2 from one triangular solve of the block
 * (dtrsm) and the squared norms of its rows. */
static int gp_predict(const void *self, tn_context *ctx, int n, const double *x, double *mean,
                      double *var, double *grad)
{
    const gp *g = self;
    if (!g->out)
        return tn_error(ctx, TN_ERR_INVALID, "gp: predict before fit");
    const int m = g->m, d = g->d, nout = g->nout;
    double *Ks = malloc(sizeof(double) * (size_t)GP_CHUNK * (size_t)m);
    double *G = grad ? malloc(sizeof(double) * (size_t)GP_CHUNK * (size_t)m) : NULL;
    double *GX = grad ? malloc(sizeof(double) * GP_CHUNK * (size_t)d) : NULL;
    if (!Ks || (grad && (!G || !GX))) {
        free(Ks);
        free(G);
        free(GX);
        return tn_error(ctx, TN_ERR_NOMEM, "gp: no memory to predict");
    }
    for (int start = 0; start < n; start += GP_CHUNK) {
        int B = n - start < GP_CHUNK ? n - start : GP_CHUNK;
        const double *U = x + (long)start * d;
        for (int o = 0; o < nout; o++) {
            const gp_out *out = &g->out[o];
            double inv_l2[GP_MAX_DIM];
            for (int k = 0; k < d; k++)
                inv_l2[k] = exp(-2.0 * out->theta[k]);
            const double sf2 = exp(out->theta[d]);
            for (int i = 0; i < B; i++) {
                const double *u = U + (long)i * d;
                double *row = Ks + (long)i * m, *grow = G ? G + (long)i * m : NULL;
                double s = 0;
                for (int j = 0; j < m; j++) {
                    double gj;
                    row[j] = gp_kernel(g->fkernel, d, u, g->x + (long)j * d, inv_l2, sf2, &gj);
                    s += row[j] * out->alpha[j];
                    if (grow)
                        grow[j] = gj * out->alpha[j];
                }
                mean[((long)start + i) * nout + o] = out->mean + s;
            }
            if (grad) {
                /* d mean / d u_k = -sum_j G_ij (u_k - x_jk) / l_k^2 = ((G X)_ik - u_k sum_j G_ij)
                 * / l_k^2 */
                cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, B, d, m, 1.0, G, m, g->x,
                            d, 0.0, GX, d);
                for (int i = 0; i < B; i++) {
                    const double *grow = G + (long)i * m, *u = U + (long)i * d;
                    double sg = 0;
                    for (int j = 0; j < m; j++)
                        sg += grow[j];
                    double *gr = grad + (((long)start + i) * nout + o) * d;
                    for (int k = 0; k < d; k++)
                        gr[k] = (GX[(long)i * d + k] - u[k] * sg) * inv_l2[k];
                }
            }
            if (var) {
                /* rows of Ks L^-T are L^-1 k: the variance is sf2 - |L^-1 k|^2 */
                cblas_dtrsm(CblasRowMajor, CblasRight, CblasLower, CblasTrans, CblasNonUnit, B, m,
                            1.0, out->L, m, Ks, m);
                for (int i = 0; i < B; i++) {
                    const double *row = Ks + (long)i * m;
                    double q = 0;
                    for (int j = 0; j < m; j++)
                        q += row[j] * row[j];
                    double v = sf2 - q;
                    var[((long)start + i) * nout + o] = v > 0 ? v : 0;
                }
            }
        }
    }
    free(Ks);
    free(G);
    free(GX);
    return 0;
}

static int gp_save(const void *self, tn_context *ctx, FILE *f)
{
    const gp *g = self;
    if (!g->out)
        return tn_error(ctx, TN_ERR_INVALID, "gp: save before fit");
    fprintf(f, "gp %d\nkernel %s\npoints %d\ndim %d\nnout %d\n", GP_PAYLOAD_VERSION,
            gp_kernel_names[g->fkernel], g->m, g->d, g->nout);
    int rc = tn_surr_write_doubles(f, "x", g->m * g->d, g->x);
    for (int o = 0; !rc && o < g->nout; o++) {
        rc = tn_surr_write_doubles(f, "theta", g->d + 2, g->out[o].theta);
        if (!rc)
            rc = tn_surr_write_doubles(f, "mean", 1, &g->out[o].mean);
        if (!rc)
            rc = tn_surr_write_doubles(f, "alpha", g->m, g->out[o].alpha);
    }
    return rc ? tn_error(ctx, TN_ERR_IO, "gp: write error") : 0;
}

static int load_run(gp *g, tn_context *ctx, FILE *f)
{
    int version = 0, m = 0, d = 0, nout = 0;
    char word[64];
    int rc = tn_surr_read_int(f, ctx, "gp", &version);
    if (rc)
        return rc;
    if (version != GP_PAYLOAD_VERSION)
        return tn_error(ctx, TN_ERR_VERSION, "gp payload version %d, this plugin reads %d",
                        version, GP_PAYLOAD_VERSION);
    if ((rc = tn_surr_read_word(f, ctx, "kernel", word, sizeof word)))
        return rc;
    int kernel = -1;
    for (int i = 0; gp_kernel_names[i]; i++)
        if (strcmp(word, gp_kernel_names[i]) == 0)
            kernel = i;
    if (kernel < 0)
        return tn_error(ctx, TN_ERR_IO, "gp: unknown kernel '%s'", word);
    if ((rc = tn_surr_read_int(f, ctx, "points", &m)) || (rc = tn_surr_read_int(f, ctx, "dim", &d)) ||
        (rc = tn_surr_read_int(f, ctx, "nout", &nout)))
        return rc;
    if (m < 1 || m > 1000000 || d < 1 || d > GP_MAX_DIM || nout < 1 || nout > 1000)
        return tn_error(ctx, TN_ERR_IO, "gp: %d points, %d inputs, %d outputs: out of range", m,
                        d, nout);
    if (gp_alloc(g, m, d, nout))
        return tn_error(ctx, TN_ERR_NOMEM, "gp: no memory for %d points", m);
    g->fkernel = kernel;
    if ((rc = tn_surr_read_doubles(f, ctx, "x", m * d, g->x)))
        return rc;
    for (int o = 0; o < nout; o++) {
        gp_out *out = &g->out[o];
        if ((rc = tn_surr_read_doubles(f, ctx, "theta", d + 2, out->theta)) ||
            (rc = tn_surr_read_doubles(f, ctx, "mean", 1, &out->mean)) ||
            (rc = tn_surr_read_doubles(f, ctx, "alpha", m, out->alpha)))
            return rc;
        if (gp_cholesky(kernel, m, d, g->x, out->theta, out->L))
            return tn_error(ctx, TN_ERR_IO, "gp: the covariance of output %d is not positive "
                            "definite", o);
    }
    remember(g);
    return 0;
}

static int gp_load(void *self, tn_context *ctx, FILE *f)
{
    gp *g = self;
    tn_blas_one_begin();
    int rc = load_run(g, ctx, f);
    tn_blas_one_end();
    if (rc)
        gp_clear(g);
    return rc;
}

static int gp_dims(const void *self, int *din, int *dout)
{
    const gp *g = self;
    if (!g->out)
        return TN_ERR_INVALID;
    *din = g->d;
    *dout = g->nout;
    return 0;
}

static const tn_surrogate_ops gp_ops = {
    .struct_size = sizeof(tn_surrogate_ops),
    .fit = gp_fit,
    .predict = gp_predict,
    .save = gp_save,
    .load = gp_load,
    .dims = gp_dims,
};

static const tn_plugin_desc gp_desc = {
    TN_PLUGIN_DESC_HEAD,
    .kind = TN_KIND_SURROGATE,
    .name = "gp",
    .version = "1.0.0",
    .summary = "Gaussian process per output (sqexp or Matern 5/2, ML hyperparameters); means, "
               "variances, gradients",
    .options = gp_options,
    .state_size = sizeof(gp),
    .init = gp_init,
    .fini = gp_fini,
    .ops = &gp_ops,
};

TN_PLUGIN_DEFINE(&gp_desc);
