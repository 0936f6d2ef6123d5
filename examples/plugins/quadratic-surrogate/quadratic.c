/* quadratic: an example surrogate plugin built out of the tree against the installed SDK.
 *
 * A full quadratic response surface per output,
 *
 *   y(x) = c_0 + sum_i c_i x_i + sum_{i<=j} c_ij x_i x_j,
 *
 * that is 1 + d + d(d+1)/2 coefficients for d inputs, fitted by linear least squares with
 * LAPACKE_dgelsd (SVD: a rank-deficient design, such as a two-level factorial where x_i^2
 * equals x_i, gets the minimum-norm solution). The option `lambda` adds a ridge penalty
 * lambda |c|^2 on every coefficient but the constant, as extra rows sqrt(lambda) e_k.
 *
 * The core scales the inputs to [0, 1] and standardises the outputs, so the coefficients are
 * in scaled units. predict gives means and analytic input gradients; it has no variance and
 * says so (TN_ERR_UNSUPPORTED). save writes the coefficients as hex floats, so that a loaded
 * model predicts the same bits. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include <tentacle/plugin.h>
#include <tentacle/surrogate.h>

#define QUAD_PAYLOAD_VERSION 1
#define QUAD_MAX_DIN 64

typedef struct quad {
    /* options */
    double lambda;
    double rcond;
    /* the fitted model: nc coefficients per output, coef[k * dout + o] */
    int din, dout, nc;
    double *coef;
} quad;

static const tn_option quad_options[] = {
    TN_OPT_DOUBLE_(quad, lambda, "lambda", "0", 0, 1e6, NULL,
                   "ridge penalty on every coefficient but the constant (scaled units)"),
    TN_OPT_DOUBLE_(quad, rcond, "rcond", "1e-10", 0, 1, NULL,
                   "singular values below rcond times the largest count as zero"),
    TN_OPT_END,
};

static int ncoef(int d)
{
    return 1 + d + d * (d + 1) / 2;
}

/* The basis at x: 1, x_0 .. x_{d-1}, then x_i x_j for i <= j in row order. */
static void basis(int d, const double *x, double *phi)
{
    int k = 0;
    phi[k++] = 1.0;
    for (int i = 0; i < d; i++)
        phi[k++] = x[i];
    for (int i = 0; i < d; i++)
        for (int j = i; j < d; j++)
            phi[k++] = x[i] * x[j];
}

static void quad_fini(void *state)
{
    quad *q = state;
    free(q->coef);
    q->coef = NULL;
}

static int quad_fit(void *self, tn_context *ctx, int n, int din, int dout, const double *x,
                    const double *y, tn_rng *rng, tn_fit_report *report)
{
    quad *q = self;
    (void)rng; /* the fit is deterministic */
    if (din < 1 || din > QUAD_MAX_DIN || dout < 1 || n < 1)
        return tn_error(ctx, TN_ERR_INVALID, "quadratic: %d samples of %d inputs and %d "
                        "outputs; expected at least one of each and at most %d inputs",
                        n, din, dout, QUAD_MAX_DIN);
    const int nc = ncoef(din);
    const int ridge = q->lambda > 0 ? nc - 1 : 0;
    const int m = n + ridge, ldb_rows = m > nc ? m : nc;
    double *A = calloc((size_t)m * (size_t)nc, sizeof(double));
    double *B = calloc((size_t)ldb_rows * (size_t)dout, sizeof(double));
    double *sv = malloc(sizeof(double) * (size_t)(m < nc ? m : nc));
    double *coef = malloc(sizeof(double) * (size_t)nc * (size_t)dout);
    if (!A || !B || !sv || !coef) {
        free(A);
        free(B);
        free(sv);
        free(coef);
        return tn_error(ctx, TN_ERR_NOMEM, "quadratic: no memory for %d samples", n);
    }
    for (int i = 0; i < n; i++) {
        basis(din, x + (size_t)i * din, A + (size_t)i * nc);
        memcpy(B + (size_t)i * dout, y + (size_t)i * dout, sizeof(double) * (size_t)dout);
    }
    for (int k = 0; k < ridge; k++) /* rows sqrt(lambda) e_{k+1}, right-hand side 0 */
        A[(size_t)(n + k) * nc + (size_t)(k + 1)] = sqrt(q->lambda);
    lapack_int rank = 0;
    lapack_int info = LAPACKE_dgelsd(LAPACK_ROW_MAJOR, m, nc, dout, A, nc, B, dout, sv,
                                     q->rcond, &rank);
    int rc = 0;
    if (info != 0) {
        rc = tn_error(ctx, TN_ERR_SOLVER, "quadratic: LAPACKE_dgelsd failed (info %d) on %d "
                      "samples and %d coefficients", (int)info, n, nc);
    } else {
        memcpy(coef, B, sizeof(double) * (size_t)nc * (size_t)dout);
        if (rank < nc)
            tn_log(ctx, TN_LOG_INFO, "quadratic: %d samples determine %d of the %d "
                   "coefficients; the rest take the minimum-norm solution (more samples or "
                   "lambda > 0 help)", n, (int)rank, nc);
    }
    free(A);
    free(B);
    free(sv);
    if (rc) {
        free(coef);
        return rc;
    }
    free(q->coef);
    q->coef = coef;
    q->din = din;
    q->dout = dout;
    q->nc = nc;

    /* the report: no epochs; the training mean squared error */
    double phi[1 + QUAD_MAX_DIN + QUAD_MAX_DIN * (QUAD_MAX_DIN + 1) / 2], sse = 0;
    for (int i = 0; i < n; i++) {
        basis(din, x + (size_t)i * din, phi);
        for (int o = 0; o < dout; o++) {
            double p = 0;
            for (int k = 0; k < nc; k++)
                p += phi[k] * coef[(size_t)k * dout + o];
            double e = p - y[(size_t)i * dout + o];
            sse += e * e;
        }
    }
    if (report) {
        memset(report, 0, sizeof *report);
        report->epochs = 0;
        report->best_epoch = 0;
        report->train_loss = report->val_loss = NULL;
        report->final_train_loss = sse / ((double)n * dout);
        report->final_val_loss = NAN;
        report->log_likelihood = NAN;
    }
    return 0;
}

