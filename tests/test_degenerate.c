/* Degenerate studies (issue 21): design ranges one ulp wide drawn without a hang, an infinite
 * hypervolume refused by name, studies in which every simulation failed exiting 1, batches
 * that bring no new design counted and stopping the study, K-fold metrics on the pooled
 * out-of-fold predictions, a constant output predicted exactly, a target listed twice refused,
 * an absurd length refused with its value, bench optimizers refusing -c and --set, nlopt settings
 * checked against the study's objectives before any simulation, simulate's warning on a mean
 * below its quadrature tolerance, the simulations a wall-time limit stopped counted; and a sweep of the studies' files and logs for NaN or infinite figures. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include <jansson.h>

#include "testutil.h"

#define QUICK "-c " TN_TEST_SOURCE_DIR "/../examples/studies/quick.ini --set study.progress=false"
#define SMALL QUICK " --set sampler.levels=2"
/* a hang fails the case instead of stalling the suite */
#define BIN "timeout 300 " TN_TEST_BIN

/* Runs "tentacle ARGS -o DIR" into a fresh folder named tag; returns the exit status. */
static int run_in(const char *tag, const char *args, char *dir, size_t cap, char **out, char **err) {
    snprintf(dir, cap, "%s", tt_tmpdir(tag));
    char cmd[4096];
    snprintf(cmd, sizeof cmd, BIN " %s -o %s", args, dir);
    return tt_run(cmd, out, err);
}

/* The last nonempty line of text (static copy). */
static const char *last_line(const char *text) {
    static char line[2048];
    size_t n = text ? strlen(text) : 0;
    while (n && text[n - 1] == '\n') n--;
    size_t s = n;
    while (s && text[s - 1] != '\n') s--;
    snprintf(line, sizeof line, "%.*s", (int)(n - s), text ? text + s : "");
    return line;
}

/* 1 when text holds a word "nan" or "inf" (any case), as printf writes them. */
static int has_nonfinite(const char *text, const char **where) {
    for (const char *p = text; p && *p; p++) {
        if (p != text && (isalnum((unsigned char)p[-1]) || p[-1] == '_')) continue;
        if (strncasecmp(p, "nan", 3) == 0 || strncasecmp(p, "inf", 3) == 0) {
            const char *e = p + 3;
            if (strncasecmp(p, "infinite", 8) == 0 || strncasecmp(p, "info", 4) == 0) continue;
            if (isalpha((unsigned char)*e) && strncasecmp(p, "infinity", 8) != 0) continue;
            *where = p;
            return 1;
        }
    }
    return 0;
}

static void sweep_text(const char *what, const char *text) {
    const char *w;
    ck_assert_msg(!has_nonfinite(text, &w), "%s prints a non-finite figure: ...%.80s", what, w);
}

/* Checks that no figure of a study folder is NaN or infinite: summary.json, sweeps.csv,
 * history.csv (but delta_hv_mW of iteration 1, which has no previous one: "nan") and
 * pareto.csv (but the _sim cells of front designs not simulated: "nan"), and the report. */
