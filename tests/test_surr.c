/* The core's surrogate wrapper (surr.h) with a probe plugin linked into the test: the scaling
 * of inputs and outputs and its undoing on predict (means, variances, gradients), and the model
 * file: round trip, refusals of another format version, another plugin, another plugin major
 * version, a truncated or foreign file, each naming the file; and no temporary file left. */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/registry.h>
#include <tentacle/host/store.h>
#include <tentacle/host/surr.h>

#include "testutil.h"

/* --- the probe: records what it is given; predicts (o + 1) * sum(u) --- */

typedef struct probe {
    int n, din, dout;
    double umin, umax, ymean[4], yvar[4];
    double c[4];
} probe;

static int probe_fit(void *self, tn_context *ctx, int n, int din, int dout, const double *x,
                     const double *y, tn_rng *rng, tn_fit_report *report)
{
    (void)ctx;
    (void)rng;
    probe *p = self;
    p->n = n;
    p->din = din;
    p->dout = dout;
    p->umin = INFINITY;
    p->umax = -INFINITY;
    for (int i = 0; i < n * din; i++) {
        if (x[i] < p->umin)
            p->umin = x[i];
        if (x[i] > p->umax)
            p->umax = x[i];
    }
    for (int o = 0; o < dout; o++) {
        double m = 0, v = 0;
        for (int i = 0; i < n; i++)
            m += y[i * dout + o] / n;
        for (int i = 0; i < n; i++)
            v += (y[i * dout + o] - m) * (y[i * dout + o] - m) / (n - 1);
        p->ymean[o] = m;
        p->yvar[o] = v;
        p->c[o] = o + 1;
    }
    report->epochs = 1;
    return 0;
}

static int probe_predict(const void *self, tn_context *ctx, int n, const double *x, double *mean,
                         double *var, double *grad)
{
    (void)ctx;
    const probe *p = self;
    for (int i = 0; i < n; i++)
        for (int o = 0; o < p->dout; o++) {
            double s = 0;
            for (int d = 0; d < p->din; d++)
                s += x[i * p->din + d];
            mean[i * p->dout + o] = p->c[o] * s;
            if (var)
                var[i * p->dout + o] = 0.25;
            if (grad)
                for (int d = 0; d < p->din; d++)
                    grad[(i * p->dout + o) * p->din + d] = p->c[o];
        }
    return 0;
}

static int probe_save(const void *self, tn_context *ctx, FILE *f)
{
    (void)ctx;
    const probe *p = self;
    fprintf(f, "probe %d %d\n", p->din, p->dout);
    return tn_surr_write_doubles(f, "c", p->dout, p->c);
}

static int probe_load(void *self, tn_context *ctx, FILE *f)
{
    probe *p = self;
    int rc = tn_surr_read_int(f, ctx, "probe", &p->din);
    if (rc)
        return rc;
    if (fscanf(f, "%d", &p->dout) != 1)
        return tn_error(ctx, TN_ERR_IO, "probe: truncated");
    return tn_surr_read_doubles(f, ctx, "c", p->dout, p->c);
}

static const tn_surrogate_ops probe_ops = { sizeof(tn_surrogate_ops), probe_fit, probe_predict,
                                            probe_save, probe_load, NULL };

static const tn_plugin_desc probe_desc = {
    TN_PLUGIN_DESC_HEAD,
    .kind = TN_KIND_SURROGATE,
    .name = "probe",
    .version = "1.2.0",
    .summary = "test probe",
    .state_size = sizeof(probe),
    .ops = &probe_ops,
};

/* --- fixtures --- */

static tn_context *ctx;
static tn_registry *reg;

static void setup(void)
{
    ctx = tn_context_new(3);
    reg = tn_registry_new();
    ck_assert_msg(tn_registry_add(reg, ctx, &probe_desc, "test") == 0, "%s", tn_errmsg(ctx));
}

static void teardown(void)
{
    tn_registry_free(reg);
    tn_context_free(ctx);
}

