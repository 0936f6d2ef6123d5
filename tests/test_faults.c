/* Faults and bad input through the command: a model that returns NaN, a fatal error or a
 * recoverable error forever, an integrator out of its step budget, a simulation over its
 * wall-time limit: each is a failed sample with its reason, the rest goes on. And refusals: a
 * design out of its bounds, an output folder that cannot be made. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "testutil.h"

#define FAULTY "--plugin-path " TN_TEST_FIXTURE_DIR "/faults --set model.plugin=fx-faulty --set sampler.levels=3 --set study.progress=false"

/* Runs a doe of the faulty model; returns the CSV text. */
static char *faulty_doe(const char *tag, const char *extra, char **out) {
    char dir[1024], cmd[4096], *err = NULL;
    snprintf(dir, sizeof dir, "%s", tt_tmpdir(tag));
    snprintf(cmd, sizeof cmd, "%s doe " FAULTY " %s -o %s", TN_TEST_BIN, extra, dir);
    int rc = tt_run(cmd, out, &err);
    ck_assert_msg(rc == 0, "%s: %d: %s", cmd, rc, err);
    free(err);
    char p[2048];
    snprintf(p, sizeof p, "%s/samples.csv", dir);
    return tt_read_file(p);
}

static int count(const char *text, const char *needle) {
    int n = 0;
    for (const char *p = text; (p = strstr(p, needle)); p += strlen(needle)) n++;
    return n;
}

/* 81 designs, l at 0.1, 0.35 and 0.6: the 27 with l = 0.6 fail (threshold 0.35), the rest not. */
START_TEST(nan_is_a_failure) {
    char *out = NULL, *csv = faulty_doe("fault_nan", "--set model.mode=nan", &out);
    ck_assert_int_eq(count(csv, ",nonfinite,"), 27);
    ck_assert_int_eq(count(csv, ",ok,"), 54);
    ck_assert_ptr_nonnull(strstr(out, "doe: 27 failed (nonfinite), for example: "));
    free(csv);
    free(out);
}
END_TEST

START_TEST(fatal_is_a_failure) {
    char *out = NULL, *csv = faulty_doe("fault_fatal", "--set model.mode=fatal", &out);
    ck_assert_int_eq(count(csv, ",nonfinite,"), 27);
    ck_assert_ptr_nonnull(strstr(csv, "CV_RHSFUNC_FAIL at t = "));
    free(csv);
    free(out);
}
END_TEST

START_TEST(retry_forever_runs_out_of_budget) {
    char *out = NULL, *csv = faulty_doe("fault_retry", "--set model.mode=retry --set integrator.max_steps=2000", &out);
    ck_assert_int_eq(count(csv, ",budget,"), 27);
    ck_assert_ptr_nonnull(strstr(csv, "the budget of max_steps = 2000 steps is spent"));
    free(csv);
    free(out);
}
END_TEST

START_TEST(slow_simulation_times_out) {
    char *out = NULL, *csv = faulty_doe("fault_slow", "--set model.mode=slow --set model.t_end=50 --set study.sim_timeout=0.1", &out);
    ck_assert_int_eq(count(csv, ",timeout,"), 27);
    ck_assert_ptr_nonnull(strstr(csv, "simulation exceeded the wall-time limit sim_timeout = 0.1 s"));
    free(csv);
    free(out);
}
END_TEST

/* A study on the faulty model goes on: the failures are stored, counted, and kept out of fits. */
START_TEST(study_goes_on) {
    char dir[1024], cmd[4096], *err = NULL;
    snprintf(dir, sizeof dir, "%s", tt_tmpdir("fault_study"));
    snprintf(cmd, sizeof cmd,
             "%s run " FAULTY " --set model.mode=fatal --set active.batch=6 --set active.max_iterations=2 --set active.verify=4 "
             "--set surrogate.hidden=8 --set surrogate.max_epochs=50 --set optimizer.population=16 --set optimizer.generations=10 -o %s",
             TN_TEST_BIN, dir);
    int rc = tt_run(cmd, NULL, &err);
    ck_assert_msg(rc == 0, "%d: %s", rc, err);
    ck_assert_ptr_nonnull(strstr(err, "failed (nonfinite), for example: "));
    char p[2048];
    snprintf(p, sizeof p, "%s/summary.json", dir);
    json_error_t je;
    json_t *s = json_load_file(p, 0, &je);
    ck_assert_ptr_nonnull(s);
    ck_assert_int_ge(json_integer_value(json_object_get(s, "failed")), 27);
    json_decref(s);
    snprintf(p, sizeof p, "%s/history.csv", dir);
    char *hist = tt_read_file(p);
    /* The first fit had the 54 successful designs of the 81, not 81. */
    ck_assert_msg(strstr(hist, "\n1,54,") != NULL, "%s", hist);
    free(hist);
    free(err);
}
END_TEST

START_TEST(design_out_of_bounds) {
    char cmd[2048], *out = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s simulate l=0.7 c=0.4 f=0.5 A=60", TN_TEST_BIN);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 2);
    ck_assert_msg(strstr(err, "l = 0.7") != NULL && strstr(err, "0.1") && strstr(err, "0.6"), "%s", err);
    free(out);
    free(err);
    snprintf(cmd, sizeof cmd, "%s simulate l=nan c=0.4 f=0.5 A=60", TN_TEST_BIN);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 2);
    free(out);
    free(err);
}
END_TEST

START_TEST(unwritable_output_folder) {
    char cmd[2048], *out = NULL, *err = NULL;
    /* A folder inside a regular file cannot be made, whoever runs the test (even root). */
    snprintf(cmd, sizeof cmd, "%s doe " FAULTY " -o /etc/hostname/out", TN_TEST_BIN);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 2);
    ck_assert_msg(strstr(err, "cannot create output folder '/etc/hostname/out': Not a directory") != NULL, "%s", err);
    free(out);
    free(err);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("faults");
    TCase *tc = tcase_create("faults");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, nan_is_a_failure);
    tcase_add_test(tc, fatal_is_a_failure);
    tcase_add_test(tc, retry_forever_runs_out_of_budget);
    tcase_add_test(tc, slow_simulation_times_out);
    tcase_add_test(tc, study_goes_on);
    tcase_add_test(tc, design_out_of_bounds);
    tcase_add_test(tc, unwritable_output_folder);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
