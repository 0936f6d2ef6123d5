/* The nsga2 optimizer: NSGA-II (Deb, Pratap, Agarwal and Meyarivan 2002, "A fast and elitist
 * multiobjective genetic algorithm: NSGA-II"). Binary tournaments on rank then crowding, SBX,
 * polynomial mutation, elitist (mu + lambda) survival by rank and crowding. One call of the
 * problem's eval per generation for the whole offspring population; every random number from
 * the generator passed in, so the same seed gives the same front bit for bit. With constraints
 * (ABI 2.2), Deb's constrained domination (tn_pareto_rank_constrained) replaces Pareto
 * domination in the ranking, hence in the tournaments and the survival, and the front returned
 * is the feasible one. The ranking, crowding, SBX and mutation are the runtime's (pareto.h,
 * variation.h), shared with nsga3. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/optimizer.h>
#include <tentacle/pareto.h>

#include "nsga2.h"

static const tn_option nsga2_options[] = {
    TN_OPT_INT_(nsga2_opts, population, "population", "200", 4, 1000000,
                "individuals per generation; a multiple of 4 (tournaments take four at a time)"),
    TN_OPT_INT_(nsga2_opts, generations, "generations", "250", 0, 100000000,
                "generations after the initial population"),
    TN_OPT_DOUBLE_(nsga2_opts, crossover, "crossover", "0.9", 0, 1, NULL,
                   "probability that a pair of parents is crossed (SBX)"),
    TN_OPT_DOUBLE_(nsga2_opts, eta_c, "eta_c", "15", 0, 1000, NULL,
                   "SBX distribution index"),
    TN_OPT_DOUBLE_(nsga2_opts, mutation, "mutation", "0", -1, 1, NULL,
                   "probability that each variable is mutated; 0 or less means 1/dim, which "
                   "is the paper's 1/4 for its four variables"),
    TN_OPT_DOUBLE_(nsga2_opts, eta_m, "eta_m", "20", 0, 1000, NULL,
                   "polynomial mutation distribution index"),
    TN_OPT_END
};

static int nsga2_init(void *state, tn_context *ctx) {
    nsga2_opts *o = state;
    if (o->population % 4 != 0) {
        int lo = o->population / 4 * 4;
        return tn_error(ctx, TN_ERR_INVALID,
                        "nsga2: population = %d is not a multiple of 4 (the tournaments take "
                        "four individuals at a time); use %d or %d",
                        o->population, lo > 0 ? lo : 4, lo + 4);
    }
    return 0;
}

/* Replaces NaN objectives by +inf, so that a failed point is dominated by any other. */
static void sanitize(int n, double *f) {
    for (int i = 0; i < n; i++)
        if (isnan(f[i])) f[i] = INFINITY;
}

/* Calls the problem's eval (and eval_con into g and viol when constrained); on failure, keeps an
 * error it recorded in ctx and says where. */
static int evaluate(const tn_problem *p, tn_context *ctx, int gen, int n, const double *x,
                    double *f, double *g, double *viol) {
    char before[256];
    snprintf(before, sizeof before, "%s", tn_errmsg(ctx));
    int rc = p->eval(p->user, n, x, f, NULL);
    if (rc == 0 && viol) {
        rc = p->eval_con(p->user, n, x, g, NULL);
        if (rc == 0) tn_pareto_violations(n, p->ncon, g, viol);
    }
    if (rc == 0) {
        sanitize(n * p->nobj, f);
        return 0;
    }
    int st = rc < 0 ? rc : TN_ERR_SOLVER;
    if (strcmp(before, tn_errmsg(ctx)) != 0 && *tn_errmsg(ctx))
        return tn_error_prefix(ctx, "nsga2: evaluating generation %d", gen);
    return tn_error(ctx, st, "nsga2: the objective failed evaluating generation %d (status %d, %s)",
                    gen, rc, tn_status_name(rc));
}

/* The hypervolume of the rank-0 feasible members of the population, or NaN without a
 * reference. */
static double front_hv(const tn_problem *p, int n, const double *f, const double *viol,
                       const int *rank, double *buf) {
    if (!p->ref) return NAN;
    const int m = p->nobj;
    int k = 0;
    for (int i = 0; i < n; i++)
        if (rank[i] == 0 && (!viol || viol[i] == 0)) memcpy(buf + (size_t)k++ * m, f + (size_t)i * m, (size_t)m * sizeof *f);
    return tn_pareto_hv(k, m, buf, p->ref);
}

/* The result: the population's distinct non-dominated points, in order of the objectives. */
static int final_front(tn_context *ctx, const tn_problem *p, int n, const double *x,
                       const double *f, tn_opt_result *res) {
    if (tn_opt_result_front(res, n, p->dim, p->nobj, x, f))
        return tn_error(ctx, TN_ERR_NOMEM, "nsga2: out of memory for the final front");
    return 0;
}

/* With constraints: the front of the feasible members, or when none is feasible, of those with
 * the smallest violation (rank 0 holds exactly these). */
static int final_front_con(tn_context *ctx, const tn_problem *p, int n, const double *x,
                           const double *f, const int *rank, tn_opt_result *res) {
    const int d = p->dim, m = p->nobj;
    double *kx = malloc((size_t)n * d * sizeof *kx), *kf = malloc((size_t)n * m * sizeof *kf);
    int k = 0, rc = 0;
    if (!kx || !kf) rc = tn_error(ctx, TN_ERR_NOMEM, "nsga2: out of memory for the final front");
    for (int i = 0; !rc && i < n; i++)
        if (rank[i] == 0) {
            memcpy(kx + (size_t)k * d, x + (size_t)i * d, (size_t)d * sizeof *x);
            memcpy(kf + (size_t)k++ * m, f + (size_t)i * m, (size_t)m * sizeof *f);
        }
    if (!rc) rc = final_front(ctx, p, k, kx, kf, res);
    free(kx);
    free(kf);
    return rc;
}