static tn_space space(void)
{
    const char *const names[] = { "l", "f", "A" };
    const double lo[] = { 0.1, 0.2, 10 }, hi[] = { 1.0, 2.0, 90 };
    return tt_space(3, 0, names, lo, hi);
}

enum { N = 30 };
static const char *const outnames[] = { "thrust_mN", "velocity_cms" };

/* A fitted probe over space(); x and y (N x 3, N x 2) are filled, the first point at the lower
 * corner and the second at the upper one. */
static tn_surr *fitted(double *x, double *y)
{
    tn_space s = space();
    tn_surr *sur = NULL;
    ck_assert_msg(tn_surr_new_desc(ctx, &probe_desc, NULL, &s, &sur) == 0, "%s", tn_errmsg(ctx));
    tn_rng *r = tn_rng_new(ctx, "data", 0);
    for (int i = 0; i < N; i++) {
        for (int d = 0; d < 3; d++) {
            double t = i == 0 ? 0 : i == 1 ? 1 : tn_rng_uniform(r);
            x[i * 3 + d] = s.lo[d] + (s.hi[d] - s.lo[d]) * t;
        }
        y[i * 2] = 5 + 40 * tn_rng_uniform(r);
        y[i * 2 + 1] = -3 + 0.01 * tn_rng_uniform(r);
    }
    tn_rng_free(r);
    ck_assert_msg(tn_surr_fit(sur, ctx, N, x, y, 2, outnames, 9, NULL) == 0, "%s",
                  tn_errmsg(ctx));
    return sur;
}

START_TEST(scales_inputs_and_outputs)
{
    double x[N * 3], y[N * 2];
    tn_surr *sur = fitted(x, y);
    const probe *p = tn_surr_instance(sur)->state;
    ck_assert_int_eq(p->n, N);
    ck_assert_int_eq(p->din, 3);
    ck_assert_int_eq(p->dout, 2);
    tt_assert_close(p->umin, 0.0, 1e-15);
    tt_assert_close(p->umax, 1.0, 1e-15);
    for (int o = 0; o < 2; o++) {
        tt_assert_close(p->ymean[o], 0.0, 1e-12);
        tt_assert_close(p->yvar[o], 1.0, 1e-12);
    }
    /* predictions in output units: mean_o = m_o + sd_o (o + 1) sum(u), var = sd^2 / 4,
     * grad = sd_o (o + 1) / (hi - lo) */
    double m[2] = { 0, 0 }, sd[2] = { 0, 0 };
    for (int i = 0; i < N; i++)
        for (int o = 0; o < 2; o++)
            m[o] += y[i * 2 + o] / N;
    for (int i = 0; i < N; i++)
        for (int o = 0; o < 2; o++)
            sd[o] += (y[i * 2 + o] - m[o]) * (y[i * 2 + o] - m[o]) / (N - 1);
    sd[0] = sqrt(sd[0]);
    sd[1] = sqrt(sd[1]);
    tn_space s = space();
    double pt[3] = { 0.55, 0.5, 30 }, mean[2], var[2], grad[6];
    ck_assert_int_eq(tn_surr_predict(sur, ctx, 1, pt, mean, var, grad), 0);
    double su = 0;
    for (int d = 0; d < 3; d++)
        su += (pt[d] - s.lo[d]) / (s.hi[d] - s.lo[d]);
    for (int o = 0; o < 2; o++) {
        tt_assert_rel(mean[o], m[o] + sd[o] * (o + 1) * su, 1e-12);
        tt_assert_rel(var[o], sd[o] * sd[o] * 0.25, 1e-12);
        for (int d = 0; d < 3; d++)
            tt_assert_rel(grad[o * 3 + d], sd[o] * (o + 1) / (s.hi[d] - s.lo[d]), 1e-12);
    }
    ck_assert_str_eq(tn_surr_plugin_name(sur), "probe");
    ck_assert_int_eq(tn_surr_output_index(sur, "velocity_cms"), 1);
    tn_surr_free(sur);
}
END_TEST

