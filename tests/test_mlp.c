/* The mlp surrogate through the core wrapper: input gradients against finite differences for
 * each activation, learning a smooth function of four variables, the same fit for the same
 * seed, save and load to the last bit, no variances, and the plugin's own products giving the
 * bits of CBLAS's. */
#include <dlfcn.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/registry.h>
#include <tentacle/host/surr.h>

#include "testutil.h"

static tn_context *ctx;
static tn_registry *reg;
static const tn_plugin_desc *desc;

static void setup(void)
{
    ctx = tn_context_new(7);
    reg = tn_registry_new();
    desc = tt_plugin(reg, ctx, "mlp.so", TN_KIND_SURROGATE, "mlp");
}

static void teardown(void)
{
    tn_registry_free(reg);
    tn_context_free(ctx);
}

/* Four variables with bounds unlike the unit cube, so that the wrapper's scaling matters. */
static tn_space space4(void)
{
    const char *const names[] = { "a", "b", "c", "d" };
    const double lo[] = { -1, 0.5, -2, 10 }, hi[] = { 2, 1.5, 1, 40 };
    return tt_space(4, 2, names, lo, hi);
}

/* y = sin(x1) + x2 x3 - x4^2 on [-1, 1]^4 (variables of space4 mapped there), and a second
 * output 2 x1 - x4. */
static void target(const tn_space *s, const double *x, double *y)
{
    double v[4];
    for (int d = 0; d < 4; d++)
        v[d] = -1 + 2 * (x[d] - s->lo[d]) / (s->hi[d] - s->lo[d]);
    y[0] = sin(v[0]) + v[1] * v[2] - v[3] * v[3];
    y[1] = 2 * v[0] - v[3];
}

static void sample(const tn_space *s, tn_rng *r, int n, double *x, double *y)
{
    for (int i = 0; i < n; i++) {
        for (int d = 0; d < 4; d++)
            x[i * 4 + d] = s->lo[d] + (s->hi[d] - s->lo[d]) * tn_rng_uniform(r);
        target(s, x + i * 4, y + i * 2);
    }
}

static const char *const outnames[] = { "f", "g" };

static tn_surr *fit_small(const char *activation, int epochs)
{
    tn_space s = space4();
    char ep[32];
    snprintf(ep, sizeof ep, "%d", epochs);
    const char *kv[] = { "activation", activation, "max_epochs", ep, "hidden", "16 12", NULL };
    tn_surr *sur = NULL;
    ck_assert_int_eq(tn_surr_new_desc(ctx, desc, kv, &s, &sur), 0);
    tn_rng *r = tn_rng_new(ctx, "data", 0);
    double x[200 * 4], y[200 * 2];
    sample(&s, r, 200, x, y);
    tn_rng_free(r);
    tn_fit_report rep;
    int rc = tn_surr_fit(sur, ctx, 200, x, y, 2, outnames, 3, &rep);
    ck_assert_msg(rc == 0, "fit: %s", tn_errmsg(ctx));
    ck_assert_int_eq(rep.epochs, epochs);
    ck_assert(rep.train_loss && rep.val_loss);
    return sur;
}

START_TEST(gradient_matches_finite_differences)
{
    static const char *acts[] = { "tanh", "relu", "silu" };
    const char *act = acts[_i];
    tn_surr *sur = fit_small(act, 30);
    tn_space s = space4();
    tn_rng *r = tn_rng_new(ctx, "points", 1);
    double worst = 0;
    for (int p = 0; p < 20; p++) {
        double x[4], mean[2], grad[8];
        for (int d = 0; d < 4; d++)
            x[d] = s.lo[d] + (s.hi[d] - s.lo[d]) * (0.05 + 0.9 * tn_rng_uniform(r));
        ck_assert_int_eq(tn_surr_predict(sur, ctx, 1, x, mean, NULL, grad), 0);
        for (int d = 0; d < 4; d++) {
            double h = 1e-6 * (s.hi[d] - s.lo[d]);
            double xp[4], xm[4], mp[2], mm[2];
            memcpy(xp, x, sizeof x);
            memcpy(xm, x, sizeof x);
            xp[d] += h;
            xm[d] -= h;
            ck_assert_int_eq(tn_surr_predict(sur, ctx, 1, xp, mp, NULL, NULL), 0);
            ck_assert_int_eq(tn_surr_predict(sur, ctx, 1, xm, mm, NULL, NULL), 0);
            for (int o = 0; o < 2; o++) {
                double fd = (mp[o] - mm[o]) / (2 * h);
                double err = fabs(fd - grad[o * 4 + d]) / (fabs(fd) + 1e-3);
                if (err > worst)
                    worst = err;
            }
        }
    }
    tn_rng_free(r);
    ck_assert_msg(worst < 1e-5, "%s: worst relative gradient error %g", act, worst);
    tn_surr_free(sur);
}
END_TEST

