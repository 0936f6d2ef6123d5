#define _POSIX_C_SOURCE 200809L
/* The testproblems model family: each problem's outputs at known points, the family as
 * optimizer problems through tn_model_problem (values, central-difference gradients against
 * the analytic ones, evaluation counts, refusals), and a whole study on ZDT1 (the `none`
 * waveform adds no variables). */
#include <math.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <tentacle/host/model_problem.h>
#include <tentacle/host/registry.h>

#include "testutil.h"

/* `tentacle simulate --json` of a model with the none waveform; the output text. */
static char *simulate(const char *model, const char *design) {
    char cmd[4096], *out = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd, "%s simulate --set model.plugin=%s --set waveform.plugin=none %s --json", TN_TEST_BIN,
             model, design);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 0);
    free(err);
    return out;
}

START_TEST(outputs_at_known_points) {
    char *o = simulate("zdt1", "x1=0.25 x2=0 x3=0 x4=0");  /* on the front: f2 = 1 - sqrt(f1) */
    ck_assert_ptr_nonnull(strstr(o, "\"f1\": 0.25,\n  \"f2\": 0.5,\n"));
    free(o);
    o = simulate("zdt1", "x1=0.25 x2=1 x3=1 x4=1");  /* g = 10: f2 = 10 (1 - sqrt(0.025)) */
    ck_assert_ptr_nonnull(strstr(o, "\"f2\": 8.41886117,\n"));
    free(o);
    o = simulate("dtlz2-2", "x1=0 x2=0.5 x3=0.5 x4=1");  /* g = 0.25: (1.25, 0) */
    ck_assert_ptr_nonnull(strstr(o, "\"f1\": 1.25,\n  \"f2\": 0.0,\n"));
    free(o);
    o = simulate("dtlz2-3", "x1=0.5 x2=0.5 x3=0.5 x4=0.5");  /* on the sphere: (1/2, 1/2, 1/sqrt 2) */
    ck_assert_ptr_nonnull(strstr(o, "\"f1\": 0.5,\n  \"f2\": 0.5,\n  \"f3\": 0.7071067812,\n"));
    free(o);
    o = simulate("branin-currin", "x1=0.5 x2=0.5");
    ck_assert_ptr_nonnull(strstr(o, "\"f1\": 24.12996441,\n  \"f2\": 7.405123913,\n"));
    ck_assert_ptr_nonnull(strstr(o, "\"design\": {\n    \"x1\": 0.5,\n    \"x2\": 0.5\n  },"));
    free(o);
}
END_TEST

