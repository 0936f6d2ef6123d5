/* The study: the design of experiments, then the active-learning loop of the paper's
 * section 4 (fit, optimise on the surrogate, measure the hypervolume, simulate a perturbed
 * batch of the front), until the hypervolume stops growing. Every random draw of iteration k
 * comes from streams named for k, and iteration k fits only the samples of the iterations
 * before it, so a study resumed after a kill ends with the same results. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/acq.h>
#include <tentacle/pareto.h>

#include "space_problem.h"
#include "study_impl.h"

/* The objectives of n points from a surrogate that also fits the constrained outputs. */
static int objectives_of_more(study *S, int n, const double *x, double *f, double *grad) {
    const int m = S->nobj, ny = S->ny, d = S->sp->dim;
    double *y = malloc(((size_t)n * ny + 1) * sizeof *y);
    double *gy = grad ? malloc(((size_t)n * ny * d + 1) * sizeof *gy) : NULL;
    int rc = !y || (grad && !gy) ? TN_ERR_NOMEM : tn_surr_predict(S->surr, S->ctx, n, x, y, NULL, gy);
    for (int i = 0; !rc && i < n; i++) {
        memcpy(f + (size_t)i * m, y + (size_t)i * ny, (size_t)m * sizeof *f);
        if (gy) memcpy(grad + (size_t)i * m * d, gy + (size_t)i * ny * d, (size_t)m * d * sizeof *grad);
    }
    free(y);
    free(gy);
    return rc;
}

int tn_study_objectives(void *user, int n, const double *x, double *f, double *grad) {
    study *S = user;
    int m = S->nobj, d = S->sp->dim;
    int rc = S->ny > m ? objectives_of_more(S, n, x, f, grad) : tn_surr_predict(S->surr, S->ctx, n, x, f, NULL, grad);
    if (rc) return rc;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < m; j++) {
            f[i * m + j] *= S->sign[j];
            if (grad)
                for (int k = 0; k < d; k++) grad[((size_t)i * m + j) * d + k] *= S->sign[j];
        }
    return 0;
}

/* The history as CSV, with doubles to prec significant digits. */
static char *history_text(const study *S, int prec) {
    size_t cap = 200 + (size_t)S->niter * 300, len = 0;
    char *buf = malloc(cap);
    if (!buf) return NULL;
    len += (size_t)snprintf(buf, cap, "iteration,samples,hv,delta_hv,train_loss,val_loss,epochs,wall_s,new_designs\n");
    for (int i = 0; i < S->niter; i++) {
        const hist_row *h = &S->hist[i];
        char added[16] = "";
        if (h->added >= 0) snprintf(added, sizeof added, "%d", h->added);
        len += (size_t)snprintf(buf + len, cap - len, "%d,%d,%.*g,%.*g,%.*g,%.*g,%d,%.4f,%s\n", h->iteration, h->samples,
                                prec, h->hv, prec, h->delta, prec, h->train_loss, prec, h->val_loss, h->epochs, h->wall_s, added);
    }
    return buf;
}

/* history.csv for people, and the same at full precision in the store for --resume. */
static int write_history(study *S) {
    char *text = history_text(S, 10), *exact = history_text(S, 17);
    int rc = (!text || !exact) ? tn_error(S->ctx, TN_ERR_NOMEM, "out of memory") : 0;
    if (!rc) rc = tn_write_file_atomic(S->ctx, S->dir, "history.csv", text);
    if (!rc) rc = tn_store_meta_set(S->st, S->ctx, "history", exact);
    free(text);
    free(exact);
    return rc;
}

/* Reads the history a killed study left in its store. */
static int read_history(study *S) {
    char *buf = malloc(1 << 20);
    if (!buf) return TN_ERR_NOMEM;
    if (tn_store_meta_get(S->st, "history", buf, 1 << 20) > 0) {
        char *save = NULL;
        char *line = strtok_r(buf, "\n", &save);  /* the header */
        while ((line = strtok_r(NULL, "\n", &save))) {
            if (S->niter == S->caphist) {
                S->caphist = S->caphist ? 2 * S->caphist : 64;
                S->hist = realloc(S->hist, (size_t)S->caphist * sizeof *S->hist);
            }
            hist_row *h = &S->hist[S->niter];
            int used = 0;
            if (sscanf(line, "%d,%d,%lf,%lf,%lf,%lf,%d,%lf%n", &h->iteration, &h->samples, &h->hv, &h->delta,
                       &h->train_loss, &h->val_loss, &h->epochs, &h->wall_s, &used) == 8) {
                /* new_designs: empty for an iteration without a batch (and in older stores) */
                if (sscanf(line + used, ",%d", &h->added) != 1) h->added = -1;
                S->niter++;
            }
        }
    }
    free(buf);
    return 0;
}