START_TEST(refuses_bad_data)
{
    tn_space s = space();
    tn_surr *sur = NULL;
    ck_assert_int_eq(tn_surr_new_desc(ctx, &probe_desc, NULL, &s, &sur), 0);
    double x[6] = { 0.5, 1, 20, 0.6, 1, 30 }, y[4] = { 1, 2, NAN, 4 }, m[2];
    ck_assert_int_eq(tn_surr_predict(sur, ctx, 1, x, m, NULL, NULL), TN_ERR_INVALID);
    ck_assert_int_eq(tn_surr_fit(sur, ctx, 2, x, y, 2, outnames, 0, NULL), TN_ERR_NONFINITE);
    ck_assert_ptr_nonnull(strstr(tn_errmsg(ctx), "sample 1"));
    ck_assert_int_eq(tn_surr_fit(sur, ctx, 1, x, y, 2, outnames, 0, NULL), TN_ERR_INVALID);
    ck_assert_int_eq(tn_surr_save(sur, ctx, "/nonexistent/x.model"), TN_ERR_INVALID);
    tn_surr_free(sur);
}
END_TEST

static void model_file(char *path, size_t size, const char *tag)
{
    double x[N * 3], y[N * 2];
    tn_surr *sur = fitted(x, y);
    snprintf(path, size, "%s/s.model", tt_tmpdir(tag));
    ck_assert_msg(tn_surr_save(sur, ctx, path) == 0, "%s", tn_errmsg(ctx));
    tn_surr_free(sur);
}

/* Replaces the first occurrence of from by to in the file. */
static void edit(const char *path, const char *from, const char *to)
{
    char *text = tt_read_file(path);
    ck_assert_ptr_nonnull(text);
    char *at = strstr(text, from);
    ck_assert_ptr_nonnull(at);
    size_t len = strlen(text) + strlen(to) + 1;
    char *out = malloc(len);
    snprintf(out, len, "%.*s%s%s", (int)(at - text), text, to, at + strlen(from));
    ck_assert_int_eq(tt_write_file(path, out), 0);
    free(out);
    free(text);
}

START_TEST(round_trip_and_no_temporary)
{
    char path[1024];
    model_file(path, sizeof path, "surr_round");
    tn_surr *back = NULL;
    ck_assert_msg(tn_surr_load_registry(reg, ctx, path, "probe", &back) == 0, "%s",
                  tn_errmsg(ctx));
    ck_assert_int_eq(tn_surr_nout(back), 2);
    ck_assert_str_eq(tn_surr_outname(back, 0), "thrust_mN");
    double x[N * 3], y[N * 2], m1[N * 2], m2[N * 2];
    tn_surr *sur = fitted(x, y);
    ck_assert_int_eq(tn_surr_predict(sur, ctx, N, x, m1, NULL, NULL), 0);
    ck_assert_int_eq(tn_surr_predict(back, ctx, N, x, m2, NULL, NULL), 0);
    ck_assert(memcmp(m1, m2, sizeof m1) == 0);
    /* saving again over the file leaves only it in the folder */
    ck_assert_int_eq(tn_surr_save(back, ctx, path), 0);
    char dir[1024];
    snprintf(dir, sizeof dir, "%s", path);
    *strrchr(dir, '/') = 0;
    DIR *dp = opendir(dir);
    ck_assert_ptr_nonnull(dp);
    int files = 0;
    struct dirent *e;
    while ((e = readdir(dp)))
        if (e->d_name[0] != '.') {
            ck_assert_str_eq(e->d_name, "s.model");
            files++;
        }
    closedir(dp);
    ck_assert_int_eq(files, 1);
    tn_surr_free(sur);
    tn_surr_free(back);
}
END_TEST

