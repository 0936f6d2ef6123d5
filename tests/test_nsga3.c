/* The nsga3 optimizer: its Das-Dennis directions (counts and exact lattice sums), the
 * normalisation and association on a hand case, the niche-preserving operation, constrained
 * domination's order; and through the plugin on the testproblems models, DTLZ2 to 95% of the
 * true hypervolume at 100 x 100, the same seed giving the same front bit for bit, one eval
 * call per generation, the archive's bound, and refusals. */
#include <math.h>
#include <string.h>

#include <tentacle/host/instance.h>
#include <tentacle/optimizer.h>
#include <tentacle/pareto.h>
#include <tentacle/host/registry.h>
#include <tentacle/host/model_problem.h>

#include "nsga3.h"
#include "testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static tn_context *ctx;
static tn_registry *reg;
static const double ref3[3] = { 1.1, 1.1, 1.1 };

static void setup(void) {
    ctx = tn_context_new(42);
    reg = tn_registry_new();
    ck_assert_int_ge(tn_registry_scan(reg, ctx, TN_TEST_PLUGIN_DIR), 1);
}

static void teardown(void) {
    tn_registry_free(reg);
    tn_context_free(ctx);
}

START_TEST(das_dennis_counts_and_sums) {
    static const struct { int m, h; long count; } cases[] = {
        { 2, 5, 6 }, { 3, 2, 6 }, { 3, 12, 91 }, { 3, 18, 190 }, { 3, 43, 990 },
        { 5, 4, 70 }, { 10, 3, 220 }, { 1, 7, 1 },
    };
    for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
        const int m = cases[c].m, h = cases[c].h;
        ck_assert_int_eq(nsga3_das_dennis_count(m, h, 1000000), cases[c].count);
        double w[990 * 3 > 220 * 10 ? 990 * 3 : 220 * 10];
        int n = nsga3_das_dennis(m, h, w);
        ck_assert_int_eq(n, cases[c].count);
        for (int i = 0; i < n; i++) {
            long sum = 0;
            for (int j = 0; j < m; j++) { /* each coordinate is exactly k / h, k integral */
                int hh = m == 1 ? 1 : h;
                long k = lround(w[i * m + j] * hh);
                ck_assert_msg(k >= 0 && w[i * m + j] == (double)k / hh, "m %d h %d row %d: %.17g", m, h, i,
                              w[i * m + j]);
                sum += k;
            }
            ck_assert_int_eq(sum, m == 1 ? 1 : h); /* the numerators sum to h exactly */
            for (int t = 0; t < i; t++) /* distinct */
                ck_assert(memcmp(w + i * m, w + t * m, (size_t)m * sizeof *w) != 0);
        }
    }
    /* the order: (k_1, ..., k_m) lexicographically descending */
    double w[18];
    ck_assert_int_eq(nsga3_das_dennis(3, 2, w), 6);
    const double want[18] = { 1, 0, 0, .5, .5, 0, .5, 0, .5, 0, 1, 0, 0, .5, .5, 0, 0, 1 };
    ck_assert(memcmp(w, want, sizeof want) == 0);
    ck_assert_int_eq(nsga3_das_dennis_count(3, 100000, 1000000), -1); /* beyond the limit */
    ck_assert_int_eq(nsga3_das_dennis_count(3, 0, 1000000), -1);
    ck_assert_int_eq(nsga3_divisions_for(3, 200), 18);
    ck_assert_int_eq(nsga3_divisions_for(3, 91), 12);
    ck_assert_int_eq(nsga3_divisions_for(3, 1000), 43);
    ck_assert_int_eq(nsga3_divisions_for(2, 200), 199);
}
END_TEST

/* Ideal (1, 1, 1); the extreme points (3, 1, 1), (1, 5, 1), (1, 1, 2) translate to
 * (2, 0, 0), (0, 4, 0), (0, 0, 1): intercepts 2, 4, 1; (2, 3, 1.25) normalises to
 * (0.5, 0.5, 0.25), 0.25 from the line of (1/2, 1/2, 0). */