static int nsga2_minimize(void *self, tn_context *ctx, const tn_problem *p, tn_rng *rng,
                          tn_opt_result *res) {
    const nsga2_opts *o = self;
    memset(res, 0, sizeof *res);
    if (!p || p->dim < 1 || p->nobj < 1 || !p->lo || !p->hi || !p->eval)
        return tn_error(ctx, TN_ERR_INVALID, "nsga2: the problem needs dim >= 1, nobj >= 1, "
                                             "bounds and an eval function");
    for (int i = 0; i < p->dim; i++)
        if (!(p->lo[i] <= p->hi[i]))
            return tn_error(ctx, TN_ERR_INVALID, "nsga2: variable %d has bounds [%g, %g]", i,
                            p->lo[i], p->hi[i]);
    if (o->population % 4 != 0 || o->population < 4) return nsga2_init(self, ctx);
    const int n = o->population, d = p->dim, m = p->nobj, G = o->generations;
    const int nc = p->ncon > 0 && p->eval_con ? p->ncon : 0;
    if (p->ncon > 0 && !p->eval_con)
        return tn_error(ctx, TN_ERR_INVALID, "nsga2: the problem has %d constraints and no eval_con", p->ncon);
    const double pmut = o->mutation > 0 ? o->mutation : 1.0 / d;
    res->dim = d;
    res->nobj = m;

    double *x = malloc(2 * (size_t)n * d * sizeof *x);
    double *f = malloc(2 * (size_t)n * m * sizeof *f);
    double *buf = malloc((size_t)n * m * sizeof *buf);
    int *rank = malloc((size_t)n * sizeof *rank), *perm = malloc((size_t)n * sizeof *perm);
    double *crowd = malloc((size_t)n * sizeof *crowd);
    double *g = nc ? malloc((size_t)n * nc * sizeof *g) : NULL;
    double *viol = nc ? malloc(2 * (size_t)n * sizeof *viol) : NULL;
    res->hv = malloc(((size_t)G + 1) * sizeof *res->hv);
    res->evals = malloc(((size_t)G + 1) * sizeof *res->evals);
    nsga2_work w;
    int rc = nsga2_work_alloc(&w, n, d, m);
    if (rc == 0 && (!x || !f || !buf || !rank || !perm || !crowd || !res->hv || !res->evals ||
                    (nc && (!g || !viol))))
        rc = TN_ERR_NOMEM;
    if (rc) {
        rc = tn_error(ctx, TN_ERR_NOMEM, "nsga2: out of memory for a population of %d", n);
        goto done;
    }

    for (int i = 0; i < n; i++)
        for (int j = 0; j < d; j++)
            x[(size_t)i * d + j] = p->lo[j] + (p->hi[j] - p->lo[j]) * tn_rng_uniform(rng);
    if ((rc = evaluate(p, ctx, 0, n, x, f, g, viol))) goto done;
    long evals = n;
    if ((rc = nsga2_assess(n, m, f, viol, rank, crowd))) goto nomem;
    res->hv[0] = front_hv(p, n, f, viol, rank, buf);
    res->evals[0] = evals;
    res->ngen = 1;

    for (int gen = 1; gen <= G; gen++) {
        if (tn_interrupted()) {
            rc = tn_error(ctx, TN_ERR_INTERRUPTED, "nsga2: interrupted at generation %d", gen);
            goto done;
        }
        double *cx = x + (size_t)n * d, *cf = f + (size_t)n * m;
        nsga2_offspring(o, pmut, p, rng, n, x, rank, crowd, cx, perm);
        if ((rc = evaluate(p, ctx, gen, n, cx, cf, g, viol ? viol + n : NULL))) goto done;
        evals += n;
        if ((rc = nsga2_survive(n, d, m, x, f, viol, rank, crowd, &w))) goto nomem;
        res->hv[gen] = front_hv(p, n, f, viol, rank, buf);
        res->evals[gen] = evals;
        res->ngen = gen + 1;
    }
    rc = viol ? final_front_con(ctx, p, n, x, f, rank, res) : final_front(ctx, p, n, x, f, res);
    goto done;
nomem:
    rc = tn_error(ctx, TN_ERR_NOMEM, "nsga2: out of memory sorting a population of %d", n);
done:
    nsga2_work_free(&w);
    free(x);
    free(f);
    free(buf);
    free(rank);
    free(perm);
    free(crowd);
    free(g);
    free(viol);
    if (rc) tn_opt_result_free(res);
    return rc;
}

/* Constraints: Deb's constrained domination, whatever the options. */
static int nsga2_constraints(void *self, tn_context *ctx, const tn_problem *shape) {
    (void)self;
    (void)ctx;
    (void)shape;
    return 0;
}

static const tn_optimizer_ops nsga2_ops = {
    .struct_size = sizeof(tn_optimizer_ops),
    .minimize = nsga2_minimize,
    .constraints = nsga2_constraints,
};

static const tn_plugin_desc nsga2_desc = {
    TN_PLUGIN_DESC_HEAD,
    .kind = TN_KIND_OPTIMIZER,
    .name = "nsga2",
    .version = "1.0.0",
    .summary = "NSGA-II: elitist multi-objective genetic algorithm (SBX, polynomial mutation)",
    .options = nsga2_options,
    .state_size = sizeof(nsga2_opts),
    .init = nsga2_init,
    .ops = &nsga2_ops,
};

TN_PLUGIN_DEFINE(&nsga2_desc);
