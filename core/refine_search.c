/* The local searches of the end phase on the model (refine_search.h): NLopt's derivative-free
 * algorithms over the free variables' unit cube, every evaluation a simulation through the
 * evaluator, stored under the search's own iteration; deterministic, and replayed from the store
 * after a kill. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nlopt_module.h"
#include "refine_search.h"

static const nlopt_algorithm algorithms[] = { NLOPT_LN_BOBYQA, NLOPT_LN_COBYLA, NLOPT_LN_NELDERMEAD, NLOPT_LN_SBPLX };
static const char *const algorithm_names[] = { "bobyqa", "cobyla", "neldermead", "sbplx" };

const char *tn_refine_algorithm_name(int a) {
    return a >= 0 && a < 4 ? algorithm_names[a] : "?";
}

int tn_refine_algorithm_is_bobyqa(int a) {
    return a >= 0 && a < 4 && algorithms[a] == NLOPT_LN_BOBYQA;
}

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

/* The minimised value of a simulated result: sign x the objective, or for a gap the
 * Tchebycheff distance past its corner, max_k (f_k - corner_k) / width_k (negative where the
 * design dominates the corner); NaN for a failed one. */
double tn_refine_value(const refine_run *R, const tn_sim_result *r) {
    const study *S = R->S;
    if (r->status != 0) return NAN;
    if (R->j >= 0) return S->sign[R->j] * r->outputs[S->obj[R->j]];
    double v = -HUGE_VAL;
    for (int k = 0; k < 2; k++) {
        double t = (S->sign[k] * r->outputs[S->obj[k]] - R->corner[k]) / R->width[k];
        v = t > v ? t : v;
    }
    return v;
}

static int gf_add(refine_run *R, const tn_sim_result *r) {
    const study *S = R->S;
    if (R->ngf == R->capgf) {
        int cap = R->capgf ? 2 * R->capgf : 64;
        double *t = realloc(R->gf, (size_t)cap * 2 * sizeof *t);
        if (!t) return TN_ERR_NOMEM;
        R->gf = t;
        R->capgf = cap;
    }
    for (int k = 0; k < 2; k++) R->gf[2 * R->ngf + k] = S->sign[k] * r->outputs[S->obj[k]];
    R->ngf++;
    return 0;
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
    double v = tn_refine_value(R, &r);
    if (R->j < 0 && isfinite(v) && (rc = gf_add(R, &r)) != 0) {
        R->rc = tn_error(S->ctx, rc, "out of memory");
        R->nl->force_stop(R->opt);
        return HUGE_VAL;
    }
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
int tn_refine_samples_before(refine_run *R, double **x, tn_sim_result **res, int *n) {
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
    R->best = tn_refine_value(R, r0);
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

typedef struct ranked {
    double v;
    int i;
} ranked;

static int by_value(const void *pa, const void *pb) {
    const ranked *a = pa, *b = pb;
    if (a->v != b->v) return a->v < b->v ? -1 : 1;
    return (a->i > b->i) - (a->i < b->i);
}

/* The search from up to [active] refine_starts starts among the n samples (sx, sr): the best by
 * value (then in the store's order), each further one at least refine_step from every earlier
 * start in each free variable of the unit cube, the budget shared equally among them in that
 * order. R->best, bx and br end as the best of all. *nstarts gets the starts searched. */
int tn_refine_multi_search(refine_run *R, int n, const double *sx, const tn_sim_result *sr, int *nstarts) {
    study *S = R->S;
    const tn_active_opts *ao = S->ao;
    const int dim = S->sp->dim, nfree = tn_space_nfree(S->sp);
    const int want = ao->refine_starts > 0 ? ao->refine_starts : 1;
    ranked *rk = malloc((size_t)(n > 0 ? n : 1) * sizeof *rk);
    int *start = malloc((size_t)want * sizeof *start);
    double *su = malloc((size_t)want * (nfree > 0 ? nfree : 1) * sizeof *su);
    if (!rk || !start || !su) {
        free(rk);
        free(start);
        free(su);
        return tn_error(S->ctx, TN_ERR_NOMEM, "out of memory");
    }
    int nr = 0, ns = 0;
    for (int i = 0; i < n; i++) {
        double v = tn_refine_value(R, &sr[i]);
        if (isfinite(v)) rk[nr++] = (ranked){ v, i };
    }
    qsort(rk, (size_t)nr, sizeof *rk, by_value);
    for (int r = 0; r < nr && ns < want; r++) {
        double u[TN_MAX_DIM];
        tn_space_to_unit(S->sp, sx + (size_t)rk[r].i * dim, u);
        int far = 1;
        for (int s = 0; s < ns && far; s++) {
            int near = 1;
            for (int k = 0; k < nfree && near; k++) near = fabs(u[k] - su[(size_t)s * nfree + k]) < ao->refine_step;
            far = !near;
        }
        if (!far) continue;
        memcpy(su + (size_t)ns * nfree, u, (size_t)nfree * sizeof *u);
        start[ns++] = rk[r].i;
    }
    const int total = R->budget;
    double gbest = HUGE_VAL, gx[TN_MAX_DIM];
    tn_sim_result gres;
    memset(&gres, 0, sizeof gres);
    int rc = 0, done = 0;
    for (int s = 0; s < ns && !rc; s++) {
        R->budget = (int)((long)total * (s + 1) / ns);
        if (R->counted >= R->budget) continue;
        rc = search(R, sx + (size_t)start[s] * dim, &sr[start[s]]);
        done++;
        if (s == 0 || R->best < gbest) {
            gbest = R->best;
            memcpy(gx, R->bx, (size_t)dim * sizeof *gx);
            gres = *R->br;
        }
        if (R->failed) break;
    }
    R->budget = total;
    if (done > 0) {
        R->best = gbest;
        memcpy(R->bx, gx, (size_t)dim * sizeof *gx);
        *R->br = gres;
    }
    *nstarts = done;
    free(rk);
    free(start);
    free(su);
    return rc;
}

void tn_refine_report_add(json_t *report, const char *what, int tag, const char *alg, double start, double best, const refine_run *R,
                       int nstarts) {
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
    json_object_set_new(o, "starts", json_integer(nstarts));
    json_array_append_new(report, o);
}