static void sweep_folder(const char *dir) {
    static const char *const files[] = { "summary.json", "sweeps.csv", "history.csv", "pareto.csv" };
    for (int f = 0; f < 4; f++) {
        char p[1400];
        snprintf(p, sizeof p, "%s/%s", dir, files[f]);
        char *text = tt_read_file(p);
        ck_assert_msg(text != NULL, "no %s", p);
        char *hdr_end = strchr(text, '\n');
        ck_assert_ptr_nonnull(hdr_end);
        int allowed[64] = { 0 }, col = 0;
        if (f >= 2) /* the columns that may say "nan" for "none" */
            for (char *c = text; c < hdr_end; col++) {
                char *e = strpbrk(c, ",\n");
                int len = (int)(e - c);
                if ((f == 2 && len == 8 && strncmp(c, "delta_hv", 8) == 0) ||
                    (f == 3 && len > 4 && strncmp(e - 4, "_sim", 4) == 0))
                    allowed[col] = 1;
                c = e + 1;
            }
        int row = 0;
        for (char *line = f >= 2 ? hdr_end + 1 : text; *line; row++) {
            char *end = strchr(line, '\n');
            if (!end) end = line + strlen(line);
            char save = *end;
            *end = 0;
            if (f < 2) {
                const char *w;
                ck_assert_msg(!has_nonfinite(line, &w), "%s: a non-finite figure: %s", p, line);
            } else {
                col = 0;
                for (char *c = line; c; col++) {
                    char *e = strchr(c, ',');
                    if (e) *e = 0;
                    int ok_nan = col < 64 && allowed[col] && (f == 3 || row == 0);
                    const char *w;
                    if (!(ok_nan && strcmp(c, "nan") == 0))
                        ck_assert_msg(!has_nonfinite(c, &w), "%s row %d column %d: '%s'", p, row + 1, col + 1, c);
                    if (e) *e = ',';
                    c = e ? e + 1 : NULL;
                }
            }
            *end = save;
            line = *end ? end + 1 : end;
        }
        free(text);
    }
    char cmd[1400], *out = NULL;
    snprintf(cmd, sizeof cmd, BIN " report %s", dir);
    ck_assert_int_eq(tt_run(cmd, &out, NULL), 0);
    sweep_text("report", out);
    free(out);
}


static int count_files(const char *dir) {
    char p[1400];
    int n = 0;
    for (int k = 4; k <= 7; k++)
        for (int e = 0; e < 2; e++) {
            struct stat st;
            snprintf(p, sizeof p, "%s/figures/fig%d.%s", dir, k, e ? "svg" : "png");
            n += stat(p, &st) == 0 && st.st_size > 1000;
        }
    return n;
}

/* Item 1: a design range about one ulp wide hung run (and plot) in PLplot's axis code. */
START_TEST(ulp_wide_ranges) {
    static const char *const sets[2] = { "--set design.A=\"5 5.000000000000001\"",
                                         "--set design.c=\"0.5 0.5000000000000001\"" };
    for (int i = 0; i < 2; i++) {
        char dir[1200], args[1024], *out = NULL, *err = NULL;
        snprintf(args, sizeof args, "run " SMALL " --set active.max_iterations=1 %s", sets[i]);
        int rc = run_in(i ? "ulp_c" : "ulp_a", args, dir, sizeof dir, &out, &err);
        ck_assert_msg(rc == 0, "%s: rc %d: %s", sets[i], rc, err);
        ck_assert_int_eq(count_files(dir), 8);
        sweep_folder(dir);
        sweep_text("run", out);
        sweep_text("run", err);
        free(out);
        free(err);
        char cmd[2048];
        snprintf(cmd, sizeof cmd, BIN " plot %s", dir);
        ck_assert_int_eq(tt_run(cmd, NULL, NULL), 0);
        ck_assert_int_eq(count_files(dir), 8);
    }
}
END_TEST

/* Item 7: hv_scale = 1e308 made the hypervolume "inf mW" and summary.json drop hv_mW. */
START_TEST(infinite_hypervolume) {
    char dir[1200], *err = NULL;
    int rc = run_in("hv_inf", "run " SMALL " --set active.max_iterations=1 --set active.hv_scale=1e308", dir, sizeof dir,
                    NULL, &err);
    ck_assert_msg(rc == 1, "rc %d: %s", rc, err);
    ck_assert_str_eq(last_line(err), "tentacle: iteration 1: the hypervolume is inf [1e-308 mN*cm/s], not a finite figure (active.hv_scale = 1e+308)");
    char p[1400];
    snprintf(p, sizeof p, "%s/summary.json", dir);
    ck_assert_int_ne(access(p, F_OK), 0);
    free(err);
}
END_TEST