START_TEST(variance_is_unsupported)
{
    tn_surr *sur = fit_small("tanh", 2);
    double x[4] = { 0, 1, 0, 20 }, mean[2], var[2];
    ck_assert_int_eq(tn_surr_predict(sur, ctx, 1, x, mean, var, NULL), TN_ERR_UNSUPPORTED);
    ck_assert_ptr_nonnull(strstr(tn_errmsg(ctx), "variances"));
    tn_surr_free(sur);
}
END_TEST

START_TEST(same_seed_same_fit)
{
    tn_surr *a = fit_small("tanh", 10), *b = fit_small("tanh", 10);
    tn_space s = space4();
    double x[50 * 4], y[50 * 2], ma[100], mb[100];
    tn_rng *r = tn_rng_new(ctx, "points", 2);
    sample(&s, r, 50, x, y);
    tn_rng_free(r);
    ck_assert_int_eq(tn_surr_predict(a, ctx, 50, x, ma, NULL, NULL), 0);
    ck_assert_int_eq(tn_surr_predict(b, ctx, 50, x, mb, NULL, NULL), 0);
    ck_assert(memcmp(ma, mb, sizeof ma) == 0);
    tn_surr_free(a);
    tn_surr_free(b);
}
END_TEST

/* Fits the paper's recipe (64 64 tanh, Adam 1e-3, batch 64, early stopping on 10%) in the
 * given precision to 2,000 samples of the function; the held-out RMSE of each output over
 * 1,000 others into rmse. */
static void smooth_fit(const char *precision, double rmse[2])
{
    tn_space s = space4();
    tn_surr *sur = NULL;
    const char *kv[] = { "max_epochs", "400", "precision", precision, NULL };
    ck_assert_int_eq(tn_surr_new_desc(ctx, desc, kv, &s, &sur), 0);
    enum { N = 2000, T = 1000 };
    double *x = malloc(sizeof(double) * N * 4), *y = malloc(sizeof(double) * N * 2);
    double *xt = malloc(sizeof(double) * T * 4), *yt = malloc(sizeof(double) * T * 2);
    double *pt = malloc(sizeof(double) * T * 2);
    tn_rng *r = tn_rng_new(ctx, "data", 10);
    sample(&s, r, N, x, y);
    sample(&s, r, T, xt, yt);
    tn_rng_free(r);
    tn_fit_report rep;
    double t0 = tn_now();
    ck_assert_msg(tn_surr_fit(sur, ctx, N, x, y, 2, outnames, 1, &rep) == 0, "%s",
                  tn_errmsg(ctx));
    double t1 = tn_now();
    ck_assert_int_eq(tn_surr_predict(sur, ctx, T, xt, pt, NULL, NULL), 0);
    double se[2] = { 0, 0 };
    for (int i = 0; i < T; i++)
        for (int o = 0; o < 2; o++)
            se[o] += (pt[i * 2 + o] - yt[i * 2 + o]) * (pt[i * 2 + o] - yt[i * 2 + o]);
    rmse[0] = sqrt(se[0] / T);
    rmse[1] = sqrt(se[1] / T);
    printf("mlp smooth function, %s: %d epochs (best %d), val loss %.3g, held-out RMSE %.4g "
           "%.4g, fit %.2f s\n", precision, rep.epochs, rep.best_epoch, rep.final_val_loss,
           rmse[0], rmse[1], t1 - t0);
    ck_assert(rep.best_epoch >= 1 && rep.best_epoch <= rep.epochs);
    ck_assert(rep.final_val_loss == rep.val_loss[rep.best_epoch - 1]);
    free(x);
    free(y);
    free(xt);
    free(yt);
    free(pt);
    tn_surr_free(sur);
}

