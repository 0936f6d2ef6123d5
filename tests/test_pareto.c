/* Pareto tools: hypervolumes by hand and against inclusion-exclusion, non-dominated sorting
 * against brute force, crowding distances by hand, the non-dominated set, the spread picks,
 * and the test problems (values, gradients, true fronts). */
#include <stdlib.h>
#include <string.h>

#include <tentacle/pareto.h>

#include "testutil.h"

/* the bench's true fronts (a source of the command: the test builds it in) */
#include "../core/cli/bench_fronts.c"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Hypervolume by inclusion-exclusion over every subset (n <= 12). */
static double hv_brute(int n, int m, const double *f, const double *r) {
    double tot = 0.0;
    for (unsigned s = 1; s < (1u << n); s++) {
        double mx[8];
        int c = 0;
        for (int j = 0; j < m; j++) mx[j] = -1e300;
        for (int i = 0; i < n; i++)
            if (s >> i & 1) {
                c++;
                for (int j = 0; j < m; j++)
                    if (f[i * m + j] > mx[j]) mx[j] = f[i * m + j];
            }
        double v = 1.0;
        for (int j = 0; j < m; j++) v *= r[j] > mx[j] ? r[j] - mx[j] : 0.0;
        tot += (c & 1) ? v : -v;
    }
    return tot;
}

/* Ranks by peeling: front k is what no other remaining point dominates. */
static void rank_brute(int n, int m, const double *f, int *rank) {
    for (int i = 0; i < n; i++) rank[i] = -1;
    for (int k = 0, left = n; left > 0; k++) {
        int *now = calloc((size_t)n, sizeof *now);
        for (int i = 0; i < n; i++) {
            if (rank[i] >= 0) continue;
            int dom = 0;
            for (int q = 0; q < n && !dom; q++)
                if (q != i && rank[q] < 0 && tn_pareto_dominates(m, f + q * m, f + i * m)) dom = 1;
            now[i] = !dom;
        }
        for (int i = 0; i < n; i++)
            if (now[i]) {
                rank[i] = k;
                left--;
            }
        free(now);
    }
}

START_TEST(hv_2d_by_hand) {
    double r[2] = { 4, 4 };
    double f[] = { 1, 3, 2, 2, 3, 1 };
    tt_assert_close(tn_pareto_hv(3, 2, f, r), 6.0, 1e-15);
    /* duplicates count once, a dominated point adds nothing, order does not matter */
    double g[] = { 3, 1, 2, 2, 2, 2, 1, 3, 3, 3, 2, 2 };
    tt_assert_close(tn_pareto_hv(6, 2, g, r), 6.0, 1e-15);
    /* points on or beyond the reference count zero */
    double h[] = { 1, 3, 0.5, 4, 5, 0, 2, 2, -1, 7, 3, 1, 4, 4 };
    tt_assert_close(tn_pareto_hv(7, 2, h, r), 6.0, 1e-15);
    /* one point, negative coordinates */
    double one[] = { -1, -2 };
    tt_assert_close(tn_pareto_hv(1, 2, one, r), 30.0, 1e-15);
    /* the empty set, and a set entirely beyond the reference */
    ck_assert(tn_pareto_hv(0, 2, f, r) == 0.0);
    double out[] = { 5, 5, 4, 1 };
    ck_assert(tn_pareto_hv(2, 2, out, r) == 0.0);
    /* many points: the large-set sort path gives the same as a hand-made staircase */
    int n = 1000;
    double *s = malloc(2 * (size_t)n * sizeof *s);
    for (int i = 0; i < n; i++) {
        s[2 * i] = (double)((i * 7919) % n); /* a permutation of 0..n-1 */
        s[2 * i + 1] = (double)(n - 1) - s[2 * i];
    }
    double rr[2] = { (double)n, (double)n };
    /* the staircase x = k, y = n-1-k: steps of height 1 and width n - k */
    tt_assert_close(tn_pareto_hv(n, 2, s, rr), 0.5 * n * (n + 1), 1e-9);
    free(s);
}
END_TEST

START_TEST(hv_3d_4d_by_hand) {
    double r[3] = { 2, 2, 2 };
    double a[] = { 1, 1, 1 };
    tt_assert_close(tn_pareto_hv(1, 3, a, r), 1.0, 1e-15);
    /* three axis points: the cube less [0,1)^3 */
    double b[] = { 0, 0, 1, 0, 1, 0, 1, 0, 0 };
    tt_assert_close(tn_pareto_hv(3, 3, b, r), 7.0, 1e-15);
    /* with duplicates, a dominated point and points beyond the reference */
    double c[] = { 0, 0, 1, 1, 1, 1, 0, 1, 0, 0, 0, 1, 1, 0, 0, 3, -1, -1, 0, 2, 0, 1, 0, 0 };
    tt_assert_close(tn_pareto_hv(8, 3, c, r), 7.0, 1e-15);
    ck_assert(tn_pareto_hv(0, 3, c, r) == 0.0);
    double r4[4] = { 2, 2, 2, 2 };
    double d[] = { 0, 1, 1, 1, 1, 0, 1, 1, 0, 1, 1, 1 };
    tt_assert_close(tn_pareto_hv(3, 4, d, r4), 3.0, 1e-15);
    double r1[1] = { 3 };
    double e[] = { 2, 0.5, 4 };
    tt_assert_close(tn_pareto_hv(3, 1, e, r1), 2.5, 1e-15);
}
END_TEST

