/* The testproblems model family: each problem's outputs at known points, and a whole study on
 * ZDT1 (the `none` waveform adds no variables). */
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
             " --set active.verify=3 --set study.progress=false --set study.threads=1 -o %s/out",
             TN_TEST_BIN, dir);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 0);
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
    tcase_add_test(tc, study_on_zdt1);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