/* The paper's recipe learns the function to a held-out RMSE below 0.03 (the output's sd is
 * about 0.8). */
START_TEST(learns_smooth_function)
{
    double rmse[2];
    smooth_fit("double", rmse);
    ck_assert_msg(rmse[0] < 0.03, "held-out RMSE %g", rmse[0]);
    ck_assert_msg(rmse[1] < 0.03, "held-out RMSE %g", rmse[1]);
}
END_TEST

START_TEST(save_load_bit_exact)
{
    tn_surr *sur = fit_small("silu", 15);
    const char *dir = tt_tmpdir("mlp_save");
    char path[1024];
    snprintf(path, sizeof path, "%s/m.model", dir);
    ck_assert_msg(tn_surr_save(sur, ctx, path) == 0, "%s", tn_errmsg(ctx));
    tn_surr *back = NULL;
    ck_assert_msg(tn_surr_load_registry(reg, ctx, path, "mlp", &back) == 0, "%s",
                  tn_errmsg(ctx));
    ck_assert_str_eq(tn_surr_plugin_name(back), "mlp");
    ck_assert_int_eq(tn_surr_nout(back), 2);
    ck_assert_str_eq(tn_surr_outname(back, 1), "g");
    tn_space s = space4();
    double x[64 * 4], y[64 * 2], m1[128], m2[128], g1[512], g2[512];
    tn_rng *r = tn_rng_new(ctx, "points", 3);
    sample(&s, r, 64, x, y);
    tn_rng_free(r);
    ck_assert_int_eq(tn_surr_predict(sur, ctx, 64, x, m1, NULL, g1), 0);
    ck_assert_int_eq(tn_surr_predict(back, ctx, 64, x, m2, NULL, g2), 0);
    ck_assert(memcmp(m1, m2, sizeof m1) == 0);
    ck_assert(memcmp(g1, g2, sizeof g1) == 0);
    tn_surr_free(sur);
    tn_surr_free(back);
}
END_TEST

/* A surrogate with the options kv fitted on n samples of the target drawn from stream "data",
 * index data; the fit's seed is seed and its report *rep. */
static tn_surr *fit_kv(const char *const *kv, int n, uint64_t data, uint64_t seed,
                       tn_fit_report *rep)
{
    tn_space s = space4();
    tn_surr *sur = NULL;
    ck_assert_int_eq(tn_surr_new_desc(ctx, desc, kv, &s, &sur), 0);
    double *x = malloc(sizeof(double) * (size_t)n * 4), *y = malloc(sizeof(double) * (size_t)n * 2);
    tn_rng *r = tn_rng_new(ctx, "data", data);
    sample(&s, r, n, x, y);
    tn_rng_free(r);
    ck_assert_msg(tn_surr_fit(sur, ctx, n, x, y, 2, outnames, seed, rep) == 0, "%s",
                  tn_errmsg(ctx));
    free(x);
    free(y);
    return sur;
}

/* Fits n samples with the given layout and kernels; writes the model file's text to *model
 * and the predictions and input gradients of 131 points (a chunk of 128 and an odd rest) to
 * mean and grad. */
static void fit_prec(const char *precision, const char *kernels, const char *threads,
                     const char *hidden, const char *batch, const char *activation, int n,
                     char **model, double *mean, double *grad)
{
    tn_space s = space4();
    const char *kv[] = { "kernels", kernels, "hidden", hidden, "batch_size", batch,
                         "activation", activation, "max_epochs", "4", "threads", threads,
                         "precision", precision, NULL };
    tn_fit_report rep;
    tn_surr *sur = fit_kv(kv, n, 4, 5, &rep);
    ck_assert_int_eq(rep.epochs, 4);
    double px[131 * 4], py[131 * 2];
    tn_rng *r = tn_rng_new(ctx, "points", 5);
    sample(&s, r, 131, px, py);
    tn_rng_free(r);
    ck_assert_int_eq(tn_surr_predict(sur, ctx, 131, px, mean, NULL, grad), 0);
    char path[1024];
    snprintf(path, sizeof path, "%s/%s-%s-%s.model", tt_tmpdir("mlp_kernels"), precision, kernels,
             threads);
    ck_assert_msg(tn_surr_save(sur, ctx, path) == 0, "%s", tn_errmsg(ctx));
    *model = tt_read_file(path);
    ck_assert_ptr_nonnull(*model);
    tn_surr_free(sur);
}