/* Loads path expecting status and a message naming the file and holding what. */
static void refused(const char *path, const char *plugin, int status, const char *what)
{
    tn_surr *s = NULL;
    int rc = tn_surr_load_registry(reg, ctx, path, plugin, &s);
    ck_assert_msg(rc == status, "status %d (%s), expected %d", rc, tn_errmsg(ctx), status);
    ck_assert_ptr_null(s);
    ck_assert_msg(strstr(tn_errmsg(ctx), path) != NULL, "message '%s' does not name %s",
                  tn_errmsg(ctx), path);
    ck_assert_msg(strstr(tn_errmsg(ctx), what) != NULL, "message '%s' does not say '%s'",
                  tn_errmsg(ctx), what);
}

/* A model file whose header fixes c (one free input fewer) over an mlp payload of 4 inputs: the
 * payload's own dimensions (ABI 2.2 dims) disagree with the header, and the load refuses it
 * (the fuzzer's input: predict used to read past the core's 3-input buffer). */
START_TEST(refuses_payload_against_header)
{
    ck_assert_int_ge(tn_registry_scan(reg, ctx, TN_TEST_PLUGIN_DIR), 1);
    refused(TN_TEST_SOURCE_DIR "/fuzz/surrogate/regress-payload-dims", NULL, TN_ERR_IO,
            "the mlp payload's model takes 4 inputs and gives 2 outputs; the header declares 3 free inputs and 2 outputs");
}
END_TEST

START_TEST(refuses_another_format_version)
{
    char path[1024];
    model_file(path, sizeof path, "surr_version");
    edit(path, "\nformat 1\n", "\nformat 2\n");
    refused(path, NULL, TN_ERR_VERSION, "format 2, this build reads format 1");
}
END_TEST

START_TEST(refuses_another_plugin_major)
{
    char path[1024];
    model_file(path, sizeof path, "surr_major");
    edit(path, "plugin probe 1.2.0", "plugin probe 2.0.0");
    refused(path, NULL, TN_ERR_VERSION, "written by probe 2.0.0, this is probe 1.2.0");
}
END_TEST

START_TEST(refuses_another_plugin)
{
    char path[1024];
    model_file(path, sizeof path, "surr_other");
    refused(path, "mlp", TN_ERR_PLUGIN, "a model of the 'probe' surrogate, not 'mlp'");
    edit(path, "plugin probe", "plugin nosuch");
    refused(path, NULL, TN_ERR_PLUGIN, "'nosuch', which is not loaded");
}
END_TEST

START_TEST(refuses_truncated_and_foreign)
{
    char path[1024];
    model_file(path, sizeof path, "surr_trunc");
    char *text = tt_read_file(path);
    ck_assert_ptr_nonnull(text);
    size_t len = strlen(text);
    /* cut anywhere after the first line: always refused as truncated */
    for (size_t cut = strlen(TN_SURR_MAGIC) + 1; cut < len - 1; cut += 7) {
        char *part = strndup(text, cut);
        ck_assert_int_eq(tt_write_file(path, part), 0);
        free(part);
        tn_surr *s = NULL;
        int rc = tn_surr_load_registry(reg, ctx, path, NULL, &s);
        ck_assert_msg(rc == TN_ERR_IO, "cut at %zu of %zu: status %d (%s)", cut, len, rc,
                      tn_errmsg(ctx));
        ck_assert_ptr_nonnull(strstr(tn_errmsg(ctx), path));
    }
    char *part = strndup(text, len - 20);
    ck_assert_int_eq(tt_write_file(path, part), 0);
    free(part);
    refused(path, NULL, TN_ERR_IO, "truncated");
    free(text);
    ck_assert_int_eq(tt_write_file(path, "l,f,A\n1,2,3\n"), 0);
    refused(path, NULL, TN_ERR_IO, "not a surrogate model");
    char missing[1100];
    snprintf(missing, sizeof missing, "%s.missing", path);
    refused(missing, NULL, TN_ERR_IO, "cannot open");
}
END_TEST

/* --- with the runtime: the built-in study's space, its [surrogate] plugin, the fit command --- */

static tn_runtime *open_rt(void)
{
    const char *paths[] = { TN_TEST_PLUGIN_DIR };
    tn_runtime_args a = { NULL, NULL, 0, paths, 1 };
    tn_runtime *rt = NULL;
    ck_assert_msg(tn_runtime_open(ctx, &a, &rt) == 0, "%s", tn_errmsg(ctx));
    return rt;
}

