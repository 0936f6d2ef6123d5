/* Every integrator on a stiff linear ODE with a known solution, through its ops directly:
 *   y0' = -1000 (y0 - cos t) - sin t   (y0 = cos t from y0(0) = 1)
 *   y1' = -0.5 y1                      (y1 = exp(-t/2))
 * and the refusals: an analytic Jacobian the ODE does not have, a failing right-hand side. */
#include <math.h>
#include <string.h>

#include <tentacle/host/instance.h>
#include <tentacle/integrator.h>
#include <tentacle/host/registry.h>

#include "testutil.h"

static tn_registry *reg;
static tn_context *ctx;

static void setup(void) {
    ctx = tn_context_new(1);
    reg = tn_registry_new();
    ck_assert_int_gt(tn_registry_scan(reg, ctx, TN_TEST_PLUGIN_DIR), 0);
}
static void teardown(void) {
    tn_registry_free(reg);
    tn_context_free(ctx);
}

typedef struct prob { int fail_after; long calls; double seen[4][2]; int nseen; } prob;

static int rhs(void *user, double t, const double *y, double *ydot) {
    prob *p = user;
    if (p->fail_after && ++p->calls > p->fail_after) return TN_ERR_NONFINITE;
    ydot[0] = -1000.0 * (y[0] - cos(t)) - sin(t);
    ydot[1] = -0.5 * y[1];
    return 0;
}

static int jac(void *user, double t, const double *y, const double *f, double *J, int ld) {
    (void)user; (void)t; (void)y; (void)f;
    J[0] = -1000.0;
    J[1 * ld + 1] = -0.5;
    return 0;
}

static int observe(void *user, int k, double t, const double *y) {
    prob *p = user;
    (void)t;
    p->seen[k][0] = y[0];
    p->seen[k][1] = y[1];
    p->nseen++;
    return 0;
}

static int solve(const char *name, const char *const *kv, prob *p, int with_jac, tn_integ_stats *st) {
    const tn_plugin_desc *d = tn_registry_find(reg, TN_KIND_INTEGRATOR, name);
    ck_assert_msg(d != NULL, "integrator %s not found", name);
    tn_instance *in = NULL;
    ck_assert_int_eq(tn_instance_create(ctx, d, kv, &in), 0);
    const tn_integrator_ops *ops = in->ops;
    tn_ode ode = { 2, p, rhs, with_jac ? jac : NULL, 0, 0, 0, 0 };
    const double tout[3] = { 0.5, 1.0, 2.0 };
    int r = 0;
    for (int rep = 0; rep < 2 && r == 0; rep++) { /* twice: the second reuses the memory */
        double y[2] = { 1.0, 1.0 };
        p->nseen = 0;
        r = ops->solve(in->state, ctx, &ode, 0.0, y, 3, tout, observe, p, st);
        if (r == 0) {
            tt_assert_close(y[0], cos(2.0), 1e-4);
            tt_assert_close(y[1], exp(-1.0), 1e-4);
        }
    }
    tn_instance_free(in);
    return r;
}

static void check_exact(const char *name, const char *const *kv) {
    prob p;
    memset(&p, 0, sizeof p);
    tn_integ_stats st;
    ck_assert_msg(solve(name, kv, &p, 1, &st) == 0, "%s: %s", name, tn_errmsg(ctx));
    ck_assert_int_eq(p.nseen, 3);
    const double tout[3] = { 0.5, 1.0, 2.0 };
    for (int k = 0; k < 3; k++) {
        tt_assert_close(p.seen[k][0], cos(tout[k]), 1e-4);
        tt_assert_close(p.seen[k][1], exp(-0.5 * tout[k]), 1e-4);
    }
    ck_assert_int_gt(st.steps, 0);
    ck_assert_int_gt(st.rhs_evals, st.steps - 1);
    tt_assert_close(st.t_reached, 2.0, 1e-9);
}

