/* Studies with [active] strategy = ehvi on Branin-Currin (no ODE, so a study takes seconds): the
 * batches are the same bits on 1 and 2 threads, a study killed (SIGKILL) after its second
 * iteration and resumed ends with the files of an uninterrupted one, [active] budget stops at
 * exactly that many simulations (the last batch cut), and a surrogate without variances is
 * refused with exit status 2 before anything is written. [active] exploit: a batch's first
 * designs are those a batch made of the surrogate's spread front alone holds (the same fit),
 * for ehvi and for perturb, and the rest are the acquisition's own. */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <sqlite3.h>

#include "testutil.h"

#define BC "--set model.plugin=branin-currin --set waveform.plugin=none --set sampler.plugin=lhs " \
           "--set sampler.lhs.count=8 --set surrogate.plugin=gp --set optimizer.plugin=nsga2 " \
           "--set optimizer.nsga2.population=24 --set optimizer.nsga2.generations=20 " \
           "--set active.strategy=ehvi --set active.batch=4 --set active.max_iterations=100 " \
           "--set active.patience=100 --set active.verify=2 --set active.polish=false " \
           "--set active.hv_reference='18 6' --set active.hv_scale=1 --set active.acq_candidates=256 " \
           "--set study.progress=false"

/* The paper's model, short: 2 s simulated, a Sobol start of 12, batches of 4 on the gp. */
#define TENT "--set sampler.plugin=sobol --set sampler.sobol.count=12 --set model.t_end=2 " \
             "--set surrogate.plugin=gp --set optimizer.plugin=nsga2 --set optimizer.nsga2.population=24 " \
             "--set optimizer.nsga2.generations=20 --set active.strategy=ehvi --set active.batch=4 " \
             "--set active.max_iterations=100 --set active.patience=100 --set active.verify=2 " \
             "--set active.polish=false --set active.acq_candidates=256 --set study.progress=false"
#define BC_OUTS "hex(f1), hex(f2)"
#define TENT_OUTS "hex(thrust_mN), hex(velocity_cms)"

/* A study with the base options (BC or TENT) and extra ones, to the end. */
static void run_base(const char *base, const char *dir, const char *extra) {
    char cmd[4096], *err = NULL;
    snprintf(cmd, sizeof cmd, "%s run %s %s -o %s", TN_TEST_BIN, base, extra, dir);
    int rc = tt_run(cmd, NULL, &err);
    ck_assert_msg(rc == 0, "%s: %d: %s", cmd, rc, err);
    free(err);
}

static void run_bc(const char *dir, const char *extra) { run_base(BC, dir, extra); }

/* The sorted dump of the samples' values (the designs' bits, outputs, status, iteration). */
static char *db_dump(const char *dir, const char *outs) {
    char cmd[4096], *out = NULL;
    snprintf(cmd, sizeof cmd, "sqlite3 %s/samples.db \"select iteration, hex(x), %s, status from samples "
             "order by iteration, hex(x)\"", dir, outs);
    ck_assert_int_eq(tt_run(cmd, &out, NULL), 0);
    ck_assert_ptr_nonnull(out);
    return out;
}

/* A file of the folder without its wall-time column (col from the end, 1 = last; 0: whole). */
static char *file_without(const char *dir, const char *name, int col_from_end) {
    char path[2048];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    char *t = tt_read_file(path);
    ck_assert_msg(t != NULL, "no %s", path);
    if (!col_from_end) return t;
    char *out = malloc(strlen(t) + 1), *o = out;
    for (char *line = t; *line;) {
        char *end = strchr(line, '\n');
        size_t len = end ? (size_t)(end - line) : strlen(line);
        char *commas[64] = { NULL };
        int nc = 0;
        for (char *p = line; p < line + len && nc < 64; p++)
            if (*p == ',') commas[nc++] = p;
        if (nc >= col_from_end) {
            char *from = commas[nc - col_from_end];
            char *to = col_from_end > 1 ? commas[nc - col_from_end + 1] : line + len;
            memcpy(o, line, (size_t)(from - line));
            o += from - line;
            memcpy(o, to, (size_t)(line + len - to));
            o += line + len - to;
        }
        *o++ = '\n';
        line += len + (end ? 1 : 0);
    }
    *o = 0;
    free(t);
    return out;
}

