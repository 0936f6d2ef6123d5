/* tentacle fit DIR: fits a surrogate to an output folder's samples and measures it on a seeded
 * held-out tenth (or by K-fold cross-validation); writes DIR/surrogate.<plugin>.model. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <jansson.h>

#include <tentacle/model.h>
#include <tentacle/host/store.h>
#include <tentacle/host/surr.h>

#include "commands.h"
#include "common.h"

static const char *const fit_usage =
    "tentacle fit DIR [-c FILE] [--set S.K=V]... [--folds K] [--targets A,B] [--bench] [--json]\n"
    "  fits the [surrogate] plugin (e.g. --set surrogate.plugin=gp) to DIR/samples.db with\n"
    "  DIR/study.ini as the configuration; measures R^2, RMSE and max |error| per output on a\n"
    "  seeded held-out tenth (the model written, DIR/surrogate.<plugin>.model, is the one\n"
    "  measured, fitted on the other nine tenths) or, with --folds K, by K-fold cross-validation\n"
    "  (means over the folds; the model written is then fitted on all samples). --targets: the\n"
    "  outputs to fit (default: the model's objectives). --bench: also times predicting 100,000\n"
    "  points.";

#define FIT_MAX_OUT 16

typedef struct fit_metrics {
    double r2[FIT_MAX_OUT], rmse[FIT_MAX_OUT], maxerr[FIT_MAX_OUT];
} fit_metrics;

typedef struct fit_data {
    const char *plugin;            /* --set surrogate.plugin, or NULL: the configured one */
    const char *kv[2 * TN_CLI_MAX_SETS + 1]; /* the other --set surrogate.K=V, as K, V pairs */
    char *kvbuf[TN_CLI_MAX_SETS];
    int nkv;
    int n, dim, nout;
    double *x, *y;                 /* n x dim (space order), n x nout (selected outputs) */
    const char *names[FIT_MAX_OUT];
} fit_data;

/* Fills the outputs to fit: the --targets list, or the model's objectives, or all. */
static int select_outputs(tn_cli *cli, const tn_samples *smp, const char *list, int *col,
                          int *nsel)
{
    *nsel = 0;
    if (list) {
        char buf[1024];
        snprintf(buf, sizeof buf, "%s", list);
        for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok;
             tok = strtok_r(NULL, ",", &save)) {
            int j = -1;
            for (int o = 0; o < smp->nout; o++)
                if (strcmp(smp->outnames[o], tok) == 0)
                    j = o;
            if (j < 0)
                return tn_error(cli->ctx, TN_ERR_INVALID, "--targets: the store has no output "
                                "'%s'", tok);
            if (*nsel == FIT_MAX_OUT)
                return tn_error(cli->ctx, TN_ERR_INVALID, "--targets: at most %d", FIT_MAX_OUT);
            col[(*nsel)++] = j;
        }
        return *nsel ? 0 : tn_error(cli->ctx, TN_ERR_INVALID, "--targets: an empty list");
    }
    const tn_plugin_desc *md = tn_runtime_plugin(cli->rt, TN_KIND_MODEL);
    const tn_model_ops *mo = md ? md->ops : NULL;
    for (int o = 0; mo && o < smp->nout && *nsel < FIT_MAX_OUT; o++)
        for (int k = 0; k < mo->n_outputs; k++)
            if (mo->outputs[k].objective && strcmp(mo->outputs[k].name, smp->outnames[o]) == 0)
                col[(*nsel)++] = o;
    for (int o = 0; *nsel == 0 && o < smp->nout && o < FIT_MAX_OUT; o++)
        col[o] = o;
    if (*nsel == 0)
        *nsel = smp->nout < FIT_MAX_OUT ? smp->nout : FIT_MAX_OUT;
    return *nsel ? 0 : tn_error(cli->ctx, TN_ERR_INVALID, "the store has no outputs");
}

