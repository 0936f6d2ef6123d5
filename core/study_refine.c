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
 * round improved on it. With refine_starts = S the N simulations are shared among S distinct
 * starts; with refine_gaps = G, G searches of the front's widest gaps follow (front_gaps.h), N
 * simulations each, under the iterations after the ends'. The searches themselves are
 * refine_search.c's.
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
#include "refine_search.h"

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
    if (tn_refine_algorithm_is_bobyqa(ao->refine_algorithm) && nfree < 2) {
        key_where(S, "refine_algorithm", where, sizeof where);
        return tn_error(S->ctx, TN_ERR_INVALID,
                        "%s[active] refine_algorithm = bobyqa needs at least 2 free design variables, and [design] leaves %d "
                        "(expected cobyla, neldermead or sbplx)", where, nfree);
    }
    return 0;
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
    int n = 0, rc = tn_refine_samples_before(&R, &sx, &sr, &n);
    int best = -1;
    for (int i = 0; !rc && i < n; i++) /* the first of equals, in the store's order */
        if (best < 0 || tn_refine_value(&R, &sr[i]) < tn_refine_value(&R, &sr[best])) best = i;
    const char *unit = S->O->unit[j] ? S->O->unit[j] : "";
    if (!rc && best < 0) fprintf(stderr, "run: refining %s skipped: no successful simulation to start from\n", S->objname[j]);
    if (!rc && best >= 0) {
        double t0 = tn_now(), start = sr[best].outputs[S->obj[j]];
        fprintf(stderr, "run: refining %s (%s) on the model with %s: up to %d simulations from %.10g [%s]\n", S->objname[j],
                S->sign[j] < 0 ? "max" : "min", tn_refine_algorithm_name(ao->refine_algorithm), ao->refine, start, unit);
        int nst = 0;
        rc = tn_refine_multi_search(&R, n, sx, sr, &nst);
        if (!rc) {
            *have = 1;
            double b = S->sign[j] * R.best;
            char starts[64] = "";
            if (ao->refine_starts > 1) snprintf(starts, sizeof starts, " from %d starts", nst);
            fprintf(stderr, "run: refined %s: %.10g [%s] (%+.4g %%) after %d evaluations%s, %d counted as simulations (%d "
                    "failed) in %.1f s%s%s\n", S->objname[j], b, unit, start != 0 ? 100.0 * (b - start) / fabs(start) : 0.0,
                    R.evals, starts, R.counted, R.failed, tn_now() - t0, R.reason[0] ? "; " : "", R.reason);
            tn_refine_report_add(report, S->objname[j], tag, tn_refine_algorithm_name(ao->refine_algorithm), start, b, &R, nst);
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
 * *tried). tn_refine_multi_search starts it from the designs of least distance past the
 * corner, 0: the gap's two neighbours (and designs with their values), in the store's order;
 * with refine_starts > 1 the next starts must lie refine_step from the earlier ones, so the
 * second neighbour is skipped when it is that close to the first. *done = 1 when no untried
 * gap is left. */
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
    int n = 0, rc = tn_refine_samples_before(&R, &sx, &sr, &n), a = -1, b = -1, found = 0;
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
                "simulations\n", g + 1, ao->refine_gaps, tn_refine_algorithm_name(ao->refine_algorithm), pa, pb, ao->refine);
        int nst = 0;
        rc = tn_refine_multi_search(&R, n, sx, sr, &nst);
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
            tn_refine_report_add(report, "gap", tag, tn_refine_algorithm_name(ao->refine_algorithm), 0.0, R.best, &R, nst);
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
