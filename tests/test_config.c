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

/* examples/studies/branin-currin-ehvi.ini spends at most the 100 evaluations of issue 18: its
 * budget (the design of experiments and the batches) plus the verified front designs (at least
 * one: 0 verifies them all), with no polished ends; and the acquisition's settings that reach
 * 99 % on 5 seeds of 5 (docs/benchmarks.md, "Branin-Currin"). */
START_TEST(branin_currin_ehvi_ini_spends_100) {
    char cmd[4096], *a = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s config -c %s/../examples/studies/branin-currin-ehvi.ini", TN_TEST_BIN,
             TN_TEST_SOURCE_DIR);
    ck_assert_int_eq(tt_run(cmd, &a, &err), 0);
    const char *b = strstr(a, "\nbudget = "), *v = strstr(a, "\nverify = ");
    ck_assert_ptr_nonnull(b);
    ck_assert_ptr_nonnull(v);
    int budget = atoi(b + strlen("\nbudget = ")), verify = atoi(v + strlen("\nverify = "));
    ck_assert_int_ge(verify, 1);
    ck_assert_int_eq(budget + verify, 100);
    ck_assert_ptr_nonnull(strstr(a, "\npolish = false\n"));
    ck_assert_ptr_nonnull(strstr(a, "\nstrategy = ehvi\n"));
    ck_assert_ptr_nonnull(strstr(a, "\nacq_candidates = 4096\nacq_starts = 80\n"));
    free(a);
    free(err);
}
END_TEST

/* examples/studies/efficient.ini spends at most 1,000 simulations: the budget, the verified front
 * designs, the 2 polished ends, and refine for each of the 2 ends and each gap search. */
static int key_int(const char *text, const char *key) {
    char pat[64];
    snprintf(pat, sizeof pat, "\n%s = ", key);
    const char *p = strstr(text, pat);
    ck_assert_msg(p != NULL, "no %s", key);
    return atoi(p + strlen(pat));
}