/* Reads DIR/samples.db into d: the successful samples, columns in the runtime's order. */
static int read_data(tn_cli *cli, const char *dir, const char *list, fit_data *d,
                     tn_samples *smp)
{
    tn_store *st = NULL;
    int rc = tn_store_open(cli->ctx, dir, TN_STORE_READ, NULL, NULL, 0, &st);
    if (!rc)
        rc = tn_store_read(st, cli->ctx, smp);
    tn_store_close(st);
    if (rc)
        return rc;
    const tn_space *sp = tn_runtime_space(cli->rt);
    int map[TN_MAX_DIM], col[FIT_MAX_OUT], nsel = 0;
    for (int k = 0; k < sp->dim; k++) {
        map[k] = -1;
        for (int j = 0; j < smp->dim; j++)
            if (strcmp(smp->names[j], sp->name[k]) == 0)
                map[k] = j;
        if (map[k] < 0)
            return tn_error(cli->ctx, TN_ERR_INVALID, "%s/samples.db has no design variable "
                            "'%s' of the study", dir, sp->name[k]);
    }
    if ((rc = select_outputs(cli, smp, list, col, &nsel)))
        return rc;
    double *x = NULL, *y = NULL;
    int n = tn_samples_ok(smp, &x, &y);
    d->n = n;
    d->dim = sp->dim;
    d->nout = nsel;
    d->x = malloc(sizeof(double) * (size_t)(n ? n : 1) * (size_t)sp->dim);
    d->y = malloc(sizeof(double) * (size_t)(n ? n : 1) * (size_t)nsel);
    if (!x || !y || !d->x || !d->y) {
        free(x);
        free(y);
        return tn_error(cli->ctx, TN_ERR_NOMEM, "no memory for %d samples", n);
    }
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < sp->dim; k++)
            d->x[(long)i * sp->dim + k] = x[(long)i * smp->dim + map[k]];
        for (int o = 0; o < nsel; o++)
            d->y[(long)i * nsel + o] = y[(long)i * smp->nout + col[o]];
    }
    for (int o = 0; o < nsel; o++)
        d->names[o] = smp->outnames[col[o]];
    free(x);
    free(y);
    if (n < 10)
        return tn_error(cli->ctx, TN_ERR_INVALID, "%s/samples.db has %d successful samples, "
                        "at least 10 are needed to fit and measure a surrogate", dir, n);
    return 0;
}

/* The process's CPU seconds (all threads): less sensitive than wall time to a busy machine. */
static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Takes the --set surrogate.K=V flags out of the runtime's overrides: the study's [surrogate]
 * section holds the options of the plugin it selects, so that another plugin's options are
 * applied to the instance (after that section, where it selects the same plugin) instead. */
static void take_surrogate_sets(tn_cli *cli, fit_data *d)
{
    static const char prefix[] = "surrogate.";
    const size_t pl = sizeof prefix - 1;
    int keep = 0;
    for (int i = 0; i < cli->nsets; i++) {
        const char *a = cli->sets[i];
        const char *eq = strchr(a, '=');
        if (strncmp(a, prefix, pl) != 0 || !eq || eq == a + pl) {
            cli->sets[keep++] = a;
            continue;
        }
        char *kv = strdup(a + pl);
        if (!kv) {
            cli->sets[keep++] = a;
            continue;
        }
        d->kvbuf[d->nkv] = kv;
        kv[eq - a - pl] = 0;
        const char *key = kv, *value = kv + (eq - a - pl) + 1;
        if (strcmp(key, "plugin") == 0) {
            d->plugin = value;
        } else {
            d->kv[2 * d->nkv] = key;
            d->kv[2 * d->nkv + 1] = value;
        }
        d->nkv++;
    }
    cli->nsets = keep;
    /* compact the pairs: plugin= entries left holes */
    int k = 0;
    for (int i = 0; i < d->nkv; i++)
        if (d->kv[2 * i]) {
            d->kv[2 * k] = d->kv[2 * i];
            d->kv[2 * k + 1] = d->kv[2 * i + 1];
            k++;
        }
    d->kv[2 * k] = NULL;
}

