/* The samplers: counts, bounds, the factorial's exact levels, the Latin hypercube's strata,
 * Sobol's known first points, sameness for a seed. */
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/instance.h>
#include <tentacle/host/registry.h>
#include <tentacle/sampler.h>

#include "testutil.h"

static tn_context *ctx;
static tn_registry *reg;

static void setup(void) {
    ctx = tn_context_new(7);
    reg = tn_registry_new();
    ck_assert_int_gt(tn_registry_scan(reg, ctx, TN_TEST_PLUGIN_DIR), 0);
}
static void teardown(void) {
    tn_registry_free(reg);
    tn_context_free(ctx);
}

/* Samples with a plugin; returns the points (malloc'd) and their count. */
static double *sample(const char *name, const char *const *kv, int dim, long *count, uint64_t seed) {
    const tn_plugin_desc *d = tn_registry_find(reg, TN_KIND_SAMPLER, name);
    ck_assert_ptr_nonnull(d);
    tn_instance *in;
    ck_assert_int_eq(tn_instance_create(ctx, d, kv, &in), 0);
    const tn_sampler_ops *ops = in->ops;
    *count = ops->count(in->state, dim);
    double *x = malloc((size_t)*count * dim * sizeof *x);
    tn_context_set_seed(ctx, seed);
    tn_rng *r = tn_rng_new(ctx, "sampler", 0);
    ck_assert_int_eq(ops->sample(in->state, ctx, dim, *count, r, x), 0);
    tn_rng_free(r);
    tn_instance_free(in);
    return x;
}

START_TEST(factorial_levels) {
    const char *const kv[] = { "levels", "8", NULL };
    long n;
    double *x = sample("factorial", kv, 4, &n, 1);
    ck_assert_int_eq(n, 4096);
    /* Every combination of the 8 levels k/7 appears exactly once. */
    int seen[4096] = { 0 };
    for (long i = 0; i < n; i++) {
        int code = 0;
        for (int d = 0; d < 4; d++) {
            double v = x[i * 4 + d] * 7;
            int k = (int)(v + 0.5);
            ck_assert_msg(fabs(v - k) < 1e-12, "level %g is not k/7", x[i * 4 + d]);
            code = code * 8 + k;
        }
        seen[code]++;
    }
    for (int c = 0; c < 4096; c++) ck_assert_int_eq(seen[c], 1);
    ck_assert(x[0] == 0.0 && x[4095 * 4 + 3] == 1.0);
    free(x);
}
END_TEST

START_TEST(lhs_one_per_stratum) {
    const char *const kv[] = { "count", "50", NULL };
    long n;
    double *x = sample("lhs", kv, 5, &n, 3);
    ck_assert_int_eq(n, 50);
    for (int d = 0; d < 5; d++) {
        int hits[50] = { 0 };
        for (long i = 0; i < n; i++) {
            double v = x[i * 5 + d];
            ck_assert(v >= 0 && v < 1);
            hits[(int)(v * 50)]++;
        }
        for (int s = 0; s < 50; s++) ck_assert_int_eq(hits[s], 1);
    }
    free(x);
}
END_TEST

START_TEST(sobol_known_points) {
    const char *const kv[] = { "count", "4", NULL };
    long n;
    double *x = sample("sobol", kv, 2, &n, 1);
    /* GSL's Sobol sequence in 2-D starts 0.5 0.5, 0.75 0.25, 0.25 0.75, 0.375 0.375. */
    const double want[8] = { 0.5, 0.5, 0.75, 0.25, 0.25, 0.75, 0.375, 0.375 };
    for (int i = 0; i < 8; i++) tt_assert_close(x[i], want[i], 0);
    free(x);
}
END_TEST

START_TEST(seeded_sameness) {
    const char *const kv[] = { "count", "20", NULL };
    const char *names[] = { "lhs", "random" };
    for (int k = 0; k < 2; k++) {
        long n;
        double *a = sample(names[k], kv, 3, &n, 11), *b = sample(names[k], kv, 3, &n, 11), *c = sample(names[k], kv, 3, &n, 12);
        ck_assert_msg(memcmp(a, b, (size_t)n * 3 * sizeof(double)) == 0, "%s: same seed, same points", names[k]);
        ck_assert_msg(memcmp(a, c, (size_t)n * 3 * sizeof(double)) != 0, "%s: another seed, other points", names[k]);
        for (long i = 0; i < n * 3; i++) ck_assert(a[i] >= 0 && a[i] <= 1);
        free(a);
        free(b);
        free(c);
    }
}
END_TEST

START_TEST(factorial_refuses_huge) {
    const char *const kv[] = { "levels", "1000", NULL };
    const tn_plugin_desc *d = tn_registry_find(reg, TN_KIND_SAMPLER, "factorial");
    tn_instance *in;
    ck_assert_int_eq(tn_instance_create(ctx, d, kv, &in), 0);
    const tn_sampler_ops *ops = in->ops;
    ck_assert_int_eq(ops->count(in->state, 4), -1);
    ck_assert_int_eq(ops->sample(in->state, ctx, 4, 10, NULL, NULL), TN_ERR_INVALID);
    ck_assert_str_eq(tn_errmsg(ctx), "levels = 1000 in 4 dimensions makes more than 1e8 points");
    tn_instance_free(in);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("samplers");
    TCase *tc = tcase_create("samplers");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, factorial_levels);
    tcase_add_test(tc, lhs_one_per_stratum);
    tcase_add_test(tc, sobol_known_points);
    tcase_add_test(tc, seeded_sameness);
    tcase_add_test(tc, factorial_refuses_huge);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