/* A smooth stand-in for the simulations over the study's box. */
static void smooth(const tn_space *sp, const double *x, double *y)
{
    double u[TN_MAX_DIM];
    tn_space_to_unit(sp, x, u);
    y[0] = 100 + 50 * sin(2 * u[0]) * u[1] + 80 * u[2] * u[3];
    y[1] = 5 + 3 * u[0] - 2 * u[1] * u[1] + u[2] + u[3];
}

START_TEST(runtime_surrogates_round_trip)
{
    tn_runtime *rt = open_rt();
    const tn_space *sp = tn_runtime_space(rt);
    enum { M = 120 };
    double x[M * TN_MAX_DIM], y[M * 2];
    tn_rng *r = tn_rng_new(ctx, "rt", 0);
    for (int i = 0; i < M; i++) {
        double u[TN_MAX_DIM];
        for (int d = 0; d < sp->dim; d++)
            u[d] = tn_rng_uniform(r);
        tn_space_from_unit(sp, u, x + i * sp->dim);
        smooth(sp, x + i * sp->dim, y + i * 2);
    }
    tn_rng_free(r);
    static const char *const plugins[] = { NULL, "gp" };
    static const char *const want[] = { "mlp", "gp" };
    for (int p = 0; p < 2; p++) {
        tn_surr *s = NULL, *back = NULL;
        ck_assert_msg(tn_surr_new(rt, ctx, plugins[p], &s) == 0, "%s", tn_errmsg(ctx));
        ck_assert_str_eq(tn_surr_plugin_name(s), want[p]);
        ck_assert_int_eq(tn_surr_dim(s), sp->dim);
        ck_assert_msg(tn_surr_fit(s, ctx, M, x, y, 2, outnames, 5, NULL) == 0, "%s",
                      tn_errmsg(ctx));
        char path[1024];
        snprintf(path, sizeof path, "%s/m.model", tt_tmpdir("surr_rt"));
        ck_assert_msg(tn_surr_save(s, ctx, path) == 0, "%s", tn_errmsg(ctx));
        ck_assert_msg(tn_surr_load(rt, ctx, path, &back) == 0, "%s", tn_errmsg(ctx));
        ck_assert_str_eq(tn_surr_plugin_name(back), want[p]);
        double m1[M * 2], m2[M * 2];
        ck_assert_int_eq(tn_surr_predict(s, ctx, M, x, m1, NULL, NULL), 0);
        ck_assert_int_eq(tn_surr_predict(back, ctx, M, x, m2, NULL, NULL), 0);
        ck_assert(memcmp(m1, m2, sizeof m1) == 0);
        tn_surr_free(s);
        tn_surr_free(back);
    }
    tn_runtime_free(rt);
}
END_TEST

static tn_runtime *open_rt_sets(const char *const *sets, int nsets)
{
    const char *paths[] = { TN_TEST_PLUGIN_DIR };
    tn_runtime_args a = { NULL, sets, nsets, paths, 1 };
    tn_runtime *rt = NULL;
    ck_assert_msg(tn_runtime_open(ctx, &a, &rt) == 0, "%s", tn_errmsg(ctx));
    return rt;
}

/* A sawtooth in l: 10 times l's phase within its 25 mm segments (the steps of the paper's
 * model), on a smooth trend. */
static double sawtooth(const tn_space *sp, const double *x)
{
    double r = x[0] / 0.025, n = floor(r + 0.5);
    double u[TN_MAX_DIM];
    tn_space_to_unit(sp, x, u);
    return 10 * (r - n + 0.5) + 5 * u[1] + 3 * u[2] * u[3];
}

/* [active] features = true: the gp sees the model's phases and fits the sawtooth the plain gp
 * cannot; the model file names the model's features and reads back to the same predictions;
 * gradients, a load without the study, and a model without features are refused by name. */