START_TEST(hv_against_inclusion_exclusion) {
    srand(12345);
    for (int m = 2; m <= 5; m++)
        for (int trial = 0; trial < 300; trial++) {
            int n = 1 + rand() % 12;
            double f[12 * 5], r[5];
            for (int i = 0; i < n * m; i++) f[i] = (rand() % 9) / 8.0 - 0.1; /* ties, beyond r */
            for (int j = 0; j < m; j++) r[j] = 0.8 + 0.1 * (rand() % 3);
            tt_assert_close(tn_pareto_hv(n, m, f, r), hv_brute(n, m, f, r), 1e-12);
        }
}
END_TEST

START_TEST(rank_against_brute_force) {
    srand(777);
    for (int m = 1; m <= 4; m++)
        for (int trial = 0; trial < 100; trial++) {
            int n = 1 + rand() % 60;
            double *f = malloc((size_t)n * m * sizeof *f);
            int *r1 = malloc((size_t)n * sizeof *r1), *r2 = malloc((size_t)n * sizeof *r2);
            for (int i = 0; i < n * m; i++) f[i] = rand() % (trial % 2 ? 5 : 1000);
            int nf = tn_pareto_rank(n, m, f, r1);
            rank_brute(n, m, f, r2);
            int mx = 0;
            for (int i = 0; i < n; i++) {
                ck_assert_msg(r1[i] == r2[i], "m=%d n=%d point %d: rank %d, brute force %d", m, n,
                              i, r1[i], r2[i]);
                if (r2[i] > mx) mx = r2[i];
            }
            ck_assert_int_eq(nf, mx + 1);
            free(f);
            free(r1);
            free(r2);
        }
    ck_assert_int_eq(tn_pareto_rank(0, 2, NULL, NULL), 0);
}
END_TEST

START_TEST(crowding_by_hand) {
    double f[] = { 0, 5, 1, 3, 3, 1, 4, 0 };
    double d[4];
    ck_assert_int_eq(tn_pareto_crowding(4, 2, f, NULL, d), 0);
    ck_assert(isinf(d[0]) && isinf(d[3]));
    tt_assert_close(d[1], 0.75 + 0.8, 1e-15);
    tt_assert_close(d[2], 0.75 + 0.6, 1e-15);
    /* the same set through indices, shuffled, inside a larger array */
    double g[] = { 9, 9, 3, 1, 7, 7, 0, 5, 4, 0, 1, 3 };
    int idx[] = { 5, 1, 4, 3 };
    ck_assert_int_eq(tn_pareto_crowding(4, 2, g, idx, d), 0);
    tt_assert_close(d[0], 1.55, 1e-15);
    tt_assert_close(d[1], 1.35, 1e-15);
    ck_assert(isinf(d[2]) && isinf(d[3]));
    /* two points: both infinite; a constant objective adds nothing */
    ck_assert_int_eq(tn_pareto_crowding(2, 2, f, NULL, d), 0);
    ck_assert(isinf(d[0]) && isinf(d[1]));
    double h[] = { 0, 1, 1, 1, 3, 1, 4, 1 };
    tn_pareto_crowding(4, 2, h, NULL, d);
    tt_assert_close(d[1], 0.75, 1e-15);
    tt_assert_close(d[2], 0.75, 1e-15);
}
END_TEST

START_TEST(nondominated_set) {
    double f[] = { 1, 3, 2, 2, 2, 2, 3, 3, 3, 1, 0, 5, 1, 3 };
    int idx[7];
    ck_assert_int_eq(tn_pareto_nondominated(7, 2, f, 0, idx), 6);
    int want[] = { 0, 1, 2, 4, 5, 6 };
    for (int i = 0; i < 6; i++) ck_assert_int_eq(idx[i], want[i]);
    ck_assert_int_eq(tn_pareto_nondominated(7, 2, f, 1, idx), 4);
    int want1[] = { 0, 1, 4, 5 };
    for (int i = 0; i < 4; i++) ck_assert_int_eq(idx[i], want1[i]);
    ck_assert(tn_pareto_dominates(2, f + 2, f + 6));
    ck_assert(!tn_pareto_dominates(2, f + 2, f + 4));
    ck_assert(!tn_pareto_dominates(2, f, f + 2));
}
END_TEST