/* The successful samples of the iterations before k: x (n x dim) and the surrogate's outputs
 * (the objectives', then the constrained ones'). */
static int training_set(study *S, int k, double **x, double **y, int *n) {
    tn_samples all;
    int rc = tn_store_read(S->st, S->ctx, &all);
    if (rc) return rc;
    *x = malloc((size_t)(all.n + 1) * S->sp->dim * sizeof(double));
    *y = malloc((size_t)(all.n + 1) * S->ny * sizeof(double));
    int m = 0;
    S->failed = 0;
    for (int i = 0; i < all.n; i++) {
        if (all.status[i] != 0) S->failed++;
        if (all.iteration[i] >= k || all.status[i] != 0) continue;
        int ok = 1;
        for (int j = 0; j < S->ny; j++) ok &= isfinite(all.y[(size_t)i * all.nout + S->ycol[j]]);
        if (!ok) continue;
        memcpy(*x + (size_t)m * S->sp->dim, all.x + (size_t)i * all.dim, (size_t)S->sp->dim * sizeof(double));
        for (int j = 0; j < S->ny; j++) (*y)[(size_t)m * S->ny + j] = all.y[(size_t)i * all.nout + S->ycol[j]];
        m++;
    }
    *n = m;
    tn_samples_free(&all);
    return 0;
}

/* [active] redraw_stored: redraws (up to REDRAW_TRIES times, from the same stream) each design of
 * the batch that the store already holds or that an earlier design of the batch repeats. */
#define REDRAW_TRIES 100
static void redraw_stored(study *S, int k, double *batch, const int *from, tn_rng *rng) {
    const int dim = S->sp->dim;
    long redrawn = 0, kept = 0;
    for (int b = 0; b < S->ao->batch; b++) {
        double *x = batch + (size_t)b * dim;
        for (int t = 0;; t++) {
            tn_sim_result r;
            int dup = tn_store_lookup(S->st, x, &r);
            for (int e = 0; !dup && e < b; e++) dup = memcmp(batch + (size_t)e * dim, x, (size_t)dim * sizeof *x) == 0;
            if (!dup) break;
            if (t == REDRAW_TRIES) {
                kept++;
                break;
            }
            if (t == 0) redrawn++;
            tn_study_perturb(S->sp, S->front.x + (size_t)from[b] * dim, S->ao->sigma.v, rng, x);
        }
    }
    if (redrawn)
        fprintf(stderr, "run: iteration %d: redrew %ld designs of the batch that were already stored (%ld still were after %d tries)\n", k,
                redrawn, kept, REDRAW_TRIES);
}

/* The designs the store holds from iteration k's batch: those it did not hold before. */
static int count_added(study *S, int k, int *added) {
    tn_samples all;
    int rc = tn_store_read(S->st, S->ctx, &all);
    if (rc) return rc;
    *added = 0;
    for (int i = 0; i < all.n; i++) *added += all.iteration[i] == k;
    tn_samples_free(&all);
    return 0;
}

/* The designs the store holds from the iterations before k (the design of experiments is 0),
 * failed ones included: what the study had simulated when iteration k's batch was chosen, also
 * after a kill in the middle of that batch. */
static int count_stored(study *S, int k, long *n) {
    tn_samples all;
    int rc = tn_store_read(S->st, S->ctx, &all);
    if (rc) return rc;
    *n = 0;
    for (int i = 0; i < all.n; i++) *n += all.iteration[i] < k;
    tn_samples_free(&all);
    return 0;
}

/* The surrogate as the acquisition sees it: minimisation means and their variances. */
static int acq_predict(void *user, tn_context *ctx, int n, const double *x, double *mean, double *var) {
    study *S = user;
    int rc = tn_surr_predict(S->surr, ctx, n, x, mean, var, NULL);
    if (rc) return rc;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < S->nobj; j++) mean[(size_t)i * S->nobj + j] *= S->sign[j];
    return 0;
}