/* Fits on the rows of perm outside [t0, t1) and measures on those inside. */
static int fit_fold(tn_cli *cli, const fit_data *d, const int *perm, int t0, int t1,
                    uint64_t seed, tn_surr **out, fit_metrics *m, double *train_s,
                    double *train_cpu, tn_fit_report *rep)
{
    const int n = d->n, dim = d->dim, nout = d->nout, ntest = t1 - t0, ntrain = n - ntest;
    double *xt = malloc(sizeof(double) * (size_t)ntrain * dim);
    double *yt = malloc(sizeof(double) * (size_t)ntrain * nout);
    double *xv = malloc(sizeof(double) * (size_t)(ntest ? ntest : 1) * dim);
    double *pv = malloc(sizeof(double) * (size_t)(ntest ? ntest : 1) * nout);
    int rc = 0;
    if (!xt || !yt || !xv || !pv)
        rc = tn_error(cli->ctx, TN_ERR_NOMEM, "no memory");
    for (int i = 0, a = 0, b = 0; !rc && i < n; i++) {
        int r = perm[i];
        if (i >= t0 && i < t1) {
            memcpy(xv + (long)b++ * dim, d->x + (long)r * dim, sizeof(double) * dim);
        } else {
            memcpy(xt + (long)a * dim, d->x + (long)r * dim, sizeof(double) * dim);
            memcpy(yt + (long)a++ * nout, d->y + (long)r * nout, sizeof(double) * nout);
        }
    }
    tn_surr *s = NULL;
    if (!rc)
        rc = tn_surr_new_kv(cli->rt, cli->ctx, d->plugin, d->kv, &s);
    double t = tn_now(), c = cpu_now();
    if (!rc)
        rc = tn_surr_fit(s, cli->ctx, ntrain, xt, yt, nout, d->names, seed, rep);
    *train_s = tn_now() - t;
    *train_cpu = cpu_now() - c;
    if (!rc && ntest > 0)
        rc = tn_surr_predict(s, cli->ctx, ntest, xv, pv, NULL, NULL);
    for (int o = 0; !rc && ntest > 0 && o < nout; o++) {
        double mean = 0, sst = 0, sse = 0, mx = 0;
        for (int i = 0; i < ntest; i++)
            mean += d->y[(long)perm[t0 + i] * nout + o] / ntest;
        for (int i = 0; i < ntest; i++) {
            double yv = d->y[(long)perm[t0 + i] * nout + o], e = pv[(long)i * nout + o] - yv;
            sst += (yv - mean) * (yv - mean);
            sse += e * e;
            if (fabs(e) > mx)
                mx = fabs(e);
        }
        m->r2[o] = sst > 0 ? 1.0 - sse / sst : NAN;
        m->rmse[o] = sqrt(sse / ntest);
        m->maxerr[o] = mx;
    }
    free(xt);
    free(yt);
    free(xv);
    free(pv);
    if (rc) {
        tn_surr_free(s);
        return rc;
    }
    *out = s;
    return 0;
}

/* Times predicting 100,000 uniform points of the box (means only). */
static int bench_predict(tn_cli *cli, const tn_surr *s, double *secs, double *cpu)
{
    enum { NP = 100000 };
    const tn_space *sp = tn_runtime_space(cli->rt);
    double *x = malloc(sizeof(double) * NP * (size_t)sp->dim);
    double *m = malloc(sizeof(double) * NP * (size_t)tn_surr_nout(s));
    tn_rng *r = tn_rng_new(cli->ctx, "fit.bench", 0);
    int rc = (!x || !m || !r) ? tn_error(cli->ctx, TN_ERR_NOMEM, "no memory") : 0;
    for (long i = 0; !rc && i < (long)NP * sp->dim; i++)
        x[i] = tn_rng_uniform(r);
    for (int i = 0; !rc && i < NP; i++)
        tn_space_from_unit(sp, x + (long)i * sp->dim, x + (long)i * sp->dim);
    if (!rc) /* the caller's arrays exist: do not time their first touch */
        memset(m, 0, sizeof(double) * NP * (size_t)tn_surr_nout(s));
    double t = tn_now(), c = cpu_now();
    if (!rc)
        rc = tn_surr_predict(s, cli->ctx, NP, x, m, NULL, NULL);
    *secs = tn_now() - t;
    *cpu = cpu_now() - c;
    if (r)
        tn_rng_free(r);
    free(x);
    free(m);
    return rc;
}

typedef struct fit_times {
    double train_s, train_cpu_s, predict_s, predict_cpu_s; /* predict: < 0 if not measured */
} fit_times;

