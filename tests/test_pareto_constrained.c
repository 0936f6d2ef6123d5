/* The runtime's constrained domination (pareto.h), which nsga2 and nsga3 rank by: total
 * violations, the rule on pairs, the ranking of a hand-made set with known fronts (feasible
 * Pareto fronts, then one front per violation, NaN last) and the crowding within each front. */
#include <math.h>

#include <tentacle/pareto.h>

#include "testutil.h"

/* Ten points: four feasible on the first front, two feasible dominated ones, three infeasible
 * that would dominate the feasible ones (two of equal violation) and one NaN violation. */
static const double F[10 * 2] = {
    1, 5,  2, 3,  4, 2,  6, 1,   /* 0-3: feasible, front 0 */
    3, 4,                        /* 4: dominated by 1, front 1 */
    5, 5,                        /* 5: dominated by 4, front 2 */
    0, 0,                        /* 6: violation 0.5 */
    9, 9,                        /* 7: violation 0.25, the least: front 3 */
    8, 0,                        /* 8: violation 0.5, with 6: front 4 */
    0, 0,                        /* 9: violation NaN, counted as +inf: front 5 */
};
static const double V[10] = { 0, 0, 0, 0, 0, 0, 0.5, 0.25, 0.5, NAN };

START_TEST(violations_sum_positive_parts) {
    const double g[4 * 2] = { -1, 0.5, 0.25, 0.5, NAN, -2, -1, -2 };
    double v[4];
    tn_pareto_violations(4, 2, g, v);
    ck_assert(v[0] == 0.5 && v[1] == 0.75 && isinf(v[2]) && v[2] > 0 && v[3] == 0);
}
END_TEST

START_TEST(cdominates_rules) {
    const double good[2] = { 0, 0 }, bad[2] = { 9, 9 }, a[2] = { 1, 3 }, b[2] = { 2, 2 };
    ck_assert_int_eq(tn_pareto_cdominates(2, bad, 0.0, good, 0.1), 1);
    ck_assert_int_eq(tn_pareto_cdominates(2, good, 0.1, bad, 0.0), -1);
    ck_assert_int_eq(tn_pareto_cdominates(2, bad, 1.0, good, 2.0), 1);
    ck_assert_int_eq(tn_pareto_cdominates(2, good, 0.5, bad, 0.5), 0);
    ck_assert_int_eq(tn_pareto_cdominates(2, a, 0.0, b, 0.0), 0);
    ck_assert_int_eq(tn_pareto_cdominates(2, good, 0.0, a, 0.0), 1);
    /* a negative violation is feasible, a NaN one worse than any number */
    ck_assert_int_eq(tn_pareto_cdominates(2, good, -1.0, a, 0.0), 1);
    ck_assert_int_eq(tn_pareto_cdominates(2, a, -1.0, good, 0.0), -1);
    ck_assert_int_eq(tn_pareto_cdominates(2, good, NAN, bad, 1e300), -1);
    ck_assert_int_eq(tn_pareto_cdominates(2, bad, 1e300, good, NAN), 1);
}
END_TEST

START_TEST(ranking_hand_made_set) {
    int rank[10];
    ck_assert_int_eq(tn_pareto_rank_constrained(10, 2, F, V, rank), 6);
    const int want[10] = { 0, 0, 0, 0, 1, 2, 4, 3, 4, 5 };
    for (int i = 0; i < 10; i++)
        ck_assert_msg(rank[i] == want[i], "point %d: rank %d, expected %d", i, rank[i], want[i]);
    /* every pair the rule orders is ordered by the ranks, and a tie shares a rank only when
     * neither dominates */
    for (int i = 0; i < 10; i++)
        for (int j = 0; j < 10; j++) {
            int d = tn_pareto_cdominates(2, F + 2 * i, V[i], F + 2 * j, V[j]);
            if (d == 1) ck_assert_msg(rank[i] < rank[j], "%d dominates %d: ranks %d, %d", i, j, rank[i], rank[j]);
            if (rank[i] == rank[j]) ck_assert_int_eq(d, 0);
        }
    /* no violations (NULL, or all zero): the ranks of tn_pareto_rank, where point 6 leads */
    int plain[10], zero[10];
    const double none[10] = { 0 };
    ck_assert_int_eq(tn_pareto_rank_constrained(10, 2, F, NULL, rank), tn_pareto_rank(10, 2, F, plain));
    ck_assert_int_eq(tn_pareto_rank_constrained(10, 2, F, none, zero), tn_pareto_rank(10, 2, F, plain));
    for (int i = 0; i < 10; i++) ck_assert(rank[i] == plain[i] && zero[i] == plain[i]);
    ck_assert_int_eq(rank[6], 0);
    /* none feasible: the fronts start at the least violation */
    const double all[3] = { 2, 1, 2 };
    ck_assert_int_eq(tn_pareto_rank_constrained(3, 2, F, all, rank), 2);
    ck_assert(rank[0] == 1 && rank[1] == 0 && rank[2] == 1);
    ck_assert_int_eq(tn_pareto_rank_constrained(0, 2, NULL, NULL, NULL), 0);
}
END_TEST

START_TEST(crowding_within_fronts) {
    int rank[10];
    double crowd[10];
    ck_assert_int_eq(tn_pareto_rank_constrained(10, 2, F, V, rank), 6);
    ck_assert_int_eq(tn_pareto_crowding_fronts(10, 2, F, rank, crowd), 0);
    /* front 0, (1,5) (2,3) (4,2) (6,1): the ends infinite; point 1 has neighbours 1 and 4 on
     * the first objective (range 5) and 2 and 5 on the second (range 4), point 2 6 - 2 and
     * 3 - 1 */
    ck_assert(isinf(crowd[0]) && isinf(crowd[3]));
    ck_assert_msg(crowd[1] == 3.0 / 5 + 3.0 / 4, "crowd[1] = %.17g", crowd[1]);
    ck_assert_msg(crowd[2] == 4.0 / 5 + 2.0 / 4, "crowd[2] = %.17g", crowd[2]);
    /* the other fronts have one or two points each: infinite */
    for (int i = 4; i < 10; i++) ck_assert_msg(isinf(crowd[i]), "crowd[%d] = %g", i, crowd[i]);
    /* the same as tn_pareto_crowding on front 0 alone, whatever the other fronts hold */
    const int idx[4] = { 0, 1, 2, 3 };
    double d[4];
    ck_assert_int_eq(tn_pareto_crowding(4, 2, F, idx, d), 0);
    for (int t = 0; t < 4; t++) ck_assert(d[t] == crowd[t]);
}
END_TEST

static Suite *pareto_constrained_suite(void) {
    Suite *s = suite_create("pareto_constrained");
    TCase *c = tcase_create("core");
    tcase_add_test(c, violations_sum_positive_parts);
    tcase_add_test(c, cdominates_rules);
    tcase_add_test(c, ranking_hand_made_set);
    tcase_add_test(c, crowding_within_fronts);
    suite_add_tcase(s, c);
    return s;
}

TT_MAIN(pareto_constrained_suite)
