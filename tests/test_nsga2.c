/* The nsga2 optimizer on the testproblems model plugins (through tn_model_problem): ZDT1 to
 * 99% of the true hypervolume within 200 x 250, the same seed giving the same front bit for
 * bit, one eval call per generation, refusals and failures. */
#include <string.h>

#include <tentacle/host/instance.h>
#include <tentacle/optimizer.h>
#include <tentacle/pareto.h>
#include <tentacle/host/registry.h>
#include <tentacle/host/model_problem.h>

#include "testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static tn_context *ctx;
static tn_registry *reg;
static const double ref3[3] = { 1.1, 1.1, 1.1 };

/* The model plugin's problem, with the reference point 1.1 in each objective. */
static tn_model_problem *problem(const char *model) {
    tn_model_problem *mp = NULL;
    ck_assert_msg(tn_model_problem_new(ctx, reg, model, NULL, NULL, 0, &mp) == 0, "%s", tn_errmsg(ctx));
    tn_model_problem_get(mp)->ref = ref3;
    return mp;
}

static void setup(void) {
    ctx = tn_context_new(42);
    reg = tn_registry_new();
    ck_assert_int_ge(tn_registry_scan(reg, ctx, TN_TEST_PLUGIN_DIR), 1);
}

static void teardown(void) {
    tn_registry_free(reg);
    tn_context_free(ctx);
}

static tn_instance *make(const char *const *kv) {
    const tn_plugin_desc *d = tn_registry_find(reg, TN_KIND_OPTIMIZER, "nsga2");
    ck_assert_msg(d != NULL, "nsga2 not found in %s", TN_TEST_PLUGIN_DIR);
    tn_instance *in = NULL;
    int rc = tn_instance_create(ctx, d, kv, &in);
    ck_assert_msg(rc == 0, "%s", tn_errmsg(ctx));
    return in;
}

static int run(tn_instance *in, const tn_problem *p, uint64_t seed, tn_opt_result *res) {
    tn_rng *r = tn_rng_new(ctx, "optimizer", seed);
    int rc = ((const tn_optimizer_ops *)in->ops)->minimize(in->state, ctx, p, r, res);
    tn_rng_free(r);
    return rc;
}

START_TEST(zdt1_reaches_99_percent) {
    tn_instance *in = make(NULL); /* the defaults: 200 x 250 */
    tn_model_problem *mp = problem("zdt1-n12");
    tn_problem *p = tn_model_problem_get(mp);
    ck_assert_int_eq(p->dim, 12);
    ck_assert_int_eq(p->nobj, 2);
    tn_opt_result res;
    ck_assert_msg(run(in, p, 1, &res) == 0, "%s", tn_errmsg(ctx));
    double hv = tn_pareto_hv(res.n, 2, res.f, ref3), truth = 1.21 - 1.0 / 3.0;
    ck_assert_msg(hv >= 0.99 * truth, "hv %.6f is %.4f of the true %.6f", hv, hv / truth, truth);
    ck_assert_int_eq(res.ngen, 251);
    ck_assert_int_eq(res.evals[0], 200);
    ck_assert_int_eq(res.evals[250], 200 + 250 * 200);
    ck_assert_int_eq(tn_model_problem_evals(mp), 50200);
    tt_assert_close(res.hv[250], hv, 1e-12); /* the final set is the last rank-0 set */
    ck_assert(res.hv[250] > res.hv[0]);
    /* the result: distinct, mutually non-dominated, sorted on f1, inside the box */
    ck_assert_int_gt(res.n, 150);
    ck_assert_int_le(res.n, 200);
    ck_assert_int_eq(res.dim, 12);
    for (int i = 0; i < res.n; i++) {
        for (int j = 0; j < 12; j++) ck_assert(res.x[i * 12 + j] >= 0 && res.x[i * 12 + j] <= 1);
        if (i > 0) ck_assert(res.f[2 * i] > res.f[2 * i - 2] && res.f[2 * i + 1] < res.f[2 * i - 1]);
        double f[2];
        ck_assert_int_eq(p->eval(p->user, 1, res.x + i * 12, f, NULL), 0);
        ck_assert(f[0] == res.f[2 * i] && f[1] == res.f[2 * i + 1]);
    }
    tn_opt_result_free(&res);
    ck_assert(res.x == NULL && res.n == 0);
    tn_model_problem_free(mp);
    tn_instance_free(in);
}
END_TEST