static void print_json(const char *name, const fit_data *d, const fit_metrics *m,
                       const fit_times *ft, int ntrain, int ntest, int folds, const char *model,
                       const tn_fit_report *rep)
{
    json_t *root = json_object(), *outs = json_object();
    json_object_set_new(root, "surrogate", json_string(name));
    json_object_set_new(root, "train_s", json_real(ft->train_s));
    json_object_set_new(root, "train_cpu_s", json_real(ft->train_cpu_s));
    for (int o = 0; o < d->nout; o++) {
        json_t *e = json_object();
        json_object_set_new(e, "r2", isfinite(m->r2[o]) ? json_real(m->r2[o]) : json_null());
        json_object_set_new(e, "rmse", json_real(m->rmse[o]));
        json_object_set_new(e, "max_error", json_real(m->maxerr[o]));
        json_object_set_new(outs, d->names[o], e);
    }
    json_object_set_new(root, "outputs", outs);
    json_object_set_new(root, "samples", json_integer(d->n));
    json_object_set_new(root, "n_train", json_integer(ntrain));
    json_object_set_new(root, "n_test", json_integer(ntest));
    json_object_set_new(root, "folds", json_integer(folds));
    json_object_set_new(root, "epochs", json_integer(rep->epochs));
    if (isfinite(rep->log_likelihood))
        json_object_set_new(root, "log_likelihood", json_real(rep->log_likelihood));
    if (ft->predict_s >= 0) {
        json_object_set_new(root, "predict_100k_s", json_real(ft->predict_s));
        json_object_set_new(root, "predict_100k_cpu_s", json_real(ft->predict_cpu_s));
    }
    json_object_set_new(root, "model", json_string(model));
    char *text = json_dumps(root, JSON_COMPACT | JSON_REAL_PRECISION(8));
    printf("%s\n", text ? text : "{}");
    free(text);
    json_decref(root);
}

static void print_text(const char *name, const fit_data *d, const fit_metrics *m,
                       const fit_times *ft, int ntrain, int ntest, int folds, const char *model,
                       const tn_fit_report *rep)
{
    if (folds > 1)
        printf("surrogate %s: %d samples, %d-fold cross-validation (means over the folds), "
               "%.2f s of training per fold (%.2f s CPU)\n", name, d->n, folds, ft->train_s,
               ft->train_cpu_s);
    else
        printf("surrogate %s: %d training samples, %d held out (seeded tenth), trained in "
               "%.2f s (%.2f s CPU)\n", name, ntrain, ntest, ft->train_s, ft->train_cpu_s);
    if (rep->train_loss)
        printf("  %d epochs, best %d: train loss %.4g, validation loss %.4g (standardised)\n",
               rep->epochs, rep->best_epoch, rep->final_train_loss, rep->final_val_loss);
    else if (isfinite(rep->log_likelihood))
        printf("  %d likelihood evaluations, log-likelihood %.6g\n", rep->epochs,
               rep->log_likelihood);
    printf("  %-16s %10s %12s %12s\n", "output", "R^2", "RMSE", "max|error|");
    for (int o = 0; o < d->nout; o++)
        printf("  %-16s %10.5f %12.5g %12.5g\n", d->names[o], m->r2[o], m->rmse[o],
               m->maxerr[o]);
    if (ft->predict_s >= 0)
        printf("  predicting 100,000 points: %.4f s (%.4f s CPU)\n", ft->predict_s,
               ft->predict_cpu_s);
    printf("model: %s\n", model);
}

