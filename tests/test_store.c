/* The sample store: round trip, lookup, failures kept with their reason and out of fits, the
 * CSV export, and the refusal of a foreign, corrupt or other configuration's store. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sqlite3.h>

#include <tentacle/host/runtime.h>
#include <tentacle/host/store.h>

#include "testutil.h"

static const tn_output_desc outs[] = { { "thrust_mN", "mN", 1 }, { "velocity_cms", "cm/s", 1 }, { "power_mW", "mW", 0 } };

static tn_runtime *open_rt(tn_context *ctx, const char *set) {
    const char *paths[] = { TN_TEST_PLUGIN_DIR };
    const char *sets[] = { set };
    tn_runtime_args a = { NULL, sets, set ? 1 : 0, paths, 1 };
    tn_runtime *rt = NULL;
    ck_assert_msg(tn_runtime_open(ctx, &a, &rt) == 0, "%s", tn_errmsg(ctx));
    return rt;
}

static tn_sim_result ok_result(double t, double v) {
    tn_sim_result r;
    memset(&r, 0, sizeof r);
    r.n_outputs = 3;
    r.outputs[0] = t;
    r.outputs[1] = v;
    r.outputs[2] = t * v / 100;
    r.steps = 10;
    r.rhs_evals = 20;
    r.wall_s = 0.5;
    return r;
}

START_TEST(round_trip) {
    tn_context *ctx = tn_context_new(1);
    tn_runtime *rt = open_rt(ctx, NULL);
    const char *dir = tt_tmpdir("store_rt");
    tn_store *st;
    ck_assert_int_eq(tn_store_open(ctx, dir, TN_STORE_CREATE, rt, outs, 3, &st), 0);
    double x1[4] = { 0.4, 0.4, 0.5, 60 }, x2[4] = { 0.1, 1.0 / 3.0, 3, 135 }, x3[4] = { 0.6, 0, 0.01, 5 };
    tn_sim_result r1 = ok_result(12.5, 3.25), r2 = ok_result(-1, 0.1 + 0.2), r3;
    memset(&r3, 0, sizeof r3);
    r3.status = TN_ERR_SOLVER;
    r3.n_outputs = 3;
    r3.outputs[0] = r3.outputs[1] = r3.outputs[2] = NAN;
    snprintf(r3.message, sizeof r3.message, "CVODE: CV_TOO_MUCH_WORK at t = 12.5, \"quoted\"");
    ck_assert_int_eq(tn_store_put(st, ctx, x1, &r1, 0, NULL), 0);
    ck_assert_int_eq(tn_store_put(st, ctx, x2, &r2, 1, NULL), 0);
    ck_assert_int_eq(tn_store_put(st, ctx, x3, &r3, 0, NULL), 0);
    tn_sim_result got;
    ck_assert_int_eq(tn_store_lookup(st, x2, &got), 1);
    ck_assert(got.outputs[1] == 0.1 + 0.2);
    ck_assert_int_eq(tn_store_lookup(st, x3, &got), 1);
    ck_assert_int_eq(got.status, TN_ERR_SOLVER);
    ck_assert_str_eq(got.message, r3.message);
    ck_assert(isnan(got.outputs[0]));
    double x4[4] = { 0.4, 0.4, 0.5, 60.000000000000007 };
    ck_assert_int_eq(tn_store_lookup(st, x4, &got), 0);
    tn_samples s;
    ck_assert_int_eq(tn_store_read(st, ctx, &s), 0);
    ck_assert_int_eq(s.n, 3);
    ck_assert_int_eq(s.dim, 4);
    ck_assert_str_eq(s.names[3], "A");
    ck_assert_str_eq(s.outnames[1], "velocity_cms");
    double *ox, *oy;
    int k = tn_samples_ok(&s, &ox, &oy);
    ck_assert_int_eq(k, 2);  /* the failure is kept out of every fit */
    free(ox);
    free(oy);
    tn_samples_free(&s);
    char csv[2048];
    snprintf(csv, sizeof csv, "%s/samples.csv", dir);
    ck_assert_int_eq(tn_store_export_csv(st, ctx, csv), 0);
    char *text = tt_read_file(csv);
    ck_assert_ptr_nonnull(strstr(text, "id,l,c,f,A,thrust_mN,velocity_cms,power_mW,status,message,steps,rhs_evals,wall_s,iteration\n"));
    ck_assert_ptr_nonnull(strstr(text, ",nan,nan,nan,solver,\"CVODE: CV_TOO_MUCH_WORK at t = 12.5, \"\"quoted\"\"\","));
    ck_assert_ptr_nonnull(strstr(text, "\n3,0.10000000000000001,0.33333333333333331,3,135,-1,0.30000000000000004,"));
    free(text);
    tn_store_close(st);
    /* The same configuration opens again and sees the rows. */
    ck_assert_int_eq(tn_store_open(ctx, dir, TN_STORE_RESUME, rt, outs, 3, &st), 0);
    ck_assert_int_eq(tn_store_lookup(st, x1, &got), 1);
    tn_store_close(st);
    tn_runtime_free(rt);
    tn_context_free(ctx);
}
END_TEST

