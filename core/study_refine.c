/* [active] refine = N: the end phase's refinement of the front's ends on the model itself. For
 * each objective in turn, a local derivative-free NLopt search ([active] refine_algorithm) of
 * that objective alone, over the free design variables' unit cube, started from the best
 * feasible design the store holds for it, every evaluation a simulation through the evaluator
 * (stored as a sample of its own iteration, the end's verification's + 1 + the objective's
 * index). A failed simulation is stored with its reason and stops that objective's search. A
 * round of the search ends when its steps have shrunk to a fiftieth of refine_step (a model's
 * outputs may be stepped, as the tentacle's are in its composition, where finer steps only
 * see flat ground); the search then
 * restarts from its best design with the full step while its simulations last and the last
 * round improved on it.
 *
 * Reproducible and resumable: the search is sequential and deterministic, the start is chosen
 * among the samples of the iterations before its own, and an evaluation the store already
 * holds is taken from it (tn_evaluate looks each design up by its exact bits), so a study
 * resumed after a kill replays the search to the same designs. The N simulations are counted
 * as the evaluations whose design the store holds under the search's own iteration: the same
 * count whether the search simulated them now or a killed run did. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nlopt_module.h"
#include "study_impl.h"

static const nlopt_algorithm algorithms[] = { NLOPT_LN_BOBYQA, NLOPT_LN_COBYLA, NLOPT_LN_NELDERMEAD, NLOPT_LN_SBPLX };
static const char *const algorithm_names[] = { "bobyqa", "cobyla", "neldermead", "sbplx" };

/* The "where: " of an [active] key in the configuration, or "". */
static void key_where(const study *S, const char *key, char *where, size_t n) {
    where[0] = 0;
    const tn_config_entry *e = tn_config_find(tn_runtime_config(S->rt), "active", key);
    if (e) {
        tn_config_where(e, where, n);
        strncat(where, ": ", n - strlen(where) - 1);
    }
}

int tn_study_refine_check(const study *S) {
    const tn_active_opts *ao = S->ao;
    char where[512];
    if (ao->refine <= 0) return 0;
    if (S->C->n > 0) {
        key_where(S, "refine", where, sizeof where);
        return tn_error(S->ctx, TN_ERR_INVALID,
                        "%s[active] refine = %d does not take [study] constraints (its search on the model would ignore "
                        "them; expected refine = 0 in a constrained study)", where, ao->refine);
    }
    int nfree = tn_space_nfree(S->sp);
    if (algorithms[ao->refine_algorithm] == NLOPT_LN_BOBYQA && nfree < 2) {
        key_where(S, "refine_algorithm", where, sizeof where);
        return tn_error(S->ctx, TN_ERR_INVALID,
                        "%s[active] refine_algorithm = bobyqa needs at least 2 free design variables, and [design] leaves %d "
                        "(expected cobyla, neldermead or sbplx)", where, nfree);
    }
    return 0;
}

/* One objective's search. */
typedef struct refine_run {
    study *S;
    int j;               /* the objective */
    int tag;             /* its iteration in the store */
    int budget;          /* simulations at most */
    const tn_nlopt_fns *nl; /* NLopt (nlopt_module.h) */
    nlopt_opt opt;
    double *tagged;      /* designs stored under tag (ntagged x dim) */
    int ntagged, captagged;
    int counted;         /* evaluations counted against the budget */
    int evals, failed;
    int rc;              /* the first error (store, interrupt) */
    double best;         /* the best minimised value, and its design and result */
    double *bx;
    tn_sim_result *br;
    char reason[600];    /* why the search stopped early, or "" */
} refine_run;

static int tagged_has(const refine_run *R, const double *x) {
    const int dim = R->S->sp->dim;
    for (int i = 0; i < R->ntagged; i++)
        if (!memcmp(R->tagged + (size_t)i * dim, x, (size_t)dim * sizeof *x)) return 1;
    return 0;
}

static int tagged_add(refine_run *R, const double *x) {
    const int dim = R->S->sp->dim;
    if (R->ntagged == R->captagged) {
        int cap = R->captagged ? 2 * R->captagged : 64;
        double *t = realloc(R->tagged, (size_t)cap * dim * sizeof *t);
        if (!t) return TN_ERR_NOMEM;
        R->tagged = t;
        R->captagged = cap;
    }
    memcpy(R->tagged + (size_t)R->ntagged++ * dim, x, (size_t)dim * sizeof *x);
    return 0;
}

/* The minimised value of a simulated result: sign x the objective; NaN for a failed one. */
static double value_of(const refine_run *R, const tn_sim_result *r) {
    const study *S = R->S;
    return r->status != 0 ? NAN : S->sign[R->j] * r->outputs[S->obj[R->j]];
}

