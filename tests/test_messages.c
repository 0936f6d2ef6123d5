/* Clear messages (issue 13, item 16): a value outside its bounds shows the digits that put it
 * there; a subnormal number is a number; a huge value is cut in the message, never the message;
 * a plugin's init error names the entry that set the value last (the --set over the file); a
 * time series that cannot be written says why. Each asserts the exact message and exit status. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "testutil.h"

#define QUICK TN_TEST_SOURCE_DIR "/../examples/studies/quick.ini"
#define NSGA2_6 "optimizer plugin 'nsga2' failed to initialise: nsga2: population = 6 is not a multiple " \
                "of 4 (the tournaments take four individuals at a time); use 4 or 8\n"

/* Runs tentacle with args; asserts exit status want, stderr equal to msg and, on a refusal,
 * nothing on stdout. */
static void expect(const char *args, int want, const char *msg) {
    size_t n = strlen(TN_TEST_BIN) + strlen(args) + 2;
    char *cmd = malloc(n), *out = NULL, *err = NULL;
    ck_assert_ptr_nonnull(cmd);
    snprintf(cmd, n, "%s %s", TN_TEST_BIN, args);
    int rc = tt_run(cmd, &out, &err);
    ck_assert_msg(rc == want, "exit %d, expected %d: %s", rc, want, err ? err : "");
    ck_assert_str_eq(err ? err : "", msg);
    if (want == 2) ck_assert_str_eq(out ? out : "", "");
    free(cmd);
    free(out);
    free(err);
}

/* (a) 0.09999999999999999 is below 0.1: the message shows all the digits it needs. */
START_TEST(bounds_show_round_trip_digits) {
    expect("simulate l=0.09999999999999999 c=0.4 f=0.5 A=60", 2,
           "tentacle: simulate: design variable l = 0.09999999999999999 m is outside its bounds [0.1, 0.6] "
           "(change them in [design], e.g. --set design.l=\"LO HI\")\n");
    expect("simulate l=0.6000000000000001 c=0.4 f=0.5 A=60", 2,
           "tentacle: simulate: design variable l = 0.6000000000000001 m is outside its bounds [0.1, 0.6] "
           "(change them in [design], e.g. --set design.l=\"LO HI\")\n");
    expect("simulate l=0.4 c=0.4 f=0.5 --set design.A=\"0.1 0.30000000000000004\"", 2,
           "tentacle: simulate: missing design variable A [deg], bounds [0.1, 0.30000000000000004] "
           "(give every one of: l, c, f, A)\n");
}
END_TEST

/* (b) a subnormal number is accepted; one below the smallest double, or above the largest, says so. */
START_TEST(subnormal_is_a_number) {
    expect("simulate l=0.4 c=1e-400 f=0.5 A=60", 2,
           "tentacle: simulate: design variable c = '1e-400' is too small for a double (below about "
           "4.9e-324, it would read as 0)\n");
    expect("simulate l=0.4 c=-1e400 f=0.5 A=60", 2,
           "tentacle: simulate: design variable c = '-1e400' is too large for a double (above about 1.8e308)\n");
    expect("simulate l=0.4 c=inf f=0.5 A=60", 2, "tentacle: simulate: design variable c = 'inf' is not finite\n");
    expect("simulate l=0.4 c=0.4x f=0.5 A=60", 2, "tentacle: simulate: design variable c = '0.4x' is not a number\n");
    expect("config --set active.hv_tolerance=1e400", 2,
           "tentacle: --set #1: [active] hv_tolerance = 1e400: the value is too large for a double (above about "
           "1.8e308): expected a finite number in [0, inf]\n");
    char *out = NULL, *err = NULL;
    int rc = tt_run(TN_TEST_BIN " config --set active.hv_tolerance=1e-310", &out, &err);
    ck_assert_msg(rc == 0, "exit %d: %s", rc, err);
    ck_assert_msg(out && strstr(out, "\nhv_tolerance = 1e-310\n"), "%s", out);
    free(out);
    free(err);
}
END_TEST