START_TEST(spread_picks) {
    /* a front given out of order: f1 = i, f2 = 10 - i */
    double f[22];
    int perm[11] = { 4, 9, 0, 7, 2, 10, 5, 1, 8, 3, 6 };
    for (int i = 0; i < 11; i++) {
        f[2 * i] = perm[i];
        f[2 * i + 1] = 10 - perm[i];
    }
    int idx[11];
    ck_assert_int_eq(tn_pareto_spread(11, 2, f, 4, idx), 4);
    double want[] = { 0, 3, 7, 10 }; /* 0, 3.33, 6.67, 10 rounded */
    for (int j = 0; j < 4; j++) tt_assert_close(f[2 * idx[j]], want[j], 0);
    ck_assert_int_eq(tn_pareto_spread(11, 2, f, 1, idx), 1);
    tt_assert_close(f[2 * idx[0]], 0, 0);
    ck_assert_int_eq(tn_pareto_spread(11, 2, f, 20, idx), 11);
    for (int j = 0; j < 11; j++) tt_assert_close(f[2 * idx[j]], j, 0);
    ck_assert_int_eq(tn_pareto_spread(11, 2, f, 0, idx), 0);
    ck_assert_int_lt(tn_pareto_spread(11, 2, f, -1, idx), 0);
    /* every n and k: both ends, k distinct picks in increasing f1 */
    for (int n = 1; n <= 40; n++) {
        double *g = malloc(2 * (size_t)n * sizeof *g);
        int *p = malloc((size_t)n * sizeof *p);
        for (int i = 0; i < n; i++) {
            g[2 * i] = (double)((i * 41) % n) / n; /* a permutation: 41 is prime */
            g[2 * i + 1] = 1 - g[2 * i];
        }
        for (int k = 2; k <= n; k++) {
            ck_assert_int_eq(tn_pareto_spread(n, 2, g, k, p), k);
            tt_assert_close(g[2 * p[0]], 0.0, 0);
            tt_assert_close(g[2 * p[k - 1]], (double)(n - 1) / n, 0);
            for (int j = 1; j < k; j++)
                ck_assert_msg(g[2 * p[j]] > g[2 * p[j - 1]], "n=%d k=%d: picks %d and %d", n, k,
                              j - 1, j);
        }
        free(g);
        free(p);
    }
}
END_TEST

START_TEST(true_fronts) {
    const double ref[3] = { 1.1, 1.1, 1.1 };
    tt_assert_close(tn_bench_true_hv(TN_FRONT_ZDT1, ref), 1.21 - 1.0 / 3.0, 1e-15);
    /* the sampled front's exact hypervolume approaches the analytic one from below */
    int n = 100001;
    double *f = malloc(3 * (size_t)n * sizeof *f);
    int k = tn_bench_front(TN_FRONT_ZDT1, n, f);
    ck_assert_int_eq(k, n);
    double hs = tn_pareto_hv(k, 2, f, ref);
    ck_assert(hs < 1.21 - 1.0 / 3.0);
    tt_assert_close(hs, 1.21 - 1.0 / 3.0, 1e-5);
    tt_assert_close(tn_bench_true_hv(TN_FRONT_ZDT2, ref), 1.21 - 2.0 / 3.0, 1e-15);
    k = tn_bench_front(TN_FRONT_ZDT2, n, f);
    tt_assert_close(tn_pareto_hv(k, 2, f, ref), 1.21 - 2.0 / 3.0, 1e-5);
    /* a reference inside the front's box takes the sampled path: ZDT1 with ref (0.25, 1) is
     * the integral of 1 - (1 - sqrt x) from 0 to 0.25 = (2/3) 0.25^1.5 */
    double r[2] = { 0.25, 1.0 };
    tt_assert_close(tn_bench_true_hv(TN_FRONT_ZDT1, r), 2.0 / 3.0 * 0.125, 1e-6);
    /* ZDT3: five disconnected pieces, and more than ZDT1's volume (its f2 goes negative) */
    k = tn_bench_front(TN_FRONT_ZDT3, n, f);
    ck_assert_int_lt(k, n / 2);
    double h3 = tn_bench_true_hv(TN_FRONT_ZDT3, ref);
    ck_assert(h3 > 1.2 && h3 < 1.4);
    tt_assert_close(tn_pareto_hv(k, 2, f, ref), h3, 1e-4);
    /* DTLZ2: the box less the unit ball's octant; the sampled sphere comes close from below */
    double h2 = tn_bench_true_hv(TN_FRONT_DTLZ2, ref);
    tt_assert_close(h2, 1.331 - M_PI / 6, 1e-15);
    k = tn_bench_front(TN_FRONT_DTLZ2, n, f);
    ck_assert_int_gt(k, n / 2);
    double hd = tn_pareto_hv(k, 3, f, ref);
    ck_assert(hd < h2);
    tt_assert_rel(hd, h2, 0.02);
    ck_assert_int_eq(tn_bench_front(TN_FRONT_ZDT1, 1, f), -1);
    free(f);
}
END_TEST

static Suite *pareto_suite(void) {
    Suite *s = suite_create("pareto");
    TCase *c = tcase_create("pareto");
    tcase_add_test(c, hv_2d_by_hand);
    tcase_add_test(c, hv_3d_4d_by_hand);
    tcase_add_test(c, hv_against_inclusion_exclusion);
    tcase_add_test(c, rank_against_brute_force);
    tcase_add_test(c, crowding_by_hand);
    tcase_add_test(c, nondominated_set);
    tcase_add_test(c, spread_picks);
    tcase_add_test(c, true_fronts);
    suite_add_tcase(s, c);
    return s;
}

TT_MAIN(pareto_suite)