static double objective(unsigned n, const double *u, double *grad, void *data) {
    (void)n;
    (void)grad;
    refine_run *R = data;
    study *S = R->S;
    const int dim = S->sp->dim;
    double x[TN_MAX_DIM];
    tn_space_from_unit(S->sp, u, x);
    tn_sim_result r;
    tn_eval_stats es = { 0, 0, 0, 0, 0 };
    int rc = tn_evaluate(S->ev, S->ctx, S->st, 1, x, R->tag, &r, NULL, &es);
    if (!rc && es.simulated > 0) rc = tagged_add(R, x);
    if (rc) {
        R->rc = rc;
        R->nl->force_stop(R->opt);
        return HUGE_VAL;
    }
    R->evals++;
    if (es.simulated > 0 || tagged_has(R, x)) R->counted++;
    double v = value_of(R, &r);
    if (!isfinite(v)) {
        R->failed++;
        snprintf(R->reason, sizeof R->reason, "a simulation failed (%s): the search stopped there",
                 r.status ? r.message : "a non-finite objective");
        R->nl->force_stop(R->opt);
        return HUGE_VAL;
    }
    if (v < R->best) {
        R->best = v;
        memcpy(R->bx, x, (size_t)dim * sizeof *x);
        *R->br = r;
    }
    if (R->counted >= R->budget) R->nl->force_stop(R->opt);
    if (tn_interrupted()) {
        R->rc = tn_error(S->ctx, TN_ERR_INTERRUPTED, "interrupted while refining on the model");
        R->nl->force_stop(R->opt);
    }
    return v;
}

/* The successful samples of the iterations before R->tag with finite objectives: their
 * designs and results (n of them, malloc'd); the designs stored under R->tag itself go to
 * R->tagged. */
static int samples_before(refine_run *R, double **x, tn_sim_result **res, int *n) {
    study *S = R->S;
    tn_samples all;
    int rc = tn_store_read(S->st, S->ctx, &all);
    if (rc) return rc;
    const int dim = S->sp->dim;
    *x = malloc((size_t)(all.n + 1) * dim * sizeof **x);
    *res = calloc((size_t)all.n + 1, sizeof **res);
    *n = 0;
    if (!*x || !*res) rc = TN_ERR_NOMEM;
    for (int i = 0; !rc && i < all.n; i++) {
        if (all.iteration[i] == R->tag) rc = tagged_add(R, all.x + (size_t)i * all.dim);
        if (all.iteration[i] >= R->tag || all.status[i] != 0) continue;
        int ok = 1;
        for (int k = 0; k < S->nobj; k++) ok &= isfinite(all.y[(size_t)i * all.nout + S->obj[k]]) != 0;
        if (!ok) continue;
        memcpy(*x + (size_t)*n * dim, all.x + (size_t)i * all.dim, (size_t)dim * sizeof **x);
        tn_sim_result *r = &(*res)[*n];
        r->n_outputs = all.nout;
        for (int o = 0; o < all.nout && o < TN_MAX_OUTPUTS; o++) r->outputs[o] = all.y[(size_t)i * all.nout + o];
        (*n)++;
    }
    tn_samples_free(&all);
    return rc ? tn_error(S->ctx, rc, "out of memory") : 0;
}

/* Runs the search from x0 (value v0): NLopt from the best so far, restarted with the initial
 * step while the budget lasts and the last round improved on the best. */