/* (c) a 100,000-character value: its first 60 characters and its length, and the whole reason. */
START_TEST(long_value_cut_not_message) {
    size_t n = 100000;
    char *args = malloc(n + 64), *want = malloc(400);
    ck_assert_ptr_nonnull(args);
    ck_assert_ptr_nonnull(want);
    strcpy(args, "config --set study.seed=");
    size_t k = strlen(args);
    memset(args + k, '7', n);
    args[k + n] = 0;
    snprintf(want, 400, "tentacle: --set #1: [study] seed = %.60s... (100000 characters): expected an "
             "integer in [0, 2147483647]\n", args + k);
    expect(args, 2, want);
    strcpy(args, "simulate l=0.4 f=0.5 A=60 c=");
    k = strlen(args);
    memset(args + k, '7', n);
    args[k + n] = 0;
    snprintf(want, 400, "tentacle: simulate: design variable c = '%.60s... (100000 characters)' is too "
             "large for a double (above about 1.8e308)\n", args + k);
    expect(args, 2, want);
    /* a malformed --set (no section.key=) is quoted cut too, with its "expected" part */
    strcpy(args, "config --set ");
    k = strlen(args);
    memset(args + k, 'x', n);
    args[k + n] = 0;
    snprintf(want, 400, "tentacle: --set #1 '%.60s... (100000 characters)': expected section.key=value "
             "(for example integrator.rtol=1e-6)\n", args + k);
    expect(args, 2, want);
    free(args);
    free(want);
}
END_TEST

/* (d) an init error names the entry that set the value last: the --set over the file. */
START_TEST(init_error_names_last_entry) {
    expect("config -c " QUICK " --set optimizer.population=6", 2,
           "tentacle: --set #1: [optimizer] population = 6: " NSGA2_6);
    expect("config -c " QUICK " --set optimizer.nsga2.population=6", 2,
           "tentacle: --set #1: [optimizer.nsga2] population = 6: " NSGA2_6);
    const char *dir = tt_tmpdir("msg_init");
    char ini[1200], args[2600], want[3000];
    snprintf(ini, sizeof ini, "%s/study.ini", dir);
    ck_assert_int_eq(tt_write_file(ini, "[optimizer]\nplugin = nsga2\n\n[optimizer.nsga2]\npopulation = 6\n"), 0);
    snprintf(args, sizeof args, "config -c %s --set optimizer.generations=7", ini);
    snprintf(want, sizeof want, "tentacle: %s:5: [optimizer.nsga2] population = 6: " NSGA2_6, ini);
    expect(args, 2, want);
    /* the file's 6 overridden by a valid --set: no error */
    snprintf(args, sizeof args, "%s config -c %s --set optimizer.population=8 >/dev/null", TN_TEST_BIN, ini);
    ck_assert_int_eq(tt_run(args, NULL, NULL), 0);
}
END_TEST

/* (e) a time series on a full disk: the reason, exit 1. */
START_TEST(timeseries_write_error_has_reason) {
    struct stat st;
    if (stat("/dev/full", &st) != 0) return; /* not on this system */
    expect("simulate l=0.4 c=0.4 f=0.5 A=60 --timeseries /dev/full", 1,
           "tentacle: simulate: the simulation failed (io): cannot write '/dev/full': No space left on device\n");
}
END_TEST

static Suite *suite(void) {
    Suite *su = suite_create("messages");
    TCase *tc = tcase_create("messages");
    tcase_add_test(tc, bounds_show_round_trip_digits);
    tcase_add_test(tc, subnormal_is_a_number);
    tcase_add_test(tc, long_value_cut_not_message);
    tcase_add_test(tc, init_error_names_last_entry);
    tcase_add_test(tc, timeseries_write_error_has_reason);
    suite_add_tcase(su, tc);
    return su;
}

TT_MAIN(suite)
