/* The runtime's variation operators (variation.h), which nsga2 and nsga3 share: SBX and
 * polynomial mutation on a seeded stream give the recorded children bit for bit with the
 * documented number of draws, copy when they must, and keep every child inside the box. */
#include <math.h>
#include <string.h>

#include <tentacle/variation.h>

#include "testutil.h"

static const double lo[3] = { 0, -1, 10 }, hi[3] = { 1, 1, 20 };
static const double pa[3] = { 0.2, -0.5, 12 }, pb[3] = { 0.9, 0.5, 19 };

/* The k-th uniform draw (from 0) of a fresh stream of the seed. */
static double draw_k(unsigned long seed, int k) {
    tn_rng *r = tn_rng_new_seeded(seed);
    double u = 0;
    for (int i = 0; i <= k; i++) u = tn_rng_uniform(r);
    tn_rng_free(r);
    return u;
}

/* Recorded with the operators nsga2 and nsga3 used before they moved into the runtime (the
 * quick and efficiency studies' fronts are unchanged): variable 0 is copied (its coin),
 * variable 1 crossed and swapped, variable 2 crossed; then every variable mutated. */
START_TEST(recorded_children) {
    tn_rng *r = tn_rng_new_seeded(12345);
    double c1[3], c2[3], x[3] = { 0.5, 0.0, 15 };
    tn_sbx(r, 3, lo, hi, 1.0, 15, pa, pb, c1, c2);
    const double w1[3] = { 0x1.999999999999ap-3, 0x1.d6d15ae8d966ep-2, 0x1.86164b5a58afap+3 };
    const double w2[3] = { 0x1.ccccccccccccdp-1, -0x1.d6d15ae8d966ep-2, 0x1.2ced876e49c8p+4 };
    for (int i = 0; i < 3; i++) {
        ck_assert_msg(c1[i] == w1[i], "c1[%d] = %a, expected %a", i, c1[i], w1[i]);
        ck_assert_msg(c2[i] == w2[i], "c2[%d] = %a, expected %a", i, c2[i], w2[i]);
    }
    tn_polynomial_mutation(r, 3, lo, hi, 1.0, 20, x);
    const double wx[3] = { 0x1.019d3312b3a4p-1, 0x1.c0df008390358p-3, 0x1.decb9db1e9a09p+3 };
    for (int i = 0; i < 3; i++) ck_assert_msg(x[i] == wx[i], "x[%d] = %a, expected %a", i, x[i], wx[i]);
    /* draws: SBX 1 + 1 (copied) + 3 + 3, the mutation 2 a variable: the next is the 15th */
    ck_assert(tn_rng_uniform(r) == draw_k(12345, 14));
    tn_rng_free(r);
}
END_TEST

START_TEST(copies_when_not_crossed) {
    tn_rng *r = tn_rng_new_seeded(7);
    double c1[3], c2[3], x[3];
    tn_sbx(r, 3, lo, hi, 0.0, 15, pa, pb, c1, c2); /* one draw, no crossing */
    ck_assert(memcmp(c1, pa, sizeof pa) == 0 && memcmp(c2, pb, sizeof pb) == 0);
    ck_assert(tn_rng_uniform(r) == draw_k(7, 1));
    memcpy(x, pa, sizeof x);
    tn_polynomial_mutation(r, 3, lo, hi, 0.0, 20, x); /* one draw a variable, none mutated */
    ck_assert(memcmp(x, pa, sizeof pa) == 0);
    ck_assert(tn_rng_uniform(r) == draw_k(7, 5));
    /* identical parents are copied even when crossed */
    tn_sbx(r, 3, lo, hi, 1.0, 15, pa, pa, c1, c2);
    ck_assert(memcmp(c1, pa, sizeof pa) == 0 && memcmp(c2, pa, sizeof pa) == 0);
    /* a fixed variable (lo = hi) is never mutated */
    const double flo[1] = { 3 }, fhi[1] = { 3 };
    double y[1] = { 3 };
    for (int t = 0; t < 100; t++) tn_polynomial_mutation(r, 1, flo, fhi, 1.0, 20, y);
    ck_assert(y[0] == 3);
    tn_rng_free(r);
}
END_TEST

START_TEST(children_stay_in_the_box) {
    tn_rng *r = tn_rng_new_seeded(99);
    double a[3], b[3], c1[3], c2[3];
    int moved = 0;
    for (int t = 0; t < 2000; t++) {
        for (int i = 0; i < 3; i++) {
            /* parents anywhere in the box, the bounds themselves included */
            a[i] = t % 7 == 0 ? lo[i] : lo[i] + (hi[i] - lo[i]) * tn_rng_uniform(r);
            b[i] = t % 11 == 0 ? hi[i] : lo[i] + (hi[i] - lo[i]) * tn_rng_uniform(r);
        }
        tn_sbx(r, 3, lo, hi, 0.9, 2, a, b, c1, c2);
        tn_polynomial_mutation(r, 3, lo, hi, 0.5, 1, c1);
        tn_polynomial_mutation(r, 3, lo, hi, 0.5, 1, c2);
        for (int i = 0; i < 3; i++) {
            ck_assert_msg(c1[i] >= lo[i] && c1[i] <= hi[i], "c1[%d] = %g at %d", i, c1[i], t);
            ck_assert_msg(c2[i] >= lo[i] && c2[i] <= hi[i], "c2[%d] = %g at %d", i, c2[i], t);
            moved += c1[i] != a[i] && c1[i] != b[i];
        }
    }
    ck_assert_int_gt(moved, 1000); /* the operators do vary */
    tn_rng_free(r);
}
END_TEST

static Suite *variation_suite(void) {
    Suite *s = suite_create("variation");
    TCase *c = tcase_create("core");
    tcase_add_test(c, recorded_children);
    tcase_add_test(c, copies_when_not_crossed);
    tcase_add_test(c, children_stay_in_the_box);
    suite_add_tcase(s, c);
    return s;
}

TT_MAIN(variation_suite)
