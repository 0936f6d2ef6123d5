/* check_plugins: loads the SDK example plugins from the folders given on the command line and
 * checks their values against what the headers promise. Built by check_sdk.sh with cc and
 * `pkg-config --cflags --libs tentacle` against an installed prefix, so that it also proves
 * the pkg-config file works for a program as well as for a plugin.
 *
 *   check_plugins DIR...    exit status 0 when every check passes; each failure is printed */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/instance.h>
#include <tentacle/host/registry.h>
#include <tentacle/surrogate.h>
#include <tentacle/waveform.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int failures = 0;

#define CHECK(cond, ...)                                   \
    do {                                                   \
        if (!(cond)) {                                     \
            fprintf(stderr, "check_plugins: FAIL: ");      \
            fprintf(stderr, __VA_ARGS__);                  \
            fprintf(stderr, "\n");                         \
            failures++;                                    \
        }                                                  \
    } while (0)

static int close_to(double a, double b, double tol)
{
    return fabs(a - b) <= tol * (1.0 + fabs(b));
}

/* The pulse waveform: exact values, finite-difference derivatives, refusals. */
static void check_pulse(tn_context *ctx, const tn_plugin_desc *d)
{
    tn_instance *w = NULL;
    if (tn_instance_create(ctx, d, NULL, &w)) {
        CHECK(0, "pulse: instance: %s", tn_errmsg(ctx));
        return;
    }
    const tn_waveform_ops *ops = w->ops;
    CHECK(d->design && d->design[2].name && strcmp(d->design[2].name, "width") == 0,
          "pulse: the third design variable is not 'width'");
    double vars[3] = { 0.5, 90.0, 0.4 }, o[3], a[3], b[3];
    CHECK(ops->setup(w->state, ctx, vars) == 0, "pulse: setup refused f 0.5, A 90, width 0.4: %s",
          tn_errmsg(ctx));
    /* period 2 s, the pulse over [0, 0.8) s, its top A = pi/2 rad at 0.4 s */
    ops->eval(w->state, 0.4, o);
    CHECK(close_to(o[0], M_PI / 2, 1e-14) && fabs(o[1]) < 1e-12,
          "pulse: at the top (t = 0.4 s) angle %.17g rate %g, expected pi/2 and 0", o[0], o[1]);
    ops->eval(w->state, 2.4, a);
    CHECK(close_to(a[0], o[0], 1e-12), "pulse: not periodic: %g at 0.4 s, %g at 2.4 s", o[0],
          a[0]);
    ops->eval(w->state, 1.3, o);
    CHECK(o[0] == 0 && o[1] == 0 && o[2] == 0, "pulse: at rest (t = 1.3 s) gives %g %g %g",
          o[0], o[1], o[2]);
    const double h = 1e-6;
    for (double t = 0.05; t < 0.8; t += 0.1) {
        ops->eval(w->state, t, o);
        ops->eval(w->state, t - h, a);
        ops->eval(w->state, t + h, b);
        double rate = (b[0] - a[0]) / (2 * h), acc = (b[1] - a[1]) / (2 * h);
        CHECK(fabs(o[1] - rate) < 1e-6 * (1 + fabs(rate)),
              "pulse: rate %.9g at t = %g, finite difference %.9g", o[1], t, rate);
        CHECK(fabs(o[2] - acc) < 1e-5 * (1 + fabs(acc)),
              "pulse: acceleration %.9g at t = %g, finite difference %.9g", o[2], t, acc);
    }
    /* power 4 (the default): the acceleration vanishes at both ends of the pulse */
    ops->eval(w->state, 1e-9, o);
    CHECK(fabs(o[2]) < 1e-9, "pulse: power 4: acceleration %g at the start, expected 0", o[2]);
    vars[2] = 0.0;
    CHECK(ops->setup(w->state, ctx, vars) == TN_ERR_INVALID && strstr(tn_errmsg(ctx), "width"),
          "pulse: width 0 was not refused naming width (message '%s')", tn_errmsg(ctx));
    tn_error_clear(ctx);
    tn_instance_free(w);

    /* power 2, the raised cosine: acceleration A 2 pi^2 (f/width)^2 at the start */
    const char *const kv2[] = { "power", "2", NULL };
    if (tn_instance_create(ctx, d, kv2, &w)) {
        CHECK(0, "pulse: power 2: %s", tn_errmsg(ctx));
        return;
    }
    vars[2] = 0.4;
    ops->setup(w->state, ctx, vars);
    ops->eval(w->state, 0.0, o);
    double r = 0.5 / 0.4, want = M_PI / 2 * 2 * M_PI * M_PI * r * r;
    CHECK(close_to(o[2], want, 1e-12), "pulse: power 2: acceleration %.17g at t = 0, expected %.17g",
          o[2], want);
    tn_instance_free(w);
    const char *const kv9[] = { "power", "9", NULL };
    tn_instance *bad = NULL;
    CHECK(tn_instance_create(ctx, d, kv9, &bad) == TN_ERR_INVALID,
          "pulse: power 9 (outside [2, 8]) was not refused");
    tn_instance_free(bad);
    tn_error_clear(ctx);
}