/* Item 9: every simulation failed, yet the commands exited 0. */
START_TEST(all_failed) {
    char dir[1200], *out = NULL, *err = NULL;
    int rc = run_in("doe_fail", "doe " SMALL " --set integrator.max_steps=1", dir, sizeof dir, &out, &err);
    ck_assert_msg(rc == 1, "rc %d: %s", rc, err);
    ck_assert_str_eq(last_line(err), "tentacle: doe: all 16 simulations failed: no successful sample to stand on");
    ck_assert_ptr_nonnull(strstr(out, "16 failed"));
    free(out);
    free(err);
    /* a study whose only verified design fails (the faulty model fails above l = 0.3, where
     * the front lies), its files written nonetheless */
    rc = run_in("verify_fail",
                "run --plugin-path " TN_TEST_FIXTURE_DIR "/faults --set model.plugin=fx-faulty --set sampler.levels=3 "
                "--set study.progress=false --set model.mode=fatal --set model.threshold=0.3 --set active.max_iterations=0 "
                "--set active.polish=false --set surrogate.hidden=8 --set surrogate.max_epochs=50 "
                "--set optimizer.population=16 --set optimizer.generations=10",
                dir, sizeof dir, NULL, &err);
    ck_assert_msg(rc == 1, "rc %d: %s", rc, err);
    ck_assert_str_eq(last_line(err), "tentacle: all 1 verification simulations failed: no simulated design to stand on "
                                     "(the files are written, summary.json has no best design)");
    char p[1400];
    snprintf(p, sizeof p, "%s/samples.csv", dir);
    ck_assert_int_eq(access(p, F_OK), 0);
    free(err);
}
END_TEST

/* Item 6: batches clipped onto stored corners were silent and did not count as a stall. */
START_TEST(nothing_new) {
    char dir[1200], *err = NULL;
    int rc = run_in("nothing_new",
                    "run " SMALL " --set active.max_iterations=6 --set active.patience=2 --set active.sigma=\"1e6 1e6 1e6 1e6\"",
                    dir, sizeof dir, NULL, &err);
    ck_assert_msg(rc == 0, "rc %d: %s", rc, err);
    ck_assert_ptr_nonnull(strstr(err, "| front  96 |   0 new designs |"));
    char p[1400];
    snprintf(p, sizeof p, "%s/history.csv", dir);
    char *h = tt_read_file(p);
    ck_assert_ptr_nonnull(h);
    /* two batches with nothing new, then the stop at iteration 3 (patience 2) */
    ck_assert_msg(strstr(h, "epochs,wall_s,new_designs\n1,16,") != NULL, "%s", h);
    ck_assert_msg(strstr(h, "\n3,16,") != NULL && strstr(h, "\n4,") == NULL, "%s", h);
    int zeros = 0;
    for (const char *q = h; (q = strstr(q, ",0\n")); q++) zeros++;
    ck_assert_int_eq(zeros, 2);
    free(h);
    sweep_folder(dir);
    snprintf(p, sizeof p, "%s/summary.json", dir);
    json_error_t je;
    json_t *s = json_load_file(p, 0, &je);
    ck_assert_ptr_nonnull(s);
    ck_assert_str_eq(json_string_value(json_object_get(s, "stop_reason")),
                     "the hypervolume changed by less than 0.01 [mW], or the batch before brought no new design, for 2 "
                     "consecutive iterations");
    /* the DoE and the verification's 21 new designs: no batch added any */
    ck_assert_int_eq(json_integer_value(json_object_get(s, "samples")), 37);
    json_decref(s);
    free(err);
}
END_TEST

/* Item 6: active.redraw_stored redraws the perturbations that fall on stored designs. */
START_TEST(redraw_stored) {
    int added[2];
    for (int redraw = 0; redraw < 2; redraw++) {
        char dir[1200], args[1024], *err = NULL;
        snprintf(args, sizeof args, "run " SMALL " --set active.max_iterations=2 --set active.verify=1 "
                 "--set active.polish=false --set active.sigma=\"1 1 5 100\" --set active.redraw_stored=%s",
                 redraw ? "true" : "false");
        int rc = run_in(redraw ? "redraw_on" : "redraw_off", args, dir, sizeof dir, NULL, &err);
        ck_assert_msg(rc == 0, "rc %d: %s", rc, err);
        const char *q = strstr(err, "new design");
        ck_assert_ptr_nonnull(q);
        while (q > err && q[-1] == ' ') q--;
        while (q > err && isdigit((unsigned char)q[-1])) q--;
        added[redraw] = atoi(q);
        if (redraw) ck_assert_ptr_nonnull(strstr(err, "run: iteration 1: redrew "));
        free(err);
    }
    ck_assert_msg(added[0] < 20 && added[1] > added[0], "new designs without and with redraws: %d, %d", added[0], added[1]);
}
END_TEST