START_TEST(same_seed_same_front) {
    const char *kv[] = { "population", "100", "generations", "60", NULL };
    tn_instance *in = make(kv);
    tn_model_problem *mp = problem("zdt3-n12");
    tn_problem *p = tn_model_problem_get(mp);
    tn_opt_result a, b, c;
    ck_assert_int_eq(run(in, p, 7, &a), 0);
    ck_assert_int_eq(run(in, p, 7, &b), 0);
    ck_assert_int_eq(run(in, p, 8, &c), 0);
    ck_assert_int_eq(a.n, b.n);
    ck_assert(memcmp(a.x, b.x, (size_t)a.n * 12 * sizeof(double)) == 0);
    ck_assert(memcmp(a.f, b.f, (size_t)a.n * 2 * sizeof(double)) == 0);
    ck_assert(memcmp(a.hv, b.hv, (size_t)a.ngen * sizeof(double)) == 0);
    ck_assert(a.n != c.n || memcmp(a.f, c.f, (size_t)a.n * 2 * sizeof(double)) != 0);
    tn_opt_result_free(&a);
    tn_opt_result_free(&b);
    tn_opt_result_free(&c);
    tn_model_problem_free(mp);
    tn_instance_free(in);
}
END_TEST

START_TEST(refuses_population_not_multiple_of_4) {
    const tn_plugin_desc *d = tn_registry_find(reg, TN_KIND_OPTIMIZER, "nsga2");
    const char *kv[] = { "population", "202", NULL };
    tn_instance *in = NULL;
    ck_assert_int_eq(tn_instance_create(ctx, d, kv, &in), TN_ERR_INVALID);
    ck_assert_ptr_null(in);
    ck_assert_msg(strstr(tn_errmsg(ctx), "population = 202 is not a multiple of 4") != NULL, "%s",
                  tn_errmsg(ctx));
    ck_assert_msg(strstr(tn_errmsg(ctx), "use 200 or 204") != NULL, "%s", tn_errmsg(ctx));
    const char *kv2[] = { "population", "2", NULL };
    ck_assert_int_ne(tn_instance_create(ctx, d, kv2, &in), 0);
}
END_TEST

/* A problem that counts the calls and fails when asked. */
typedef struct counting {
    tn_problem *tp;
    int calls, fail_at, bad_n;
    int npop;
} counting;

static int counting_eval(void *user, int n, const double *x, double *f, double *grad) {
    counting *c = user;
    if (n != c->npop) c->bad_n++;
    if (++c->calls == c->fail_at) return TN_ERR_SOLVER;
    return c->tp->eval(c->tp->user, n, x, f, grad);
}

START_TEST(one_batch_per_generation) {
    const char *kv[] = { "population", "40", "generations", "12", "mutation", "0.25", NULL };
    tn_instance *in = make(kv);
    counting c = { .npop = 40 };
    tn_model_problem *mp = problem("dtlz2-3-n12");
    c.tp = tn_model_problem_get(mp);
    tn_problem p = *c.tp;
    p.eval = counting_eval;
    p.user = &c;
    tn_opt_result res;
    ck_assert_int_eq(run(in, &p, 3, &res), 0);
    ck_assert_int_eq(c.calls, 13);
    ck_assert_int_eq(c.bad_n, 0);
    ck_assert_int_eq(res.nobj, 3);
    ck_assert_int_eq(res.evals[12], 13 * 40);
    for (int i = 0; i < res.n; i++)
        for (int k = 0; k < res.n; k++) ck_assert(!tn_pareto_dominates(3, res.f + 3 * k, res.f + 3 * i));
    tn_opt_result_free(&res);
    /* without a reference point the history is NaN */
    p.ref = NULL;
    c.calls = 0;
    ck_assert_int_eq(run(in, &p, 3, &res), 0);
    ck_assert(isnan(res.hv[0]) && isnan(res.hv[12]));
    tn_opt_result_free(&res);
    /* a failing evaluation stops the search and says where */
    c.calls = 0;
    c.fail_at = 4;
    ck_assert_int_eq(run(in, &p, 3, &res), TN_ERR_SOLVER);
    ck_assert_msg(strstr(tn_errmsg(ctx), "generation 3") != NULL, "%s", tn_errmsg(ctx));
    ck_assert(res.x == NULL && res.n == 0);
    tn_model_problem_free(mp);
    tn_instance_free(in);
}
END_TEST

START_TEST(three_objectives) {
    const char *kv[] = { "population", "100", "generations", "100", NULL };
    tn_instance *in = make(kv);
    tn_model_problem *mp = problem("dtlz2-3-n12");
    tn_opt_result res;
    ck_assert_int_eq(run(in, tn_model_problem_get(mp), 5, &res), 0);
    double hv = tn_pareto_hv(res.n, 3, res.f, ref3), truth = 1.331 - M_PI / 6.0;
    ck_assert_msg(hv > 0.8 * truth, "DTLZ2 hv %.4f of the true", hv / truth);
    /* near the unit sphere on average */
    double mean = 0.0;
    for (int i = 0; i < res.n; i++) {
        const double *f = res.f + 3 * i;
        mean += sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) / res.n;
    }
    ck_assert_msg(mean >= 1.0 && mean < 1.05, "mean radius %g", mean);
    tn_opt_result_free(&res);
    tn_model_problem_free(mp);
    tn_instance_free(in);
}
END_TEST

/* Deb's rules on fixed pairs: a feasible point beats an infeasible one whatever their
 * objectives; of two infeasible ones the smaller violation wins whatever the objectives, equal
 * violations tie; two feasible ones compare by Pareto domination. */