/* [active] exploit = K: the first min(K, nb) designs of iteration k's batch, spread along the
 * surrogate's front as the end's verification is (tn_pareto_spread), written to batch; *ne gets
 * their number. */
static int exploit_designs(study *S, int nb, double *batch, int *ne) {
    const int dim = S->sp->dim;
    int want = S->ao->exploit < nb ? S->ao->exploit : nb;
    *ne = 0;
    if (want <= 0 || S->front.n <= 0) return 0;
    int *idx = malloc((size_t)S->front.n * sizeof *idx);
    if (!idx) return tn_error(S->ctx, TN_ERR_NOMEM, "out of memory");
    int n = tn_pareto_spread(S->front.n, S->nobj, S->front.f, want, idx);
    for (int i = 0; i < n; i++) memcpy(batch + (size_t)i * dim, S->front.x + (size_t)idx[i] * dim, (size_t)dim * sizeof *batch);
    free(idx);
    if (n < 0) return tn_error(S->ctx, n, "choosing the batch's designs from the surrogate's front");
    *ne = n;
    return 0;
}

/* [active] strategy = ehvi | parego: the batch of iteration k from the acquisition, against the
 * samples the surrogate was fitted on (those of the iterations before k); with [active] exploit,
 * its first designs are the surrogate's front's (exploit_designs), which the acquisition then
 * takes as observed at their predicted means. */
static int acquire(study *S, int k, int nb, double *batch) {
    const tn_active_opts *ao = S->ao;
    const int m = S->nobj, dim = S->sp->dim;
    int ne = 0, rc = exploit_designs(S, nb, batch, &ne);
    if (rc) return rc;
    if (ne == nb) return 0;
    const int nobs = S->tn + ne;
    double *f = malloc((size_t)(nobs > 0 ? nobs : 1) * m * sizeof *f);
    double *x = ne ? malloc((size_t)nobs * dim * sizeof *x) : NULL;
    if (!f || (ne && !x)) {
        free(f);
        free(x);
        return tn_error(S->ctx, TN_ERR_NOMEM, "out of memory");
    }
    for (int i = 0; i < S->tn; i++)
        for (int j = 0; j < m; j++) f[(size_t)i * m + j] = S->sign[j] * S->ty[(size_t)i * S->ny + j];
    if (ne) {
        memcpy(x, S->tx, (size_t)S->tn * dim * sizeof *x);
        memcpy(x + (size_t)S->tn * dim, batch, (size_t)ne * dim * sizeof *x);
        rc = acq_predict(S, S->ctx, ne, batch, f + (size_t)S->tn * m, NULL);
    }
    tn_acq_problem p = { ao->strategy, dim, m, S->sp->lo, S->sp->hi, S->O->ref, acq_predict, S, nobs, ne ? x : S->tx, f,
                         ao->acq_candidates, ao->acq_starts, ao->acq_evals, ao->acq_mc_samples };
    tn_rng *rng = rc ? NULL : tn_rng_new(S->ctx, "acquisition", (uint64_t)k);
    if (!rc) rc = rng ? tn_acq_batch(&p, S->ctx, rng, nb - ne, batch + (size_t)ne * dim) : TN_ERR_NOMEM;
    tn_rng_free(rng);
    free(f);
    free(x);
    if (rc) return tn_error_prefix(S->ctx, "iteration %d: the %s batch", k, ao->strategy == TN_ACQ_EHVI ? "ehvi" : "parego");
    return 0;
}

static uint64_t stream_seed(tn_context *ctx, const char *name, int k) {
    tn_rng *r = tn_rng_new(ctx, name, (uint64_t)k);
    uint64_t s = ((uint64_t)tn_rng_get(r) << 32) ^ tn_rng_get(r);
    tn_rng_free(r);
    return s;
}

static void fmt_clock(double s, char *buf, size_t n) {
    snprintf(buf, n, "%d:%02d", (int)s / 60, (int)s % 60);
}