START_TEST(bdf_each_jacobian) {
    const char *j[] = { "dq-dense", "dq-band", "analytic", "analytic-band", "auto" };
    for (int i = 0; i < 5; i++) {
        const char *kv[] = { "rtol", "1e-7", "atol", "1e-9", "jacobian", j[i], NULL };
        check_exact("cvode-bdf", kv);
    }
}
END_TEST

START_TEST(adams) {
    const char *kv[] = { "rtol", "1e-7", "atol", "1e-9", NULL };
    check_exact("cvode-adams", kv);
}
END_TEST

START_TEST(dirk) {
    const char *kv[] = { "rtol", "1e-7", "atol", "1e-9", NULL };
    check_exact("arkode-dirk", kv);
    const char *kv2[] = { "rtol", "1e-7", "atol", "1e-9", "jacobian", "dq-dense", NULL };
    check_exact("arkode-dirk", kv2);
}
END_TEST

START_TEST(erk) {
    const char *kv[] = { "rtol", "1e-7", "atol", "1e-9", NULL };
    check_exact("arkode-erk", kv);
}
END_TEST

START_TEST(erk_budget) {
    /* the stiff component keeps steps near 2.8 / 1000: 100 steps cannot reach t = 2 */
    const char *kv[] = { "max_steps", "100", NULL };
    prob p;
    memset(&p, 0, sizeof p);
    tn_integ_stats st;
    ck_assert_int_eq(solve("arkode-erk", kv, &p, 1, &st), TN_ERR_BUDGET);
    ck_assert_msg(strstr(tn_errmsg(ctx), "ARK_TOO_MUCH_WORK") != NULL, "%s", tn_errmsg(ctx));
    ck_assert_msg(st.t_reached > 0 && st.t_reached < 2.0, "t_reached %g", st.t_reached);
}
END_TEST

START_TEST(analytic_without_jacobian) {
    const char *names[] = { "cvode-bdf", "arkode-dirk" };
    for (int i = 0; i < 2; i++) {
        const char *kv[] = { "jacobian", "analytic", NULL };
        prob p;
        memset(&p, 0, sizeof p);
        tn_integ_stats st;
        ck_assert_int_eq(solve(names[i], kv, &p, 0, &st), TN_ERR_UNSUPPORTED);
        ck_assert_msg(strstr(tn_errmsg(ctx), "has no Jacobian") != NULL, "%s", tn_errmsg(ctx));
    }
    /* auto falls back to the difference quotient */
    const char *kv[] = { "jacobian", "auto", NULL };
    prob p;
    memset(&p, 0, sizeof p);
    tn_integ_stats st;
    ck_assert_int_eq(solve("cvode-bdf", kv, &p, 0, &st), 0);
}
END_TEST

START_TEST(rhs_failure) {
    const char *names[] = { "cvode-bdf", "cvode-adams", "arkode-erk", "arkode-dirk" };
    for (int i = 0; i < 4; i++) {
        prob p;
        memset(&p, 0, sizeof p);
        p.fail_after = 50;
        tn_integ_stats st;
        int r = solve(names[i], NULL, &p, 1, &st);
        ck_assert_msg(r == TN_ERR_NONFINITE, "%s returned %d: %s", names[i], r, tn_errmsg(ctx));
        ck_assert_msg(strstr(tn_errmsg(ctx), names[i]) != NULL, "%s", tn_errmsg(ctx));
        ck_assert_msg(strstr(tn_errmsg(ctx), "at t = ") != NULL, "%s", tn_errmsg(ctx));
    }
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("integrators");
    TCase *tc = tcase_create("stiff_linear");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, bdf_each_jacobian);
    tcase_add_test(tc, adams);
    tcase_add_test(tc, dirk);
    tcase_add_test(tc, erk);
    tcase_add_test(tc, erk_budget);
    tcase_add_test(tc, analytic_without_jacobian);
    tcase_add_test(tc, rhs_failure);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