START_TEST(normalisation_and_association_by_hand) {
    const double f[] = { 2, 3, 1.25, 3, 1, 1, 1, 5, 1, 1, 1, 2 };
    const int idx[] = { 0, 1, 2, 3 };
    double z[3], a[3];
    ck_assert_int_eq(nsga3_normalize(4, 3, f, idx, z, a), 1);
    ck_assert(z[0] == 1 && z[1] == 1 && z[2] == 1);
    ck_assert_msg(a[0] == 2 && a[1] == 4 && a[2] == 1, "intercepts %.17g %.17g %.17g", a[0], a[1], a[2]);
    double fn[12];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 3; j++) fn[i * 3 + j] = (f[i * 3 + j] - z[j]) / a[j];
    double w[18];
    ck_assert_int_eq(nsga3_das_dennis(3, 2, w), 6);
    int niche[4];
    double dist[4];
    nsga3_associate(4, 3, fn, 6, w, niche, dist);
    ck_assert_int_eq(niche[0], 1); /* (1/2, 1/2, 0) */
    ck_assert(dist[0] == 0.25);
    ck_assert_int_eq(niche[1], 0);
    ck_assert_int_eq(niche[2], 3);
    ck_assert_int_eq(niche[3], 5);
    ck_assert(dist[1] == 0 && dist[2] == 0 && dist[3] == 0);
    /* the hyperplane is not used when two axes share their extreme point (singular): each
     * intercept is then the largest translated objective */
    const double g[] = { 0, 0, 0, 1, 1, 0, 0, 0, 2 };
    const int gi[] = { 0, 1, 2 };
    ck_assert_int_eq(nsga3_normalize(3, 3, g, gi, z, a), 0);
    ck_assert(a[0] == 1 && a[1] == 1 && a[2] == 2);
    /* a failed point: no direction's niche by distance */
    const double bad[3] = { INFINITY, 0, 0 };
    nsga3_associate(1, 3, bad, 6, w, niche, dist);
    ck_assert(niche[0] == 0 && isinf(dist[0]));
}
END_TEST

START_TEST(niche_preserving_operation) {
    /* direction 0 already holds one kept member; the candidates' niches and distances */
    const int niche[] = { 0, 1, 1, 2 };
    const double dist[] = { 0.1, 0.3, 0.2, 0.5 };
    int count[3] = { 1, 0, 0 }, pick[4];
    ck_assert_int_eq(nsga3_niche_select(4, niche, dist, 3, count, 2, NULL, pick), 2);
    ck_assert_int_eq(pick[0], 2); /* the empty direction 1, its nearest candidate */
    ck_assert_int_eq(pick[1], 3); /* then the empty direction 2 */
    ck_assert(count[0] == 1 && count[1] == 1 && count[2] == 1);
    int count2[3] = { 1, 0, 0 };
    ck_assert_int_eq(nsga3_niche_select(4, niche, dist, 3, count2, 4, NULL, pick), 4);
    ck_assert(pick[2] == 0 && pick[3] == 1);
    ck_assert(count2[0] == 2 && count2[1] == 2 && count2[2] == 1);
}
END_TEST

/* Constrained domination: the feasible fronts first (0 dominates 1), then one front per
 * violation, the smaller first, whatever the objectives (point 3 would dominate everyone). */