int tn_cmd_fit(int argc, char **argv)
{
    static const char *const extra[] = { "--folds=", "--targets=", "--bench", NULL };
    tn_cli cli;
    int rc = tn_cli_parse(&cli, argc, argv, fit_usage, extra);
    if (rc)
        return rc;
    if (cli.nrest != 1) {
        fprintf(stderr, "tentacle: fit: %s\nusage: %s\n",
                cli.nrest ? "one output folder, please" : "which output folder?", fit_usage);
        return 2;
    }
    const char *dir = cli.rest[0];
    int folds = 0;
    const char *fv = tn_cli_flag(&cli, "--folds");
    if (fv) {
        char *end = NULL;
        long k = strtol(fv, &end, 10);
        if (!*fv || *end || k < 2 || k > 1000) {
            fprintf(stderr, "tentacle: fit: --folds '%s': expected an integer in [2, 1000]\n"
                    "usage: %s\n", fv, fit_usage);
            return 2;
        }
        folds = (int)k;
    }
    char ini[4096];
    if (!cli.config_file) {
        snprintf(ini, sizeof ini, "%s/study.ini", dir);
        if (access(ini, R_OK) == 0)
            cli.config_file = ini;
        else
            fprintf(stderr, "tentacle: fit: %s is missing; using the built-in configuration\n",
                    ini);
    }
    fit_data d;
    memset(&d, 0, sizeof d);
    take_surrogate_sets(&cli, &d);
    if ((rc = tn_cli_open(&cli))) {
        for (int i = 0; i < d.nkv; i++)
            free(d.kvbuf[i]);
        return rc;
    }
    tn_samples smp;
    memset(&smp, 0, sizeof smp);
    int *perm = NULL;
    tn_surr *model = NULL;
    int status = 0;
    {
        /* the plugin and its options first, so that a bad --set is refused before reading */
        tn_surr *probe = NULL;
        rc = tn_surr_new_kv(cli.rt, cli.ctx, d.plugin, d.kv, &probe);
        tn_surr_free(probe);
    }
    if (!rc)
        rc = read_data(&cli, dir, tn_cli_flag(&cli, "--targets"), &d, &smp);
    if (!rc && folds > d.n)
        rc = tn_error(cli.ctx, TN_ERR_INVALID, "--folds %d: more folds than the %d samples",
                      folds, d.n);
    if (!rc && !(perm = malloc(sizeof(int) * (size_t)d.n)))
        rc = tn_error(cli.ctx, TN_ERR_NOMEM, "no memory");
    const uint64_t seed = (uint64_t)tn_runtime_study(cli.rt)->seed;
    if (!rc) {
        /* the seeded order of the held-out tenth or the folds */
        tn_rng *r = tn_rng_new_seeded((unsigned long)(seed * 2654435761u + 12345u));
        for (int i = 0; i < d.n; i++)
            perm[i] = i;
        for (int i = d.n - 1; i > 0; i--) {
            int j = (int)tn_rng_uniform_int(r, (unsigned long)i + 1), t = perm[i];
            perm[i] = perm[j];
            perm[j] = t;
        }
        tn_rng_free(r);
    }
    fit_metrics m;
    memset(&m, 0, sizeof m);
    tn_fit_report rep;
    memset(&rep, 0, sizeof rep);
    fit_times ft = { 0, 0, -1, -1 };
    int ntest = 0;
    const char *name = NULL;
    if (!rc && !folds) {
        ntest = d.n / 10;
        if (!cli.quiet && !cli.json)
            fprintf(stderr, "fit: fitting on %d samples...\n", d.n - ntest);
        rc = fit_fold(&cli, &d, perm, 0, ntest, seed, &model, &m, &ft.train_s, &ft.train_cpu_s,
                      &rep);
    } else if (!rc) {
        fit_metrics fm;
        for (int f = 0; !rc && f < folds; f++) {
            int t0 = (int)((long)f * d.n / folds), t1 = (int)((long)(f + 1) * d.n / folds);
            double ts = 0, tc = 0;
            tn_surr *s = NULL;
            if (!cli.quiet && !cli.json)
                fprintf(stderr, "fit: fold %d of %d...\n", f + 1, folds);
            rc = fit_fold(&cli, &d, perm, t0, t1, seed, &s, &fm, &ts, &tc, &rep);
            tn_surr_free(s);
            ft.train_s += ts / folds;
            ft.train_cpu_s += tc / folds;
            for (int o = 0; !rc && o < d.nout; o++) {
                m.r2[o] += fm.r2[o] / folds;
                m.rmse[o] += fm.rmse[o] / folds;
                m.maxerr[o] += fm.maxerr[o] / folds;
            }
        }
        if (!rc) {
            double ts = 0, tc = 0;
            fit_metrics unused;
            if (!cli.quiet && !cli.json)
                fprintf(stderr, "fit: the final model on all %d samples...\n", d.n);
            rc = fit_fold(&cli, &d, perm, 0, 0, seed, &model, &unused, &ts, &tc, &rep);
        }
        ntest = d.n / folds;
    }
    char path[4200];
    if (!rc) {
        name = tn_surr_plugin_name(model);
        snprintf(path, sizeof path, "%s/surrogate.%s.model", dir, name);
        rc = tn_surr_save(model, cli.ctx, path);
    }
    if (!rc && tn_cli_flag(&cli, "--bench"))
        rc = bench_predict(&cli, model, &ft.predict_s, &ft.predict_cpu_s);
    if (rc) {
        status = tn_cli_fail(&cli, rc);
    } else if (cli.json) {
        print_json(name, &d, &m, &ft, d.n - ntest, ntest, folds, path, &rep);
    } else {
        print_text(name, &d, &m, &ft, d.n - ntest, ntest, folds, path, &rep);
    }
    tn_surr_free(model);
    free(perm);
    free(d.x);
    free(d.y);
    tn_samples_free(&smp);
    for (int i = 0; i < d.nkv; i++)
        free(d.kvbuf[i]);
    tn_cli_close(&cli);
    return status;
}