/* A DoE of the quick study on two levels (16 designs), for the fit command's cases. */
static const char *fit_folder(const char *tag, const char *extra) {
    static char dir[1200];
    char args[1024], *err = NULL;
    snprintf(args, sizeof args, "doe " SMALL " %s", extra);
    int rc = run_in(tag, args, dir, sizeof dir, NULL, &err);
    ck_assert_msg(rc == 0, "rc %d: %s", rc, err);
    free(err);
    char src[1400], dst[1400], cmd[3000];
    snprintf(src, sizeof src, TN_TEST_SOURCE_DIR "/../examples/studies/quick.ini");
    snprintf(dst, sizeof dst, "%s/study.ini", dir);
    snprintf(cmd, sizeof cmd, "cp %s %s", src, dst);
    ck_assert_int_eq(system(cmd), 0);
    return dir;
}

/* Item 4: K-fold metrics were means over the folds (max |error| = RMSE at K = n, R^2 NaN). */
START_TEST(kfold_pooled) {
    const char *dir = fit_folder("kfold", "");
    char cmd[2048], *out = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, BIN " fit %s --set sampler.levels=2 --folds 16 --json -q", dir);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 0);
    json_error_t je;
    json_t *j = json_loads(out, 0, &je);
    ck_assert_msg(j != NULL, "%s", out);
    ck_assert_int_eq(json_integer_value(json_object_get(j, "folds")), 16);
    /* one held-out sample per fold: the pooled maximum exceeds the RMSE, by at most sqrt(16) */
    json_t *o = json_object_get(json_object_get(j, "outputs"), "thrust_mN");
    ck_assert_ptr_nonnull(o);
    double rmse = json_real_value(json_object_get(o, "rmse")), mx = json_real_value(json_object_get(o, "max_error"));
    ck_assert_msg(json_is_real(json_object_get(o, "r2")), "R^2 is not a number: %s", out);
    ck_assert_msg(mx > 1.01 * rmse, "max |error| %g against RMSE %g", mx, rmse);
    ck_assert_msg(mx <= 4.0 * rmse + 1e-12, "max |error| %g above sqrt(16) RMSE %g", mx, rmse);
    json_decref(j);
    free(out);
    free(err);
    /* more folds than samples */
    snprintf(cmd, sizeof cmd, BIN " fit %s --folds 17", dir);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 2);
    ck_assert_str_eq(last_line(err), "tentacle: --folds 17: more folds than the 16 successful samples: a fold would hold "
                                     "out no sample");
    free(out);
    free(err);
}
END_TEST

/* Item 8: a target listed twice was fitted twice. */
START_TEST(targets_twice) {
    const char *dir = fit_folder("targets", "");
    char cmd[2048], *out = NULL, *err = NULL, p[1400];
    snprintf(cmd, sizeof cmd, BIN " fit %s --targets thrust_mN,thrust_mN", dir);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 2);
    ck_assert_str_eq(last_line(err), "tentacle: --targets: 'thrust_mN' is listed twice");
    snprintf(p, sizeof p, "%s/surrogate.mlp.model", dir);
    ck_assert_int_ne(access(p, F_OK), 0);
    free(out);
    free(err);
}
END_TEST