START_TEST(constrained_domination_order) {
    const double f[] = { 1, 1, 2, 2, 0.5, 0.5, 0, 0, 3, 0.1 };
    const double cv[] = { 0, 0, 0.5, 0.2, 0.5 };
    int rank[5], order[5];
    ck_assert_int_eq(tn_pareto_rank_constrained(5, 2, f, cv, rank), 4);
    ck_assert_int_eq(rank[0], 0);
    ck_assert_int_eq(rank[1], 1);
    ck_assert_int_eq(rank[3], 2);
    ck_assert_int_eq(rank[2], 3);
    ck_assert_int_eq(rank[4], 3);
    /* the survivors of three: both feasible, then the least violation */
    double w[2 * 2];
    ck_assert_int_eq(nsga3_das_dennis(2, 1, w), 2);
    int sel[3];
    ck_assert_int_eq(nsga3_select(5, 2, f, rank, 3, 2, w, NULL, sel), 0);
    ck_assert(sel[0] == 0 && sel[1] == 1 && sel[2] == 3);
    /* without violations: Pareto ranks, where point 3, (0, 0), dominates every other */
    ck_assert_int_eq(tn_pareto_rank_constrained(5, 2, f, NULL, rank), tn_pareto_rank(5, 2, f, order));
    ck_assert_int_eq(rank[3], 0);
}
END_TEST

static tn_instance *make(const char *const *kv) {
    const tn_plugin_desc *d = tn_registry_find(reg, TN_KIND_OPTIMIZER, "nsga3");
    ck_assert_msg(d != NULL, "nsga3 not found in %s", TN_TEST_PLUGIN_DIR);
    tn_instance *in = NULL;
    int rc = tn_instance_create(ctx, d, kv, &in);
    ck_assert_msg(rc == 0, "%s", tn_errmsg(ctx));
    return in;
}

static tn_model_problem *problem(const char *model) {
    tn_model_problem *mp = NULL;
    ck_assert_msg(tn_model_problem_new(ctx, reg, model, NULL, NULL, 0, &mp) == 0, "%s", tn_errmsg(ctx));
    tn_model_problem_get(mp)->ref = ref3;
    return mp;
}

static int run(tn_instance *in, const tn_problem *p, uint64_t seed, tn_opt_result *res) {
    tn_rng *r = tn_rng_new(ctx, "optimizer", seed);
    int rc = ((const tn_optimizer_ops *)in->ops)->minimize(in->state, ctx, p, r, res);
    tn_rng_free(r);
    return rc;
}

/* A problem that counts the calls and their sizes. */
typedef struct counting {
    tn_problem *tp;
    int calls, bad_n, npop;
} counting;

static int counting_eval(void *user, int n, const double *x, double *f, double *grad) {
    counting *c = user;
    if (n != c->npop) c->bad_n++;
    c->calls++;
    return c->tp->eval(c->tp->user, n, x, f, grad);
}

/* What a set of points on DTLZ2's front can hold (docs/benchmarks.md): the Das-Dennis
 * directions projected on the unit sphere, 190 (18 divisions) and 496 (30): both below 0.97 of
 * the true hypervolume, which is why the optimizer returns an archive. */
START_TEST(das_dennis_points_bound_the_population) {
    static double w[496 * 3];
    const double truth = 1.331 - M_PI / 6.0;
    const struct { int h, n; double frac; } cases[] = { { 18, 190, 0.9474 }, { 30, 496, 0.9680 } };
    for (int c = 0; c < 2; c++) {
        int n = nsga3_das_dennis(3, cases[c].h, w);
        ck_assert_int_eq(n, cases[c].n);
        for (int i = 0; i < n; i++) {
            double *p = w + 3 * i, r = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
            for (int j = 0; j < 3; j++) p[j] /= r;
        }
        double frac = tn_pareto_hv(n, 3, w, ref3) / truth;
        tt_assert_close(frac, cases[c].frac, 5e-5);
        ck_assert(frac < 0.97);
    }
}
END_TEST