static void same_results_of(const char *a, const char *b, const char *what, const char *outs) {
    const char *names[] = { "samples.csv", "history.csv", "pareto.csv", "sweeps.csv" };
    const int wall[] = { 2, 2, 0, 0 };
    for (int i = 0; i < 4; i++) {
        char *x = file_without(a, names[i], wall[i]), *y = file_without(b, names[i], wall[i]);
        ck_assert_msg(strcmp(x, y) == 0, "%s differs %s", names[i], what);
        free(x);
        free(y);
    }
    char *x = db_dump(a, outs), *y = db_dump(b, outs);
    ck_assert_msg(strcmp(x, y) == 0, "samples.db differs %s", what);
    free(x);
    free(y);
}

static void same_results(const char *a, const char *b, const char *what) { same_results_of(a, b, what, BC_OUTS); }

START_TEST(threads_same_bits) {
    char a[1024], b[1024];
    snprintf(a, sizeof a, "%s", tt_tmpdir("acq_threads1"));
    snprintf(b, sizeof b, "%s", tt_tmpdir("acq_threads2"));
    run_bc(a, "--set active.budget=24 --set study.threads=1");
    run_bc(b, "--set active.budget=24 --set study.threads=2");
    same_results(a, b, "between 1 and 2 threads");
    /* the batches are the acquisition's: 4 designs in each of iterations 1 to 4 */
    ck_assert_int_eq(tt_db_long(a, "select count(*) from samples where iteration between 1 and 4"), 16);
}
END_TEST

START_TEST(budget_exact) {
    char d[1024];
    snprintf(d, sizeof d, "%s", tt_tmpdir("acq_budget"));
    /* 8 + 4 + 4 + 4 + 3 = 23: the fourth batch is cut to 3 */
    run_bc(d, "--set active.budget=23");
    ck_assert_int_eq(tt_db_long(d, "select count(*) from samples where iteration < (select max(iteration) from samples)"), 23);
    ck_assert_int_eq(tt_db_long(d, "select count(*) from samples where iteration = 4"), 3);
    ck_assert_int_eq(tt_db_long(d, "select count(*) from samples where iteration = 5"), 0);
    /* the end: 2 verified front designs (iteration 6), fewer if the store held them */
    ck_assert_int_le(tt_db_long(d, "select count(*) from samples where iteration = 6"), 2);
    char path[2048];
    snprintf(path, sizeof path, "%s/summary.json", d);
    char *s = tt_read_file(path);
    ck_assert_ptr_nonnull(s);
    ck_assert_ptr_nonnull(strstr(s, "\"stop_reason\": \"budget (23 simulations) reached: 23 designs simulated\""));
    free(s);
}
END_TEST

/* Runs the study (base options BC or TENT, whose outputs outs) with extra options to the end in
 * one folder and, in another, kills it as it reports its second iteration and resumes it: the
 * same results. ref is the first folder. */