/* One iteration: fit on the samples before k, optimise on the surrogate, the hypervolume. */
static int fit_and_optimise(study *S, int k, hist_row *h) {
    double t0 = tn_now();
    double *x = NULL, *y = NULL;
    int n = 0;
    int rc = training_set(S, k, &x, &y, &n);
    if (!rc && n < 2) rc = tn_error(S->ctx, TN_ERR_SOLVER, "iteration %d: only %d successful samples to fit", k, n);
    tn_fit_report rep;
    memset(&rep, 0, sizeof rep);
    if (!rc) rc = tn_surr_fit(S->surr, S->ctx, n, x, y, S->ny, S->yname, stream_seed(S->ctx, "surrogate", k), &rep);
    free(S->tx);
    free(S->ty);
    S->tx = x;  /* kept for the acquisition's observed front */
    S->ty = y;
    S->tn = n;
    if (rc) return tn_error_prefix(S->ctx, "iteration %d: fitting the surrogate", k);
    if ((rc = tn_study_warm_save(S, k))) return rc;
    for (int j = 0; j < S->ny; j++) {
        double c;
        if (tn_surr_constant(S->surr, j, &c))
            fprintf(stderr, "run: iteration %d: %s is %.10g in all %d samples: the surrogate predicts that constant exactly\n",
                    k, S->yname[j], c, n);
    }
    tn_instance *opt;
    if ((rc = tn_runtime_instance(S->rt, S->ctx, TN_KIND_OPTIMIZER, &opt))) return rc;
    const double *ref = S->O->ref;
    double g[TN_MAX_DIM * TN_MAX_OUTPUTS];
    double f[TN_MAX_OUTPUTS];
    int has_grad = tn_surr_predict(S->surr, S->ctx, 1, S->sp->lo, f, NULL, g) == 0;
    tn_error_clear(S->ctx);
    tn_problem p = { S->sp->dim, S->nobj, S->sp->lo, S->sp->hi, tn_study_objectives, S, has_grad, ref,
                     S->C->n, S->C->n ? tn_study_constraints : NULL };
    tn_free_problem fp;  /* the free variables' box */
    tn_rng *rng = tn_rng_new(S->ctx, "optimizer", (uint64_t)k);
    tn_opt_result_free(&S->front);
    rc = ((const tn_optimizer_ops *)opt->ops)->minimize(opt->state, S->ctx, tn_free_problem_init(&fp, S->sp, &p), rng, &S->front);
    if (!rc) rc = tn_free_problem_result(&fp, S->ctx, &S->front);
    tn_rng_free(rng);
    tn_instance_free(opt);
    int nfeas = S->front.n;
    if (!rc) rc = tn_study_keep_feasible(S, &S->front, &nfeas);
    if (rc) return tn_error_prefix(S->ctx, "iteration %d: optimising on the surrogate", k);
    if (nfeas == 0)
        fprintf(stderr, "run: iteration %d: the surrogate predicts none of the %d front designs feasible (hv 0); the batch "
                "perturbs the least infeasible\n", k, S->front.n);
    h->iteration = k;
    h->samples = n;
    h->hv = nfeas ? tn_pareto_hv(S->front.n, S->nobj, S->front.f, ref) * S->ao->hv_scale : 0.0;
    if (!isfinite(h->hv))
        return tn_error(S->ctx, TN_ERR_SOLVER, "iteration %d: the hypervolume is %g [%s], not a finite figure (active.hv_scale = %g)",
                        k, h->hv, S->hv_unit, S->ao->hv_scale);
    if (nfeas && h->hv == 0 && S->niter == 0) { /* the stopping rule would watch a constant 0 */
        char pt[512];
        size_t len = 0;
        pt[0] = 0;
        for (int j = 0; j < S->nobj && len < sizeof pt; j++)
            len += (size_t)snprintf(pt + len, sizeof pt - len, "%s%s = %g", j ? ", " : "", S->O->name[j], S->O->sign[j] * ref[j] + 0.0);
        fprintf(stderr, "run: iteration %d: the hypervolume is 0: no front design is better than the reference point (%s) in "
                "every objective, so the stopping rule sees no progress; set [active] hv_reference\n", k, pt);
    }
    h->delta = S->niter ? fabs(h->hv - S->hist[S->niter - 1].hv) : NAN;
    h->train_loss = rep.final_train_loss;
    h->val_loss = rep.final_val_loss;
    h->epochs = rep.epochs;
    h->wall_s = tn_now() - t0;
    return 0;
}

