/* tentacle fit DIR: fits a surrogate to an output folder's samples and measures it on a seeded
 * held-out tenth (or by K-fold cross-validation); writes DIR/surrogate.<plugin>.model. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "json_lazy.h"

#include <tentacle/model.h>
#include <tentacle/host/store.h>
#include <tentacle/host/surr.h>

#include "commands.h"
#include "common.h"
#include "fit_folds.h"
#include "text_width.h"

static const char *const fit_usage =
    "tentacle fit DIR [-c FILE] [--set S.K=V]... [--folds K] [--targets A,B] [--bench] [--json]\n"
    "  fits the [surrogate] plugin (e.g. --set surrogate.plugin=gp) to DIR/samples.db with\n"
    "  DIR/study.ini as the configuration; measures R^2, RMSE and max |error| per output on a\n"
    "  seeded held-out tenth (the model written, DIR/surrogate.<plugin>.model, is the one\n"
    "  measured, fitted on the other nine tenths) or, with --folds K, by K-fold cross-validation\n"
    "  (R^2, RMSE and the maximum over the pooled out-of-fold predictions, K <= the samples;\n"
    "  the model written is then fitted on all samples). --targets: the outputs to fit, each\n"
    "  once (default: the study's objectives, [study] objectives). --bench: also times predicting 100,000\n"
    "  points and prints the training's epochs per second.";

typedef struct fit_metrics {
    double r2[FIT_MAX_OUT], rmse[FIT_MAX_OUT], maxerr[FIT_MAX_OUT];
} fit_metrics;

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
            for (int q = 0; q < *nsel; q++)
                if (col[q] == j)
                    return tn_error(cli->ctx, TN_ERR_INVALID, "--targets: '%s' is listed twice",
                                    tok);
            if (*nsel == FIT_MAX_OUT)
                return tn_error(cli->ctx, TN_ERR_INVALID, "--targets: at most %d", FIT_MAX_OUT);
            col[(*nsel)++] = j;
        }
        return *nsel ? 0 : tn_error(cli->ctx, TN_ERR_INVALID, "--targets: an empty list");
    }
    const tn_objectives *ob = tn_runtime_objectives(cli->rt);
    for (int j = 0; j < ob->n && *nsel < FIT_MAX_OUT; j++)
        for (int o = 0; o < smp->nout; o++)
            if (strcmp(ob->name[j], smp->outnames[o]) == 0) col[(*nsel)++] = o;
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
        const char *dot = strchr(a + pl, '.');
        /* surrogate.NAME.K=V addresses a plugin's own section: the runtime's */
        if (strncmp(a, prefix, pl) != 0 || !eq || eq == a + pl || (dot && dot < eq)) {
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

/* R^2, RMSE and max |error| of each output, computed once over the held-out rows [t0, t1) of
 * perm (pred in perm's order): R^2 is NaN when the measured values do not vary. */
static void measure(const fit_data *d, const int *perm, int t0, int t1, const double *pred,
                    fit_metrics *m)
{
    const int nout = d->nout, ntest = t1 - t0;
    for (int o = 0; o < nout && ntest > 0; o++) {
        double mean = 0, sst = 0, sse = 0, mx = 0;
        for (int i = t0; i < t1; i++)
            mean += d->y[(long)perm[i] * nout + o];
        mean /= ntest;
        for (int i = t0; i < t1; i++) {
            double yv = d->y[(long)perm[i] * nout + o], e = pred[(long)i * nout + o] - yv;
            sst += (yv - mean) * (yv - mean);
            sse += e * e;
            if (fabs(e) > mx)
                mx = fabs(e);
        }
        m->r2[o] = sst > 0 ? 1.0 - sse / sst : NAN;
        m->rmse[o] = sqrt(sse / ntest);
        m->maxerr[o] = mx;
    }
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
    double t = tn_now(), c = fit_cpu_now();
    if (!rc)
        rc = tn_surr_predict(s, cli->ctx, NP, x, m, NULL, NULL);
    *secs = tn_now() - t;
    *cpu = fit_cpu_now() - c;
    if (r)
        tn_rng_free(r);
    free(x);
    free(m);
    return rc;
}

typedef struct fit_times {
    double train_s, train_cpu_s, predict_s, predict_cpu_s; /* predict: < 0 if not measured */
    double model_s, model_cpu_s; /* the fit of the model written (rep's epochs) */
    double folds_s;              /* the wall time of all the folds */
    int fold_threads;            /* the threads they ran on */
} fit_times;

static void print_json(const char *name, const fit_data *d, const fit_metrics *m,
                       const fit_times *ft, int ntrain, int ntest, int folds, const char *model,
                       const tn_fit_report *rep, const tn_surr *s)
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
        double c;
        if (tn_surr_constant(s, o, &c))
            json_object_set_new(e, "constant", json_real(c));
        json_object_set_new(outs, d->names[o], e);
    }
    json_object_set_new(root, "outputs", outs);
    json_object_set_new(root, "samples", json_integer(d->n));
    json_object_set_new(root, "n_train", json_integer(ntrain));
    json_object_set_new(root, "n_test", json_integer(ntest));
    json_object_set_new(root, "folds", json_integer(folds));
    if (folds > 1) {
        json_object_set_new(root, "folds_wall_s", json_real(ft->folds_s));
        json_object_set_new(root, "fold_threads", json_integer(ft->fold_threads));
    }
    json_object_set_new(root, "epochs", json_integer(rep->epochs));
    if (isfinite(rep->log_likelihood))
        json_object_set_new(root, "log_likelihood", json_real(rep->log_likelihood));
    if (ft->predict_s >= 0) {
        json_object_set_new(root, "predict_100k_s", json_real(ft->predict_s));
        json_object_set_new(root, "predict_100k_cpu_s", json_real(ft->predict_cpu_s));
        if (rep->train_loss && ft->model_s > 0 && ft->model_cpu_s > 0) {
            json_object_set_new(root, "epochs_per_s", json_real(rep->epochs / ft->model_s));
            json_object_set_new(root, "epochs_per_cpu_s",
                                json_real(rep->epochs / ft->model_cpu_s));
        }
    }
    json_object_set_new(root, "model", json_string(model));
    char *text = json_dumps(root, JSON_COMPACT | JSON_REAL_PRECISION(8));
    printf("%s\n", text ? text : "{}");
    free(text);
    json_decref(root);
}

