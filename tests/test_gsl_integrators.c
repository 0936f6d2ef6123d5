/* The GSL odeiv2 integrators (plugins/integrator/gsl/): each against the known solution of the
 * fixture model fx-decay, their options (max_step, max_steps, jacobian) and their failures
 * reported with GSL's status. */
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#define DECAY "--plugin-path " TN_TEST_FIXTURE_DIR "/models --set model.plugin=fx-decay"
#define DESIGN " k=1.5 y0=2 f=1 A=60"

/* simulate --json on fx-decay with integrator p and extra settings; returns the parsed object. */
static json_t *sim_json(const char *p, const char *extra) {
    char cmd[4096], *out = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s simulate " DECAY " --set integrator.plugin=%s %s --json" DESIGN,
             TN_TEST_BIN, p, extra);
    int rc = tt_run(cmd, &out, &err);
    ck_assert_msg(rc == 0, "%s: %d: %s", cmd, rc, err);
    json_error_t je;
    json_t *j = json_loads(out, 0, &je);
    ck_assert_msg(j != NULL, "%s: not JSON: %s", cmd, out);
    free(out);
    free(err);
    return j;
}

static double num(json_t *j, const char *k) { return json_number_value(json_object_get(j, k)); }

START_TEST(agree_with_the_exact_solution) {
    static const char *const p[] = { "gsl-msbdf", "gsl-bsimp", "gsl-rk8pd", "gsl-rkf45" };
    const double yT = 2 * exp(-3.0), qT = 2 * (1 - exp(-3.0)) / 1.5;
    for (int i = 0; i < 4; i++) {
        json_t *tight = sim_json(p[i], "--set integrator.rtol=1e-10 --set integrator.atol=1e-12");
        json_t *loose = sim_json(p[i], "--set integrator.rtol=1e-3 --set integrator.atol=1e-5");
        double et = fabs(num(tight, "final_value") - yT) / yT, el = fabs(num(loose, "final_value") - yT) / yT;
        ck_assert_msg(et < 1e-7, "%s: final_value %.12g, exact %.12g", p[i], num(tight, "final_value"), yT);
        ck_assert_msg(fabs(num(tight, "decay_integral") - qT) / qT < 1e-7, "%s: decay_integral", p[i]);
        /* bsimp's extrapolation is exact to rounding on this linear problem at any tolerance */
        ck_assert_msg(i == 1 ? et <= el : et < el, "%s: error %g at rtol 1e-10, %g at 1e-3", p[i], et, el);
        ck_assert_str_eq(json_string_value(json_object_get(tight, "integrator")), p[i]);
        /* the implicit methods evaluate a Jacobian (by differences: the model has none) */
        ck_assert_int_eq(num(tight, "jac_evals") > 0, i < 2);
        json_decref(tight);
        json_decref(loose);
    }
}
END_TEST

START_TEST(max_step_is_honoured) {
    json_t *j = sim_json("gsl-rk8pd", "--set integrator.max_step=0.01");
    ck_assert_msg(num(j, "steps") >= 200, "%g steps over 2 s with max_step 0.01", num(j, "steps"));
    json_decref(j);
    j = sim_json("gsl-rk8pd", "");
    ck_assert_msg(num(j, "steps") < 100, "%g steps without max_step", num(j, "steps"));
    json_decref(j);
}
END_TEST

static void expect_failure(const char *extra, const char *model, int want_rc, const char *msg) {
    char cmd[4096], *out = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s simulate %s %s%s", TN_TEST_BIN, model, extra,
             strstr(model, "fx-decay") ? DESIGN : " l=0.5 c=0.5 f=1 A=60");
    int rc = tt_run(cmd, &out, &err);
    ck_assert_msg(rc == want_rc, "%s: rc %d: %s", cmd, rc, err);
    ck_assert_msg(strstr(err, msg) != NULL, "%s: expected '%s' in: %s", cmd, msg, err);
    free(out);
    free(err);
}

START_TEST(failures_name_their_cause) {
    expect_failure("--set integrator.plugin=gsl-rk8pd --set integrator.max_steps=3", DECAY, 1,
                   "gsl-rk8pd failed at t = ");
    expect_failure("--set integrator.plugin=gsl-rk8pd --set integrator.max_steps=3", DECAY, 1,
                   " s: the budget of max_steps = 3 steps is spent");
    expect_failure("--set integrator.plugin=gsl-msbdf --set integrator.jacobian=analytic", DECAY, 1,
                   "gsl-msbdf: jacobian = analytic, but the model has no Jacobian; use jacobian = dq-dense");
    /* the right-hand side fails fatally after t = 0.5 s: GSL's status and its text */
    expect_failure("--set integrator.plugin=gsl-bsimp --set model.mode=fatal",
                   "--plugin-path " TN_TEST_FIXTURE_DIR "/faults --set model.plugin=fx-faulty", 1,
                   "gsl-bsimp failed with GSL status 9 (problem with user-supplied function) at t = ");
    /* the explicit methods have no jacobian option */
    expect_failure("--set integrator.plugin=gsl-rkf45 --set integrator.jacobian=auto", DECAY, 2,
                   "jacobian");
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("gsl_integrators");
    TCase *tc = tcase_create("gsl_integrators");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, agree_with_the_exact_solution);
    tcase_add_test(tc, max_step_is_honoured);
    tcase_add_test(tc, failures_name_their_cause);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