START_TEST(model_problems) {
    tn_context *ctx = tn_context_new(1);
    tn_registry *reg = tn_registry_new();
    ck_assert_int_ge(tn_registry_scan(reg, ctx, TN_TEST_PLUGIN_DIR), 1);
    static const struct { const char *name; int dim, nobj; } shapes[] = {
        { "zdt1", 4, 2 }, { "zdt2", 4, 2 }, { "zdt3", 4, 2 }, { "dtlz2-2", 4, 2 },
        { "dtlz2-3", 4, 3 }, { "branin-currin", 2, 2 }, { "zdt1-n12", 12, 2 },
        { "zdt2-n12", 12, 2 }, { "zdt3-n12", 12, 2 }, { "dtlz2-3-n12", 12, 3 },
    };
    tn_model_problem *mp = NULL;
    for (size_t t = 0; t < sizeof shapes / sizeof shapes[0]; t++) {
        ck_assert_msg(tn_model_problem_new(ctx, reg, shapes[t].name, NULL, NULL, 0, &mp) == 0, "%s: %s",
                      shapes[t].name, tn_errmsg(ctx));
        tn_problem *p = tn_model_problem_get(mp);
        ck_assert_int_eq(p->dim, shapes[t].dim);
        ck_assert_int_eq(p->nobj, shapes[t].nobj);
        ck_assert(p->lo[0] == 0.0 && p->hi[p->dim - 1] == 1.0 && !p->has_grad && !p->ref);
        tn_model_problem_free(mp);
    }
    /* ZDT1 with 12 variables: g = 10 at x2..x12 = 1, f2 = 10 (1 - sqrt(0.025)); ZDT2 and
     * ZDT3 on their fronts (g = 1); DTLZ2 on the sphere */
    double x[2 * 12], f[2 * 3];
    for (int i = 0; i < 12; i++) x[i] = i == 0 ? 0.25 : 1.0;
    for (int i = 0; i < 12; i++) x[12 + i] = i == 0 ? 0.25 : 0.0;
    ck_assert_int_eq(tn_model_problem_new(ctx, reg, "zdt1-n12", NULL, NULL, 0, &mp), 0);
    tn_problem *p = tn_model_problem_get(mp);
    ck_assert_int_eq(p->eval(p->user, 2, x, f, NULL), 0);
    ck_assert(f[0] == 0.25 && f[1] == 10.0 * (1.0 - sqrt(0.025)) && f[2] == 0.25 && f[3] == 0.5);
    ck_assert_int_eq(tn_model_problem_evals(mp), 2);
    tn_model_problem_free(mp);
    double z[4] = { 0.5, 0, 0, 0 };
    ck_assert_int_eq(tn_model_problem_new(ctx, reg, "zdt2", NULL, NULL, 0, &mp), 0);
    p = tn_model_problem_get(mp);
    ck_assert_int_eq(p->eval(p->user, 1, z, f, NULL), 0);
    ck_assert(f[0] == 0.5 && f[1] == 0.75);
    tn_model_problem_free(mp);
    ck_assert_int_eq(tn_model_problem_new(ctx, reg, "zdt3", NULL, NULL, 0, &mp), 0);
    p = tn_model_problem_get(mp);
    z[0] = 0.05; /* sin(pi / 2) = 1: f2 = 1 - sqrt(0.05) - 0.05 */
    ck_assert_int_eq(p->eval(p->user, 1, z, f, NULL), 0);
    tt_assert_close(f[1], 0.95 - sqrt(0.05), 1e-15);
    tn_model_problem_free(mp);
    ck_assert_int_eq(tn_model_problem_new(ctx, reg, "dtlz2-3-n12", NULL, NULL, 0, &mp), 0);
    p = tn_model_problem_get(mp);
    double y[12];
    for (int i = 0; i < 12; i++) y[i] = 0.5;
    y[0] = 1.0 / 3.0; /* f3 = sin(pi / 6) */
    ck_assert_int_eq(p->eval(p->user, 1, y, f, NULL), 0);
    tt_assert_close(f[0] * f[0] + f[1] * f[1] + f[2] * f[2], 1.0, 1e-15);
    tt_assert_close(f[2], 0.5, 1e-15);
    tn_model_problem_free(mp);

    /* central differences against ZDT1's analytic gradient (n = 4); one-sided at x4 = 0,
     * where f2 is linear in x4; 1 + 2 x 4 evaluations */
    ck_assert_int_eq(tn_model_problem_new(ctx, reg, "zdt1", NULL, NULL, 1, &mp), 0);
    p = tn_model_problem_get(mp);
    ck_assert_int_eq(p->has_grad, 1);
    double u[4] = { 0.37, 0.2, 0.9, 0.0 }, g[2 * 4];
    ck_assert_int_eq(p->eval(p->user, 1, u, f, g), 0);
    ck_assert_int_eq(tn_model_problem_evals(mp), 9);
    double gg = 1.0 + 3.0 * (0.2 + 0.9);
    double want[8] = { 1, 0, 0, 0, -0.5 * sqrt(gg / 0.37), 0, 0, 0 };
    for (int i = 1; i < 4; i++) want[4 + i] = 3.0 * (1.0 - 0.5 * sqrt(0.37 / gg));
    for (int i = 0; i < 8; i++)
        ck_assert_msg(fabs(g[i] - want[i]) < 1e-7, "d f%d / d x%d = %.12g, analytic %.12g",
                      i / 4 + 1, i % 4 + 1, g[i], want[i]);
    tn_model_problem_free(mp);

    /* refusals: no such model; a model with an ODE */
    ck_assert_int_eq(tn_model_problem_new(ctx, reg, "zdt9", NULL, NULL, 0, &mp), TN_ERR_PLUGIN);
    ck_assert_str_eq(tn_errmsg(ctx), "model plugin 'zdt9' not found");
    ck_assert_ptr_null(mp);
    const char *kv[] = { "n", "3", NULL };
    ck_assert_int_eq(tn_model_problem_new(ctx, reg, "zdt1", kv, NULL, 0, &mp), TN_ERR_INVALID);
    ck_assert_ptr_null(mp);
    /* a model with an ODE (y' = -k y, q' = y): refused without an integrator, solved with one;
     * its maximised output final_value is negated */
    ck_assert_int_ge(tn_registry_scan(reg, ctx, TN_TEST_FIXTURE_DIR "/models"), 1);
    double kd[2] = { 1.0, 2.0 };
    ck_assert_int_eq(tn_model_problem_new(ctx, reg, "fx-decay", NULL, NULL, 0, &mp), 0);
    p = tn_model_problem_get(mp);
    ck_assert_int_eq(p->eval(p->user, 1, kd, f, NULL), TN_ERR_UNSUPPORTED);
    ck_assert_str_eq(tn_errmsg(ctx), "model 'fx-decay' has an ODE (dy0/dt = -2 at t = 0): without an "
                                     "integrator only ODE-free models are evaluated");
    ck_assert_int_eq(tn_model_problem_evals(mp), 0);
    tn_model_problem_free(mp);
    ck_assert_int_eq(tn_model_problem_new(ctx, reg, "fx-decay", NULL, "cvode-bdf", 0, &mp), 0);
    p = tn_model_problem_get(mp);
    ck_assert_msg(p->eval(p->user, 1, kd, f, NULL) == 0, "%s", tn_errmsg(ctx));
    tt_assert_rel(f[0], -2.0 * exp(-2.0), 1e-3); /* cvode-bdf at its default tolerances */
    tt_assert_rel(f[1], 2.0 * (1.0 - exp(-2.0)), 1e-3);
    ck_assert(f[0] != -2.0 * exp(-2.0) && f[0] != -2.0); /* integrated, not the initial state */
    tn_model_problem_free(mp);
    /* the test problems through the integrator give the shortcut's values */
    ck_assert_int_eq(tn_model_problem_new(ctx, reg, "zdt1-n12", NULL, "cvode-bdf", 0, &mp), 0);
    p = tn_model_problem_get(mp);
    ck_assert_msg(p->eval(p->user, 1, x, f, NULL) == 0, "%s", tn_errmsg(ctx));
    ck_assert(f[0] == 0.25 && f[1] == 10.0 * (1.0 - sqrt(0.025)));
    tn_model_problem_free(mp);
    ck_assert_int_eq(tn_model_problem_new(ctx, reg, "zdt1", NULL, "no-such", 0, &mp), TN_ERR_PLUGIN);
    ck_assert_str_eq(tn_errmsg(ctx), "integrator plugin 'no-such' not found");
    tn_registry_free(reg);
    tn_context_free(ctx);
}
END_TEST