static int quad_predict(const void *self, tn_context *ctx, int n, const double *x, double *mean,
                        double *var, double *grad)
{
    const quad *q = self;
    if (!q->coef)
        return tn_error(ctx, TN_ERR_INVALID, "quadratic: predict before fit or load");
    if (var)
        return tn_error(ctx, TN_ERR_UNSUPPORTED, "quadratic: no predictive variance");
    const int d = q->din, dout = q->dout, nc = q->nc;
    double phi[1 + QUAD_MAX_DIN + QUAD_MAX_DIN * (QUAD_MAX_DIN + 1) / 2];
    for (int i = 0; i < n; i++) {
        const double *xi = x + (size_t)i * d;
        basis(d, xi, phi);
        for (int o = 0; o < dout; o++) {
            double p = 0;
            for (int k = 0; k < nc; k++)
                p += phi[k] * q->coef[(size_t)k * dout + o];
            mean[(size_t)i * dout + o] = p;
        }
        if (!grad)
            continue;
        /* d/dx_a: c_a + sum_{i<=j} c_ij (delta_ia x_j + x_i delta_ja) */
        double *g = grad + (size_t)i * dout * d;
        for (int o = 0; o < dout; o++)
            for (int a = 0; a < d; a++)
                g[(size_t)o * d + a] = q->coef[(size_t)(1 + a) * dout + o];
        int k = 1 + d;
        for (int a = 0; a < d; a++)
            for (int b = a; b < d; b++, k++)
                for (int o = 0; o < dout; o++) {
                    double c = q->coef[(size_t)k * dout + o];
                    g[(size_t)o * d + a] += c * xi[b];
                    g[(size_t)o * d + b] += c * xi[a];
                }
    }
    return 0;
}

static int quad_save(const void *self, tn_context *ctx, FILE *f)
{
    const quad *q = self;
    if (!q->coef)
        return tn_error(ctx, TN_ERR_INVALID, "quadratic: save before fit");
    if (fprintf(f, "quadratic %d\ninputs %d\noutputs %d\n", QUAD_PAYLOAD_VERSION, q->din,
                q->dout) < 0 ||
        tn_surr_write_doubles(f, "coef", q->nc * q->dout, q->coef))
        return tn_error(ctx, TN_ERR_IO, "quadratic: write error");
    return 0;
}

static int quad_load(void *self, tn_context *ctx, FILE *f)
{
    quad *q = self;
    int version = 0, din = 0, dout = 0, rc;
    if ((rc = tn_surr_read_int(f, ctx, "quadratic", &version)))
        return rc;
    if (version != QUAD_PAYLOAD_VERSION)
        return tn_error(ctx, TN_ERR_VERSION, "quadratic payload version %d, this plugin reads %d",
                        version, QUAD_PAYLOAD_VERSION);
    if ((rc = tn_surr_read_int(f, ctx, "inputs", &din)) ||
        (rc = tn_surr_read_int(f, ctx, "outputs", &dout)))
        return rc;
    if (din < 1 || din > QUAD_MAX_DIN || dout < 1 || dout > 100000)
        return tn_error(ctx, TN_ERR_IO, "quadratic: %d inputs and %d outputs, expected 1 to %d "
                        "inputs and at least one output", din, dout, QUAD_MAX_DIN);
    const int nc = ncoef(din);
    double *coef = malloc(sizeof(double) * (size_t)nc * (size_t)dout);
    if (!coef)
        return tn_error(ctx, TN_ERR_NOMEM, "quadratic: no memory for %d coefficients", nc);
    if ((rc = tn_surr_read_doubles(f, ctx, "coef", nc * dout, coef))) {
        free(coef);
        return rc;
    }
    free(q->coef);
    q->coef = coef;
    q->din = din;
    q->dout = dout;
    q->nc = nc;
    return 0;
}

static const tn_surrogate_ops quad_ops = {
    .struct_size = sizeof(tn_surrogate_ops),
    .fit = quad_fit,
    .predict = quad_predict,
    .save = quad_save,
    .load = quad_load,
};

static const tn_plugin_desc quad_desc = {
    TN_PLUGIN_DESC_HEAD,
    .kind = TN_KIND_SURROGATE,
    .name = "quadratic",
    .version = "1.0.0",
    .summary = "full quadratic response surface per output (least squares, optional ridge)",
    .options = quad_options,
    .state_size = sizeof(quad),
    .init = NULL,
    .fini = quad_fini,
    .ops = &quad_ops,
    .design = NULL,
};

TN_PLUGIN_DEFINE(&quad_desc);