/* A known quadratic of 3 inputs, 2 outputs, and its gradient. */
static void truth(const double *x, double *y, double *g)
{
    y[0] = 1.5 - 2 * x[0] + 0.5 * x[1] + 3 * x[0] * x[0] - x[0] * x[2] + 0.25 * x[1] * x[1];
    y[1] = -0.5 + x[2] + 2 * x[1] * x[2] - 4 * x[2] * x[2];
    if (!g)
        return;
    g[0] = -2 + 6 * x[0] - x[2];
    g[1] = 0.5 + 0.5 * x[1];
    g[2] = -x[0];
    g[3] = 0;
    g[4] = 2 * x[2];
    g[5] = 1 + 2 * x[1] - 8 * x[2];
}

static tn_instance *fitted(tn_context *ctx, const tn_plugin_desc *d, const char *const *kv, int n,
                           const double *x, const double *y, tn_fit_report *rep)
{
    tn_instance *s = NULL;
    if (tn_instance_create(ctx, d, kv, &s)) {
        CHECK(0, "quadratic: instance: %s", tn_errmsg(ctx));
        return NULL;
    }
    const tn_surrogate_ops *ops = s->ops;
    tn_rng *rng = tn_rng_new(ctx, "check", 0);
    int rc = ops->fit(s->state, ctx, n, 3, 2, x, y, rng, rep);
    tn_rng_free(rng);
    if (rc) {
        CHECK(0, "quadratic: fit of %d samples: %s", n, tn_errmsg(ctx));
        tn_instance_free(s);
        return NULL;
    }
    return s;
}

/* The quadratic surrogate: an exact fit of a quadratic, its gradients, no variance, save and
 * load to the bit, ridge shrinkage, a rank-deficient design. */