START_TEST(features_from_the_model)
{
    static const char *const on[] = { "active.features=true" };
    static const char *const legacy[] = { "active.features=true", "model.plugin=tentacle-legacy" };
    tn_runtime *rt = open_rt_sets(on, 1), *plain = open_rt();
    const tn_space *sp = tn_runtime_space(rt);
    enum { M = 200, T = 300 };
    double x[(M + T) * TN_MAX_DIM], y[M + T];
    tn_rng *r = tn_rng_new(ctx, "features", 0);
    for (int i = 0; i < M + T; i++) {
        double u[TN_MAX_DIM];
        for (int d = 0; d < sp->dim; d++)
            u[d] = tn_rng_uniform(r);
        tn_space_from_unit(sp, u, x + i * sp->dim);
        y[i] = sawtooth(sp, x + i * sp->dim);
    }
    tn_rng_free(r);
    static const char *const name[] = { "y" };
    double rmse[2];
    tn_surr *s[2] = { NULL, NULL };
    for (int k = 0; k < 2; k++) {
        ck_assert_msg(tn_surr_new(k ? plain : rt, ctx, "gp", &s[k]) == 0, "%s", tn_errmsg(ctx));
        ck_assert_msg(tn_surr_fit(s[k], ctx, M, x, y, 1, name, 3, NULL) == 0, "%s", tn_errmsg(ctx));
        double p[T], q = 0;
        ck_assert_int_eq(tn_surr_predict(s[k], ctx, T, x + M * sp->dim, p, NULL, NULL), 0);
        for (int i = 0; i < T; i++)
            q += (p[i] - y[M + i]) * (p[i] - y[M + i]);
        rmse[k] = sqrt(q / T);
    }
    ck_assert_msg(rmse[0] < 0.1 && rmse[1] > 1.5, "held-out rmse %g with the features, %g without", rmse[0], rmse[1]);
    double g[TN_MAX_DIM], m1[T], m2[T];
    ck_assert_int_eq(tn_surr_predict(s[0], ctx, 1, x, m1, NULL, g), TN_ERR_UNSUPPORTED);
    ck_assert_msg(strstr(tn_errmsg(ctx), "gives no gradients with the model's features") != NULL, "%s", tn_errmsg(ctx));
    ck_assert_int_eq(tn_surr_predict(s[1], ctx, 1, x, m1, NULL, g), 0); /* the plain gp gives them */
    char path[1024], *text = NULL;
    snprintf(path, sizeof path, "%s/f.model", tt_tmpdir("surr_features"));
    ck_assert_msg(tn_surr_save(s[0], ctx, path) == 0, "%s", tn_errmsg(ctx));
    ck_assert_int_eq(tn_surr_model_text(s[0], ctx, &text), 0);
    ck_assert_msg(strstr(text, "\nfeatures tentacle 2\nnout 1\n") != NULL, "%s", text);
    free(text);
    tn_surr *back = NULL;
    ck_assert_msg(tn_surr_load(rt, ctx, path, &back) == 0, "%s", tn_errmsg(ctx));
    ck_assert_int_eq(tn_surr_predict(s[0], ctx, T, x + M * sp->dim, m1, NULL, NULL), 0);
    ck_assert_int_eq(tn_surr_predict(back, ctx, T, x + M * sp->dim, m2, NULL, NULL), 0);
    ck_assert(memcmp(m1, m2, sizeof m1) == 0);
    tn_surr_free(back);
    back = NULL;
    ck_assert_int_ne(tn_surr_load_registry(tn_runtime_registry(rt), ctx, path, NULL, &back), 0);
    ck_assert_msg(strstr(tn_errmsg(ctx), "fitted with the features of the model 'tentacle': it needs the study's "
                         "configuration") != NULL, "%s", tn_errmsg(ctx));
    tn_surr_free(s[0]);
    tn_surr_free(s[1]);
    tn_runtime_free(rt);
    tn_runtime_free(plain);
    const char *paths[] = { TN_TEST_PLUGIN_DIR };
    tn_runtime_args a = { NULL, legacy, 2, paths, 1 };
    tn_runtime *lg = NULL;
    ck_assert_int_eq(tn_runtime_open(ctx, &a, &lg), TN_ERR_INVALID);
    ck_assert_ptr_null(lg);
    ck_assert_msg(strstr(tn_errmsg(ctx), "[active] features = true: the model 'tentacle-legacy' declares no features (it "
                         "has no 'features' op, ABI 2.3); expected features = false") != NULL, "%s", tn_errmsg(ctx));
}
END_TEST