static void kill_and_resume_of(const char *base, const char *outs, const char *extra, char *ref, size_t refsize) {
    char dir[1024], cmd[4096], opts[1024];
    snprintf(ref, refsize, "%s", tt_tmpdir("acq_ref"));
    snprintf(dir, sizeof dir, "%s", tt_tmpdir("acq_kill"));
    snprintf(opts, sizeof opts, "--set active.budget=40 %s", extra);
    run_base(base, ref, opts);
    /* killed as soon as it reports its second iteration (no timing: on the line itself) */
    snprintf(cmd, sizeof cmd, "%s run %s %s -o %s", TN_TEST_BIN, base, opts, dir);
    ck_assert_msg(tt_run_kill_at(cmd, "iter   2 "), "the study was not killed");
    /* it had not finished: no summary, fewer than the budget's designs */
    char path[2048];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    ck_assert_int_ne(access(path, F_OK), 0);
    ck_assert_int_lt(tt_db_long(dir, "select count(*) from samples"), 40);
    snprintf(cmd, sizeof cmd, "%s --resume", opts);
    run_base(base, dir, cmd);
    same_results_of(ref, dir, "after a kill and --resume", outs);
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *a = file_without(ref, "summary.json", 0), *b = tt_read_file(path);
    /* summary.json differs only in wall_s */
    char *wa = strstr(a, "\"wall_s\""), *wb = strstr(b, "\"wall_s\"");
    ck_assert(wa && wb);
    *wa = *wb = 0;
    ck_assert_str_eq(a, b);
    free(a);
    free(b);
}

static void kill_and_resume(const char *extra, char *ref, size_t refsize) {
    kill_and_resume_of(BC, BC_OUTS, extra, ref, refsize);
}

START_TEST(resume_after_kill) {
    char ref[1024];
    kill_and_resume("", ref, sizeof ref);
}
END_TEST

/* The gp's warm start (hyperparameters from the last fit, reloaded from the store on --resume):
 * killed and resumed it ends as uninterrupted, and it is really on (another front than cold). */
START_TEST(resume_after_kill_warm_start) {
    char warm[1024], cold[1024];
    kill_and_resume("--set surrogate.warm_start=true", warm, sizeof warm);
    snprintf(cold, sizeof cold, "%s", tt_tmpdir("acq_cold"));
    run_bc(cold, "--set active.budget=40");
    char *a = file_without(cold, "pareto.csv", 0), *b = file_without(warm, "pareto.csv", 0);
    ck_assert_msg(strcmp(a, b) != 0, "warm_start gave the cold study's front");
    free(a);
    free(b);
}
END_TEST

/* [active] features = true on the paper's model (short): the gp's model file carries the
 * model's features (and warm_start reloads it from the store); killed and resumed the study ends
 * as uninterrupted, and the features change the study (another front than without). */
START_TEST(resume_after_kill_features) {
    char feat[1024], plain[1024];
    kill_and_resume_of(TENT, TENT_OUTS, "--set active.features=true --set surrogate.warm_start=true", feat, sizeof feat);
    char path[2048];
    snprintf(path, sizeof path, "%s/surrogate.model", feat);
    char *m = tt_read_file(path);
    ck_assert_msg(m && strstr(m, "\nfeatures tentacle 2\nnout 2\n"), "%s: no features line", path);
    free(m);
    snprintf(plain, sizeof plain, "%s", tt_tmpdir("acq_plain"));
    run_base(TENT, plain, "--set active.budget=40 --set surrogate.warm_start=true");
    char *a = file_without(plain, "pareto.csv", 0), *b = file_without(feat, "pareto.csv", 0);
    ck_assert_msg(strcmp(a, b) != 0, "features gave the plain study's front");
    free(a);
    free(b);
}
END_TEST

START_TEST(refuses_mlp) {
    char d[1024], cmd[4096], *err = NULL;
    snprintf(d, sizeof d, "%s/never", tt_tmpdir("acq_mlp"));
    snprintf(cmd, sizeof cmd, "%s run " BC " --set surrogate.plugin=mlp -o %s", TN_TEST_BIN, d);
    ck_assert_int_eq(tt_run(cmd, NULL, &err), 2);
    ck_assert_ptr_nonnull(err);
    ck_assert_msg(strstr(err, "--set #9: [active] strategy = ehvi: the surrogate mlp predicts no variances, which the "
                              "acquisition needs (expected a surrogate that does, such as [surrogate] plugin = gp)"),
                  "%s", err);
    free(err);
    struct stat st;
    ck_assert_int_ne(stat(d, &st), 0);  /* nothing written */
}
END_TEST

