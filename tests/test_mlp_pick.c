/* The mlp's choice between two threads and one (plugins/surrogate/mlp/mlp_pick.c, compiled
 * into this test): which epochs try the slower way, and what a fit hands to the next. */
#include <check.h>

#include "../plugins/surrogate/mlp/mlp_pick.h"
#include "testutil.h"

/* Runs epochs 0..n-1 with two threads taking t2 seconds an epoch and one thread t1; writes
 * the epochs that ran on the slower way's threads into tries (at most cap) and returns their
 * number. */
static int run(mlp_pick *p, int n, double t1, double t2, int *tries, int cap) {
    int k = 0;
    for (int e = 0; e < n; e++) {
        int two = mlp_pick_two(p, e);
        if ((two ? t2 > t1 : t1 > t2) && k < cap) tries[k++] = e;
        mlp_pick_timed(p, e, two, two ? t2 : t1);
    }
    return k;
}

/* A fresh pick's n epochs at t1 and t2 seconds: asserts that the slower way ran exactly at the
 * epochs want[0..nwant-1]. */
static void assert_tries(mlp_pick *p, int n, double t1, double t2, const int *want, int nwant) {
    double none[2] = { 0, 0 };
    mlp_pick_start(p, none, 0, 1000);
    int tries[32];
    int k = run(p, n, t1, t2, tries, 32);
    ck_assert_int_eq(k, nwant);
    for (int i = 0; i < k; i++) ck_assert_int_eq(tries[i], want[i]);
}

/* One thread faster: epochs 0 and 2 try two threads, then tries at 3 + 25, + 50, + 100, then
 * every 200 epochs. */
START_TEST(slower_way_tried_ever_less) {
    mlp_pick p;
    const int want[] = { 0, 2, 28, 78, 178, 378, 578, 778, 978 };
    assert_tries(&p, 1000, 1.0, 1.5, want, 9);
    ck_assert_int_eq(p.gap, MLP_PROBE_MAX);
}
END_TEST

/* Two threads faster: the same schedule with the ways swapped (one thread at 1 and 3). */
START_TEST(two_threads_when_faster) {
    mlp_pick p;
    const int want[] = { 1, 3, 28, 78, 178 };
    assert_tries(&p, 200, 1.5, 1.0, want, 5);
}
END_TEST

/* A try that finds the slower way faster now switches to it and starts the gaps again. */
START_TEST(drift_switches_and_restarts_the_gaps) {
    mlp_pick p;
    double none[2] = { 0, 0 };
    mlp_pick_start(&p, none, 0, 1000);
    int tries[32];
    run(&p, 100, 1.0, 1.5, tries, 32); /* tries at 0, 2, 28, 78; the next at 178 */
    ck_assert_int_eq(p.probe_at, 178);
    for (int e = 100; e < 178; e++) {
        ck_assert_int_eq(mlp_pick_two(&p, e), 0);
        mlp_pick_timed(&p, e, 0, 1.0);
    }
    ck_assert_int_eq(mlp_pick_two(&p, 178), 1); /* the try, which now finds two threads faster */
    mlp_pick_timed(&p, 178, 1, 0.5);
    ck_assert_int_eq(p.gap, MLP_PROBE);
    ck_assert_int_eq(mlp_pick_two(&p, 179), 1);
    ck_assert_int_eq(p.probe_at, 178 + MLP_PROBE);
}
END_TEST

/* A fit hands its per-row times and its gap to the next, which starts without trying both
 * ways (no warm epochs) and scales the times to its rows; a fit that timed one way only
 * hands nothing. */
START_TEST(next_fit_starts_from_the_last) {
    mlp_pick p;
    double none[2] = { 0, 0 }, rows[2] = { 0, 0 };
    int gap = 0;
    mlp_pick_start(&p, none, 0, 1000);
    mlp_pick_timed(&p, 0, 1, 1.5);
    ck_assert_int_eq(mlp_pick_keep(&p, 1000, rows, &gap), 0);
    ck_assert_int_eq(gap, 0);
    int tries[32];
    run(&p, 100, 1.0, 1.5, tries, 32);
    ck_assert_int_eq(mlp_pick_keep(&p, 1000, rows, &gap), 1);
    ck_assert_double_eq(rows[0], 1.0 / 1000);
    ck_assert_double_eq(rows[1], 1.5 / 1000);
    ck_assert_int_eq(gap, 100);
    mlp_pick next;
    mlp_pick_start(&next, rows, gap, 2000);
    ck_assert_int_eq(next.warm, 0);
    ck_assert_double_eq(next.sec[0], 2.0);
    ck_assert_double_eq(next.sec[1], 3.0);
    ck_assert_int_eq(mlp_pick_two(&next, 0), 0);
    ck_assert_int_eq(next.probe_at, 100);
    ck_assert_int_eq(mlp_pick_two(&next, 100), 1);
}
END_TEST

static Suite *pick_suite(void) {
    Suite *s = suite_create("mlp_pick");
    TCase *tc = tcase_create("mlp_pick");
    tcase_add_test(tc, slower_way_tried_ever_less);
    tcase_add_test(tc, two_threads_when_faster);
    tcase_add_test(tc, drift_switches_and_restarts_the_gaps);
    tcase_add_test(tc, next_fit_starts_from_the_last);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(pick_suite)
