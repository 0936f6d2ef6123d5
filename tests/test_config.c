/* The configuration: round trip through `tentacle config`, overrides, refusals outside files. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/config.h>
#include <tentacle/host/runtime.h>

#include "testutil.h"

START_TEST(round_trip) {
    const char *dir = tt_tmpdir("config_rt");
    char cmd[4096], *a = NULL, *b = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s config --set integrator.rtol=1e-7 --set design.l='0.2 0.5' > %s/a.ini", TN_TEST_BIN, dir);
    ck_assert_int_eq(tt_run(cmd, NULL, &err), 0);
    snprintf(cmd, sizeof cmd, "%s/a.ini", dir);
    a = tt_read_file(cmd);
    snprintf(cmd, sizeof cmd, "%s config -c %s/a.ini", TN_TEST_BIN, dir);
    ck_assert_int_eq(tt_run(cmd, &b, &err), 0);
    ck_assert_str_eq(a, b);
    ck_assert_ptr_nonnull(strstr(a, "\n[integrator]\nplugin = cvode-bdf\n"));
    ck_assert_ptr_nonnull(strstr(a, "\nrtol = 1e-07\n"));
    ck_assert_ptr_nonnull(strstr(a, "\nl = 0.2 0.5\n"));
    ck_assert_ptr_nonnull(strstr(a, "\nsigma = 0.2 0.2 0.4 10\n"));
    ck_assert_ptr_nonnull(strstr(a, "\n[model]\nplugin = tentacle\n"));
    free(a);
    free(b);
    free(err);
}
END_TEST

/* examples/studies/paper.ini is the built-in configuration written out. */
START_TEST(paper_ini_is_the_builtin) {
    char cmd[4096], *a = NULL, *b = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s config", TN_TEST_BIN);
    ck_assert_int_eq(tt_run(cmd, &a, &err), 0);
    free(err);
    snprintf(cmd, sizeof cmd, "%s config -c %s/../examples/studies/paper.ini", TN_TEST_BIN, TN_TEST_SOURCE_DIR);
    ck_assert_int_eq(tt_run(cmd, &b, &err), 0);
    ck_assert_str_eq(a, b);
    free(a);
    free(b);
    free(err);
}
END_TEST

START_TEST(set_overrides_file) {
    tn_context *ctx = tn_context_new(1);
    tn_config *cfg = tn_config_new();
    ck_assert_int_eq(tn_config_read_string(cfg, ctx, "x.ini", "[study]\nseed = 4\n[active]\nbatch = 10\n"), 0);
    ck_assert_int_eq(tn_config_set(cfg, ctx, "study.seed=9", 1), 0);
    ck_assert_int_eq(tn_config_set(cfg, ctx, "sampler.levels=3", 2), 0);
    const tn_config_entry *e = tn_config_find(cfg, "study", "seed");
    ck_assert_str_eq(e->value, "9");
    char w[100];
    ck_assert_str_eq(tn_config_where(e, w, sizeof w), "--set #1");
    ck_assert_str_eq(tn_config_where(tn_config_find(cfg, "active", "batch"), w, sizeof w), "x.ini:4");
    ck_assert_int_eq(tn_config_set(cfg, ctx, "seed=9", 3), TN_ERR_INVALID);
    ck_assert_str_eq(tn_errmsg(ctx), "--set #3 'seed=9': expected section.key=value (for example integrator.rtol=1e-6)");
    tn_config_free(cfg);
    tn_context_free(ctx);
}
END_TEST

START_TEST(missing_file) {
    char *out = NULL, *err = NULL;
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "%s config -c /nonexistent/study.ini", TN_TEST_BIN);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 2);
    ck_assert_str_eq(out, "");
    ck_assert_str_eq(err, "tentacle: cannot read configuration '/nonexistent/study.ini': No such file or directory\n");
    free(out);
    free(err);
}
END_TEST

START_TEST(bad_set_from_command_line) {
    char *out = NULL, *err = NULL;
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "%s config --set integrator.rtol=abc", TN_TEST_BIN);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 2);
    ck_assert_str_eq(out, "");
    ck_assert_ptr_nonnull(strstr(err, "tentacle: --set #1: [integrator] rtol = abc: expected a finite number"));
    free(out);
    free(err);
    snprintf(cmd, sizeof cmd, "%s config --set surrogate.plugin=mlp --set surrogate.hiden='8 8'", TN_TEST_BIN);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 2);
    ck_assert_ptr_nonnull(strstr(err, "tentacle: --set #2: [surrogate] hiden = 8 8: unknown key for mlp (did you mean 'hidden'?)"));
    free(out);
    free(err);
}
END_TEST

START_TEST(unknown_plugin_of_kind) {
    char *out = NULL, *err = NULL;
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "%s config --set model.plugin=sawtooth", TN_TEST_BIN);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 2);
    ck_assert_ptr_nonnull(strstr(err, "[model] plugin = sawtooth: unknown model plugin 'sawtooth' (known: "));
    free(out);
    free(err);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("config");
    TCase *tc = tcase_create("config");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, round_trip);
    tcase_add_test(tc, paper_ini_is_the_builtin);
    tcase_add_test(tc, set_overrides_file);
    tcase_add_test(tc, missing_file);
    tcase_add_test(tc, bad_set_from_command_line);
    tcase_add_test(tc, unknown_plugin_of_kind);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