START_TEST(constrained_domination_rules) {
    const double good[2] = { 0, 0 }, bad[2] = { 9, 9 }, a[2] = { 1, 3 }, b[2] = { 2, 2 };
    ck_assert_int_eq(tn_pareto_cdominates(2, bad, 0.0, good, 0.1), 1);    /* feasible vs infeasible */
    ck_assert_int_eq(tn_pareto_cdominates(2, good, 0.1, bad, 0.0), -1);
    ck_assert_int_eq(tn_pareto_cdominates(2, bad, 1.0, good, 2.0), 1);    /* smaller violation wins */
    ck_assert_int_eq(tn_pareto_cdominates(2, good, 2.0, bad, 1.0), -1);
    ck_assert_int_eq(tn_pareto_cdominates(2, good, 0.5, bad, 0.5), 0);    /* equal violations tie */
    ck_assert_int_eq(tn_pareto_cdominates(2, good, 0.0, bad, 0.0), 1);    /* feasible: Pareto */
    ck_assert_int_eq(tn_pareto_cdominates(2, bad, 0.0, good, 0.0), -1);
    ck_assert_int_eq(tn_pareto_cdominates(2, a, 0.0, b, 0.0), 0);
    ck_assert_int_eq(tn_pareto_cdominates(2, a, 0.0, a, 0.0), 0);
    /* the ranking: the feasible fronts first, then one front per violation, smallest first */
    const double f[7 * 2] = { 1, 2, 2, 1, 3, 3, 0, 0, 0, 0, 9, 9, 5, 5 };
    const double v[7] = { 0, 0, 0, 0.5, 0.2, 0.2, 0 };
    int rank[7];
    ck_assert_int_eq(tn_pareto_rank_constrained(7, 2, f, v, rank), 5);
    const int want[7] = { 0, 0, 1, 4, 3, 3, 2 };
    for (int i = 0; i < 7; i++) ck_assert_msg(rank[i] == want[i], "point %d: rank %d, expected %d", i, rank[i], want[i]);
    /* every pair ordered by the rule is ordered by the ranks */
    for (int i = 0; i < 7; i++)
        for (int j = 0; j < 7; j++)
            if (tn_pareto_cdominates(2, f + 2 * i, v[i], f + 2 * j, v[j]) == 1) ck_assert_int_lt(rank[i], rank[j]);
}
END_TEST

/* TNK under c1 >= 0 and c2 <= 0.5: every point of the front is feasible, and the front's
 * hypervolume (reference 1.2, 1.2) reaches 98% of the feasible region's, 0.655012 (computed on
 * a 24000 x 24000 grid; docs/benchmarks.md). Without the constraints the front would be the
 * point (0, 0), of hypervolume 1.44. */
START_TEST(tnk_constrained_front) {
    const char *kv[] = { "population", "100", "generations", "200", NULL };
    tn_instance *in = make(kv);
    tn_model_problem *mp = NULL;
    ck_assert_int_eq(tn_model_problem_new(ctx, reg, "tnk", NULL, NULL, 0, &mp), 0);
    ck_assert_msg(tn_model_problem_constrain(mp, ctx, "c1>=0 c2<=0.5") == 0, "%s", tn_errmsg(ctx));
    tn_problem *p = tn_model_problem_get(mp);
    ck_assert_int_eq(p->ncon, 2);
    tn_opt_result res;
    ck_assert_int_eq(run(in, p, 3, &res), 0);
    ck_assert_int_gt(res.n, 20);
    double g[2];
    for (int i = 0; i < res.n; i++) {
        ck_assert_int_eq(p->eval_con(p->user, 1, res.x + 2 * i, g, NULL), 0);
        ck_assert_msg(g[0] <= 0 && g[1] <= 0, "front point %d (%g, %g) infeasible: g = %g, %g", i, res.x[2 * i],
                      res.x[2 * i + 1], g[0], g[1]);
    }
    const double ref[2] = { 1.2, 1.2 }, truth = 0.655012;
    double hv = tn_pareto_hv(res.n, 2, res.f, ref);
    ck_assert_msg(hv >= 0.98 * truth && hv <= 1.001 * truth, "TNK hv %.6f, %.4f of the feasible region's", hv, hv / truth);
    tn_opt_result_free(&res);
    tn_model_problem_free(mp);
    tn_instance_free(in);
}
END_TEST

static Suite *nsga2_suite(void) {
    Suite *s = suite_create("nsga2");
    TCase *c = tcase_create("nsga2");
    tcase_add_checked_fixture(c, setup, teardown);
    tcase_add_test(c, zdt1_reaches_99_percent);
    tcase_add_test(c, same_seed_same_front);
    tcase_add_test(c, refuses_population_not_multiple_of_4);
    tcase_add_test(c, one_batch_per_generation);
    tcase_add_test(c, three_objectives);
    tcase_add_test(c, constrained_domination_rules);
    tcase_add_test(c, tnk_constrained_front);
    suite_add_tcase(s, c);
    return s;
}

TT_MAIN(nsga2_suite)