static void check_quadratic(tn_context *ctx, const tn_plugin_desc *d)
{
    enum { N = 40, M = 7 };
    double x[N * 3], y[N * 2], xt[M * 3], yt[M * 2], gt[M * 6];
    tn_rng *rng = tn_rng_new(ctx, "data", 0);
    for (int i = 0; i < N * 3; i++)
        x[i] = tn_rng_uniform(rng);
    for (int i = 0; i < M * 3; i++)
        xt[i] = tn_rng_uniform(rng);
    tn_rng_free(rng);
    for (int i = 0; i < N; i++)
        truth(x + 3 * i, y + 2 * i, NULL);
    for (int i = 0; i < M; i++)
        truth(xt + 3 * i, yt + 2 * i, gt + 6 * i);

    tn_fit_report rep;
    tn_instance *s = fitted(ctx, d, NULL, N, x, y, &rep);
    if (!s)
        return;
    const tn_surrogate_ops *ops = s->ops;
    CHECK(rep.final_train_loss < 1e-20, "quadratic: training MSE %g on an exact quadratic",
          rep.final_train_loss);
    double mean[M * 2], grad[M * 6], var[M * 2];
    CHECK(ops->predict(s->state, ctx, M, xt, mean, NULL, grad) == 0, "quadratic: predict: %s",
          tn_errmsg(ctx));
    for (int i = 0; i < M * 2; i++)
        CHECK(fabs(mean[i] - yt[i]) < 1e-10, "quadratic: prediction %d is %.17g, expected %.17g",
              i, mean[i], yt[i]);
    for (int i = 0; i < M * 6; i++)
        CHECK(fabs(grad[i] - gt[i]) < 1e-9, "quadratic: gradient entry %d is %.17g, expected %.17g",
              i, grad[i], gt[i]);
    CHECK(ops->predict(s->state, ctx, M, xt, mean, var, NULL) == TN_ERR_UNSUPPORTED,
          "quadratic: asked for variances, did not answer TN_ERR_UNSUPPORTED");
    tn_error_clear(ctx);

    /* save, load into a fresh instance: the same bits */
    FILE *f = tmpfile();
    CHECK(f && ops->save(s->state, ctx, f) == 0, "quadratic: save: %s", tn_errmsg(ctx));
    tn_instance *t = NULL;
    if (f && tn_instance_create(ctx, d, NULL, &t) == 0) {
        rewind(f);
        double m2[M * 2], g2[M * 6];
        ops->predict(s->state, ctx, M, xt, mean, NULL, grad);
        CHECK(ops->load(t->state, ctx, f) == 0, "quadratic: load: %s", tn_errmsg(ctx));
        CHECK(ops->predict(t->state, ctx, M, xt, m2, NULL, g2) == 0 &&
              memcmp(m2, mean, sizeof m2) == 0 && memcmp(g2, grad, sizeof g2) == 0,
              "quadratic: the loaded model does not predict the same bits");
        /* a truncated file is refused */
        rewind(f);
        fputs("quadratic 1\ninputs 3\noutputs 2\ncoef 20\n0x1p+0\n", f);
        fflush(f);
        rewind(f);
        CHECK(ops->load(t->state, ctx, f) == TN_ERR_IO, "quadratic: a truncated file loaded");
        tn_error_clear(ctx);
    }
    if (f)
        fclose(f);
    tn_instance_free(t);
    tn_instance_free(s);

    /* a ridge penalty shrinks: the fit is no longer exact */
    const char *const kvr[] = { "lambda", "0.1", NULL };
    s = fitted(ctx, d, kvr, N, x, y, &rep);
    if (s) {
        CHECK(rep.final_train_loss > 1e-6, "quadratic: lambda 0.1 left the training MSE at %g",
              rep.final_train_loss);
        tn_instance_free(s);
    }

    /* a two-level factorial (8 points, 10 coefficients, x_i^2 = x_i): the minimum-norm fit
     * still interpolates the data */
    double xf[8 * 3], yf[8 * 2];
    for (int i = 0; i < 8; i++) {
        for (int k = 0; k < 3; k++)
            xf[3 * i + k] = (i >> k) & 1;
        truth(xf + 3 * i, yf + 2 * i, NULL);
    }
    s = fitted(ctx, d, NULL, 8, xf, yf, &rep);
    if (s) {
        CHECK(rep.final_train_loss < 1e-20, "quadratic: rank-deficient fit leaves MSE %g",
              rep.final_train_loss);
        tn_instance_free(s);
    }
}

int main(int argc, char **argv)
{
    tn_context *ctx = tn_context_new(7);
    tn_registry *reg = tn_registry_new();
    for (int i = 1; i < argc; i++)
        CHECK(tn_registry_scan(reg, ctx, argv[i]) > 0, "no plugin loaded from %s: %s", argv[i],
              tn_errmsg(ctx));
    const tn_plugin_desc *pulse = tn_registry_find(reg, TN_KIND_WAVEFORM, "pulse");
    const tn_plugin_desc *quad = tn_registry_find(reg, TN_KIND_SURROGATE, "quadratic");
    CHECK(pulse, "the waveform 'pulse' is not among the loaded plugins");
    CHECK(quad, "the surrogate 'quadratic' is not among the loaded plugins");
    if (pulse)
        check_pulse(ctx, pulse);
    if (quad)
        check_quadratic(ctx, quad);
    tn_registry_free(reg);
    tn_context_free(ctx);
    if (failures)
        fprintf(stderr, "check_plugins: %d checks failed\n", failures);
    else
        printf("check_plugins: every check passed\n");
    return failures ? 1 : 0;
}
