/* The nsga3 optimizer: NSGA-III (Deb and Jain 2014), a selection made for three or more
 * objectives. Non-dominated sorting (constrained domination when violations are given), then
 * the front that overflows the population is cut by niching on Das-Dennis reference
 * directions after normalising by the ideal point and the extreme points' intercepts. Parents
 * are drawn at random (a violation tournament when there are constraints), SBX and polynomial
 * mutation make the children. One call of the problem's eval per generation for the whole
 * offspring population; every random number from the generator passed in, so the same seed
 * gives the same front bit for bit. The result is the external archive of the non-dominated
 * points evaluated (archive > 0), or the last population's non-dominated members. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/optimizer.h>
#include <tentacle/pareto.h>

#include "nsga3.h"

/* The most reference directions a run may use. */
#define MAX_DIRECTIONS 1000000L

static const tn_option nsga3_options[] = {
    TN_OPT_INT_(nsga3_opts, population, "population", "200", 4, 1000000,
                "individuals per generation, even (children are made in pairs)"),
    TN_OPT_INT_(nsga3_opts, generations, "generations", "250", 0, 100000000,
                "generations after the initial population"),
    TN_OPT_INT_(nsga3_opts, divisions, "divisions", "0", 0, 100000,
                "Das-Dennis divisions of each objective: C(divisions + m - 1, m - 1) reference "
                "directions for m objectives; 0: the most whose count does not exceed the "
                "population (18 and 190 directions for 3 objectives and 200)"),
    TN_OPT_DOUBLE_(nsga3_opts, crossover, "crossover", "1", 0, 1, NULL,
                   "probability that a pair of parents is crossed (SBX)"),
    TN_OPT_DOUBLE_(nsga3_opts, eta_c, "eta_c", "30", 0, 1000, NULL,
                   "SBX distribution index"),
    TN_OPT_DOUBLE_(nsga3_opts, mutation, "mutation", "0", -1, 1, NULL,
                   "probability that each variable is mutated; 0 or less means 1/dim"),
    TN_OPT_DOUBLE_(nsga3_opts, eta_m, "eta_m", "20", 0, 1000, NULL,
                   "polynomial mutation distribution index"),
    TN_OPT_INT_(nsga3_opts, archive, "archive", "1000", 0, 1000000,
                "the result: at most this many distinct non-dominated points of all those "
                "evaluated, thinned by niching on finer reference directions; 0: the last "
                "population's non-dominated members"),
    TN_OPT_END
};

static int nsga3_init(void *state, tn_context *ctx) {
    nsga3_opts *o = state;
    if (o->population % 2 != 0)
        return tn_error(ctx, TN_ERR_INVALID,
                        "nsga3: population = %d is odd (children are made in pairs); use %d or %d",
                        o->population, o->population - 1, o->population + 1);
    return 0;
}

/* The divisions used for m objectives. */
static int divisions(const nsga3_opts *o, int m) {
    return o->divisions > 0 ? o->divisions : nsga3_divisions_for(m, o->population);
}

static int check_shape(const nsga3_opts *o, tn_context *ctx, int m) {
    if (m >= 2 && nsga3_das_dennis_count(m, divisions(o, m), MAX_DIRECTIONS) < 0)
        return tn_error(ctx, TN_ERR_INVALID,
                        "nsga3: divisions = %d gives more than %ld reference directions for %d "
                        "objectives",
                        o->divisions, MAX_DIRECTIONS, m);
    return 0;
}

static int nsga3_check(void *self, tn_context *ctx, const tn_problem *shape) {
    return check_shape(self, ctx, shape->nobj);
}

/* Replaces NaN objectives by +inf, so that a failed point is dominated by any other. */
static void sanitize(int n, double *f) {
    for (int i = 0; i < n; i++)
        if (isnan(f[i])) f[i] = INFINITY;
}

/* Calls the problem's eval; on failure, keeps an error it recorded in ctx and says where. */
static int evaluate(const tn_problem *p, tn_context *ctx, int gen, int n, const double *x,
                    double *f) {
    char before[256];
    snprintf(before, sizeof before, "%s", tn_errmsg(ctx));
    int rc = p->eval(p->user, n, x, f, NULL);
    if (rc == 0) {
        sanitize(n * p->nobj, f);
        return 0;
    }
    int st = rc < 0 ? rc : TN_ERR_SOLVER;
    if (strcmp(before, tn_errmsg(ctx)) != 0 && *tn_errmsg(ctx))
        return tn_error_prefix(ctx, "nsga3: evaluating generation %d", gen);
    return tn_error(ctx, st, "nsga3: the objective failed evaluating generation %d (status %d, %s)",
                    gen, rc, tn_status_name(rc));
}

/* The total constraint violation of each of the n points x (0: feasible): the sum of the
 * positive constraint values p->eval_con gives (ABI 2.2; +inf where one is NaN), or 0 for every
 * point of a problem without constraints. g is n x ncon scratch. Ranking, survival, the
 * tournament and the archive use cv. */