static long count(sqlite3 *db, const char *sql) {
    sqlite3_stmt *s;
    ck_assert_int_eq(sqlite3_prepare_v2(db, sql, -1, &s, NULL), SQLITE_OK);
    ck_assert_int_eq(sqlite3_step(s), SQLITE_ROW);
    long n = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
    return n;
}

START_TEST(study_on_zdt1) {
    const char *dir = tt_tmpdir("tp_zdt1");
    char cmd[8192], *out = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd,
             "%s run --set model.plugin=zdt1 --set waveform.plugin=none --set sampler.factorial.levels=3"
             " --set surrogate.mlp.hidden='8 8' --set surrogate.mlp.max_epochs=50 --set optimizer.nsga2.population=20"
             " --set optimizer.nsga2.generations=10 --set active.batch=5 --set active.max_iterations=1"
             " --set active.verify=3 --set active.hv_reference='1.1 1.1' --set active.hv_scale=1"
             " --set study.progress=false --set study.threads=1 -o %s/out",
             TN_TEST_BIN, dir);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 0);
    free(out);
    free(err);
    /* report and plot follow the problem's own names and units: two minimised objectives */
    snprintf(cmd, sizeof cmd, "%s report %s/out", TN_TEST_BIN, dir);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 0);
    ck_assert_msg(strstr(out, "\n  best  x1 [-]  x2 [-]  x3 [-]  x4 [-]  f1 [-]  f2 [-]\n  f1  ") != NULL, "%s", out);
    ck_assert_msg(strstr(out, "\n  f2  ") != NULL && strstr(out, "final hypervolume: ") != NULL, "%s", out);
    ck_assert_msg(strstr(out, " [-]\nstop reason") != NULL || strstr(out, "[-]\n") != NULL, "%s", out);
    ck_assert_msg(!strstr(out, "mW") && !strstr(out, "thrust"), "%s", out);
    free(out);
    free(err);
    snprintf(cmd, sizeof cmd, "%s plot %s/out", TN_TEST_BIN, dir);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 0);
    static const char *const figs[] = { "fig4.png", "fig5.png", "fig6.svg", "fig7.png" };
    for (int i = 0; i < 4; i++) {
        char p[4200];
        snprintf(p, sizeof p, "%s/out/figures/%s", dir, figs[i]);
        ck_assert_msg(access(p, R_OK) == 0, "missing %s", p);
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/out/samples.db", dir);
    sqlite3 *db;
    ck_assert_int_eq(sqlite3_open_v2(path, &db, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
    ck_assert_int_eq(count(db, "SELECT count(*) FROM samples WHERE iteration = 0"), 81);  /* 3^4 */
    ck_assert_int_eq(count(db, "SELECT count(*) FROM samples WHERE status != 0"), 0);
    /* ZDT1's first objective is its first variable, in every stored row */
    ck_assert_int_eq(count(db, "SELECT count(*) FROM samples WHERE f1 != x1"), 0);
    ck_assert_int_eq(count(db, "SELECT count(*) FROM samples WHERE x1 = 0 AND x2 = 0 AND x3 = 0 AND x4 = 0 AND f2 = 1"), 1);
    sqlite3_close(db);
    snprintf(path, sizeof path, "%s/out/study.ini", dir);
    char *ini = tt_read_file(path);
    ck_assert_ptr_nonnull(strstr(ini, "\n[model]\nplugin = zdt1\n\n[waveform]\nplugin = none\n\n[integrator]\n"));
    ck_assert_ptr_nonnull(strstr(ini, "\n[design]\nx1 = 0 1\nx2 = 0 1\nx3 = 0 1\nx4 = 0 1\n"));
    free(ini);
    free(out);
    free(err);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("testproblems");
    TCase *tc = tcase_create("testproblems");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, outputs_at_known_points);
    tcase_add_test(tc, model_problems);
    tcase_add_test(tc, study_on_zdt1);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
