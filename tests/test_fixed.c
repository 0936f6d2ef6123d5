/* Fixed design variables: one value in [design] takes a variable out of the sampler's,
 * surrogate's and optimizer's box, while the store, the CSVs and study.ini still show it. */
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/runtime.h>

#include "testutil.h"

/* The one mapping, with the middle variable fixed: free <-> full, in place too. */
START_TEST(mapping) {
    static const char *const names[] = { "a", "b", "c" };
    const double lo[] = { 0, 2, 10 }, hi[] = { 1, 2, 20 };
    tn_space s = tt_space(3, 3, names, lo, hi);
    ck_assert_int_eq(tn_space_nfree(&s), 2);
    ck_assert_int_eq(tn_space_fixed(&s, 1), 1);
    ck_assert_int_eq(tn_space_fixed(&s, 2), 0);
    double u[3] = { 0.25, 0.5, -1 }, x[3];
    tn_space_from_unit(&s, u, x);
    ck_assert(x[0] == 0.25 && x[1] == 2 && x[2] == 15);
    tn_space_from_unit(&s, u, u);  /* in place */
    ck_assert(u[0] == 0.25 && u[1] == 2 && u[2] == 15);
    double v[3] = { -1, -1, -1 };
    tn_space_to_unit(&s, x, v);
    ck_assert(v[0] == 0.25 && v[1] == 0.5 && v[2] == -1);
    double z[3] = { 0.75, 12, -1 };
    tn_space_expand(&s, z, z);
    ck_assert(z[0] == 0.75 && z[1] == 2 && z[2] == 12);
    double w[2];
    tn_space_reduce(&s, z, w);
    ck_assert(w[0] == 0.75 && w[1] == 12);
}
END_TEST

static long count(sqlite3 *db, const char *sql) {
    sqlite3_stmt *st;
    ck_assert_int_eq(sqlite3_prepare_v2(db, sql, -1, &st, NULL), SQLITE_OK);
    ck_assert_int_eq(sqlite3_step(st), SQLITE_ROW);
    long n = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    return n;
}

/* ZDT1 with x4 fixed (a model's variable) and the sawtooth's f and A fixed (a waveform's). */
START_TEST(study_with_fixed_variables) {
    const char *dir = tt_tmpdir("fixed_study");
    char cmd[8192], *out = NULL, *err = NULL;
    snprintf(cmd, sizeof cmd,
             "%s run --set model.plugin=zdt1 --set design.x4=0.5 --set design.f=1 --set design.A=30"
             " --set sampler.factorial.levels=3 --set surrogate.mlp.hidden='8 8' --set surrogate.mlp.max_epochs=50"
             " --set optimizer.nsga2.population=20 --set optimizer.nsga2.generations=10 --set active.batch=5"
             " --set active.max_iterations=2 --set active.verify=3 --set study.progress=false --set study.threads=1"
             " -o %s/out",
             TN_TEST_BIN, dir);
    ck_assert_int_eq(tt_run(cmd, &out, &err), 0);
    char path[4096];
    snprintf(path, sizeof path, "%s/out/samples.db", dir);
    sqlite3 *db;
    ck_assert_int_eq(sqlite3_open_v2(path, &db, SQLITE_OPEN_READONLY, NULL), SQLITE_OK);
    /* the factorial covers the three free variables only: 3^3 designs */
    ck_assert_int_eq(count(db, "SELECT count(*) FROM samples WHERE iteration = 0"), 27);
    ck_assert_int_eq(count(db, "SELECT count(DISTINCT x1) FROM samples WHERE iteration = 0"), 3);
    /* every sample, the optimizer's and the perturbations' too, has the fixed values */
    ck_assert_int_gt(count(db, "SELECT count(*) FROM samples WHERE iteration > 0"), 0);
    ck_assert_int_eq(count(db, "SELECT count(*) FROM samples WHERE x4 != 0.5 OR f != 1 OR A != 30"), 0);
    sqlite3_close(db);
    snprintf(path, sizeof path, "%s/out/pareto.csv", dir);
    char *csv = tt_read_file(path);
    ck_assert_ptr_nonnull(csv);
    ck_assert(strncmp(csv, "x1,x2,x3,x4,f,A,", 16) == 0);
    int rows = 0;
    for (char *line = strchr(csv, '\n'); line && line[1]; line = strchr(line + 1, '\n')) {
        double v[6];
        ck_assert_int_eq(sscanf(line + 1, "%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]), 6);
        ck_assert(v[3] == 0.5 && v[4] == 1 && v[5] == 30);
        rows++;
    }
    ck_assert_int_gt(rows, 0);
    free(csv);
    snprintf(path, sizeof path, "%s/out/study.ini", dir);
    char *ini = tt_read_file(path);
    ck_assert_ptr_nonnull(strstr(ini, "\n[design]\nx1 = 0 1\nx2 = 0 1\nx3 = 0 1\nx4 = 0.5\nf = 1\nA = 30\n"));
    free(ini);
    free(out);
    free(err);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("fixed");
    TCase *tc = tcase_create("fixed");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, mapping);
    tcase_add_test(tc, study_with_fixed_variables);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