START_TEST(efficient_ini_spends_1000) {
    char cmd[4096], *a = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s config -c %s/../examples/studies/efficient.ini", TN_TEST_BIN, TN_TEST_SOURCE_DIR);
    ck_assert_int_eq(tt_run(cmd, &a, &err), 0);
    int budget = key_int(a, "budget"), verify = key_int(a, "verify"), refine = key_int(a, "refine");
    int gaps = key_int(a, "refine_gaps"), starts = key_int(a, "refine_starts");
    ck_assert_ptr_nonnull(strstr(a, "\npolish = true\n"));
    ck_assert_ptr_nonnull(strstr(a, "\nstrategy = ehvi\n"));
    ck_assert_int_eq(key_int(a, "exploit"), 10);
    ck_assert_ptr_nonnull(strstr(a, "\nfeatures = true\n"));
    ck_assert_int_ge(verify, 1);
    ck_assert_int_eq(starts, 1);
    ck_assert_int_eq(budget + verify + 2 + refine * (2 + gaps), 1000);
    free(a);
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
    ck_assert_int_eq(tn_config_set(cfg, ctx, "surrogate.mlp.hidden=8 8", 4), 0);
    ck_assert_str_eq(tn_config_find(cfg, "surrogate.mlp", "hidden")->value, "8 8");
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

/* Switching a plugin keeps a written configuration valid: each plugin's options are in its own
 * section, applied only when it is selected. */
START_TEST(switch_plugin_keeps_file_valid) {
    const char *dir = tt_tmpdir("config_switch");
    char cmd[4096], *a = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s config > %s/my.ini", TN_TEST_BIN, dir);
    ck_assert_int_eq(tt_run(cmd, NULL, &err), 0);
    free(err);
    snprintf(cmd, sizeof cmd, "%s config -c %s/my.ini --set integrator.plugin=arkode-erk", TN_TEST_BIN, dir);
    ck_assert_int_eq(tt_run(cmd, &a, &err), 0);
    ck_assert_str_eq(err, "");
    ck_assert_ptr_nonnull(strstr(a, "\n[integrator]\nplugin = arkode-erk\n\n[integrator.arkode-erk]\nrtol = 0.0001\n"));
    ck_assert_ptr_null(strstr(a, "[integrator.cvode-bdf]"));
    ck_assert_ptr_null(strstr(a, "jacobian"));
    free(a);
    free(err);
    snprintf(cmd, sizeof cmd, "%s config -c %s/../examples/studies/quick.ini --set surrogate.plugin=gp", TN_TEST_BIN,
             TN_TEST_SOURCE_DIR);
    ck_assert_int_eq(tt_run(cmd, &a, &err), 0);
    ck_assert_ptr_nonnull(strstr(a, "\n[surrogate]\nplugin = gp\n\n[surrogate.gp]\nkernel = matern52\n"));
    ck_assert_ptr_null(strstr(a, "hidden"));
    free(a);
    free(err);
    /* The mlp's section of quick.ini applies once it is selected again. */
    snprintf(cmd, sizeof cmd, "%s config -c %s/../examples/studies/quick.ini", TN_TEST_BIN, TN_TEST_SOURCE_DIR);
    ck_assert_int_eq(tt_run(cmd, &a, &err), 0);
    ck_assert_ptr_nonnull(strstr(a, "\n[surrogate.mlp]\nhidden = 32 32\n"));
    free(a);
    free(err);
}
END_TEST

/* --set addresses one plugin's section, selected or not; --all writes every plugin's section
 * and reads back to the same. */
START_TEST(set_plugin_section_and_all) {
    const char *dir = tt_tmpdir("config_all");
    char cmd[4096], *a = NULL, *b = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s config --set surrogate.mlp.hidden='8 8' --set surrogate.gp.kernel=sqexp", TN_TEST_BIN);
    ck_assert_int_eq(tt_run(cmd, &a, &err), 0);
    ck_assert_ptr_nonnull(strstr(a, "\n[surrogate.mlp]\nhidden = 8 8\n"));
    ck_assert_ptr_null(strstr(a, "[surrogate.gp]"));
    free(a);
    free(err);
    snprintf(cmd, sizeof cmd, "%s config --all --set surrogate.gp.kernel=sqexp --set integrator.rtol=1e-7 > %s/all.ini",
             TN_TEST_BIN, dir);
    ck_assert_int_eq(tt_run(cmd, NULL, &err), 0);
    free(err);
    snprintf(cmd, sizeof cmd, "%s/all.ini", dir);
    a = tt_read_file(cmd);
    ck_assert_ptr_nonnull(strstr(a, "\n[surrogate.gp]\nkernel = sqexp\n"));
    ck_assert_ptr_nonnull(strstr(a, "\n[integrator.cvode-bdf]\nrtol = 1e-07\n"));
    ck_assert_ptr_nonnull(strstr(a, "\n[integrator.cvode-adams]\nrtol = 0.0001\n"));
    ck_assert_ptr_nonnull(strstr(a, "\n[model.tentacle-legacy]\n"));
    snprintf(cmd, sizeof cmd, "%s config --all -c %s/all.ini", TN_TEST_BIN, dir);
    ck_assert_int_eq(tt_run(cmd, &b, &err), 0);
    ck_assert_str_eq(a, b);
    free(a);
    free(b);
    free(err);
}
END_TEST

/* `tentacle plugins NAME` lists a model's outputs with units and default objectives, and every
 * plugin's design variables with bounds and units. */
START_TEST(plugins_lists_outputs_and_variables) {
    char cmd[4096], *a = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s plugins tentacle sawtooth", TN_TEST_BIN);
    ck_assert_int_eq(tt_run(cmd, &a, &err), 0);
    ck_assert_ptr_nonnull(strstr(a, "\noutputs (default objectives):\n"
                                    "  thrust_mN        mN       maximised\n"
                                    "  velocity_cms     cm/s     maximised\n"
                                    "  power_mW         mW       reported only\n"
                                    "  power_act_mW     mW       reported only\n"
                                    "  power_pos_mW     mW       reported only\n"
                                    "  peak_torque_Nm   N m      reported only\n"
                                    "  peak_speed_rads  rad/s    reported only\n"
                                    "  efficiency       -        reported only\n"
                                    "design variables:\n"
                                    "  l                [0.1, 0.6] m  tentacle length\n"));
    ck_assert_ptr_nonnull(strstr(a, "\noptions (section [model.tentacle]):\n"));
    ck_assert_ptr_nonnull(strstr(a, "\n  f                [0.01, 3] Hz"));
    free(a);
    free(err);
}
END_TEST

/* A folder's configuration is what the run uses: an unselected plugin's section does not count,
 * the selected one's does, and a study.ini written with the options straight under [KIND]
 * (before plugins had sections) still matches. */
START_TEST(folder_compares_what_the_run_uses) {
    const char *dir = tt_tmpdir("config_folder");
    const char *common = "--set model.plugin=zdt1 --set waveform.plugin=none --set sampler.factorial.levels=2"
                         " --set study.progress=false --set study.threads=1";
    char cmd[8192], *out = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s doe %s -o %s/d", TN_TEST_BIN, common, dir);
    ck_assert_int_eq(tt_run(cmd, NULL, &err), 0);
    free(err);
    snprintf(cmd, sizeof cmd, "%s doe %s --set surrogate.gp.kernel=sqexp -o %s/d --resume", TN_TEST_BIN, common, dir);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 0);
    ck_assert_ptr_nonnull(strstr(out, "doe: 16 designs (0 simulated, 16 already in the store, 0 failed)"));
    free(out);
    free(err);
    snprintf(cmd, sizeof cmd, "%s doe %s --set surrogate.mlp.hidden='8 8' -o %s/d --resume", TN_TEST_BIN, common, dir);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 2);
    ck_assert_ptr_nonnull(strstr(err, "study.ini holds another configuration ([surrogate] 'hidden = 64 64' in the folder, 'hidden = 8 8' now)"));
    free(out);
    free(err);
    /* the same study.ini in the older form: no [KIND.NAME] lines */
    char path[4096];
    snprintf(path, sizeof path, "%s/d/study.ini", dir);
    char *ini = tt_read_file(path), *w = ini;
    ck_assert_ptr_nonnull(strstr(ini, "\n\n[surrogate.mlp]\n"));
    for (const char *r = ini; *r;) {
        const char *e = strchr(r, '\n');
        size_t len = e ? (size_t)(e - r) + 1 : strlen(r);
        int header = r[0] == '[' && memchr(r, '.', len) != NULL;
        if (header && w > ini + 1 && w[-1] == '\n' && w[-2] == '\n') w--;  /* and its blank line */
        if (!header) {
            memmove(w, r, len);
            w += len;
        }
        r += len;
    }
    *w = 0;
    ck_assert_ptr_nonnull(strstr(ini, "\n[surrogate]\nplugin = mlp\nhidden = 64 64\n"));
    ck_assert_int_eq(tt_write_file(path, ini), 0);
    free(ini);
    snprintf(cmd, sizeof cmd, "%s doe %s -o %s/d --resume", TN_TEST_BIN, common, dir);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 0);
    ck_assert_ptr_nonnull(strstr(out, "doe: 16 designs (0 simulated, 16 already in the store, 0 failed)"));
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
    tcase_add_test(tc, branin_currin_ehvi_ini_spends_100);
    tcase_add_test(tc, efficient_ini_spends_1000);
    tcase_add_test(tc, set_overrides_file);
    tcase_add_test(tc, missing_file);
    tcase_add_test(tc, bad_set_from_command_line);
    tcase_add_test(tc, unknown_plugin_of_kind);
    tcase_add_test(tc, switch_plugin_keeps_file_valid);
    tcase_add_test(tc, set_plugin_section_and_all);
    tcase_add_test(tc, plugins_lists_outputs_and_variables);
    tcase_add_test(tc, folder_compares_what_the_run_uses);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
