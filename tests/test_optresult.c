/* The optimizer result's final front (tn_opt_result_front, optimizer.h), which nsga2 and nsga3
 * return: the distinct non-dominated points in order of the objectives, each with its own x. */
#include <string.h>

#include <tentacle/optimizer.h>

#include "testutil.h"

START_TEST(front_distinct_sorted) {
    /* six points of one variable: (3,1) twice, (1,3), (2,2), and two dominated ones */
    const double x[6] = { 10, 11, 12, 13, 14, 15 };
    const double f[6 * 2] = { 3, 1, 4, 4, 1, 3, 3, 1, 2, 2, 2, 3 };
    tn_opt_result res;
    memset(&res, 0, sizeof res);
    ck_assert_int_eq(tn_opt_result_front(&res, 6, 1, 2, x, f), 0);
    ck_assert_int_eq(res.n, 3);
    const double wx[3] = { 12, 14, 10 }, wf[3 * 2] = { 1, 3, 2, 2, 3, 1 };
    for (int t = 0; t < 3; t++) {
        ck_assert_msg(res.x[t] == wx[t], "x[%d] = %g, expected %g", t, res.x[t], wx[t]);
        ck_assert(res.f[2 * t] == wf[2 * t] && res.f[2 * t + 1] == wf[2 * t + 1]);
    }
    tn_opt_result_free(&res);
    ck_assert(res.x == NULL && res.n == 0);
    /* no points: an empty front */
    ck_assert_int_eq(tn_opt_result_front(&res, 0, 1, 2, x, f), 0);
    ck_assert_int_eq(res.n, 0);
    tn_opt_result_free(&res);
}
END_TEST

static Suite *optresult_suite(void) {
    Suite *s = suite_create("optresult");
    TCase *c = tcase_create("core");
    tcase_add_test(c, front_distinct_sorted);
    suite_add_tcase(s, c);
    return s;
}

TT_MAIN(optresult_suite)