static void fit_threads(const char *kernels, const char *threads, const char *hidden,
                        const char *batch, const char *activation, int n, char **model,
                        double *mean, double *grad)
{
    fit_prec("double", kernels, threads, hidden, batch, activation, n, model, mean, grad);
}

static void fit_with(const char *kernels, const char *hidden, const char *batch,
                     const char *activation, int n, char **model, double *mean, double *grad)
{
    fit_threads(kernels, "1", hidden, batch, activation, n, model, mean, grad);
}

/* The OpenBLAS core in use ("Haswell", ...), or NULL if not known. */
static const char *openblas_core(void)
{
    void *h = dlopen("libopenblas.so.0", RTLD_LAZY | RTLD_NOLOAD);
    if (!h)
        return NULL;
    char *(*corename)(void) = (char *(*)(void))dlsym(h, "openblas_get_corename");
    const char *name = corename ? corename() : NULL;
    dlclose(h);
    return name;
}

/* Six layouts: wide, narrow and odd layers, batches that leave an odd remainder, a batch of
 * more than 256 rows (OpenBLAS splits such sums), each activation. */
static const char *const lay_hidden[] = { "64 64", "16 12", "5 33 7", "1", "64 64", "3 65" };
static const char *const lay_batch[] = { "64", "64", "17", "64", "333", "8" };
static const int lay_n[] = { 378, 250, 199, 101, 500, 61 };
static const char *const lay_act[] = { "tanh", "tanh", "silu", "relu", "tanh", "silu" };

/* kernels = fused (the default: the plugin's products and vector exp) and kernels = blas
 * (CBLAS and libm's exp) give the same model file, predictions and gradients to the last bit,
 * for layouts of wide, narrow and odd layers, batches that leave an odd remainder, a batch of
 * more than 256 rows (OpenBLAS splits such sums), and each activation. */
START_TEST(fused_kernels_match_blas)
{
    const char *const *hidden = lay_hidden, *const *batch = lay_batch, *const *act = lay_act;
    const int *n = lay_n;
    char *ma = NULL, *mb = NULL;
    double mean_a[131 * 2], mean_b[131 * 2], grad_a[131 * 8], grad_b[131 * 8];
    fit_with("blas", hidden[_i], batch[_i], act[_i], n[_i], &ma, mean_a, grad_a);
    fit_with("fused", hidden[_i], batch[_i], act[_i], n[_i], &mb, mean_b, grad_b);
    const char *core = openblas_core();
    if (!core || (strcmp(core, "Haswell") && strcmp(core, "Zen"))) {
        printf("mlp kernels: OpenBLAS core %s, not Haswell's kernel: bits not compared\n",
               core ? core : "unknown");
    } else {
        ck_assert_msg(strcmp(ma, mb) == 0, "hidden %s: the model files differ", hidden[_i]);
        ck_assert(memcmp(mean_a, mean_b, sizeof mean_a) == 0);
        ck_assert(memcmp(grad_a, grad_b, sizeof grad_a) == 0);
    }
    ck_assert_ptr_nonnull(strstr(ma, "params "));
    free(ma);
    free(mb);
}
END_TEST

/* A fit on 2 or 3 threads gives the model file, predictions and gradients of the fit on one, to
 * the last bit: wide, narrow and odd layers, odd batches and remainders (17 rows; a last batch
 * of 1 row; 9), each activation; one per core (0) too. Two threads split each layer by its
 * units where every layer is even (mlp_mp.c: two to four hidden layers, halves of one unit,
 * a last batch of 33 or 51 rows on one thread); three split each product by output element
 * (mlp_par.c), as do two for odd layers. */