static int violations(const tn_problem *p, tn_context *ctx, int gen, int n, const double *x,
                      double *g, double *cv) {
    const int nc = p->ncon > 0 ? p->ncon : 0;
    if (nc == 0) {
        for (int i = 0; i < n; i++) cv[i] = 0;
        return 0;
    }
    int rc = p->eval_con(p->user, n, x, g, NULL);
    if (rc) {
        if (*tn_errmsg(ctx)) return tn_error_prefix(ctx, "nsga3: constraints of generation %d", gen);
        return tn_error(ctx, rc < 0 ? rc : TN_ERR_SOLVER,
                        "nsga3: the constraints failed evaluating generation %d (status %d)", gen, rc);
    }
    tn_pareto_violations(n, nc, g, cv);
    return 0;
}

/* The hypervolume of the result so far, or NaN without a reference. */
static double history_hv(const tn_problem *p, const nsga3_archive *ar, int n, const double *f,
                         const int *rank, double *buf) {
    if (!p->ref) return NAN;
    const int m = p->nobj;
    if (ar->cap > 0) return tn_pareto_hv(ar->n, m, ar->f, p->ref);
    int k = 0;
    for (int i = 0; i < n; i++)
        if (rank[i] == 0) memcpy(buf + (size_t)k++ * m, f + (size_t)i * m, (size_t)m * sizeof *f);
    return tn_pareto_hv(k, m, buf, p->ref);
}

/* The result: the given points' distinct non-dominated ones, in order of the objectives. */
static int final_front(tn_context *ctx, const tn_problem *p, int n, const double *x,
                       const double *f, tn_opt_result *res) {
    if (tn_opt_result_front(res, n, p->dim, p->nobj, x, f))
        return tn_error(ctx, TN_ERR_NOMEM, "nsga3: out of memory for the final front");
    return 0;
}

/* Moves the rows sel[0..n) of x, f, cv into the first n rows (through the tmp buffers). */
static void keep_rows(int n, int d, int m, const int *sel, double *x, double *f, double *cv,
                      double *xt, double *ft, double *ct) {
    for (int t = 0; t < n; t++) {
        memcpy(xt + (size_t)t * d, x + (size_t)sel[t] * d, (size_t)d * sizeof *x);
        memcpy(ft + (size_t)t * m, f + (size_t)sel[t] * m, (size_t)m * sizeof *f);
        ct[t] = cv[sel[t]];
    }
    memcpy(x, xt, (size_t)n * d * sizeof *x);
    memcpy(f, ft, (size_t)n * m * sizeof *f);
    memcpy(cv, ct, (size_t)n * sizeof *cv);
}

