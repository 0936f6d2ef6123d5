/* tentacle check-plugin NAME|FILE: loads a plugin and exercises its contract, per kind. The
 * loader has already checked the required ops and the option defaults; this runs the ops:
 * a waveform's rate and acceleration against finite differences of its angle, a model's
 * Jacobian against finite differences of rhs and one simulation, an integrator on y' = -k y,
 * a sampler's points (inside the unit cube, the same for the same seed), a surrogate's save
 * and load (the same bits) and gradients, an optimizer on a bi-objective problem whose Pareto
 * set is known. Exit 0 when all holds, 1 naming what failed, 2 for bad usage. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/instance.h>
#include <tentacle/integrator.h>
#include <tentacle/optimizer.h>
#include <tentacle/host/registry.h>
#include <tentacle/sampler.h>
#include <tentacle/host/sim.h>
#include <tentacle/surrogate.h>
#include <tentacle/waveform.h>

#include "commands.h"
#include "common.h"
#include "surr_features.h"

static const char *const usage = "tentacle check-plugin NAME|FILE [--plugin-path DIR]";

typedef struct checker {
    const tn_plugin_desc *d;
    tn_cli *cli;        /* for the runtime a model check needs */
    tn_context *ctx;
    int failed;
} checker;

static void report(checker *c, int ok, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void report(checker *c, int ok, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    printf("%s %s '%s': ", ok ? "ok  " : "FAIL", tn_kind_name((int)c->d->kind), c->d->name);
    vprintf(fmt, ap);
    printf("\n");
    va_end(ap);
    if (!ok) c->failed = 1;
}

static int fail_ctx(checker *c, const char *what) {
    report(c, 0, "%s: %s", what, tn_errmsg(c->ctx));
    tn_error_clear(c->ctx);
    return 1;
}

/* --- waveform: rate and acceleration against central differences --- */
static void check_waveform(checker *c, tn_instance *in) {
    const tn_waveform_ops *o = in->ops;
    double vars[TN_MAX_DIM] = { 0 }, f = 1.0;
    int nv = 0;
    for (const tn_design_var *v = c->d->design; v && v->name && nv < TN_MAX_DIM; v++, nv++) {
        vars[nv] = 0.5 * (v->lo + v->hi);
        if (strcmp(v->name, "f") == 0 && vars[nv] > 0) f = vars[nv];
    }
    if (o->setup(in->state, c->ctx, vars)) { fail_ctx(c, "setup at the design's midpoint"); return; }
    double T = 1.0 / f, h = 1e-5 * T, e1 = 0, e2 = 0, s1 = 0, s2 = 0;
    for (int k = 0; k < 41; k++) {
        double t = (k + 0.3719) / 41.0 * 2.0 * T, a[3], p[3], m[3];
        o->eval(in->state, t, a);
        o->eval(in->state, t + h, p);
        o->eval(in->state, t - h, m);
        if (!isfinite(a[0]) || !isfinite(a[1]) || !isfinite(a[2])) {
            report(c, 0, "eval at t = %g s gives a non-finite value", t);
            return;
        }
        double d1 = fabs(a[1] - (p[0] - m[0]) / (2 * h)), d2 = fabs(a[2] - (p[1] - m[1]) / (2 * h));
        if (d1 > e1) e1 = d1;
        if (d2 > e2) e2 = d2;
        if (fabs(a[1]) > s1) s1 = fabs(a[1]);
        if (fabs(a[2]) > s2) s2 = fabs(a[2]);
    }
    int ok1 = e1 <= 1e-5 * (s1 + 1e-12), ok2 = e2 <= 1e-5 * (s2 + 1e-12);
    report(c, ok1, "rate against the finite difference of the angle: largest error %.3g rad/s of %.3g", e1, s1);
    report(c, ok2, "acceleration against the finite difference of the rate: largest error %.3g rad/s^2 of %.3g", e2, s2);
}

/* --- model: its features (ABI 2.3) at designs spread over the box: one count, values in [0, 1]
 * (the checks a study makes when its surrogate attaches them, at more designs) --- */
static void check_features(checker *c, const tn_runtime *rt, tn_context *ctx, const tn_space *sp) {
    if (!TN_HAS_OP((const tn_model_ops *)c->d->ops, features)) {
        report(c, 1, "has no features (optional): a surrogate sees the design only");
        return;
    }
    enum { DESIGNS = 257 };
    tn_surr_feat F;
    if (tn_surr_feat_attach(&F, rt, ctx, NULL, -1) || tn_surr_feat_probe(&F, ctx, sp, DESIGNS))
        report(c, 0, "features: %s", tn_errmsg(ctx));
    else
        report(c, 1, "features: %d per design, every one in [0, 1] at %d designs over the box", F.n, DESIGNS);
    tn_surr_feat_free(&F);
}

/* --- model: the Jacobian against central differences of rhs, and one simulation --- */
static void check_model(checker *c) {
    tn_cli *cli = c->cli;
    char set[300];
    snprintf(set, sizeof set, "model.plugin=%s", c->d->name);
    cli->sets[cli->nsets++] = set;
    int rc = tn_cli_open(cli);
    cli->nsets--;
    if (rc) { report(c, 0, "cannot open a runtime with it (see above)"); return; }
    const tn_runtime *rt = cli->rt;
    tn_context *ctx = cli->ctx;
    const tn_space *sp = tn_runtime_space(rt);
    double x[TN_MAX_DIM];
    for (int k = 0; k < sp->dim; k++) x[k] = 0.5 * (sp->lo[k] + sp->hi[k]);
    const tn_model_ops *o = c->d->ops;
    if (TN_HAS_OP(o, jac)) {
        tn_instance *m = NULL, *w = NULL;
        if (tn_runtime_instance(rt, ctx, TN_KIND_MODEL, &m) || tn_runtime_instance(rt, ctx, TN_KIND_WAVEFORM, &w)) {
            report(c, 0, "instances: %s", tn_errmsg(ctx));
        } else {
            const tn_waveform_ops *wo = w->ops;
            tn_ode_shape sh;
            memset(&sh, 0, sizeof sh);
            tn_waveform_ref ref = { wo, w->state };
            if (wo->setup(w->state, ctx, x + sp->nmodel) || o->setup(m->state, ctx, x, ref, &sh)) {
                report(c, 0, "setup at the design's midpoint: %s", tn_errmsg(ctx));
            } else {
                int n = sh.neq;
                double *y = calloc((size_t)n, sizeof *y), *f0 = calloc((size_t)n, sizeof *f0),
                       *fp = calloc((size_t)n, sizeof *fp), *fm = calloc((size_t)n, sizeof *fm),
                       *J = calloc((size_t)n * (size_t)n, sizeof *J);
                double t = sh.t0 + 0.1 * (sh.t1 - sh.t0), worst = 0;
                int wi = 0, wj = 0, bad = 0;
                double wJ = 0, wfd = 0;
                if (!y || !f0 || !fp || !fm || !J || o->initial(m->state, y)) bad = 1;
                for (int i = 0; !bad && i < n; i++) y[i] += 1e-3 * (double)((i * 7) % 5 - 2);
                if (!bad && (o->rhs(m->state, t, y, f0) || o->jac(m->state, t, y, f0, J, n))) bad = 2;
                double *rowmax = bad ? NULL : calloc((size_t)n, sizeof *rowmax), *fd = bad ? NULL : calloc((size_t)n * (size_t)n, sizeof *fd);
                if (!bad && (!rowmax || !fd)) bad = 1;
                for (int j = 0; !bad && j < n; j++) {
                    double yj = y[j], h = 1e-6 * fmax(1.0, fabs(yj));
                    y[j] = yj + h;
                    int r1 = o->rhs(m->state, t, y, fp);
                    y[j] = yj - h;
                    int r2 = o->rhs(m->state, t, y, fm);
                    y[j] = yj;
                    if (r1 || r2) { bad = 2; break; }
                    for (int i = 0; i < n; i++) {
                        fd[(size_t)j * n + i] = (fp[i] - fm[i]) / (2 * h);
                        rowmax[i] = fmax(rowmax[i], fmax(fabs(fd[(size_t)j * n + i]), fabs(J[(size_t)j * n + i])));
                    }
                }
                /* Every entry, row by row, relative to the row's largest entry. */
                char rows[512] = "";
                size_t rl = 0;
                int nbad = 0;
                double worst_ok = 0;
                for (int i = 0; !bad && i < n; i++) {
                    double row_worst = 0;
                    int rj = 0;
                    for (int j = 0; j < n; j++) {
                        double e = fabs(fd[(size_t)j * n + i] - J[(size_t)j * n + i]) / (rowmax[i] + 1e-30);
                        if (e > row_worst) { row_worst = e; rj = j; }
                    }
                    if (row_worst <= 1e-4) { worst_ok = fmax(worst_ok, row_worst); continue; }
                    if (nbad++ == 0) { wi = i; wj = rj; wJ = J[(size_t)rj * n + i]; wfd = fd[(size_t)rj * n + i]; worst = row_worst; }
                    if (rl < sizeof rows - 8) rl += (size_t)snprintf(rows + rl, sizeof rows - rl, " %d", i);
                }
                if (bad == 1) report(c, 0, "the Jacobian check: no memory, or initial failed");
                else if (bad == 2) report(c, 0, "the Jacobian check: rhs or jac failed at t = %g s", t);
                else if (nbad == 0)
                    report(c, 1, "the Jacobian (%d x %d) against central differences of rhs: every row matches, largest error %.3g of its row's largest entry",
                           n, n, worst_ok);
                else
                    report(c, 0, "the Jacobian (%d x %d) against central differences of rhs: %d rows differ:%s (first: row %d, column %d: %.6g, the difference quotient %.6g, error %.3g of the row's largest entry)",
                           n, n, nbad, rows, wi, wj, wJ, wfd, worst);
                free(y); free(f0); free(fp); free(fm); free(J); free(rowmax); free(fd);
            }
        }
        tn_instance_free(m);
        tn_instance_free(w);
    } else {
        report(c, 1, "has no Jacobian (optional): nothing to compare");
    }
    check_features(c, rt, ctx, sp);
    tn_sim *sim = NULL;
    tn_sim_result res;
    if (tn_sim_new(rt, ctx, &sim)) {
        report(c, 0, "a simulator: %s", tn_errmsg(ctx));
    } else {
        tn_sim_run(sim, x, &res);
        int finite = 1;
        for (int i = 0; i < res.n_outputs; i++) finite = finite && isfinite(res.outputs[i]);
        if (res.status) report(c, 0, "one simulation at the design's midpoint failed: %s", res.message);
        else report(c, finite, "one simulation at the design's midpoint (%s, %s): %d outputs%s, %ld steps",
                    tn_runtime_plugin(rt, TN_KIND_WAVEFORM)->name, tn_runtime_plugin(rt, TN_KIND_INTEGRATOR)->name,
                    res.n_outputs, finite ? ", finite" : ", NOT finite", res.steps);
    }
    tn_sim_free(sim);
    tn_cli_close(cli);
}

/* --- integrator: y0' = -y0, y1' = -2 y1 through two output times --- */
static int decay_rhs(void *u, double t, const double *y, double *yd) { (void)u; (void)t; yd[0] = -y[0]; yd[1] = -2 * y[1]; return 0; }
static int decay_jac(void *u, double t, const double *y, const double *f, double *J, int ld) {
    (void)u; (void)t; (void)y; (void)f;
    J[0] = -1;
    J[ld + 1] = -2;
    return 0;
}
static int decay_obs(void *u, int k, double t, const double *y) {
    double *seen = u;
    seen[3 * k] = t;
    seen[3 * k + 1] = y[0];
    seen[3 * k + 2] = y[1];
    return 0;
}

static void check_integrator(checker *c, tn_instance *in) {
    const tn_integrator_ops *o = in->ops;
    tn_ode ode = { 2, NULL, decay_rhs, decay_jac, -1, -1, 0, 0 };
    double y[2] = { 1, 1 }, tout[2] = { 0.5, 1.0 }, seen[6] = { NAN, NAN, NAN, NAN, NAN, NAN };
    tn_integ_stats st;
    memset(&st, 0, sizeof st);
    if (o->solve(in->state, c->ctx, &ode, 0.0, y, 2, tout, decay_obs, seen, &st)) { fail_ctx(c, "solve of y' = -y"); return; }
    double e = 0;
    for (int k = 0; k < 2; k++) {
        e = fmax(e, fabs(seen[3 * k + 1] - exp(-tout[k])) / exp(-tout[k]));
        e = fmax(e, fabs(seen[3 * k + 2] - exp(-2 * tout[k])) / exp(-2 * tout[k]));
    }
    int times = seen[0] == 0.5 && seen[3] == 1.0;
    /* 1e-2: a hundred times the built-ins' default rtol, a check that it integrates, not of its accuracy */
    report(c, times && e <= 1e-2, "y' = -y and y' = -2y to t = 1 s at its defaults: observed at %g and %g s, largest relative error %.3g (%ld steps)",
           seen[0], seen[3], e, st.steps);
}

/* --- sampler: inside the cube and the same points for the same seed --- */
static void check_sampler(checker *c, tn_instance *in) {
    const tn_sampler_ops *o = in->ops;
    const int dim = 3;
    long n = o->count(in->state, dim);
    if (n < 1 || n > 1000000) { report(c, 0, "count in %d dimensions is %ld", dim, n); return; }
    double *a = malloc((size_t)n * dim * sizeof *a), *b = malloc((size_t)n * dim * sizeof *b);
    tn_rng *r1 = tn_rng_new(c->ctx, "check-plugin", 0), *r2 = tn_rng_new(c->ctx, "check-plugin", 0);
    tn_instance *again = NULL;
    int rc = (!a || !b || !r1 || !r2) ? TN_ERR_NOMEM : o->sample(in->state, c->ctx, dim, n, r1, a);
    if (!rc) rc = tn_instance_create(c->ctx, c->d, NULL, &again);
    if (!rc) rc = o->sample(again->state, c->ctx, dim, n, r2, b);
    if (rc) fail_ctx(c, "sample");
    else {
        long out = 0;
        for (long i = 0; i < n * dim; i++) out += !(a[i] >= 0.0 && a[i] <= 1.0);
        report(c, out == 0, "%ld points in %d dimensions: %ld coordinates outside [0, 1]", n, dim, out);
        report(c, memcmp(a, b, (size_t)n * dim * sizeof *a) == 0, "the same seed gives the same points (bit for bit)");
    }
    tn_instance_free(again);
    tn_rng_free(r1);
    tn_rng_free(r2);
    free(a);
    free(b);
}

/* --- surrogate: save and load give the same bits; gradients against central differences --- */
#define SN 40
#define SD 2
static void check_surrogate(checker *c, tn_instance *in) {
    const tn_surrogate_ops *o = in->ops;
    double x[SN * SD], y[SN], mean = 0, sd = 0;
    tn_rng *r = tn_rng_new(c->ctx, "check-plugin", 1);
    if (!r) { report(c, 0, "no memory"); return; }
    for (int i = 0; i < SN; i++) {
        x[i * SD] = tn_rng_uniform(r);
        x[i * SD + 1] = tn_rng_uniform(r);
        y[i] = x[i * SD] * x[i * SD] + sin(3 * x[i * SD + 1]);
        mean += y[i] / SN;
    }
    for (int i = 0; i < SN; i++) sd += (y[i] - mean) * (y[i] - mean) / (SN - 1);
    for (int i = 0; i < SN; i++) y[i] = (y[i] - mean) / sqrt(sd);
    tn_fit_report rep;
    memset(&rep, 0, sizeof rep);
    int rc = o->fit(in->state, c->ctx, SN, SD, 1, x, y, r, &rep);
    tn_rng_free(r);
    if (rc) { fail_ctx(c, "fit of 40 samples of x0^2 + sin(3 x1)"); return; }
    const double q[5 * SD] = { 0.1, 0.2, 0.5, 0.5, 0.9, 0.3, 0.25, 0.75, 0.6, 0.95 };
    double m1[5], m2[5], g[5 * SD];
    int hasg = o->predict(in->state, c->ctx, 5, q, m1, NULL, g);
    if (hasg == TN_ERR_UNSUPPORTED) { tn_error_clear(c->ctx); hasg = o->predict(in->state, c->ctx, 5, q, m1, NULL, NULL); if (!hasg) hasg = 1; }
    if (hasg < 0) { fail_ctx(c, "predict"); return; }
    FILE *f = tmpfile();
    tn_instance *back = NULL;
    if (!f) { report(c, 0, "no temporary file"); return; }
    if (o->save(in->state, c->ctx, f)) fail_ctx(c, "save");
    else if (fseek(f, 0, SEEK_SET) || tn_instance_create(c->ctx, c->d, NULL, &back) || o->load(back->state, c->ctx, f))
        fail_ctx(c, "load of what save wrote");
    else if (o->predict(back->state, c->ctx, 5, q, m2, NULL, NULL)) fail_ctx(c, "predict after load");
    else report(c, memcmp(m1, m2, sizeof m1) == 0, "save then load predicts the same bits at 5 points");
    fclose(f);
    tn_instance_free(back);
    if (hasg == 1) { report(c, 1, "gives no gradients (TN_ERR_UNSUPPORTED): nothing to compare"); return; }
    double e = 0, s = 0, h = 1e-6;
    for (int i = 0; i < 5; i++)
        for (int k = 0; k < SD; k++) {
            double xp[SD], xm[SD], mp, mm;
            memcpy(xp, q + i * SD, sizeof xp);
            memcpy(xm, q + i * SD, sizeof xm);
            xp[k] += h;
            xm[k] -= h;
            if (o->predict(in->state, c->ctx, 1, xp, &mp, NULL, NULL) || o->predict(in->state, c->ctx, 1, xm, &mm, NULL, NULL)) {
                fail_ctx(c, "predict for the finite differences");
                return;
            }
            e = fmax(e, fabs(g[i * SD + k] - (mp - mm) / (2 * h)));
            s = fmax(s, fabs(g[i * SD + k]));
        }
    report(c, e <= 1e-4 * (1 + s), "gradients against central differences of the mean: largest error %.3g of %.3g", e, s);
}

/* --- optimizer: f1 = x^2, f2 = (x - 1)^2 on [-1, 2], whose Pareto set is [0, 1] --- */
static int schaffer(void *u, int n, const double *x, double *f, double *grad) {
    (void)u;
    for (int i = 0; i < n; i++) {
        f[2 * i] = x[i] * x[i];
        f[2 * i + 1] = (x[i] - 1) * (x[i] - 1);
        if (grad) {
            grad[2 * i] = 2 * x[i];
            grad[2 * i + 1] = 2 * (x[i] - 1);
        }
    }
    return 0;
}

static void check_optimizer(checker *c, tn_instance *in) {
    const tn_optimizer_ops *o = in->ops;
    const double lo[1] = { -1 }, hi[1] = { 2 }, ref[2] = { 4, 4 };
    tn_problem p = { 1, 2, lo, hi, schaffer, NULL, 1, ref, 0, NULL };
    tn_opt_result res;
    memset(&res, 0, sizeof res);
    tn_rng *r = tn_rng_new(c->ctx, "check-plugin", 2);
    int rc = r ? o->minimize(in->state, c->ctx, &p, r, &res) : TN_ERR_NOMEM;
    tn_rng_free(r);
    if (rc) { fail_ctx(c, "minimize of f1 = x^2, f2 = (x-1)^2"); tn_opt_result_free(&res); return; }
    double worst = 0;
    for (int i = 0; i < res.n; i++) {
        double xi = res.x[i];
        worst = fmax(worst, xi < 0 ? -xi : xi > 1 ? xi - 1 : 0);
        worst = fmax(worst, fabs(res.f[2 * i] - xi * xi));
    }
    report(c, res.n >= 1 && worst <= 1e-3, "f1 = x^2, f2 = (x-1)^2 on [-1, 2]: %d points, the farthest %.3g from the Pareto set [0, 1]",
           res.n, worst);
    tn_opt_result_free(&res);
}

static void check_one(checker *c) {
    report(c, 1, "loads: ABI %u.%u, required ops present, option defaults valid", c->d->abi_major, c->d->abi_minor);
    if (c->d->kind == TN_KIND_MODEL) { check_model(c); return; }
    tn_instance *in = NULL;
    if (tn_instance_create(c->ctx, c->d, NULL, &in)) { fail_ctx(c, "an instance at its defaults"); return; }
    switch (c->d->kind) {
    case TN_KIND_WAVEFORM: check_waveform(c, in); break;
    case TN_KIND_INTEGRATOR: check_integrator(c, in); break;
    case TN_KIND_SAMPLER: check_sampler(c, in); break;
    case TN_KIND_SURROGATE: check_surrogate(c, in); break;
    case TN_KIND_OPTIMIZER: check_optimizer(c, in); break;
    }
    tn_instance_free(in);
}

int tn_cmd_check_plugin(int argc, char **argv) {
    tn_cli cli;
    int rc = tn_cli_parse(&cli, argc, argv, usage, NULL);
    if (rc) return rc;
    if (cli.nrest != 1) {
        fprintf(stderr, "tentacle: check-plugin takes one plugin name or file\nusage: %s\n", usage);
        return 2;
    }
    const char *what = cli.rest[0];
    int is_file = strchr(what, '/') != NULL || (strlen(what) > 3 && strcmp(what + strlen(what) - 3, ".so") == 0);
    tn_context *ctx = tn_context_new(1);
    tn_registry *reg = tn_registry_new();
    if (!ctx || !reg) { fprintf(stderr, "tentacle: no memory\n"); return 1; }
    tn_context_set_log(ctx, NULL, NULL, TN_LOG_ERROR);
    char dir[4096] = "";
    if (is_file) {
        rc = tn_registry_load(reg, ctx, what);
        snprintf(dir, sizeof dir, "%s", what);
        char *slash = strrchr(dir, '/');
        if (slash) *slash = 0; else snprintf(dir, sizeof dir, ".");
        if (cli.npaths < 64) cli.paths[cli.npaths++] = dir; /* so that a model's runtime finds it */
    } else {
        rc = tn_registry_load_search_path(reg, ctx, cli.paths, cli.npaths);
    }
    int status = 0;
    if (rc) {
        printf("FAIL %s\n", tn_errmsg(ctx));
        status = is_file ? 1 : 2;
    } else {
        int n = 0;
        for (int i = 0; i < tn_registry_count(reg); i++) {
            const tn_plugin_desc *d = tn_registry_at(reg, i, NULL);
            if (!is_file && strcmp(d->name, what) != 0) continue;
            checker c = { d, &cli, ctx, 0 };
            check_one(&c);
            status |= c.failed;
            n++;
        }
        if (n == 0) {
            const char *why = NULL;
            for (int k = TN_KIND_FIRST; k <= TN_KIND_LAST && !why; k++) why = tn_registry_refusal(reg, k, what);
            if (why) { printf("FAIL %s\n", why); status = 1; }
            else { fprintf(stderr, "tentacle: no plugin named '%s' (see `tentacle plugins`)\n", what); status = 2; }
        }
    }
    tn_registry_free(reg);
    tn_context_free(ctx);
    return status;
}
