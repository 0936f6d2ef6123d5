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

#include <tentacle/pareto.h>

#include "front_gaps.h"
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
    if (ao->refine <= 0 && ao->refine_gaps > 0) {
        key_where(S, "refine_gaps", where, sizeof where);
        return tn_error(S->ctx, TN_ERR_INVALID,
                        "%s[active] refine_gaps = %d needs refine > 0, the simulations of each search (expected refine = N "
                        "with N > 0, or refine_gaps = 0)", where, ao->refine_gaps);
    }
    if (ao->refine <= 0) return 0;
    if (ao->refine_gaps > 0 && S->nobj != 2) {
        key_where(S, "refine_gaps", where, sizeof where);
        return tn_error(S->ctx, TN_ERR_INVALID,
                        "%s[active] refine_gaps = %d searches the gaps of a two-objective front, and the study has %d "
                        "objectives (expected refine_gaps = 0)", where, ao->refine_gaps, S->nobj);
    }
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

/* One search: of an objective, or of a gap of the front. */
typedef struct refine_run {
    study *S;
    int j;               /* the objective; -1: the gap below */
    double corner[2];    /* a gap's corner and widths, minimisation values (front_gaps.h) */
    double width[2];
    double *gf;          /* a gap search's successful results, minimisation values (ngf x 2) */
    int ngf, capgf;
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

/* The minimised value of a simulated result: sign x the objective, or for a gap the
 * Tchebycheff distance past its corner, max_k (f_k - corner_k) / width_k (negative where the
 * design dominates the corner); NaN for a failed one. */
static double value_of(const refine_run *R, const tn_sim_result *r) {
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
    double v = value_of(R, &r);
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
static int multi_search(refine_run *R, int n, const double *sx, const tn_sim_result *sr, int *nstarts) {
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
        double v = value_of(R, &sr[i]);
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

static void report_add(json_t *report, const char *what, int tag, const char *alg, double start, double best, const refine_run *R,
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
        int nst = 0;
        rc = multi_search(&R, n, sx, sr, &nst);
        if (!rc) {
            *have = 1;
            double b = S->sign[j] * R.best;
            char starts[64] = "";
            if (ao->refine_starts > 1) snprintf(starts, sizeof starts, " from %d starts", nst);
            fprintf(stderr, "run: refined %s: %.10g [%s] (%+.4g %%) after %d evaluations%s, %d counted as simulations (%d "
                    "failed) in %.1f s%s%s\n", S->objname[j], b, unit, start != 0 ? 100.0 * (b - start) / fabs(start) : 0.0,
                    R.evals, starts, R.counted, R.failed, tn_now() - t0, R.reason[0] ? "; " : "", R.reason);
            report_add(report, S->objname[j], tag, algorithm_names[ao->refine_algorithm], start, b, &R, nst);
        }
    }
    free(sx);
    free(sr);
    free(R.tagged);
    return rc;
}

/* The objectives' values "name = value, name = value" of minimisation values g. */
static void format_point(const study *S, const double *g, char *buf, size_t n) {
    size_t len = 0;
    buf[0] = 0;
    for (int k = 0; k < 2 && len < n; k++)
        len += (size_t)snprintf(buf + len, n - len, "%s%s = %.7g", k ? ", " : "", S->objname[k], S->sign[k] * g[k] + 0.0);
}

/* Gap search number g (of ao->refine_gaps), stored under tag: the widest gap of the front of
 * every successful sample before tag that no earlier search tried (its corner added to
 * *tried), searched from its neighbours (multi_search: both are the best starts). *done = 1 when no
 * untried gap is left. */
static int refine_gap(study *S, int g, int tag, double **tried, int *ntried, int *done, json_t *report) {
    const tn_active_opts *ao = S->ao;
    refine_run R;
    memset(&R, 0, sizeof R);
    R.S = S;
    R.j = -1;
    R.tag = tag;
    R.budget = ao->refine;
    double bx[TN_MAX_DIM];
    tn_sim_result br;
    R.bx = bx;
    R.br = &br;
    double *sx = NULL, *f = NULL;
    tn_sim_result *sr = NULL;
    int n = 0, rc = samples_before(&R, &sx, &sr, &n), a = -1, b = -1, found = 0;
    if (!rc && !(f = malloc((size_t)(n + 1) * 2 * sizeof *f))) rc = tn_error(S->ctx, TN_ERR_NOMEM, "out of memory");
    for (int i = 0; !rc && i < n; i++)
        for (int k = 0; k < 2; k++) f[2 * i + k] = S->sign[k] * sr[i].outputs[S->obj[k]];
    if (!rc) {
        double *t = realloc(*tried, (size_t)(*ntried + 1) * 2 * sizeof *t);
        if (!t) rc = tn_error(S->ctx, TN_ERR_NOMEM, "out of memory");
        else *tried = t;
    }
    if (!rc) found = tn_front_gap_pick(n, f, S->O->ref, *ntried, *tried, &a, &b, R.corner);
    if (found < 0) rc = tn_error(S->ctx, TN_ERR_NOMEM, "out of memory");
    if (!rc && !found) {
        fprintf(stderr, "run: refining the front's gaps: no untried gap left after %d searches\n", g);
        *done = 1;
    }
    if (!rc && found) {
        memcpy(*tried + 2 * (*ntried)++, R.corner, 2 * sizeof *R.corner);
        R.width[0] = R.corner[0] - f[2 * a];
        R.width[1] = R.corner[1] - f[2 * b + 1];
        char pa[256], pb[256];
        format_point(S, f + 2 * a, pa, sizeof pa);
        format_point(S, f + 2 * b, pb, sizeof pb);
        double hv0 = tn_pareto_hv(n, 2, f, S->O->ref), t0 = tn_now();
        fprintf(stderr, "run: refining the front's gap %d of %d on the model with %s, between (%s) and (%s): up to %d "
                "simulations\n", g + 1, ao->refine_gaps, algorithm_names[ao->refine_algorithm], pa, pb, ao->refine);
        int nst = 0;
        rc = multi_search(&R, n, sx, sr, &nst);
        if (!rc) {
            double *all = realloc(f, (size_t)(n + R.ngf + 1) * 2 * sizeof *f);
            if (!all) rc = tn_error(S->ctx, TN_ERR_NOMEM, "out of memory");
            else {
                f = all;
                if (R.ngf) memcpy(f + 2 * n, R.gf, (size_t)R.ngf * 2 * sizeof *f);
            }
        }
        if (!rc) {
            double hv1 = tn_pareto_hv(n + R.ngf, 2, f, S->O->ref);
            fprintf(stderr, "run: refined gap %d: hypervolume of the simulated front %.10g -> %.10g [%s] after %d "
                    "evaluations from %d start%s, %d counted as simulations (%d failed) in %.1f s%s%s\n", g + 1, hv0 * ao->hv_scale,
                    hv1 * ao->hv_scale, S->hv_unit, R.evals, nst, nst == 1 ? "" : "s", R.counted, R.failed, tn_now() - t0, R.reason[0] ? "; " : "",
                    R.reason);
            report_add(report, "gap", tag, algorithm_names[ao->refine_algorithm], 0.0, R.best, &R, nst);
            json_t *o = report ? json_array_get(report, json_array_size(report) - 1) : NULL;
            if (o) {
                json_t *c = json_array();
                for (int k = 0; k < 2; k++) json_array_append_new(c, json_real(S->sign[k] * R.corner[k] + 0.0));
                json_object_set_new(o, "corner", c);
                json_object_set_new(o, "hv_before", json_real(hv0 * ao->hv_scale));
                json_object_set_new(o, "hv_after", json_real(hv1 * ao->hv_scale));
            }
        }
    }
    free(f);
    free(sx);
    free(sr);
    free(R.tagged);
    free(R.gf);
    return rc;
}

int tn_study_refine(study *S, int tag0, double *x, tn_sim_result *res, int *have, json_t *report) {
    const tn_active_opts *ao = S->ao;
    int rc = 0;
    for (int j = 0; j < S->nobj; j++) have[j] = 0;
    for (int j = 0; !rc && ao->refine > 0 && j < S->nobj; j++)
        rc = refine_end(S, j, tag0 + j, x + (size_t)j * S->sp->dim, &res[j], &have[j], report);
    double *tried = NULL;
    int ntried = 0, done = 0;
    for (int g = 0; !rc && !done && ao->refine > 0 && g < ao->refine_gaps; g++)
        rc = refine_gap(S, g, tag0 + S->nobj + g, &tried, &ntried, &done, report);
    free(tried);
    return rc;
}