static int nsga3_minimize(void *self, tn_context *ctx, const tn_problem *p, tn_rng *rng,
                          tn_opt_result *res) {
    const nsga3_opts *o = self;
    memset(res, 0, sizeof *res);
    if (!p || p->dim < 1 || p->nobj < 1 || !p->lo || !p->hi || !p->eval)
        return tn_error(ctx, TN_ERR_INVALID, "nsga3: the problem needs dim >= 1, nobj >= 1, "
                                             "bounds and an eval function");
    for (int i = 0; i < p->dim; i++)
        if (!(p->lo[i] <= p->hi[i]))
            return tn_error(ctx, TN_ERR_INVALID, "nsga3: variable %d has bounds [%g, %g]", i,
                            p->lo[i], p->hi[i]);
    if (p->ncon > 0 && !p->eval_con)
        return tn_error(ctx, TN_ERR_INVALID, "nsga3: the problem has %d constraints and no eval_con",
                        p->ncon);
    int rc = nsga3_init(self, ctx);
    if (rc || (rc = check_shape(o, ctx, p->nobj))) return rc;
    const int n = o->population, d = p->dim, m = p->nobj, G = o->generations;
    const double pmut = o->mutation > 0 ? o->mutation : 1.0 / d;
    const int h = divisions(o, m);
    const long nr = nsga3_das_dennis_count(m, h, MAX_DIRECTIONS);
    res->dim = d;
    res->nobj = m;

    double *x = malloc(2 * (size_t)n * d * sizeof *x), *f = malloc(2 * (size_t)n * m * sizeof *f);
    double *cv = malloc(2 * (size_t)n * sizeof *cv), *ct = malloc((size_t)n * sizeof *ct);
    double *gc = malloc((size_t)n * (size_t)(p->ncon > 0 ? p->ncon : 1) * sizeof *gc);
    double *xt = malloc((size_t)n * d * sizeof *xt), *ft = malloc((size_t)n * m * sizeof *ft);
    double *w = malloc((size_t)nr * m * sizeof *w);
    int *rank = malloc(2 * (size_t)n * sizeof *rank), *order = malloc(2 * (size_t)n * sizeof *order);
    int *sel = malloc((size_t)n * sizeof *sel);
    res->hv = malloc(((size_t)G + 1) * sizeof *res->hv);
    res->evals = malloc(((size_t)G + 1) * sizeof *res->evals);
    nsga3_archive ar;
    memset(&ar, 0, sizeof ar);
    if (!x || !f || !cv || !gc || !ct || !xt || !ft || !w || !rank || !order || !sel || !res->hv ||
        !res->evals || (o->archive > 0 && nsga3_archive_init(&ar, o->archive, d, m)) ||
        nsga3_das_dennis(m, h, w) != nr) {
        rc = tn_error(ctx, TN_ERR_NOMEM, "nsga3: out of memory for a population of %d", n);
        goto done;
    }

    for (int i = 0; i < n; i++)
        for (int j = 0; j < d; j++)
            x[(size_t)i * d + j] = p->lo[j] + (p->hi[j] - p->lo[j]) * tn_rng_uniform(rng);
    if ((rc = evaluate(p, ctx, 0, n, x, f))) goto done;
    if ((rc = violations(p, ctx, 0, n, x, gc, cv))) goto done;
    long evals = n;
    if (ar.cap > 0 && (rc = nsga3_archive_add(&ar, n, x, f, cv, rng))) goto nomem;
    if ((rc = tn_pareto_rank_constrained(n, m, f, cv, rank)) < 0) goto nomem;
    res->hv[0] = history_hv(p, &ar, n, f, rank, ft);
    res->evals[0] = evals;
    res->ngen = 1;

    for (int g = 1; g <= G; g++) {
        if (tn_interrupted()) {
            rc = tn_error(ctx, TN_ERR_INTERRUPTED, "nsga3: interrupted at generation %d", g);
            goto done;
        }
        double *cx = x + (size_t)n * d, *cf = f + (size_t)n * m;
        nsga3_offspring(o, pmut, p, rng, n, x, cv, cx);
        if ((rc = evaluate(p, ctx, g, n, cx, cf))) goto done;
        if ((rc = violations(p, ctx, g, n, cx, gc, cv + n))) goto done;
        evals += n;
        if (ar.cap > 0 && (rc = nsga3_archive_add(&ar, n, cx, cf, cv + n, rng))) goto nomem;
        if ((rc = tn_pareto_rank_constrained(2 * n, m, f, cv, rank)) < 0) goto nomem;
        if ((rc = nsga3_select(2 * n, m, f, rank, n, (int)nr, w, rng, sel))) goto nomem;
        keep_rows(n, d, m, sel, x, f, cv, xt, ft, ct);
        for (int t = 0; t < n; t++) order[t] = rank[sel[t]];
        memcpy(rank, order, (size_t)n * sizeof *rank);
        res->hv[g] = history_hv(p, &ar, n, f, rank, ft);
        res->evals[g] = evals;
        res->ngen = g + 1;
    }
    if (ar.cap > 0) { /* thinned to its bound; the history's last entry is the result's */
        if ((rc = nsga3_archive_thin(&ar, rng))) goto nomem;
        res->hv[res->ngen - 1] = history_hv(p, &ar, n, f, rank, ft);
    }
    if (ar.cap > 0 && (ar.n > 0 || p->ncon <= 0)) {
        rc = final_front(ctx, p, ar.n, ar.x, ar.f, res);
    } else if (p->ncon > 0) { /* the population's first rank: its feasible non-dominated members,
                               * or, with none feasible, those of the smallest violation */
        int k = 0;
        for (int i = 0; i < n; i++)
            if (rank[i] == 0) {
                memcpy(xt + (size_t)k * d, x + (size_t)i * d, (size_t)d * sizeof *x);
                memcpy(ft + (size_t)k * m, f + (size_t)i * m, (size_t)m * sizeof *f);
                k++;
            }
        rc = final_front(ctx, p, k, xt, ft, res);
    } else {
        rc = final_front(ctx, p, n, x, f, res);
    }
    goto done;
nomem:
    rc = tn_error(ctx, TN_ERR_NOMEM, "nsga3: out of memory sorting a population of %d", n);
done:
    nsga3_archive_free(&ar);
    free(x);
    free(f);
    free(cv);
    free(gc);
    free(ct);
    free(xt);
    free(ft);
    free(w);
    free(rank);
    free(order);
    free(sel);
    if (rc) tn_opt_result_free(res);
    return rc;
}

/* Constraints (ABI 2.2): Deb's constrained domination in the ranking, the tournament and the
 * archive, whatever the options. */
static int nsga3_constraints(void *self, tn_context *ctx, const tn_problem *shape) {
    (void)self;
    (void)ctx;
    (void)shape;
    return 0;
}

static const tn_optimizer_ops nsga3_ops = {
    .struct_size = sizeof(tn_optimizer_ops),
    .minimize = nsga3_minimize,
    .check = nsga3_check,
    .constraints = nsga3_constraints,
};

static const tn_plugin_desc nsga3_desc = {
    TN_PLUGIN_DESC_HEAD,
    .kind = TN_KIND_OPTIMIZER,
    .name = "nsga3",
    .version = "1.0.0",
    .summary = "NSGA-III: reference-direction multi-objective genetic algorithm for 3 or more "
               "objectives, with an external archive",
    .options = nsga3_options,
    .state_size = sizeof(nsga3_opts),
    .init = nsga3_init,
    .ops = &nsga3_ops,
};

TN_PLUGIN_DEFINE(&nsga3_desc);