static void print_text(const char *name, const fit_data *d, const fit_metrics *m,
                       const fit_times *ft, int ntrain, int ntest, int folds, const char *model,
                       const tn_fit_report *rep, const tn_surr *s)
{
    if (folds > 1)
        printf("surrogate %s: %d samples, %d-fold cross-validation (metrics over the pooled "
               "out-of-fold predictions), "
               "%.2f s of training per fold (%.2f s CPU), %.2f s for all on %d thread%s\n",
               name, d->n, folds, ft->train_s, ft->train_cpu_s, ft->folds_s, ft->fold_threads,
               ft->fold_threads == 1 ? "" : "s");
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
    for (int o = 0; o < d->nout; o++) {
        char r2[32];
        if (isfinite(m->r2[o]))
            snprintf(r2, sizeof r2, "%10.5f", m->r2[o]);
        else
            snprintf(r2, sizeof r2, "%10s", "-");
        fputs("  ", stdout);
        tn_text_pad(stdout, d->names[o], -16);
        printf(" %s %12.5g %12.5g\n", r2, m->rmse[o], m->maxerr[o]);
    }
    for (int o = 0; o < d->nout; o++) {
        double c;
        if (tn_surr_constant(s, o, &c))
            printf("  %s is %.10g in every sample: the model predicts that constant exactly "
                   "(R^2 undefined)\n", d->names[o], c);
        else if (!isfinite(m->r2[o]))
            printf("  %s does not vary over the held-out samples: R^2 undefined\n",
                   d->names[o]);
    }
    if (ft->predict_s >= 0)
        printf("  predicting 100,000 points: %.4f s (%.4f s CPU)\n", ft->predict_s,
               ft->predict_cpu_s);
    if (ft->predict_s >= 0 && rep->train_loss && ft->model_s > 0 && ft->model_cpu_s > 0)
        printf("  training the model written: %.1f epochs per second (%.1f per CPU second)\n",
               rep->epochs / ft->model_s, rep->epochs / ft->model_cpu_s);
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
        rc = tn_error(cli.ctx, TN_ERR_INVALID, "--folds %d: more folds than the %d successful "
                      "samples: a fold would hold out no sample", folds, d.n);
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
    fit_times ft = { 0, 0, -1, -1, 0, 0, 0, 0 };
    int ntest = 0;
    const char *name = NULL;
    double *pred = NULL;
    if (!rc && !(pred = calloc((size_t)d.n * (size_t)d.nout, sizeof(double))))
        rc = tn_error(cli.ctx, TN_ERR_NOMEM, "no memory");
    if (!rc && !folds) {
        ntest = d.n / 10;
        if (!cli.quiet && !cli.json)
            fprintf(stderr, "fit: fitting on %d samples...\n", d.n - ntest);
        rc = fit_fold(&cli, &d, perm, 0, ntest, seed, &model, pred, &ft.train_s,
                      &ft.train_cpu_s, &rep);
        if (!rc)
            measure(&d, perm, 0, ntest, pred, &m);
        ft.model_s = ft.train_s;
        ft.model_cpu_s = ft.train_cpu_s;
    } else if (!rc) {
        /* every sample is held out once; the metrics are computed once over all of them */
        rc = fit_folds(&cli, &d, perm, folds, seed, tn_runtime_study(cli.rt)->threads, pred,
                       &ft.train_s, &ft.train_cpu_s, &ft.folds_s, &ft.fold_threads);
        if (!rc)
            measure(&d, perm, 0, d.n, pred, &m);
        if (!rc) {
            double ts = 0, tc = 0;
            if (!cli.quiet && !cli.json)
                fprintf(stderr, "fit: the final model on all %d samples...\n", d.n);
            rc = fit_fold(&cli, &d, perm, 0, 0, seed, &model, pred, &ts, &tc, &rep);
            ft.model_s = ts;
            ft.model_cpu_s = tc;
        }
        ntest = d.n / folds;
    }
    free(pred);
    char path[4200];
    if (!rc) {
        name = tn_surr_plugin_name(model);
        snprintf(path, sizeof path, "%s/surrogate.%s.model", dir, name);
        rc = tn_surr_save(model, cli.ctx, path);
        if (rc) status = 1; /* a failure while running, not bad input */
    }
    if (!rc && tn_cli_flag(&cli, "--bench"))
        rc = bench_predict(&cli, model, &ft.predict_s, &ft.predict_cpu_s);
    if (rc) {
        int code = tn_cli_fail(&cli, rc);
        status = status ? status : code;
    } else if (cli.json) {
        print_json(name, &d, &m, &ft, d.n - ntest, ntest, folds, path, &rep, model);
    } else {
        print_text(name, &d, &m, &ft, d.n - ntest, ntest, folds, path, &rep, model);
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