START_TEST(threads_same_bits)
{
    static const char *const hidden[] = { "64 64", "16 12", "5 33 7", "64 64", "64 64", "3 65",
                                          "16 12", "8 6 10", "10 14 6 8", "2 2" };
    static const char *const batch[] = { "64", "64", "17", "64", "64", "24",
                                         "64", "64", "24", "16" };
    static const int n[] = { 378, 250, 199, 72, 1000, 61, 250, 199, 300, 120 };
    static const char *const act[] = { "tanh", "relu", "silu", "tanh", "tanh", "silu",
                                       "relu", "silu", "tanh", "relu" };
    static const char *const threads[] = { "2", "3", "2", "2", "0", "3", "2", "2", "2", "2" };
    char *ma = NULL, *mb = NULL;
    double mean_a[131 * 2], mean_b[131 * 2], grad_a[131 * 8], grad_b[131 * 8];
    fit_threads("fused", "1", hidden[_i], batch[_i], act[_i], n[_i], &ma, mean_a, grad_a);
    fit_threads("fused", threads[_i], hidden[_i], batch[_i], act[_i], n[_i], &mb, mean_b, grad_b);
    ck_assert_msg(strcmp(ma, mb) == 0, "hidden %s, %s threads: the model files differ",
                  hidden[_i], threads[_i]);
    ck_assert(memcmp(mean_a, mean_b, sizeof mean_a) == 0);
    ck_assert(memcmp(grad_a, grad_b, sizeof grad_a) == 0);
    free(ma);
    free(mb);
}
END_TEST

/* The parameters in a model file's text: every number after its "params" line. */
static int model_params(const char *text, double *v, int max)
{
    const char *p = strstr(text, "params ");
    ck_assert_ptr_nonnull(p);
    p = strchr(p, '\n');
    int n = 0;
    while (p && *p && n < max) {
        char *end;
        double d = strtod(p, &end);
        if (end == p) {
            p++;
            continue;
        }
        v[n++] = d;
        p = end;
    }
    return n;
}

/* precision = single after 4 epochs: the predictions of the double fit to float's accuracy
 * (the same split, shuffles and initial weights; a product with a wrong index or a lost lane
 * would be far off), every weight a float's exact value, and the same bits when fitted again:
 * wide, narrow and odd layers (the products' masked tails), odd batches and remainders, each
 * activation. */
START_TEST(single_tracks_double)
{
    const char *const *hidden = lay_hidden, *const *batch = lay_batch, *const *act = lay_act;
    const int *n = lay_n;
    static const char *const prec[] = { "double", "single", "single" };
    char *model[3];
    double mean[3][131 * 2], grad[131 * 8];
    for (int run = 0; run < 3; run++)
        fit_prec(prec[run], "fused", "1", hidden[_i], batch[_i], act[_i], n[_i], &model[run],
                 mean[run], grad);
    double worst = 0;
    for (int i = 0; i < 131 * 2; i++) {
        double e = fabs(mean[1][i] - mean[0][i]) / (1 + fabs(mean[0][i]));
        if (e > worst)
            worst = e;
    }
    ck_assert_msg(worst < 1e-4, "hidden %s: single differs from double by %g", hidden[_i], worst);
    ck_assert_msg(worst > 0, "hidden %s: single gave double's bits", hidden[_i]);
    ck_assert_str_eq(model[1], model[2]);
    ck_assert(memcmp(mean[1], mean[2], sizeof mean[1]) == 0);
    static double v[20000];
    int np = model_params(model[1], v, 20000);
    ck_assert_int_ge(np, 9); /* hidden 1: 4 + 1 + 2 + 2 */
    for (int k = 0; k < np; k++)
        ck_assert_msg((double)(float)v[k] == v[k], "parameter %d = %.17g is not a float", k, v[k]);
    for (int run = 0; run < 3; run++)
        free(model[run]);
}
END_TEST

/* The paper's recipe in float32 learns the smooth function as well as in double (held-out
 * RMSE below 0.03, within 10 % of the double fit's). */