static int run_loop(study *S, int resume) {
    const tn_active_opts *ao = S->ao;
    int rc = 0;
    if (resume && (rc = read_history(S))) return rc;
    char stopped[16] = "";
    tn_store_meta_get(S->st, "stopped", stopped, sizeof stopped);
    /* A study killed after it stopped recomputes its last iteration (no simulation in it). */
    if (stopped[0] == '1' && S->niter > 0) S->niter--;
    if (resume && S->niter)
        fprintf(stderr, "run: resuming after iteration %d\n", S->hist[S->niter - 1].iteration);
    if (S->niter && (rc = tn_study_warm_load(S, S->hist[S->niter - 1].iteration))) return rc;
    for (int k = S->niter + 1;; k++) {
        hist_row h;
        if ((rc = fit_and_optimise(S, k, &h))) return rc;
        if (S->niter == S->caphist) {
            S->caphist = S->caphist ? 2 * S->caphist : 64;
            S->hist = realloc(S->hist, (size_t)S->caphist * sizeof *S->hist);
        }
        S->hist[S->niter++] = h;
        S->hist[S->niter - 1].added = -1;
        double hv[1024];
        int added[1024];
        int nh = S->niter < 1024 ? S->niter : 1024;
        for (int i = 0; i < nh; i++) {
            hv[i] = S->hist[S->niter - nh + i].hv;
            added[i] = S->hist[S->niter - nh + i].added;
        }
        int stop = 0;
        if (tn_study_stalled(nh, hv, added, ao->hv_tolerance, ao->patience)) {
            snprintf(S->stop_reason, sizeof S->stop_reason,
                     "the hypervolume changed by less than %g [%s], or the batch before brought no new design, for %d "
                     "consecutive iterations", ao->hv_tolerance, S->hv_unit, ao->patience);
            stop = 1;
        } else if (k >= ao->max_iterations) {
            snprintf(S->stop_reason, sizeof S->stop_reason, "max_iterations (%d) reached", ao->max_iterations);
            stop = 1;
        }
        double *batch = NULL;
        tn_eval_stats es = { 0, 0, 0, 0, 0 };
        int nb = ao->batch;
        if (!stop && ao->budget > 0) {
            long stored = 0;
            if ((rc = count_stored(S, k, &stored))) return rc;
            if (stored >= ao->budget) {
                snprintf(S->stop_reason, sizeof S->stop_reason, "budget (%d simulations) reached: %ld designs simulated",
                         ao->budget, stored);
                stop = 1;
            } else if (stored + nb > ao->budget)
                nb = (int)(ao->budget - stored);
        }
        if (!stop && ao->strategy != TN_ACQ_PERTURB) {
            batch = malloc((size_t)nb * S->sp->dim * sizeof *batch);
            rc = batch ? acquire(S, k, nb, batch) : tn_error(S->ctx, TN_ERR_NOMEM, "out of memory");
            if (!rc) rc = tn_evaluate(S->ev, S->ctx, S->st, nb, batch, k, NULL, NULL, &es);
            free(batch);
            if (!rc) rc = count_added(S, k, &S->hist[S->niter - 1].added);
            if (rc) return rc;
            S->hist[S->niter - 1].wall_s += es.wall_s;
        } else if (!stop) {
            batch = malloc((size_t)ao->batch * S->sp->dim * sizeof *batch);
            tn_rng *rng = tn_rng_new(S->ctx, "perturb", (uint64_t)k);
            int *from = malloc((size_t)ao->batch * sizeof *from);
            rc = !batch || !from ? TN_ERR_NOMEM
                                 : tn_study_select_from(S->sp, S->front.n, S->front.x, S->front.f, S->nobj, ao->batch, ao->sigma.v,
                                                        rng, batch, from);
            if (rc) rc = tn_error(S->ctx, rc, "iteration %d: choosing the batch from a front of %d points", k, S->front.n);
            if (!rc && ao->redraw_stored) redraw_stored(S, k, batch, from, rng);
            int ne = 0;
            if (!rc) rc = exploit_designs(S, nb, batch, &ne);
            free(from);
            tn_rng_free(rng);
            if (!rc) rc = tn_evaluate(S->ev, S->ctx, S->st, nb, batch, k, NULL, NULL, &es);
            free(batch);
            if (!rc) rc = count_added(S, k, &S->hist[S->niter - 1].added);
            if (rc) return rc;
            S->hist[S->niter - 1].wall_s += es.wall_s;
        }
        char news[48] = "";
        if (!stop) {
            int a = S->hist[S->niter - 1].added;
            snprintf(news, sizeof news, " | %3d new design%s", a, a == 1 ? "" : "s");
        }
        char clock[32], d[32];
        fmt_clock(tn_now() - S->t0, clock, sizeof clock);
        if (isnan(h.delta)) snprintf(d, sizeof d, "%s", "-");
        else snprintf(d, sizeof d, "%.4g", h.delta);
        fprintf(stderr, "iter %3d | %5d samples | hv %.5g [%s] | dHV %s | train %.3g val %.3g | %4d epochs | front %3d%s | %5.1f s | %s\n",
                k, h.samples, h.hv, S->hv_unit, d, h.train_loss, h.val_loss, h.epochs, S->front.n, news, S->hist[S->niter - 1].wall_s, clock);
        if ((rc = write_history(S))) return rc;
        if (stop) return tn_store_meta_set(S->st, S->ctx, "stopped", "1");
        if (tn_interrupted()) return tn_error(S->ctx, TN_ERR_INTERRUPTED, "interrupted after iteration %d", k);
    }
}