/* A store of synthetic samples in a fresh folder, with its study.ini. */
static const char *synthetic_store(const char *tag, int n)
{
    tn_runtime *rt = open_rt();
    const tn_space *sp = tn_runtime_space(rt);
    static const tn_output_desc outs[] = { { "thrust_mN", "mN", 1 },
                                           { "velocity_cms", "cm/s", 1 },
                                           { "power_mW", "mW", 0 } };
    static char dir[1024];
    snprintf(dir, sizeof dir, "%s", tt_tmpdir(tag));
    tn_store *st = NULL;
    ck_assert_msg(tn_store_open(ctx, dir, TN_STORE_CREATE, rt, outs, 3, &st) == 0, "%s",
                  tn_errmsg(ctx));
    tn_rng *r = tn_rng_new(ctx, "store", 0);
    for (int i = 0; i < n; i++) {
        double u[TN_MAX_DIM], x[TN_MAX_DIM];
        for (int d = 0; d < sp->dim; d++)
            u[d] = tn_rng_uniform(r);
        tn_space_from_unit(sp, u, x);
        tn_sim_result res;
        memset(&res, 0, sizeof res);
        res.n_outputs = 3;
        smooth(sp, x, res.outputs);
        res.outputs[2] = 1;
        if (i % 50 == 7) { /* failures stay out of the fit */
            res.status = TN_ERR_SOLVER;
            snprintf(res.message, sizeof res.message, "failed on purpose");
            res.outputs[0] = res.outputs[1] = res.outputs[2] = NAN;
        }
        ck_assert_msg(tn_store_put(st, ctx, x, &res, 0, NULL) == 0, "%s", tn_errmsg(ctx));
    }
    tn_rng_free(r);
    tn_store_close(st);
    char ini[1100];
    snprintf(ini, sizeof ini, "%s/study.ini", dir);
    FILE *f = fopen(ini, "w");
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(tn_runtime_write_ini(rt, f), 0);
    fclose(f);
    tn_runtime_free(rt);
    return dir;
}

static double json_number(const char *text, const char *key)
{
    const char *at = strstr(text, key);
    ck_assert_msg(at != NULL, "no %s in %s", key, text);
    return strtod(at + strlen(key), NULL);
}