START_TEST(single_learns_smooth_function)
{
    double rd[2], rs[2];
    smooth_fit("double", rd);
    smooth_fit("single", rs);
    for (int o = 0; o < 2; o++) {
        ck_assert_msg(rs[o] < 0.03, "single: held-out RMSE %g", rs[o]);
        ck_assert_msg(fabs(rs[o] - rd[o]) < 0.1 * rd[o], "single %g against double %g", rs[o],
                      rd[o]);
    }
}
END_TEST

/* The float fit has kernels of its own and one thread: the other settings are refused. */
START_TEST(single_refuses_blas_and_threads)
{
    tn_space s = space4();
    const char *kv1[] = { "precision", "single", "kernels", "blas", NULL };
    const char *kv2[] = { "precision", "single", "threads", "2", NULL };
    tn_surr *sur = NULL;
    ck_assert_int_eq(tn_surr_new_desc(ctx, desc, kv1, &s, &sur), TN_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(tn_errmsg(ctx), "mlp: precision = single has kernels of its "
                                 "own; kernels = blas applies to precision = double"));
    ck_assert_int_eq(tn_surr_new_desc(ctx, desc, kv2, &s, &sur), TN_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(tn_errmsg(ctx), "mlp: precision = single fits on one thread; "
                                 "threads = 2 applies to precision = double"));
}
END_TEST

/* A fit of 300 samples with lookahead on or off: its model file's text, epochs run, best epoch
 * and loss curves (max_epochs entries, NaN past the end). */
typedef struct look_fit {
    char *model;
    int epochs, best_epoch;
    double train[80], val[80];
} look_fit;

static void fit_look(const char *precision, const char *lookahead, const char *validation,
                     const char *patience, const char *epochs, look_fit *out)
{
    const char *kv[] = { "hidden", "16 12", "batch_size", "32", "max_epochs", epochs,
                         "precision", precision, "lookahead", lookahead, "validation",
                         validation, "patience", patience, "learning_rate", "0.02", NULL };
    tn_fit_report rep;
    tn_surr *sur = fit_kv(kv, 300, 6, 7, &rep);
    out->epochs = rep.epochs;
    out->best_epoch = rep.best_epoch;
    ck_assert_int_le(rep.epochs, 80);
    for (int e = 0; e < 80; e++) {
        out->train[e] = e < rep.epochs ? rep.train_loss[e] : NAN;
        out->val[e] = e < rep.epochs ? rep.val_loss[e] : NAN;
    }
    char path[1024];
    snprintf(path, sizeof path, "%s/%s-%s.model", tt_tmpdir("mlp_lookahead"), precision,
             lookahead);
    ck_assert_msg(tn_surr_save(sur, ctx, path) == 0, "%s", tn_errmsg(ctx));
    out->model = tt_read_file(path);
    ck_assert_ptr_nonnull(out->model);
    tn_surr_free(sur);
}

/* lookahead = true (the validation loss and the shuffles on a second thread, early stopping
 * told one epoch late) gives the fit of lookahead = false to the last bit: the same model
 * file, epochs, best epoch and loss curves, in double and in float, when early stopping ends
 * the fit (patience 3 of up to 80 epochs), when the epochs run out first (patience 80), and
 * without a validation split. */
START_TEST(lookahead_same_bits)
{
    static const char *const prec[] = { "double", "single", "double", "single", "double", "single" };
    static const char *const valid[] = { "0.1", "0.1", "0.1", "0.1", "0", "0" };
    static const char *const pat[] = { "3", "3", "80", "80", "3", "3" };
    look_fit a, b;
    fit_look(prec[_i], "false", valid[_i], pat[_i], "80", &a);
    fit_look(prec[_i], "true", valid[_i], pat[_i], "80", &b);
    if (_i < 2) /* stopped early: the last 3 epochs brought no better loss */
        ck_assert_msg(a.epochs < 80 && a.epochs == a.best_epoch + 3, "%s: %d epochs, best %d",
                      prec[_i], a.epochs, a.best_epoch);
    else
        ck_assert_int_eq(a.epochs, 80);
    ck_assert_int_eq(b.epochs, a.epochs);
    ck_assert_int_eq(b.best_epoch, a.best_epoch);
    ck_assert_msg(strcmp(a.model, b.model) == 0, "%s, validation %s: the model files differ",
                  prec[_i], valid[_i]);
    ck_assert(memcmp(a.train, b.train, sizeof a.train) == 0);
    ck_assert(memcmp(a.val, b.val, sizeof a.val) == 0);
    free(a.model);
    free(b.model);
}
END_TEST