/* Item 5: with cd = ca = 0 every output is 0; the MLP predicted noise around it. */
START_TEST(constant_output) {
    const char *dir = fit_folder("constant", "--set model.cd=0 --set model.ca=0");
    char cmd[2048], *out = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, BIN " fit %s --set model.cd=0 --set model.ca=0 --folds 4 -q", dir);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 0);
    ck_assert_msg(strstr(out, "  thrust_mN is 0 in every sample: the model predicts that constant exactly (R^2 undefined)\n"),
                  "%s", out);
    char row[128];
    snprintf(row, sizeof row, "  %-16s %10s %12s %12s\n", "thrust_mN", "-", "0", "0");
    ck_assert_msg(strstr(out, row), "%s", out);
    sweep_text("fit", out);
    free(out);
    free(err);
    /* and a study on it says so, with a front of one point */
    char sdir[1200];
    int rc = run_in("constant_run", "run " SMALL " --set active.max_iterations=1 --set model.cd=0 --set model.ca=0", sdir,
                    sizeof sdir, &out, &err);
    ck_assert_msg(rc == 0, "rc %d: %s", rc, err);
    ck_assert_ptr_nonnull(strstr(err, "run: iteration 1: thrust_mN is 0 in all 16 samples: the surrogate predicts that "
                                      "constant exactly\n"));
    ck_assert_ptr_nonnull(strstr(err, "| front   1 |"));
    sweep_folder(sdir);
    sweep_text("run", out);
    free(out);
    free(err);
}
END_TEST

/* Item 3: l = 1e9 reported "no memory for 1345294336 segments" (an int overflow). */
START_TEST(absurd_length) {
    static const char *const models[2] = { "tentacle", "tentacle-legacy" };
    for (int i = 0; i < 2; i++) {
        char cmd[2048], *out = NULL, *err = NULL, want[512];
        snprintf(cmd, sizeof cmd, BIN " simulate --set model.plugin=%s --set design.l=\"0.1 1e308\" --set model.t_end=1 "
                 "l=1e9 c=0.5 f=1 A=50", models[i]);
        ck_assert_int_eq(tt_run(cmd, &out, &err), 1);
        snprintf(want, sizeof want, "tentacle: simulate: the simulation failed (invalid): %s: length l = 1e+09 m in segments "
                 "of 0.025 m makes 4e+10 segments, at most 100000", models[i]);
        ck_assert_str_eq(last_line(err), want);
        free(out);
        free(err);
    }
}
END_TEST

/* Item 12: bench optimizers took -c and --set and ignored them. */
START_TEST(bench_refuses_config) {
    char *out = NULL, *err = NULL;
    ck_assert_int_eq(tt_run(BIN " bench optimizers -c /nonexistent.ini --csv /nonexistent/x.csv", &out, &err), 2);
    ck_assert_ptr_nonnull(strstr(err, "tentacle: bench optimizers: -c does not apply: the benchmark runs each optimizer at "
                                      "fixed settings on the test problems\n"));
    free(out);
    free(err);
    ck_assert_int_eq(tt_run(BIN " bench optimizers --set optimizer.population=4", &out, &err), 2);
    ck_assert_ptr_nonnull(strstr(err, "tentacle: bench optimizers: --set does not apply"));
    ck_assert_ptr_null(strstr(out, "optimizer"));
    free(out);
    free(err);
}
END_TEST

/* Item 10: nlopt settings the study's two objectives cannot meet surfaced after the DoE. */
START_TEST(optimizer_checked_first) {
    static const char *const sets[3] = { "--set optimizer.mode=epsilon", "--set optimizer.objective=5",
                                         "--set optimizer.mode=weighted --set optimizer.weights=1,2,3" };
    static const char *const want[3] = {
        "tentacle: [optimizer]: nlopt: mode = epsilon needs epsilon with 2 values (one per objective) or 1 (one per other "
        "objective), got 0",
        "tentacle: [optimizer]: nlopt: objective = 5, but the problem has 2 objectives (0 to 1)",
        "tentacle: [optimizer]: nlopt: weights has 3 values, expected one per objective (2)" };
    for (int i = 0; i < 3; i++) {
        char dir[1200], args[1024], *out = NULL, *err = NULL, p[1400];
        snprintf(args, sizeof args, "run --set study.progress=false --set optimizer.plugin=nlopt %s", sets[i]);
        ck_assert_int_eq(run_in("nlopt_shape", args, dir, sizeof dir, &out, &err), 2);
        ck_assert_str_eq(last_line(err), want[i]);
        snprintf(p, sizeof p, "%s/samples.db", dir);
        ck_assert_int_ne(access(p, F_OK), 0); /* nothing simulated */
        free(out);
        free(err);
    }
}
END_TEST