START_TEST(dtlz2_reaches_95_percent) {
    const char *kv[] = { "population", "100", "generations", "100", NULL };
    tn_instance *in = make(kv);
    tn_model_problem *mp = problem("dtlz2-3-n12");
    counting c = { .tp = tn_model_problem_get(mp), .npop = 100 };
    tn_problem p = *c.tp;
    p.eval = counting_eval;
    p.user = &c;
    tn_opt_result a, b;
    ck_assert_msg(run(in, &p, 1, &a) == 0, "%s", tn_errmsg(ctx));
    double hv = tn_pareto_hv(a.n, 3, a.f, ref3), truth = 1.331 - M_PI / 6.0;
    ck_assert_msg(hv >= 0.95 * truth, "hv %.6f is %.4f of the true %.6f", hv, hv / truth, truth);
    ck_assert_int_eq(c.calls, 101);
    ck_assert_int_eq(c.bad_n, 0);
    ck_assert_int_eq(a.ngen, 101);
    ck_assert_int_eq(a.evals[100], 101 * 100);
    tt_assert_close(a.hv[100], hv, 1e-12); /* the history's last entry is the archive's */
    ck_assert_int_gt(a.n, 100);    /* the archive holds more than a population */
    ck_assert_int_le(a.n, 1000);   /* and no more than its bound */
    for (int i = 0; i < a.n; i++) {
        for (int k = 0; k < a.n; k++) ck_assert(k == i || !tn_pareto_dominates(3, a.f + 3 * k, a.f + 3 * i));
        double f[3];
        ck_assert_int_eq(c.tp->eval(c.tp->user, 1, a.x + i * 12, f, NULL), 0);
        ck_assert(memcmp(f, a.f + 3 * i, sizeof f) == 0);
    }
    /* the same seed, the same front bit for bit */
    ck_assert_int_eq(run(in, &p, 1, &b), 0);
    ck_assert_int_eq(a.n, b.n);
    ck_assert(memcmp(a.x, b.x, (size_t)a.n * 12 * sizeof(double)) == 0);
    ck_assert(memcmp(a.f, b.f, (size_t)a.n * 3 * sizeof(double)) == 0);
    ck_assert(memcmp(a.hv, b.hv, (size_t)a.ngen * sizeof(double)) == 0);
    tn_opt_result_free(&a);
    tn_opt_result_free(&b);
    tn_model_problem_free(mp);
    tn_instance_free(in);
}
END_TEST

START_TEST(archive_bound_and_population_result) {
    /* archive = 0: the last population's distinct non-dominated members, at most 100 */
    const char *kv[] = { "population", "100", "generations", "100", "archive", "0", NULL };
    tn_instance *in = make(kv);
    tn_model_problem *mp = problem("dtlz2-3-n12");
    tn_opt_result r;
    ck_assert_int_eq(run(in, tn_model_problem_get(mp), 2, &r), 0);
    ck_assert_int_le(r.n, 100);
    double hv = tn_pareto_hv(r.n, 3, r.f, ref3), truth = 1.331 - M_PI / 6.0;
    ck_assert_msg(hv >= 0.90 * truth, "population-only hv %.4f of the true", hv / truth);
    tn_opt_result_free(&r);
    tn_instance_free(in);
    /* a small archive is kept to its bound */
    const char *kv2[] = { "population", "40", "generations", "30", "archive", "50", NULL };
    in = make(kv2);
    ck_assert_int_eq(run(in, tn_model_problem_get(mp), 2, &r), 0);
    ck_assert_int_eq(r.n, 50);
    tn_opt_result_free(&r);
    tn_instance_free(in);
    tn_model_problem_free(mp);
}
END_TEST