/* [active] strategy = ehvi | parego needs predicted variances: the surrogate is fitted on a few
 * made-up points of the box and asked for one, before anything is written. */
static int check_variances(study *S) {
    const int dim = S->sp->dim, n = 2 * dim + 4, m = S->nobj;
    tn_surr *s = NULL;
    double *x = malloc((size_t)n * dim * sizeof *x), *y = malloc((size_t)n * m * sizeof *y);
    double mu[TN_MAX_OUTPUTS], var[TN_MAX_OUTPUTS];
    int rc = x && y ? tn_surr_new(S->rt, S->ctx, NULL, &s) : TN_ERR_NOMEM;
    for (int i = 0; !rc && i < n; i++) {
        double sum = 0;
        for (int d = 0; d < dim; d++) {
            double u = fmod((i + 1) * 0.6180339887498949 * (d + 1) + 0.1 * d, 1.0);
            x[(size_t)i * dim + d] = S->sp->lo[d] + u * (S->sp->hi[d] - S->sp->lo[d]);
            sum += u * (d + 1);
        }
        for (int j = 0; j < m; j++) y[(size_t)i * m + j] = sum + j * sin((double)i);
    }
    if (!rc) rc = tn_surr_fit(s, S->ctx, n, x, y, m, S->objname, 1, NULL);
    if (!rc) rc = tn_surr_predict(s, S->ctx, 1, x, mu, var, NULL);
    const char *plugin = s ? tn_surr_plugin_name(s) : "?";
    const char *name = S->ao->strategy == TN_ACQ_EHVI ? "ehvi" : "parego";
    if (rc == TN_ERR_UNSUPPORTED) {
        char where[512] = "";
        const tn_config_entry *e = tn_config_find(tn_runtime_config(S->rt), "active", "strategy");
        if (e) {
            tn_config_where(e, where, sizeof where);
            strncat(where, ": ", sizeof where - strlen(where) - 1);
        }
        tn_error_clear(S->ctx);
        rc = tn_error(S->ctx, TN_ERR_INVALID,
                      "%s[active] strategy = %s: the surrogate %s predicts no variances, which the acquisition needs "
                      "(expected a surrogate that does, such as [surrogate] plugin = gp)", where, name, plugin);
    } else if (rc)
        rc = tn_error_prefix(S->ctx, "[active] strategy = %s: checking that the surrogate %s predicts variances", name, plugin);
    tn_surr_free(s);
    free(x);
    free(y);
    return rc;
}