/* Item 14: at the tiny-thrust corner the mean thrust came out of the wrong size (and sign at
 * rtol 1e-8) with no word: its quadrature lies below the tolerance that governs it. */
START_TEST(quadrature_warning) {
    char *out = NULL, *err = NULL;
    ck_assert_int_eq(tt_run(BIN " simulate l=0.1 f=0.01 A=5 c=0 --set integrator.rtol=1e-8", &out, &err), 0);
    ck_assert_msg(strstr(err, "tentacle: simulate: warning: quadrature 1 of 2 (an integral the model's means come from) is "
                              "3.94e-05 over the averaging window, below its absolute tolerance 1e-06 (integrator.atol, as "
                              "atol_quadrature is 0) summed over the 67 steps (6.7e-05)") != NULL, "%s", err);
    ck_assert_ptr_null(strstr(err, "quadrature 2 of 2"));
    free(out);
    free(err);
    /* with the quadratures' own tolerance small enough, and on an ordinary design: no warning */
    ck_assert_int_eq(tt_run(BIN " simulate l=0.1 f=0.01 A=5 c=0 --set integrator.rtol=1e-8 --set integrator.atol_quadrature=1e-13",
                            &out, &err), 0);
    ck_assert_msg(strstr(err, "warning") == NULL, "%s", err);
    free(out);
    free(err);
    ck_assert_int_eq(tt_run(BIN " simulate l=0.4 c=0.4 f=0.5 A=60", &out, &err), 0);
    ck_assert_msg(strstr(err, "warning") == NULL, "%s", err);
    free(out);
    free(err);
}
END_TEST

/* Item 13: the simulations a wall-time limit stopped were not counted. The faulty model's slow
 * designs (l above 0.35) sleep, so they time out whatever the machine. */
START_TEST(timeouts_counted) {
    char dir[1200], *err = NULL;
    run_in("timeouts",
           "run --plugin-path " TN_TEST_FIXTURE_DIR "/faults --set model.plugin=fx-faulty --set sampler.levels=3 "
           "--set study.progress=false --set model.mode=slow --set model.t_end=50 --set study.sim_timeout=0.1 "
           "--set active.max_iterations=0 --set active.polish=false --set surrogate.hidden=8 --set surrogate.max_epochs=50 "
           "--set optimizer.population=16 --set optimizer.generations=10 --set active.verify=4",
           dir, sizeof dir, NULL, &err);
    char p[1400];
    snprintf(p, sizeof p, "%s/summary.json", dir);
    json_error_t je;
    json_t *s = json_load_file(p, 0, &je);
    ck_assert_msg(s != NULL, "%s", err);
    long timed = (long)json_integer_value(json_object_get(s, "timed_out"));
    ck_assert_int_eq(timed, json_integer_value(json_object_get(s, "failed")));
    ck_assert_int_ge(timed, 9);
    char want[256];
    snprintf(want, sizeof want, "run: study.sim_timeout stopped %ld simulations: a wall-time limit makes the results depend on "
             "the machine's speed and load (integrator.max_steps is a deterministic budget)\n", timed);
    ck_assert_msg(strstr(err, want) != NULL, "%s", err);
    json_decref(s);
    free(err);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("degenerate");
    TCase *tc = tcase_create("degenerate");
    tcase_set_timeout(tc, 900);
    tcase_add_test(tc, ulp_wide_ranges);
    tcase_add_test(tc, infinite_hypervolume);
    tcase_add_test(tc, all_failed);
    tcase_add_test(tc, nothing_new);
    tcase_add_test(tc, redraw_stored);
    tcase_add_test(tc, kfold_pooled);
    tcase_add_test(tc, targets_twice);
    tcase_add_test(tc, constant_output);
    tcase_add_test(tc, absurd_length);
    tcase_add_test(tc, bench_refuses_config);
    tcase_add_test(tc, optimizer_checked_first);
    tcase_add_test(tc, quadrature_warning);
    tcase_add_test(tc, timeouts_counted);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