static int search(refine_run *R, const double *x0, const tn_sim_result *r0) {
    study *S = R->S;
    const tn_active_opts *ao = S->ao;
    const int nfree = tn_space_nfree(S->sp);
    char err[TN_NLOPT_ERR_SIZE];
    R->nl = tn_nlopt(err, sizeof err);
    if (!R->nl) return tn_error(S->ctx, TN_ERR, "refining on the model: %s", err);
    R->best = value_of(R, r0);
    memcpy(R->bx, x0, (size_t)S->sp->dim * sizeof *x0);
    *R->br = *r0;
    for (int round = 0; !R->rc && R->counted < R->budget && !R->failed; round++) {
        double u[TN_MAX_DIM], lb[TN_MAX_DIM], ub[TN_MAX_DIM];
        tn_space_to_unit(S->sp, R->bx, u);
        for (int i = 0; i < nfree; i++) {
            lb[i] = 0;
            ub[i] = 1;
            u[i] = u[i] < 0 ? 0 : u[i] > 1 ? 1 : u[i];
        }
        R->opt = R->nl->create(algorithms[ao->refine_algorithm], (unsigned)nfree);
        if (!R->opt) return tn_error(S->ctx, TN_ERR_NOMEM, "NLopt could not create its optimizer");
        R->nl->set_lower_bounds(R->opt, lb);
        R->nl->set_upper_bounds(R->opt, ub);
        R->nl->set_min_objective(R->opt, objective, R);
        /* the budget counts simulations (force-stopped); this bounds the evaluations the
         * store answers under another iteration's tag */
        R->nl->set_maxeval(R->opt, 10 * R->budget + 10);
        /* a round ends when its steps are a fiftieth of the first: finer steps see only the
         * flat treads of a stepped output */
        R->nl->set_xtol_abs1(R->opt, ao->refine_step / 50);
        R->nl->set_initial_step1(R->opt, ao->refine_step);
        double before = R->best, val = 0;
        nlopt_result nr = R->nl->optimize(R->opt, u, &val);
        R->nl->destroy(R->opt);
        R->opt = NULL;
        if (nr < 0 && nr != NLOPT_FORCED_STOP && !R->reason[0]) {
            snprintf(R->reason, sizeof R->reason, "NLopt stopped with code %d", (int)nr);
            break;
        }
        if (!(R->best < before)) break;  /* converged where it started */
    }
    return R->rc;
}

static void report_add(json_t *report, const char *what, int tag, const char *alg, double start, double best, const refine_run *R) {
    if (!report) return;
    json_t *o = json_object();
    json_object_set_new(o, "objective", json_string(what));
    json_object_set_new(o, "iteration", json_integer(tag));
    json_object_set_new(o, "algorithm", json_string(alg));
    json_object_set_new(o, "start", json_real(start));
    json_object_set_new(o, "best", json_real(best));
    json_object_set_new(o, "evaluations", json_integer(R->evals));
    json_object_set_new(o, "simulations", json_integer(R->counted));
    json_object_set_new(o, "failed", json_integer(R->failed));
    json_array_append_new(report, o);
}

/* Objective j's search, stored under tag. */
static int refine_end(study *S, int j, int tag, double *x, tn_sim_result *res, int *have, json_t *report) {
    const tn_active_opts *ao = S->ao;
    refine_run R;
    memset(&R, 0, sizeof R);
    R.S = S;
    R.j = j;
    R.tag = tag;
    R.budget = ao->refine;
    R.bx = x;
    R.br = res;
    double *sx = NULL;
    tn_sim_result *sr = NULL;
    int n = 0, rc = samples_before(&R, &sx, &sr, &n);
    int best = -1;
    for (int i = 0; !rc && i < n; i++) /* the first of equals, in the store's order */
        if (best < 0 || value_of(&R, &sr[i]) < value_of(&R, &sr[best])) best = i;
    const char *unit = S->O->unit[j] ? S->O->unit[j] : "";
    if (!rc && best < 0) fprintf(stderr, "run: refining %s skipped: no successful simulation to start from\n", S->objname[j]);
    if (!rc && best >= 0) {
        double t0 = tn_now(), start = sr[best].outputs[S->obj[j]];
        fprintf(stderr, "run: refining %s (%s) on the model with %s: up to %d simulations from %.10g [%s]\n", S->objname[j],
                S->sign[j] < 0 ? "max" : "min", algorithm_names[ao->refine_algorithm], ao->refine, start, unit);
        rc = search(&R, sx + (size_t)best * S->sp->dim, &sr[best]);
        if (!rc) {
            *have = 1;
            double b = S->sign[j] * R.best;
            fprintf(stderr, "run: refined %s: %.10g [%s] (%+.4g %%) after %d evaluations, %d counted as simulations (%d "
                    "failed) in %.1f s%s%s\n", S->objname[j], b, unit, start != 0 ? 100.0 * (b - start) / fabs(start) : 0.0,
                    R.evals, R.counted, R.failed, tn_now() - t0, R.reason[0] ? "; " : "", R.reason);
            report_add(report, S->objname[j], tag, algorithm_names[ao->refine_algorithm], start, b, &R);
        }
    }
    free(sx);
    free(sr);
    free(R.tagged);
    return rc;
}

int tn_study_refine(study *S, int tag0, double *x, tn_sim_result *res, int *have, json_t *report) {
    const tn_active_opts *ao = S->ao;
    int rc = 0;
    for (int j = 0; j < S->nobj; j++) have[j] = 0;
    for (int j = 0; !rc && ao->refine > 0 && j < S->nobj; j++)
        rc = refine_end(S, j, tag0 + j, x + (size_t)j * S->sp->dim, &res[j], &have[j], report);
    return rc;
}