START_TEST(fit_command)
{
    const char *dir = synthetic_store("surr_fit", 300);
    char cmd[2048], *out = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s fit %s --json", TN_TEST_BIN, dir);
    int rc = tt_run(cmd, &out, &err);
    ck_assert_msg(rc == 0, "exit %d: %s", rc, err);
    ck_assert_msg(out[0] == '{' && strchr(out, '\n') == out + strlen(out) - 1, "not one line "
                  "of JSON: %s", out);
    ck_assert_ptr_nonnull(strstr(out, "\"surrogate\":\"mlp\""));
    ck_assert_ptr_null(strstr(out, "power_mW")); /* only the objectives by default */
    ck_assert_int_eq((int)json_number(out, "\"n_test\":"), 29); /* a tenth of 294 */
    double r2 = json_number(out, "\"thrust_mN\":{\"r2\":");
    ck_assert_msg(r2 > 0.95 && r2 <= 1, "R^2 %g: %s", r2, out);
    ck_assert(json_number(out, "\"train_s\":") > 0);
    free(out);
    free(err);
    char model[1200];
    snprintf(model, sizeof model, "%s/surrogate.mlp.model", dir);
    char *text = tt_read_file(model);
    ck_assert_ptr_nonnull(text);
    ck_assert(strncmp(text, TN_SURR_MAGIC "\n", strlen(TN_SURR_MAGIC) + 1) == 0);
    free(text);

    /* another plugin with its own options, although study.ini holds the mlp's */
    snprintf(cmd, sizeof cmd, "%s fit %s --set surrogate.plugin=gp --set surrogate.restarts=0 "
             "--folds 3 --json", TN_TEST_BIN, dir);
    rc = tt_run(cmd, &out, &err);
    ck_assert_msg(rc == 0, "exit %d: %s", rc, err);
    ck_assert_ptr_nonnull(strstr(out, "\"surrogate\":\"gp\""));
    ck_assert_int_eq((int)json_number(out, "\"folds\":"), 3);
    r2 = json_number(out, "\"velocity_cms\":{\"r2\":");
    ck_assert_msg(r2 > 0.99 && r2 <= 1, "R^2 %g: %s", r2, out);
    free(out);
    free(err);
    snprintf(model, sizeof model, "%s/surrogate.gp.model", dir);
    text = tt_read_file(model);
    ck_assert_ptr_nonnull(text);
    free(text);

    /* the folds on 1 and 2 threads: the same pooled predictions, to the printed digit */
    char *outs[2];
    for (int t = 0; t < 2; t++) {
        snprintf(cmd, sizeof cmd, "%s fit %s --set surrogate.plugin=gp --set surrogate.restarts=0 "
                 "--folds 3 --json --set study.threads=%d", TN_TEST_BIN, dir, t + 1);
        rc = tt_run(cmd, &out, &err);
        ck_assert_msg(rc == 0, "exit %d: %s", rc, err);
        ck_assert_int_eq((int)json_number(out, "\"fold_threads\":"), t + 1);
        char *o = strstr(out, "\"outputs\":"), *e = o ? strchr(o, '}') : NULL;
        ck_assert_msg(o && e, "%s", out);
        e = strchr(e + 1, '}'); /* the outputs' object closes after its last output's */
        ck_assert_ptr_nonnull(e);
        outs[t] = strndup(o, (size_t)(e - o));
        free(out);
        free(err);
    }
    ck_assert_str_eq(outs[0], outs[1]);
    free(outs[0]);
    free(outs[1]);

    /* refusals: usage (2) with the reason */
    snprintf(cmd, sizeof cmd, "%s fit %s --folds 1", TN_TEST_BIN, dir);
    rc = tt_run(cmd, &out, &err);
    ck_assert_int_eq(rc, 2);
    ck_assert_ptr_nonnull(strstr(err, "--folds '1'"));
    free(out);
    free(err);
    snprintf(cmd, sizeof cmd, "%s fit %s --set surrogate.plugin=gp --set surrogate.kernl=sqexp",
             TN_TEST_BIN, dir);
    rc = tt_run(cmd, &out, &err);
    ck_assert_int_eq(rc, 2);
    ck_assert_msg(strstr(err, "kernel") != NULL, "%s", err);
    free(out);
    free(err);
    snprintf(cmd, sizeof cmd, "%s fit %s --targets nosuch", TN_TEST_BIN, dir);
    rc = tt_run(cmd, &out, &err);
    ck_assert_int_eq(rc, 2);
    ck_assert_msg(strstr(err, "nosuch") != NULL, "%s", err);
    free(out);
    free(err);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("surr");
    TCase *tc = tcase_create("surr");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, scales_inputs_and_outputs);
    tcase_add_test(tc, refuses_bad_data);
    tcase_add_test(tc, round_trip_and_no_temporary);
    tcase_add_test(tc, refuses_another_format_version);
    tcase_add_test(tc, refuses_payload_against_header);
    tcase_add_test(tc, refuses_another_plugin_major);
    tcase_add_test(tc, refuses_another_plugin);
    tcase_add_test(tc, refuses_truncated_and_foreign);
    tcase_add_test(tc, runtime_surrogates_round_trip);
    tcase_add_test(tc, features_from_the_model);
    tcase_add_test(tc, fit_command);
    tcase_set_timeout(tc, 600);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