START_TEST(refuses_other_configuration) {
    tn_context *ctx = tn_context_new(1);
    tn_runtime *rt = open_rt(ctx, NULL), *rt2 = open_rt(ctx, "integrator.rtol=1e-7");
    const char *dir = tt_tmpdir("store_other");
    tn_store *st;
    ck_assert_int_eq(tn_store_open(ctx, dir, TN_STORE_CREATE, rt, outs, 3, &st), 0);
    tn_store_close(st);
    ck_assert_int_eq(tn_store_open(ctx, dir, TN_STORE_CREATE, rt2, outs, 3, &st), TN_ERR_STORE);
    ck_assert_ptr_nonnull(strstr(tn_errmsg(ctx), "/samples.db holds samples of another configuration"));
    ck_assert_ptr_null(st);
    /* [study] threads does not change a simulation: the same store. */
    tn_runtime *rt3 = open_rt(ctx, "study.threads=1");
    ck_assert_int_eq(tn_store_open(ctx, dir, TN_STORE_RESUME, rt3, outs, 3, &st), 0);
    tn_store_close(st);
    tn_runtime_free(rt);
    tn_runtime_free(rt2);
    tn_runtime_free(rt3);
    tn_context_free(ctx);
}
END_TEST

START_TEST(refuses_corrupt_and_foreign) {
    tn_context *ctx = tn_context_new(1);
    tn_runtime *rt = open_rt(ctx, NULL);
    const char *dir = tt_tmpdir("store_corrupt");
    char path[2048];
    snprintf(path, sizeof path, "%s/samples.db", dir);
    tt_write_file(path, "this is not a database, just some text that is long enough to look like a header....");
    tn_store *st;
    ck_assert_int_eq(tn_store_open(ctx, dir, TN_STORE_RESUME, rt, outs, 3, &st), TN_ERR_STORE);
    ck_assert_ptr_nonnull(strstr(tn_errmsg(ctx), "samples.db: not a tentacle store (file is not a database)"));
    char *text = tt_read_file(path);
    ck_assert_ptr_nonnull(strstr(text, "this is not a database"));  /* left untouched */
    free(text);
    remove(path);
    sqlite3 *db;
    sqlite3_open(path, &db);
    sqlite3_exec(db, "CREATE TABLE other(a); INSERT INTO other VALUES (1);", NULL, NULL, NULL);
    sqlite3_close(db);
    ck_assert_int_eq(tn_store_open(ctx, dir, TN_STORE_CREATE, rt, outs, 3, &st), TN_ERR_STORE);
    ck_assert_ptr_nonnull(strstr(tn_errmsg(ctx), "samples.db: not a tentacle store (no such table: meta)"));
    ck_assert_int_eq(tn_store_open(ctx, "/nonexistent/dir", TN_STORE_READ, NULL, NULL, 0, &st), TN_ERR_IO);
    ck_assert_ptr_nonnull(strstr(tn_errmsg(ctx), "/nonexistent/dir/samples.db: no such store"));
    tn_runtime_free(rt);
    tn_context_free(ctx);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("store");
    TCase *tc = tcase_create("store");
    tcase_add_test(tc, round_trip);
    tcase_add_test(tc, refuses_other_configuration);
    tcase_add_test(tc, refuses_corrupt_and_foreign);
    suite_add_tcase(s, tc);
    return s;
}

TT_MAIN(suite)