START_TEST(refusals) {
    const tn_plugin_desc *d = tn_registry_find(reg, TN_KIND_OPTIMIZER, "nsga3");
    ck_assert_ptr_nonnull(d);
    const char *kv[] = { "population", "101", NULL };
    tn_instance *in = NULL;
    ck_assert_int_eq(tn_instance_create(ctx, d, kv, &in), TN_ERR_INVALID);
    ck_assert_ptr_null(in);
    ck_assert_str_eq(tn_errmsg(ctx), "optimizer plugin 'nsga3' failed to initialise: nsga3: population = 101 is odd (children are made in pairs); use 100 or 102");
    const char *kv2[] = { "divisions", "2000", NULL };
    in = make(kv2);
    const tn_optimizer_ops *ops = in->ops;
    ck_assert(TN_HAS_OP(ops, check));
    double lo[2] = { 0, 0 }, hi[2] = { 1, 1 };
    tn_problem shape = { 2, 3, lo, hi, NULL, NULL, -1, NULL, 0, NULL };
    ck_assert_int_eq(ops->check(in->state, ctx, &shape), TN_ERR_INVALID);
    ck_assert_str_eq(tn_errmsg(ctx), "nsga3: divisions = 2000 gives more than 1000000 reference directions for 3 objectives");
    shape.nobj = 2; /* 2001 directions for two */
    ck_assert_int_eq(ops->check(in->state, ctx, &shape), 0);
    tn_instance_free(in);
}
END_TEST

/* Constraints (ABI 2.2): on TNK under c1 >= 0, c2 <= 0.5 every returned point is feasible (the
 * archive keeps feasible points only) and the front holds at least 98 % of the feasible region's
 * hypervolume for the reference (1.2, 1.2): 0.655012 (nsga2's test); without the constraints
 * the unconstrained box would give about 1.44, so a plugin ignoring them fails both checks. */
START_TEST(tnk_constrained_front) {
    const char *kv[] = { "population", "100", "generations", "200", NULL };
    tn_instance *in = make(kv);
    tn_model_problem *mp = NULL;
    ck_assert_int_eq(tn_model_problem_new(ctx, reg, "tnk", NULL, NULL, 0, &mp), 0);
    ck_assert_msg(tn_model_problem_constrain(mp, ctx, "c1>=0 c2<=0.5") == 0, "%s", tn_errmsg(ctx));
    tn_problem *p = tn_model_problem_get(mp);
    ck_assert_int_eq(p->ncon, 2);
    const tn_optimizer_ops *ops = in->ops;
    ck_assert(TN_HAS_OP(ops, constraints));
    tn_opt_result res;
    ck_assert_msg(run(in, p, 3, &res) == 0, "%s", tn_errmsg(ctx));
    ck_assert_int_gt(res.n, 20);
    double g[2];
    for (int i = 0; i < res.n; i++) {
        ck_assert_int_eq(p->eval_con(p->user, 1, res.x + 2 * i, g, NULL), 0);
        ck_assert_msg(g[0] <= 0 && g[1] <= 0, "front point %d infeasible: g = %g, %g", i, g[0], g[1]);
    }
    const double ref[2] = { 1.2, 1.2 }, truth = 0.655012;
    double hv = tn_pareto_hv(res.n, 2, res.f, ref);
    ck_assert_msg(hv >= 0.98 * truth && hv <= 1.001 * truth, "TNK hv %.6f, %.4f of the feasible region's", hv,
                  hv / truth);
    tn_opt_result_free(&res);
    tn_model_problem_free(mp);
    tn_instance_free(in);
}
END_TEST

static Suite *nsga3_suite(void) {
    Suite *s = suite_create("nsga3");
    TCase *c = tcase_create("nsga3");
    tcase_add_checked_fixture(c, setup, teardown);
    tcase_add_test(c, das_dennis_counts_and_sums);
    tcase_add_test(c, normalisation_and_association_by_hand);
    tcase_add_test(c, niche_preserving_operation);
    tcase_add_test(c, constrained_domination_order);
    tcase_add_test(c, tnk_constrained_front);
    tcase_add_test(c, das_dennis_points_bound_the_population);
    tcase_add_test(c, dtlz2_reaches_95_percent);
    tcase_add_test(c, archive_bound_and_population_result);
    tcase_add_test(c, refusals);
    suite_add_tcase(s, c);
    return s;
}

TT_MAIN(nsga3_suite)