int tn_study_run(const tn_runtime *rt, tn_context *ctx, const char *dir, int resume) {
    study S;
    memset(&S, 0, sizeof S);
    S.rt = rt;
    S.ctx = ctx;
    S.dir = dir;
    S.sp = tn_runtime_space(rt);
    S.ao = tn_runtime_active(rt);
    S.t0 = tn_now();
    int rc = tn_evaluator_new(rt, ctx, &S.ev);
    if (!rc) {
        S.outs = tn_evaluator_outputs(S.ev, &S.nout);
        S.O = tn_runtime_objectives(rt);
        S.C = tn_runtime_constraints(rt);
        S.nobj = S.O->n;
        for (int j = 0; j < S.nobj; j++) {
            S.obj[j] = S.O->out[j];
            S.sign[j] = S.O->sign[j];
            S.objname[j] = S.O->name[j];
        }
        tn_study_columns(&S);
        tn_objectives_hv_unit(S.O, S.ao->hv_scale, S.hv_unit, sizeof S.hv_unit);
        if (S.nobj < 1 || S.O->nout != S.nout) rc = tn_error(ctx, TN_ERR_INVALID, "the model's outputs changed since the configuration was read");
    }
    if (!rc) { /* the optimizer's settings against the study's shape, before any simulation */
        tn_instance *opt = NULL;
        tn_problem shape = { tn_space_nfree(S.sp), S.nobj, S.sp->lo, S.sp->hi, NULL, NULL, -1, NULL, S.C->n, NULL };
        rc = tn_runtime_instance(rt, ctx, TN_KIND_OPTIMIZER, &opt);
        const tn_optimizer_ops *oo = opt ? opt->ops : NULL;
        if (!rc && TN_HAS_OP(oo, check)) rc = oo->check(opt->state, ctx, &shape);
        if (rc) rc = tn_error_prefix(ctx, "[optimizer]");
        tn_instance_free(opt);
    }
    if (!rc && S.ao->strategy != TN_ACQ_PERTURB && S.C->n > 0) { /* the acquisitions ignore g */
        char where[512] = "";
        const tn_config_entry *e = tn_config_find(tn_runtime_config(rt), "active", "strategy");
        if (e) {
            tn_config_where(e, where, sizeof where);
            strncat(where, ": ", sizeof where - strlen(where) - 1);
        }
        rc = tn_error(ctx, TN_ERR_INVALID,
                      "%s[active] strategy = %s does not take [study] constraints (its acquisition would "
                      "ignore them; expected strategy = perturb in a constrained study)",
                      where, S.ao->strategy == TN_ACQ_EHVI ? "ehvi" : "parego");
    }
    if (!rc && S.ao->strategy != TN_ACQ_PERTURB) rc = check_variances(&S);
    if (!rc) rc = tn_study_refine_check(&S);
    /* The design of experiments and the memory to simulate it before the folder is touched. */
    double *x = NULL;
    int n = 0;
    if (!rc) rc = tn_doe_points(rt, ctx, &x, &n);
    if (!rc) rc = tn_evaluator_reserve(S.ev, ctx, n);
    if (!rc) rc = tn_surr_new(rt, ctx, NULL, &S.surr);
    if (!rc) rc = tn_outdir_open(rt, ctx, dir, resume, 1, S.outs, S.nout, &S.st);
    if (!rc) tn_store_set_constraints(S.st, S.C);
    tn_eval_stats es = { 0, 0, 0, 0, 0 };
    if (!rc) rc = tn_evaluate(S.ev, ctx, S.st, n, x, 0, NULL, "doe", &es);
    free(x);
    if (!rc)
        fprintf(stderr, "run: design of experiments: %ld designs (%ld simulated, %ld from the store, %ld failed) in %.1f s\n",
                es.total, es.simulated, es.cached, es.failed, es.wall_s);
    if (!rc) rc = run_loop(&S, resume);
    if (!rc) rc = tn_study_finish(&S);
    if (S.st && (!rc || rc == TN_ERR_SOLVER) && tn_store_print_failures(S.st, stderr, "run: "))
        fprintf(stderr, "run: failed simulations are stored with their reasons (samples.csv) and kept out of every fit\n");
    if (S.st && (!rc || rc == TN_ERR_INTERRUPTED || rc == TN_ERR_SOLVER)) {
        char csv[2048];
        snprintf(csv, sizeof csv, "%s/samples.csv", dir);
        int erc = tn_store_export_csv(S.st, ctx, csv);
        if (!rc) rc = erc;
    }
    tn_opt_result_free(&S.front);
    free(S.tx);
    free(S.ty);
    tn_surr_free(S.surr);
    free(S.hist);
    tn_store_close(S.st);
    tn_evaluator_free(S.ev);
    return rc;
}