/* The log's lines at INFO, for threads_follow_the_grant. */
static char logged[4096];

static void keep_log(void *user, tn_log_level level, const char *message)
{
    (void)user;
    (void)level;
    size_t n = strlen(logged);
    snprintf(logged + n, sizeof logged - n, "%s\n", message);
}

/* threads = 0 takes two threads (each layer split by its units, or one epoch by epoch,
 * whichever has been faster) where the caller grants two (tn_context_set_threads) and the
 * layers split, else one, with the lookahead's second thread only if two are granted; an
 * explicit count is kept; the model file is the same either way (the 64 64 fits of 250 rows
 * run 4 epochs: two of each way). */
START_TEST(threads_follow_the_grant)
{
    static const int grant[] = { 1, 2, 2, 1, 2, 2 };
    static const char *const threads[] = { "0", "0", "0", "2", "3", "0" };
    static const char *const hidden[] = { "64 64", "64 64", "5 33 7", "64 64", "64 64", "64 64" };
    static const char *const prec[] = { "double", "double", "double", "double", "double", "single" };
    static const char *const says[] = {
        "mlp: fitting on 1 thread\n",
        "mlp: fitting on 2 threads, each layer split by its units, or on 1, epoch by epoch, "
        "whichever has been faster\n",
        "mlp: fitting on 1 thread, the validation loss and the shuffles on a second\n",
        "mlp: fitting on 2 threads, each layer split by its units\n",
        "mlp: fitting on 3 threads, each product split by output element\n",
        "mlp: fitting on 1 thread, the validation loss and the shuffles on a second\n",
    };
    char *ma = NULL, *mb = NULL;
    double mean_a[131 * 2], mean_b[131 * 2], grad_a[131 * 8], grad_b[131 * 8];
    fit_prec(prec[_i], "fused", "1", hidden[_i], "64", "tanh", 250, &ma, mean_a, grad_a);
    logged[0] = 0;
    tn_context_set_log(ctx, keep_log, NULL, TN_LOG_INFO);
    tn_context_set_threads(ctx, grant[_i]);
    ck_assert_int_eq(tn_context_threads(ctx), grant[_i]);
    fit_prec(prec[_i], "fused", threads[_i], hidden[_i], "64", "tanh", 250, &mb, mean_b, grad_b);
    tn_context_set_log(ctx, NULL, NULL, TN_LOG_WARN);
    tn_context_set_threads(ctx, 0);
    ck_assert_msg(strstr(logged, says[_i]), "grant %d, threads %s, hidden %s: logged \"%s\"",
                  grant[_i], threads[_i], hidden[_i], logged);
    ck_assert_msg(strcmp(ma, mb) == 0, "grant %d, threads %s: the model files differ", grant[_i],
                  threads[_i]);
    ck_assert(memcmp(mean_a, mean_b, sizeof mean_a) == 0);
    free(ma);
    free(mb);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("mlp");
    TCase *tc = tcase_create("mlp");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_set_timeout(tc, 600);
    tcase_add_loop_test(tc, gradient_matches_finite_differences, 0, 3);
    tcase_add_test(tc, variance_is_unsupported);
    tcase_add_test(tc, same_seed_same_fit);
    tcase_add_test(tc, learns_smooth_function);
    tcase_add_test(tc, save_load_bit_exact);
    tcase_add_loop_test(tc, fused_kernels_match_blas, 0, 6);
    tcase_add_loop_test(tc, threads_same_bits, 0, 10);
    tcase_add_loop_test(tc, single_tracks_double, 0, 6);
    tcase_add_test(tc, single_learns_smooth_function);
    tcase_add_test(tc, single_refuses_blas_and_threads);
    tcase_add_loop_test(tc, lookahead_same_bits, 0, 6);
    tcase_add_loop_test(tc, threads_follow_the_grant, 0, 6);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