/* Iteration it's designs (hex of x, sorted, one per line). */
static char *iteration_designs(const char *dir, int it) {
    char cmd[4096], *out = NULL;
    snprintf(cmd, sizeof cmd, "sqlite3 %s/samples.db \"select hex(x) from samples where iteration = %d order by hex(x)\"", dir,
             it);
    ck_assert_int_eq(tt_run(cmd, &out, NULL), 0);
    ck_assert_ptr_nonnull(out);
    return out;
}

static int lines_in(const char *text) {
    int n = 0;
    for (const char *p = text; *p; p++) n += *p == '\n';
    return n;
}

/* Every line of sub is a line of text. */
static int lines_within(const char *sub, const char *text) {
    for (const char *p = sub; *p;) {
        const char *e = strchr(p, '\n');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        int found = 0;
        for (const char *q = text; *q && !found;) {
            const char *f = strchr(q, '\n');
            size_t l2 = f ? (size_t)(f - q) : strlen(q);
            found = l2 == len && !memcmp(p, q, len);
            q += l2 + (f ? 1 : 0);
        }
        if (!found) return 0;
        p += len + (e ? 1 : 0);
    }
    return 1;
}

/* The first batch after the design of experiments is fitted on the same 8 samples in every run
 * below, so its surrogate front is the same: exploit = 2 of a batch of 2 is that front's two
 * ends; a batch of 4 with exploit = 2 holds them and two designs of the acquisition's (not the
 * ends of exploit = 4's spread of 4, which holds the ends too); perturb's batch with exploit = 2
 * holds them as well. */
START_TEST(exploit_takes_the_front) {
    char a[1024], b[1024], c[1024], p[1024];
    snprintf(a, sizeof a, "%s", tt_tmpdir("exploit_a"));
    snprintf(b, sizeof b, "%s", tt_tmpdir("exploit_b"));
    snprintf(c, sizeof c, "%s", tt_tmpdir("exploit_c"));
    snprintf(p, sizeof p, "%s", tt_tmpdir("exploit_p"));
    run_bc(a, "--set active.exploit=2 --set active.budget=12");
    run_bc(b, "--set active.exploit=2 --set active.batch=2 --set active.budget=10");
    run_bc(c, "--set active.exploit=4 --set active.budget=12");
    run_bc(p, "--set active.strategy=perturb --set active.exploit=2 --set active.budget=12");
    char *da = iteration_designs(a, 1), *db = iteration_designs(b, 1), *dc = iteration_designs(c, 1),
         *dp = iteration_designs(p, 1);
    ck_assert_int_eq(lines_in(db), 2);
    ck_assert_int_eq(lines_in(da), 4);
    ck_assert_int_eq(lines_in(dc), 4);
    ck_assert_int_eq(lines_in(dp), 4);
    ck_assert_msg(lines_within(db, da), "exploit = 2 of 4 lacks the front's ends:\n%s\nnot all in\n%s", db, da);
    ck_assert_msg(lines_within(db, dc), "the spread of 4 lacks the front's ends:\n%s\nnot all in\n%s", db, dc);
    ck_assert_msg(lines_within(db, dp), "perturb with exploit = 2 lacks the front's ends:\n%s\nnot all in\n%s", db, dp);
    ck_assert_msg(!lines_within(da, dc), "exploit = 2 of 4 is the spread of 4: the acquisition chose nothing");
    free(da);
    free(db);
    free(dc);
    free(dp);
}
END_TEST

static Suite *suite(void) {
    Suite *s = suite_create("study_acq");
    TCase *t = tcase_create("study_acq");
    tcase_set_timeout(t, 600);
    tcase_add_test(t, threads_same_bits);
    tcase_add_test(t, budget_exact);
    tcase_add_test(t, resume_after_kill);
    tcase_add_test(t, resume_after_kill_warm_start);
    tcase_add_test(t, resume_after_kill_features);
    tcase_add_test(t, refuses_mlp);
    tcase_add_test(t, exploit_takes_the_front);
    suite_add_tcase(s, t);
    return s;
}

TT_MAIN(suite)
